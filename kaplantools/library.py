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


def _read_header(path: Path) -> tuple[str, bool]:
    text = path.read_text(encoding="utf-8")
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
    """Fully qualified names of the non-partial models of ``KaplanHydro.Examples``."""
    examples = f"{package_dir.name}.Examples."
    return [c.name for c in library_classes(package_dir) if c.name.startswith(examples) and c.simulatable_kind]


def experiment_annotation(model_class: ModelicaClass) -> dict[str, float]:
    """StopTime, Interval and Tolerance of a class's ``experiment`` annotation."""
    text = model_class.path.read_text(encoding="utf-8")
    match = re.search(r"experiment\s*\(([^)]*)\)", text)
    if match is None:
        raise ValueError(f"{model_class.name}: no experiment annotation")
    values: dict[str, float] = {}
    for key, value in re.findall(r"(\w+)\s*=\s*([-+0-9.eE]+)", match.group(1)):
        values[key] = float(value)
    return values


def find_class(name: str, package_dir: Path = LIBRARY_DIR) -> ModelicaClass:
    """The class called ``name``; a clear error naming it when the library has none."""
    for cls in library_classes(package_dir):
        if cls.name == name:
            return cls
    raise KeyError(f"the library has no class {name!r}")
