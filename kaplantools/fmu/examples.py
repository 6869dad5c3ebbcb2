"""The example models of the library: every non-partial class of ``KaplanHydro.Examples``."""
from __future__ import annotations

import re
from pathlib import Path

from ..paths import LIBRARY_DIR

_CLASS_HEADER = re.compile(
    r"^\s*(?:within[^;]*;\s*)?(?P<prefixes>(?:(?:encapsulated|partial|final|replaceable|expandable)\s+)*)"
    r"(?P<kind>model|block|class|package|connector|record|function|type)\s+(?P<name>\w+)",
    re.MULTILINE,
)


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL)
    return re.sub(r"//[^\n]*", " ", text)


def _is_simulatable(path: Path, name: str) -> bool:
    match = _CLASS_HEADER.search(_strip_comments(path.read_text()))
    if not match or match.group("name") != name:
        return False
    return "partial" not in match.group("prefixes").split() and match.group("kind") in ("model", "block", "class")


def list_examples(library_dir: Path = LIBRARY_DIR, package: str = "Examples") -> list[str]:
    """Full names of the example models, in ``package.order`` order."""
    pkg_dir = library_dir / package
    order_file = pkg_dir / "package.order"
    if not order_file.is_file():
        return []
    names = [line.strip() for line in order_file.read_text().splitlines() if line.strip()]
    out = []
    for name in names:
        path = pkg_dir / f"{name}.mo"
        if path.is_file() and _is_simulatable(path, name):
            out.append(f"{library_dir.name}.{package}.{name}")
    return out


def short_name(model_name: str) -> str:
    return model_name.rsplit(".", 1)[-1]


_EXPERIMENT = re.compile(r"\bexperiment\s*\((?P<args>[^()]*)\)")
_EXPERIMENT_ARG = re.compile(r"(?P<key>StartTime|StopTime|Tolerance|Interval)\s*=\s*(?P<value>[-+0-9.eE]+)")


def experiment_annotation(model_name: str, library_dir: Path = LIBRARY_DIR) -> dict[str, float]:
    """StartTime/StopTime/Tolerance/Interval of a library class's ``experiment`` annotation.

    The class is looked up as one-class-per-file under ``library_dir``; an
    absent file or annotation gives an empty dict (annotations are not inherited).
    """
    parts = model_name.split(".")
    if not parts or parts[0] != library_dir.name:
        return {}
    path = library_dir.joinpath(*parts[1:]).with_suffix(".mo")
    if not path.is_file():
        return {}
    match = _EXPERIMENT.search(_strip_comments(path.read_text()))
    if not match:
        return {}
    return {m.group("key"): float(m.group("value")) for m in _EXPERIMENT_ARG.finditer(match.group("args"))}
