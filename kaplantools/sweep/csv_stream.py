"""A sweep's CSV written row by row, so that a sweep of millions of cases holds none of its rows.

The rows go to ``<name>.csv.partial`` and the file takes its real name only when the
sweep has finished: a sweep that stops half-way leaves no table that looks complete.
Each case is written at most once (a bitmap of written case ids, one byte per case),
and the lines are exactly those of :func:`kaplantools.sweep.output.write_csv`.
"""
from __future__ import annotations

import csv
import re
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType

from kaplantools.sweep.engine import CaseRow
from kaplantools.sweep.output import csv_columns


class DuplicateCase(RuntimeError):
    """A case id arrived twice; the writer keeps the first and refuses to write a second line."""


class CsvRowWriter:
    """Appends rows to a CSV; ``close()`` renames the finished file into place."""

    def __init__(self, path: Path, parameter_names: Sequence[str], outputs: Sequence[str], total: int,
                 extra_columns: Sequence[str] = ()) -> None:
        self.path = path
        self._partial = path.with_name(path.name + ".partial")
        path.parent.mkdir(parents=True, exist_ok=True)
        self._handle = self._partial.open("w", newline="", encoding="utf-8")
        self._writer = csv.DictWriter(self._handle, fieldnames=csv_columns(parameter_names, outputs, extra_columns))
        self._writer.writeheader()
        self._written = bytearray(total)
        self.rows = 0
        self.failed = 0
        self.failures: dict[str, int] = {}

    def write(self, row: CaseRow) -> None:
        if self._written[row.index]:
            raise DuplicateCase(f"case {row.index} arrived a second time")
        self._written[row.index] = 1
        line: dict[str, str] = {"case": str(row.index), "status": row.status, "error": row.error}
        line.update({k: repr(v) for k, v in row.parameters.items()})
        line.update({k: repr(v) for k, v in row.results.items()})
        self._writer.writerow(line)
        self.rows += 1
        if not row.ok:
            self.failed += 1
            # As output.failure_counts: numbers stripped so that equal causes group.
            key = re.sub(r"(?<![A-Za-z_])[-+]?\d[\d.eE+-]*", "#", row.error)
            self.failures[key] = self.failures.get(key, 0) + 1

    def missing(self) -> list[int]:
        return [i for i, done in enumerate(self._written) if not done]

    def close(self) -> Path:
        self._handle.close()
        self._partial.replace(self.path)
        return self.path

    def abort(self) -> None:
        self._handle.close()
        self._partial.unlink(missing_ok=True)

    def __enter__(self) -> "CsvRowWriter":
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 tb: TracebackType | None) -> None:
        if kind is None:
            self.close()
        else:
            self.abort()
