"""What a sweep hands back to people: the CSV table, a progress line, a summary of failures."""
from __future__ import annotations

import csv
import re
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TextIO

from kaplantools.sweep.engine import CaseRow
from kaplantools.sweep.runners import STATISTICS


def csv_columns(parameter_names: Sequence[str], outputs: Sequence[str]) -> list[str]:
    return (["case", "status", "error", *parameter_names]
            + [f"{name}:{stat}" for name in outputs for stat in STATISTICS])


def write_csv(rows: Sequence[CaseRow], parameter_names: Sequence[str], outputs: Sequence[str], path: Path) -> Path:
    """One line per row; a failed row leaves the result columns empty (never NaN)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = csv_columns(parameter_names, outputs)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            # repr keeps every digit, so the CSV reads back to the same floats.
            line: dict[str, str] = {"case": str(row.index), "status": row.status, "error": row.error}
            line.update({k: repr(v) for k, v in row.parameters.items()})
            line.update({k: repr(v) for k, v in row.results.items()})
            writer.writerow(line)
    return path


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


class StderrProgress:
    """A one-line progress bar redrawn in place on a terminal stream."""

    def __init__(self, stream: TextIO = sys.stderr, width: int = 30) -> None:
        self._stream = stream
        self._width = width
        self._start = time.perf_counter()

    def __call__(self, done: int, total: int, failed: int) -> None:
        elapsed = time.perf_counter() - self._start
        filled = int(self._width * done / total) if total else self._width
        rate = done / elapsed if elapsed > 0 else 0.0
        bar = "#" * filled + "." * (self._width - filled)
        end = "\n" if done >= total else ""
        self._stream.write(f"\r[{bar}] {done}/{total} failed {failed} {rate:6.1f} runs/s {elapsed:6.1f} s{end}")
        self._stream.flush()


def failure_counts(rows: Sequence[CaseRow]) -> Mapping[str, int]:
    """How often each failure reason occurs, its numbers stripped so that equal causes group."""
    counts: dict[str, int] = {}
    for row in rows:
        if not row.ok:
            key = re.sub(r"(?<![A-Za-z_])[-+]?\d[\d.eE+-]*", "#", row.error)
            counts[key] = counts.get(key, 0) + 1
    return counts
