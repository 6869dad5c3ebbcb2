"""A sweep written to its CSV while it runs: in case order, locked, interruptible and resumable.

- **Order and durability.** Rows go to ``<out>.partial`` in case order, each as soon as every
  earlier case has its row, and the file is flushed after each such batch. An interrupted
  sweep's partial output is therefore a prefix of the complete table, whatever stopped it.
- **Rows that finish early.** A row whose earlier cases are still running is appended to the
  journal ``<out>.partial.rows`` (the same CSV lines, in the order they arrive) and flushed at
  once, so that no finished case is lost when the sweep stops: an interrupted sweep keeps its
  journal (rewritten atomically to hold only the rows that are not yet in the partial output),
  a killed one keeps what it had appended. The journal is removed with the partial output.
- **One writer.** The sweep holds an exclusive lock on ``<out>.lock``
  (:class:`kaplantools.outputs.OutputLock`) from before its first case to after its last
  row; a second sweep to the same ``--out`` is refused with a message naming the holder.
- **The final file** appears by an atomic rename of the partial output in the same folder: an
  existing ``<out>`` is not touched before the new table is complete.
- **Resume.** ``<out>.partial.json`` records a hash of the sweep (the model and its FMU's bytes,
  the horizon, the outputs, the columns, the number of cases); each case is identified by a
  hash of the model and its parameter values (:func:`case_key`). A resumed sweep checks that
  the partial output belongs to the same sweep and that its rows are the first cases, cuts a
  row torn by a kill, takes over the journal's rows (checked in the same way), skips every done
  case and runs the others only: the result is byte for byte the table of an uninterrupted run.
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import re
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from threading import Event

from kaplantools.outputs import OutputLock, atomic_write_text, check_output_location
from kaplantools.sweep.csv_stream import DuplicateCase
from kaplantools.sweep.engine import CaseRow, ProgressCallback
from kaplantools.sweep.output import csv_columns, csv_line
from kaplantools.sweep.spec import Case

#: Bytes per CSV field assumed when the free space for a sweep's table is checked (a repr'd float is ~20).
BYTES_PER_FIELD = 24


class ResumeError(ValueError):
    """The partial output cannot be continued by this sweep; the message says why."""


class SweepBroken(RuntimeError):
    """The sweep's machinery failed after cases had finished (e.g. a worker that can no longer be started).

    Not a usage error: the finished rows are kept for ``--resume``. A set-up failure before
    any row of this run is a :class:`~kaplantools.sweep.engine.SweepSetupError` instead.
    """


def partial_path(out: Path) -> Path:
    return out.with_name(out.name + ".partial")


def meta_path(out: Path) -> Path:
    return out.with_name(out.name + ".partial.json")


def journal_path(out: Path) -> Path:
    return out.with_name(out.name + ".partial.rows")


def case_key(model_key: str, case: Mapping[str, float]) -> str:
    """A case's identity: the model and its parameter values (exact: repr of each float)."""
    text = json.dumps([model_key, sorted((name, repr(float(value))) for name, value in case.items())])
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def file_digest(path: Path) -> str:
    h = hashlib.sha256()
    with Path(path).open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def expected_csv_bytes(cases: int, columns: int) -> int:
    """The table's size; twice that, as the journal may hold up to every row while the sweep runs."""
    return 2 * (cases + 1) * columns * BYTES_PER_FIELD


@dataclass
class StreamState:
    """What has been written so far; failure reasons with their numbers stripped, as output.failure_counts."""

    rows: int = 0
    failed: int = 0
    failures: dict[str, int] = field(default_factory=dict)

    def count(self, status_ok: bool, error: str) -> None:
        self.rows += 1
        if not status_ok:
            self.failed += 1
            key = re.sub(r"(?<![A-Za-z_])[-+]?\d[\d.eE+-]*", "#", error)
            self.failures[key] = self.failures.get(key, 0) + 1


class PartialOutput:
    """The locked ``<out>.partial`` of one sweep; rows are handed in any order and written in case order."""

    def __init__(self, out: Path, parameter_names: Sequence[str], outputs: Sequence[str],
                 cases: Sequence[Case], model_key: str, setup: Mapping[str, object],
                 extra_columns: Sequence[str] = (), resume: bool = False) -> None:
        self.out = Path(out)
        self.partial = partial_path(self.out)
        self.meta = meta_path(self.out)
        self.journal = journal_path(self.out)
        self.columns = csv_columns(parameter_names, outputs, extra_columns)
        self._parameter_names = list(parameter_names)
        self._cases = cases
        self._model_key = model_key
        self.sweep_key = hashlib.sha256(json.dumps(
            [model_key, dict(setup), self.columns, len(cases)], sort_keys=True, default=repr).encode()).hexdigest()
        self.state = StreamState()
        # Rows whose earlier cases have no row yet: their CSV fields, ok, error (also kept in the journal).
        self._buffer: dict[int, tuple[list[str], bool, str]] = {}
        check_output_location(self.out, expected_csv_bytes(len(cases), len(self.columns)))
        self._lock = OutputLock(self.out).acquire()
        try:
            self.next_index = self._resume() if resume else self._fresh()
            self.taken_over = self.next_index + len(self._buffer)
            self._drain()
        except BaseException:
            self._lock.release()
            raise

    # --- opening --------------------------------------------------------------------------

    def _fresh(self) -> int:
        if self.partial.exists():
            raise ResumeError(f"{self.partial} holds the rows of an interrupted sweep: run again with --resume "
                              f"to continue it, or delete it to start anew")
        atomic_write_text(self.meta, json.dumps({"sweep": self.sweep_key, "cases": len(self._cases)}) + "\n")
        self._handle = self.partial.open("w", newline="", encoding="utf-8")
        self._writer = csv.writer(self._handle)
        self._writer.writerow(self.columns)
        self._handle.flush()
        self._journal = self.journal.open("w", newline="", encoding="utf-8")
        self._journal_writer = csv.writer(self._journal)
        self._journal_writer.writerow(self.columns)
        self._journal.flush()
        return 0

    def _resume(self) -> int:
        if not self.partial.is_file():
            raise ResumeError(f"--resume: there is no partial output {self.partial} to continue")
        try:
            meta = json.loads(self.meta.read_text(encoding="utf-8"))
        except (OSError, ValueError) as error:
            raise ResumeError(f"--resume: cannot read {self.meta}: {error}") from error
        if meta.get("sweep") != self.sweep_key:
            raise ResumeError(f"--resume: {self.partial} was written by a different sweep (another model, FMU, "
                              f"horizon, outputs or set of cases); delete it or give the same sweep")
        records = self._whole_records(self.partial)
        for k, record in enumerate(records):
            index = self._check_record(self.partial, k, record)
            if index != k:
                raise ResumeError(f"--resume: row {k + 1} of {self.partial} is case {record[0]!r}, "
                                  f"expected {k}: not a partial output of this sweep")
            line = dict(zip(self.columns, record))
            self.state.count(line["status"] == "ok", line["error"])
        good = len(records)
        self._handle = self.partial.open("a", newline="", encoding="utf-8")
        self._writer = csv.writer(self._handle)
        # The journal of the rows that finished before an earlier case (absent in partial outputs of older runs).
        if self.journal.is_file():
            for k, record in enumerate(self._whole_records(self.journal)):
                index = self._check_record(self.journal, k, record)
                if index >= good and index not in self._buffer:
                    line = dict(zip(self.columns, record))
                    self._buffer[index] = (record, line["status"] == "ok", line["error"])
            self._journal = self.journal.open("a", newline="", encoding="utf-8")
            self._journal_writer = csv.writer(self._journal)
        else:
            self._journal = self.journal.open("w", newline="", encoding="utf-8")
            self._journal_writer = csv.writer(self._journal)
            self._journal_writer.writerow(self.columns)
            self._journal.flush()
        return good

    def _whole_records(self, path: Path) -> list[list[str]]:
        """The rows of ``path`` after its header; a last row torn by a kill is cut off the file."""
        text = path.read_bytes().decode("utf-8")
        records = list(csv.reader(io.StringIO(text, newline="")))
        if not records or records[0] != self.columns:
            raise ResumeError(f"--resume: the columns of {path} are not those of this sweep")
        # Re-render the records: the longest prefix that matches the file byte for byte is kept,
        # which drops a last row torn by a kill (it is run again).
        kept = len(_render(records[0]))
        good = 0
        for record in records[1:]:
            piece = _render(record)
            if len(record) != len(self.columns) or not text.startswith(piece, kept):
                break
            kept += len(piece)
            good += 1
        os.truncate(path, len(text[:kept].encode("utf-8")))
        return records[1:1 + good]

    def _check_record(self, path: Path, k: int, record: Sequence[str]) -> int:
        """The case index of row ``k`` of ``path``; ResumeError unless it is a case of this sweep with its values."""
        line = dict(zip(self.columns, record))
        index = int(line["case"]) if line["case"].isdigit() else -1
        if not 0 <= index < len(self._cases):
            raise ResumeError(f"--resume: row {k + 1} of {path} is case {line['case']!r}, which this sweep "
                              f"does not have: not a partial output of this sweep")
        try:
            done = {n: float(line[n]) for n in self._parameter_names if line.get(n, "") != ""}
        except ValueError as error:
            raise ResumeError(f"--resume: row {k + 1} of {path}: {error}") from error
        if case_key(self._model_key, done) != case_key(self._model_key, self._cases[index]):
            raise ResumeError(f"--resume: the parameters of case {index} in {path} differ from this "
                              f"sweep's case {index}")
        return index

    # --- writing --------------------------------------------------------------------------

    def remaining(self) -> Iterator[tuple[int, Case]]:
        """The cases without a row yet (neither in the partial output nor in the journal), in case order."""
        for index in range(self.next_index, len(self._cases)):
            if index not in self._buffer:
                yield index, self._cases[index]

    @property
    def complete(self) -> bool:
        return self.next_index == len(self._cases)

    @property
    def kept(self) -> int:
        """Rows of finished cases held: in the partial output and (not yet there) in the journal."""
        return self.next_index + len(self._buffer)

    @property
    def journaled_failed(self) -> int:
        return sum(not ok for _record, ok, _error in self._buffer.values())

    def add(self, row: CaseRow) -> None:
        if row.index < self.next_index or row.index in self._buffer:
            raise DuplicateCase(f"case {row.index} arrived a second time")
        line = csv_line(row)
        extra = set(line) - set(self.columns)
        if extra:
            raise ValueError(f"case {row.index} has fields that are not columns of the table: {sorted(extra)}")
        record = [line.get(column, "") for column in self.columns]
        self._buffer[row.index] = (record, row.ok, row.error)
        if row.index != self.next_index:
            # Kept at once: the sweep may stop before the cases in front of it are done.
            self._journal_writer.writerow(record)
            self._journal.flush()
        self._drain()

    def _drain(self) -> None:
        wrote = False
        while self.next_index in self._buffer:
            record, ok, error = self._buffer.pop(self.next_index)
            self._writer.writerow(record)
            self.state.count(ok, error)
            self.next_index += 1
            wrote = True
        if wrote:
            self._handle.flush()

    def finish(self) -> Path:
        """Rename the complete table onto ``out`` and release the lock."""
        if not self.complete:
            raise RuntimeError(f"the sweep ended without the rows of cases {self.next_index} and after")
        try:
            self._handle.flush()
            os.fsync(self._handle.fileno())
            self._handle.close()
            # The journal first: a complete partial output does not need it, a journal without one is never read.
            self._journal.close()
            self.journal.unlink(missing_ok=True)
            os.replace(self.partial, self.out)
            self.meta.unlink(missing_ok=True)
        finally:
            self._lock.release()
        return self.out

    def suspend(self) -> None:
        """Keep the partial output and the journal of the rows past it for --resume; release the lock.

        The journal is rewritten (atomically) to hold just the rows that are not in the partial
        output yet. A sweep that kept no row at all holds nothing to keep: its files are removed,
        so that a sweep that failed at its set-up can simply be run again.
        """
        try:
            if not self._handle.closed:
                self._handle.flush()
                os.fsync(self._handle.fileno())
                self._handle.close()
            if not self._journal.closed:
                self._journal.close()
            if self.kept == 0:
                self.journal.unlink(missing_ok=True)
                self.partial.unlink(missing_ok=True)
                self.meta.unlink(missing_ok=True)
            else:
                lines = [_render(self.columns)] + [_render(self._buffer[i][0]) for i in sorted(self._buffer)]
                try:
                    atomic_write_text(self.journal, "".join(lines))
                except OSError:  # e.g. the full disk that stopped the sweep: the appended journal still serves
                    pass
        finally:
            self._lock.release()


def sweep_setup(spec, backend: str, driver: str, factory: object) -> tuple[str, dict[str, object]]:
    """(model key, setup) that identify a sweep for --resume: the FMU's bytes where there is one."""
    fmu = getattr(factory, "fmu_path", None)
    model_key = spec.qualified_model + (f"@{file_digest(Path(fmu))}" if fmu is not None else "")
    setup = {"stop_time": repr(spec.stop_time), "output_interval": repr(spec.output_interval),
             "outputs": list(spec.outputs), "relative_tolerance": repr(spec.relative_tolerance),
             "backend": backend, "driver": driver, "inflow": repr(spec.inflow), "indicators": repr(spec.indicators)}
    return model_key, setup


def _render(record: Sequence[str]) -> str:
    buffer = io.StringIO(newline="")
    csv.writer(buffer).writerow(record)
    return buffer.getvalue()


@dataclass(frozen=True)
class StreamOutcome:
    """How a streamed sweep ended: ``complete`` (the table is at ``path``) or stopped with rows kept."""

    complete: bool
    path: Path
    rows: int
    failed: int
    failures: dict[str, int]
    total: int
    resumed: int = 0
    """Rows taken over from the partial output and the journal of an earlier run."""
    journaled: int = 0
    """Of ``rows``, those kept in the journal (finished while an earlier case had not)."""


def run_sweep_to_csv(spec, out: Path, *, backend: str = "fmu", fmu_dir: Path | None = None, driver: str = "lean",
                     workers: int = 1, dask: object = None, chunk_size: int = 16,
                     time_limit: float | None = None, resume: bool = False, stop: Event | None = None,
                     grace: float = 10.0, progress: ProgressCallback | None = None) -> StreamOutcome:
    """Every case of ``spec`` in worker processes (or on the Dask cluster ``dask``), streamed into ``out``.

    Raises OutputLocationError (refused output, also OutputBusy), ResumeError, SweepSetupError
    and the back end's errors before any case runs, SweepBroken when the machinery fails after
    rows of this run were kept (they stay for ``resume``); returns with ``complete = False`` when
    ``stop`` was set (the partial output is kept for ``resume``). ``dask``: a scheduler address
    (``local:N`` for a new local cluster) or a ``distributed.Client``; None runs on the local process pool.
    """
    from kaplantools.paths import DEFAULT_FMU_DIR
    from kaplantools.sweep import engine

    out = Path(out)
    check_output_location(out, expected_csv_bytes(len(spec.cases), len(spec.parameter_names) + 8))
    factory = engine.factory_for(spec, backend, fmu_dir or DEFAULT_FMU_DIR, driver)
    model_key, setup = sweep_setup(spec, backend, driver, factory)
    partial = PartialOutput(out, spec.parameter_names, spec.outputs, spec.cases, model_key, setup,
                            spec.indicator_columns, resume=resume)
    resumed = partial.taken_over
    total = len(spec.cases)

    def on_row(row: CaseRow) -> None:
        partial.add(row)
        if progress:
            progress(partial.kept, total, partial.state.failed + partial.journaled_failed)

    try:
        if dask is None:
            from kaplantools.sweep.pool import WorkerPool

            with tempfile.TemporaryDirectory(prefix="kaplan-sweep-") as tmp:
                WorkerPool(factory, spec.outputs, spec.stop_time, workers, Path(tmp), chunk_size=chunk_size,
                           time_limit=time_limit).run(partial.remaining(), on_row, stop, grace)
        else:
            from kaplantools.sweep.dask_engine import dask_client, run_cases_dask

            with dask_client(dask) if isinstance(dask, str) else nullcontext(dask) as client:
                run_cases_dask(client, factory, partial.remaining(), spec.outputs, spec.stop_time, on_row,
                               chunk_size, time_limit, stop=stop, grace=grace, total=total - resumed,
                               in_order=False)
    except engine.SweepSetupError as error:
        finished = partial.kept - resumed
        partial.suspend()
        if finished:
            raise SweepBroken(f"{error} (after {finished} cases of this run had finished)") from error
        raise
    except BaseException:
        partial.suspend()
        raise
    state = partial.state
    kept = partial.kept
    failed = state.failed + partial.journaled_failed
    if partial.complete:
        partial.finish()
    else:
        partial.suspend()
    return StreamOutcome(partial.complete, out if partial.complete else partial.partial, kept, failed,
                         dict(state.failures), total, resumed, kept - state.rows)
