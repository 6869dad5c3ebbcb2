"""Discover the classes of the KaplanHydro Modelica library from its files.

The library follows the one-class-per-file layout with a ``package.order`` in
every package, so the class tree can be read without a Modelica compiler.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from kaplantools.paths import LIBRARY_DIR

# The class header after `within ...;`: optional prefixes, the restriction, the name.
_HEADER = re.compile(
    r"^\s*(?P<prefixes>(?:(?:partial|encapsulated|final|expandable|operator|pure|impure)\s+)*)"
    r"(?P<restriction>model|block|connector|record|type|package|function|class)\s+(?P<name>\w+)",
    re.MULTILINE,
)


@dataclass(frozen=True)
class ModelicaClass:
    """One class of the library as declared in its file."""

    name: str  # fully qualified, e.g. "KaplanHydro.Components.Dam"
    restriction: str  # "model", "block", "package", ...
    partial: bool
    path: Path

    @property
    def simulatable_kind(self) -> bool:
        """True for a non-partial model or block, the classes a tool can instantiate on their own."""
        return self.restriction in ("model", "block") and not self.partial


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL)
    return re.sub(r"//[^\n]*", " ", text)


def _read_header(path: Path) -> tuple[str, bool]:
    text = _strip_comments(path.read_text(encoding="utf-8"))
    body = re.sub(r"^\s*within[^;]*;", "", text, count=1)
    match = _HEADER.search(body)
    if match is None:
        raise ValueError(f"{path}: no Modelica class header found")
    return match.group("restriction"), "partial" in match.group("prefixes").split()


def library_classes(package_dir: Path = LIBRARY_DIR, prefix: str | None = None) -> list[ModelicaClass]:
    """All classes of a package directory, in ``package.order`` order, depth first."""
    prefix = prefix or package_dir.name
    order_file = package_dir / "package.order"
    if not order_file.is_file():
        raise FileNotFoundError(f"package {prefix}: missing {order_file}")
    restriction, partial = _read_header(package_dir / "package.mo")
    classes = [ModelicaClass(prefix, restriction, partial, package_dir / "package.mo")]
    for entry in order_file.read_text(encoding="utf-8").split():
        sub_dir = package_dir / entry
        if sub_dir.is_dir():
            classes.extend(library_classes(sub_dir, f"{prefix}.{entry}"))
            continue
        file = package_dir / f"{entry}.mo"
        if not file.is_file():
            raise FileNotFoundError(f"package {prefix}: package.order lists {entry!r} but {file} does not exist")
        restriction, partial = _read_header(file)
        classes.append(ModelicaClass(f"{prefix}.{entry}", restriction, partial, file))
    return classes


def example_models(package_dir: Path = LIBRARY_DIR) -> list[str]:
    """Fully qualified names of the non-partial models and blocks of the library's ``Examples`` package."""
    examples = package_dir / "Examples"
    if not examples.is_dir():
        return []
    return [c.name for c in library_classes(examples, f"{package_dir.name}.Examples") if c.simulatable_kind]


def short_name(model: str) -> str:
    """The last part of a fully qualified class name: ``KaplanHydro.Examples.OpenLoopPlant`` -> ``OpenLoopPlant``."""
    return model.rsplit(".", 1)[-1]


def qualified_name(name: str, package_dir: Path = LIBRARY_DIR) -> str:
    """The full name of ``name``: an example's short name (``OpenLoopPlant``) or any class's full name.

    Raises KeyError naming ``name`` and listing the examples when the library has no such class.
    """
    examples = example_models(package_dir)
    if "." in name:
        if any(cls.name == name for cls in library_classes(package_dir)):
            return name
    else:
        for example in examples:
            if short_name(example) == name:
                return example
    raise KeyError(f"unknown model {name!r}; examples: {', '.join(map(short_name, examples))}")


def find_class(name: str, package_dir: Path = LIBRARY_DIR) -> ModelicaClass:
    """The class called ``name``; a clear error naming it when the library has none."""
    for cls in library_classes(package_dir):
        if cls.name == name:
            return cls
    raise KeyError(f"the library has no class {name!r}")


_EXPERIMENT = re.compile(r"\bexperiment\s*\((?P<args>[^()]*)\)")
_EXPERIMENT_ARG = re.compile(r"(?P<key>StartTime|StopTime|Tolerance|Interval)\s*=\s*(?P<value>[-+0-9.eE]+)")


def experiment_annotation(name: str, package_dir: Path = LIBRARY_DIR) -> dict[str, float]:
    """StartTime, StopTime, Interval and Tolerance of a class's own ``experiment`` annotation.

    Empty when the class has none (annotations are not inherited).
    """
    return experiment_in_source(find_class(name, package_dir).path.read_text(encoding="utf-8"))


def experiment_in_source(source: str) -> dict[str, float]:
    """The first ``experiment(...)`` annotation in Modelica source text (comments ignored); empty if none."""
    text = _strip_comments(source)
    match = _EXPERIMENT.search(text)
    if match is None:
        return {}
    return {m.group("key"): float(m.group("value")) for m in _EXPERIMENT_ARG.finditer(match.group("args"))}
