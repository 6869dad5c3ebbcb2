"""Which row of OMEdit's Libraries browser shows a class once the browser is filtered and expanded.

OMEdit keeps a class in the filtered tree when its name matches the filter or one of its classes
does, in ``package.order`` order; read from the library's files (kaplantools.library), so a new
class moves the rows without a change here.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Sequence

from ..library import library_classes
from ..paths import LIBRARY_DIR


def filter_for(short_name: str) -> str:
    """A filter that keeps exactly the classes of this short name (and their packages)."""
    return rf"(^|\.){re.escape(short_name)}$"


def filter_for_all(short_names: Sequence[str]) -> str:
    """A filter that keeps exactly the classes of these short names (and their packages)."""
    return rf"(^|\.)({'|'.join(re.escape(n) for n in short_names)})$"


def visible_rows(pattern: str, package_dir: Path = LIBRARY_DIR) -> list[str]:
    """Full names of the rows of the filtered, fully expanded tree, top to bottom."""
    names = [c.name for c in library_classes(package_dir)]
    regex = re.compile(pattern)
    matching = [n for n in names if regex.search(n.rsplit(".", 1)[-1]) or regex.search(n)]
    keep = {n for n in names if any(m == n or m.startswith(n + ".") for m in matching)}
    return [n for n in names if n in keep]


def row_of(name: str, package_dir: Path = LIBRARY_DIR) -> tuple[str, int]:
    """The filter to type and the 0-based row at which ``name`` then shows."""
    pattern = filter_for(name.rsplit(".", 1)[-1])
    rows = visible_rows(pattern, package_dir)
    if name not in rows:
        raise ValueError(f"{name} is not a class of the library in {package_dir}")
    return pattern, rows.index(name)


def rows_of_all(names: Sequence[str], package_dir: Path = LIBRARY_DIR) -> tuple[str, dict[str, int]]:
    """The one filter that shows every class of ``names``, and the 0-based row of each once it is typed."""
    pattern = filter_for_all(sorted({n.rsplit(".", 1)[-1] for n in names}))
    rows = visible_rows(pattern, package_dir)
    missing = [n for n in names if n not in rows]
    if missing:
        raise ValueError(f"{missing} are not classes of the library in {package_dir}")
    return pattern, {n: rows.index(n) for n in names}


def groups_that_fit(names: Sequence[str], max_row: int, package_dir: Path = LIBRARY_DIR) -> list[list[str]]:
    """``names`` in order, cut into groups whose combined filter shows every row at or above ``max_row``
    (the Libraries browser shows about 16 rows without scrolling)."""
    groups: list[list[str]] = []
    for name in names:
        trial = (groups[-1] if groups else []) + [name]
        if groups and max(rows_of_all(trial, package_dir)[1].values()) <= max_row:
            groups[-1] = trial
        else:
            if max(rows_of_all([name], package_dir)[1].values()) > max_row:
                raise ValueError(f"{name} is below row {max_row} even under a filter of its own")
            groups.append([name])
    return groups
