"""The local process pool of a sweep: one :class:`~kaplantools.sweep.case_process.CaseChild` per worker.

``concurrent.futures.ProcessPoolExecutor`` breaks as a whole when one worker dies: every queued
task fails with BrokenProcessPool, so one crashing FMU turned most of a sweep into failed rows.
This pool keeps its own children and talks to them over their pipes from one loop in the
calling thread:

- **Feeding.** A child gets at most ``DEPTH`` chunks of cases ahead, so that it never waits
  for the parent, and sends the rows of a chunk together (and, from a thread of its own, those
  it has every ``ROW_FLUSH_PERIOD``, also while a long case runs in compiled code), so that the
  parent wakes seldom (a wake-up per case took a core from the workers on a small machine) and
  no finished row waits in a child that may be killed. Which case a
  child is running it writes into a small file shared with the parent
  (:meth:`~kaplantools.sweep.case_process.CaseChild.running`): the case a dead child was
  running is known, and so is the start of a case for the time limit. Cases are taken in case order, at most ``window`` cases past the oldest unfinished
  one, so the rows waiting for an earlier case stay few (they are kept in the output's journal meanwhile).
- **A dead child** costs only the case it was running: that case is run once more on a fresh
  child and, if that dies too, becomes a failed row with the cause (the signal; out of memory
  when the kernel's OOM-kill count shows it). Its other cases run again untouched. After a
  crash inside a chunk of the compiled loop the chunk's cases are run one by one.
- **Stopping.** When ``stop`` is set (SIGINT, SIGTERM) no case is sent any more and each child is
  asked to stop: it finishes the case it is running (a compiled chunk: the chunk), sends the rows
  it has and starts no other. Cases still running after ``grace`` seconds are killed; they and the
  cases that never started are left unfinished (a resumed sweep runs them).
"""
from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import wait
from pathlib import Path
from threading import Event

from kaplantools.sweep.case_process import CaseChild, crash_reason, time_limit_reason
from kaplantools.sweep.engine import FAILED, CaseRow, SweepSetupError
from kaplantools.sweep.runners import RunnerFactory
from kaplantools.sweep.spec import Case

#: Chunks a child may have waiting: one running, one queued, so that it never idles between chunks.
DEPTH = 2

#: How long the loop sleeps at most between looks at the stop flag and the time limits [s].
TICK = 0.2


@dataclass
class _Slot:
    child: CaseChild | None = None
    # (index, case), oldest first: the cases sent to the child without a row yet.
    pending: deque = field(default_factory=deque)
    # Number of cases of each chunk in flight, oldest first.
    due: deque = field(default_factory=deque)
    watched: int | None = None  # the case the child was running when last looked at
    since: float = 0.0  # when that was first seen


@dataclass
class PoolOutcome:
    """``complete``: every case has its row; else the run was stopped and ``unfinished`` cases remain."""

    complete: bool
    unfinished: int = 0


class WorkerPool:
    """``workers`` children running ``factory``'s runner; :meth:`run` hands each case's row to ``on_row``.

    Rows arrive in the order the chunks finish, not in case order (see
    :class:`kaplantools.sweep.stream.PartialOutput`).
    """

    def __init__(self, factory: RunnerFactory, outputs: Sequence[str], stop_time: float, workers: int,
                 workdir: Path, chunk_size: int = 16, time_limit: float | None = None,
                 window: int | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self._args = (factory, list(outputs), float(stop_time), workdir)
        self._chunk = max(1, chunk_size)
        self._time_limit = time_limit
        self._window = window or max(64, 8 * workers * self._chunk)
        self._slots = [_Slot() for _ in range(workers)]
        self._retry: deque[tuple[int, Case]] = deque()
        self._crashed: set[int] = set()
        self._lookahead: deque[tuple[int, Case]] = deque()
        self._source: Iterator[tuple[int, Case]] = iter(())
        self._exhausted = False
        self._abandoned = 0

    def run(self, cases: Iterable[tuple[int, Case]], on_row: Callable[[CaseRow], None],
            stop: Event | None = None, grace: float = 10.0) -> PoolOutcome:
        self._source, self._exhausted = iter(cases), False
        self._lookahead.clear()
        self._retry.clear()
        self._crashed.clear()
        self._abandoned = 0
        deadline: float | None = None
        try:
            while True:
                stopping = stop is not None and stop.is_set()
                if stopping and deadline is None:
                    deadline = time.monotonic() + grace
                    for slot in self._slots:
                        if slot.child is not None:
                            slot.child.request_stop()
                if not stopping:
                    self._feed()
                running = any(s.pending for s in self._slots)
                if not running and not self._retry and self._peek() is None:
                    return PoolOutcome(True)
                if stopping and (not running or time.monotonic() > deadline):  # type: ignore[operator]
                    left = sum(len(s.pending) for s in self._slots) + self._abandoned
                    return PoolOutcome(False, unfinished=left + self._count_left())
                busy = {s.child.inbox: s for s in self._slots
                        if s.child is not None and (s.pending or not s.child.ready)}
                for conn in wait(list(busy), TICK):
                    self._receive(busy[conn], on_row, stopping)
                if self._time_limit is not None:
                    self._enforce_time_limit(on_row)
        finally:
            for slot in self._slots:
                self._discard(slot)

    # --- the case queue: retries first, then the cases in order within the window -----------

    def _peek(self) -> tuple[int, Case] | None:
        if not self._lookahead and not self._exhausted:
            try:
                self._lookahead.append(next(self._source))
            except StopIteration:
                self._exhausted = True
        return self._lookahead[0] if self._lookahead else None

    def _oldest_unfinished(self) -> int | None:
        candidates = [slot.pending[0][0] for slot in self._slots if slot.pending]
        candidates += [i for i, _ in self._retry]
        head = self._peek()
        if head is not None:
            candidates.append(head[0])
        return min(candidates) if candidates else None

    def _take(self) -> list[tuple[int, Case]]:
        if self._retry:
            return [self._retry.popleft()]
        oldest = self._oldest_unfinished()
        taken: list[tuple[int, Case]] = []
        for _ in range(self._chunk):
            head = self._peek()
            if head is None or (oldest is not None and head[0] - oldest >= self._window):
                break
            taken.append(self._lookahead.popleft())
        return taken

    def _count_left(self) -> int:
        return len(self._retry) + len(self._lookahead) + sum(1 for _ in self._source)

    # --- the children -----------------------------------------------------------------------

    def _feed(self) -> None:
        for slot in self._slots:
            if slot.child is None:
                if self._retry or self._peek() is not None:
                    slot.child = CaseChild(*self._args)  # it is sent cases once it says "ready"
                continue
            if not slot.child.ready:
                continue
            while len(slot.due) < DEPTH:
                items = self._take()
                if not items:
                    break
                slot.pending.extend(items)
                slot.due.append(len(items))
                try:
                    slot.child.send(items)
                except OSError:  # dead already: the closed pipe is seen next and the cases put back
                    break

    def _receive(self, slot: _Slot, on_row: Callable[[CaseRow], None], stopping: bool) -> None:
        child = slot.child
        assert child is not None
        try:
            message = child.recv()
        except (EOFError, OSError):
            self._on_death(slot, on_row)
            return
        if not child.ready:
            kind, value = message
            if kind != "ready":
                raise SweepSetupError(value)
            child.ready, child.batched = True, bool(value)
            return
        _kind, rows, end = message
        for row in rows:
            index = slot.pending.popleft()[0]
            if row.index != index:  # the protocol keeps order; anything else is a bug worth stopping for
                raise RuntimeError(f"worker sent case {row.index} while case {index} was expected")
            on_row(row)
        slot.due[0] -= len(rows)
        if end:
            # The child stopped early on request if rows are missing: the rest of its chunk never started.
            skipped = [slot.pending.popleft() for _ in range(slot.due.popleft())]
            if stopping:
                self._abandoned += len(skipped)
            else:
                self._retry.extendleft(reversed(skipped))

    def _on_death(self, slot: _Slot, on_row: Callable[[CaseRow], None]) -> None:
        child = slot.child
        assert child is not None
        cause = child.cause()
        if not child.ready:
            self._discard(slot)
            raise SweepSetupError(f"a worker process ended while starting ({cause})")
        running = child.running()
        pending = list(slot.pending)
        batched = child.batched and slot.due and slot.due[0] > 1
        self._discard(slot)
        if not pending:
            return
        indices = [i for i, _ in pending]
        if batched:
            # A chunk in one call: the case that killed it is unknown, so its cases go one by one.
            self._retry.extendleft(reversed(pending))
            return
        # The case it was running killed it; the rows of the cases before it in its chunk were not sent
        # yet, so those run again, as do the cases behind it.
        at = indices.index(running) if running in indices else 0
        index, case = pending[at]
        again = pending[:at] + pending[at + 1:]
        if index in self._crashed:
            on_row(CaseRow(index, dict(case), FAILED, crash_reason(cause)))
        else:
            self._crashed.add(index)
            again.insert(at, (index, case))
        self._retry.extendleft(reversed(again))

    def _enforce_time_limit(self, on_row: Callable[[CaseRow], None]) -> None:
        limit = self._time_limit
        assert limit is not None
        now = time.monotonic()
        for slot in self._slots:
            child = slot.child
            if child is None or not child.ready or child.batched or not slot.pending:
                continue
            running = child.running()
            if running != slot.watched:
                slot.watched, slot.since = running, now
                continue
            indices = [i for i, _ in slot.pending]
            if running in indices and now - slot.since > limit:
                pending = list(slot.pending)
                at = indices.index(running)
                index, case = pending[at]
                self._discard(slot)
                on_row(CaseRow(index, dict(case), FAILED, time_limit_reason(limit)))
                # Its chunk's other cases run again on the next child (the rows before it were not sent).
                self._retry.extendleft(reversed(pending[:at] + pending[at + 1:]))

    @staticmethod
    def _discard(slot: _Slot) -> None:
        if slot.child is not None:
            slot.child.close()
        slot.child = None
        slot.pending.clear()
        slot.due.clear()
        slot.watched = None
