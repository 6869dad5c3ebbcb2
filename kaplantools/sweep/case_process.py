"""Runs a sweep's cases in a child process that the parent can kill: the per-case time limit.

A hanging case usually hangs inside compiled code (the FMU's C functions, CVode), where
neither a Python timeout nor a signal handler runs until the C call returns. The only
limit that acts there is the end of the process: :class:`CaseProcess` runs the back end
in a child (``python -m kaplantools.sweep.case_process``), waits for each case's row at
most ``time_limit`` seconds, and on expiry kills the child with SIGKILL, reports the case
as failed (reason "time limit of ... s exceeded") and starts a new child for the rest of
the chunk. A child that dies on its own (a segfault in the FMU) costs its current case
only, reported as a crash. The child builds its runner once and keeps it for every chunk
it is sent, so the set-up (unzipping an FMU) is paid once per child, not per case.

Messages are pickles over a pair of pipes of their own (not stdin/stdout, which an FMU may
print to). The child asks the kernel for SIGKILL when its parent dies (Linux
``PR_SET_PDEATHSIG``) and exits when its pipe closes, so a lost worker leaves no orphans.
"""
from __future__ import annotations

import ctypes
import os
import pickle
import signal
import subprocess
import sys
from collections.abc import Sequence
from multiprocessing.connection import Connection
from pathlib import Path

from kaplantools.sweep.engine import FAILED, CaseRow, SweepSetupError, run_case
from kaplantools.sweep.runners import RunnerFactory
from kaplantools.sweep.spec import Case

CRASH_REASON = "case process terminated abruptly (simulator crash)"


def time_limit_reason(limit: float) -> str:
    return f"time limit of {limit:g} s exceeded (case process killed)"


class CaseProcess:
    """One child process holding one runner; ``run_chunk`` gives a row per case, whatever happens."""

    def __init__(self, factory: RunnerFactory, outputs: Sequence[str], stop_time: float, workdir: Path) -> None:
        self._init = (factory, list(outputs), float(stop_time), str(workdir))
        self._proc: subprocess.Popen | None = None
        self._to_child: Connection | None = None
        self._from_child: Connection | None = None

    def _start(self) -> None:
        parent_read, child_write = os.pipe()
        child_read, parent_write = os.pipe()
        env = dict(os.environ)
        # The child imports what this process imports (kaplantools, a test's back end) from the same places.
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "kaplantools.sweep.case_process", str(child_read), str(child_write)],
            pass_fds=(child_read, child_write), env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            close_fds=True)
        os.close(child_read)
        os.close(child_write)
        self._from_child = Connection(parent_read, writable=False)
        self._to_child = Connection(parent_write, readable=False)
        self._to_child.send(self._init)
        kind, message = self._from_child.recv()
        if kind != "ready":
            self.close()
            raise SweepSetupError(message)

    def _alive(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    def run_chunk(self, chunk: Sequence[tuple[int, Case]], time_limit: float | None) -> list[CaseRow]:
        """Rows of ``chunk`` in its order; SweepSetupError when the runner cannot be built."""
        rows: list[CaseRow] = []
        pending = list(chunk)
        while pending:
            if not self._alive():
                self.close()
                try:
                    self._start()
                except (EOFError, OSError) as error:
                    raise SweepSetupError(f"the case process did not start: {error}") from error
            assert self._to_child is not None and self._from_child is not None
            try:
                self._to_child.send(pending)
            except OSError:  # died between the check and the send: start again
                self.close()
                continue
            while pending:
                index, case = pending[0]
                try:
                    arrived = self._from_child.poll(time_limit)
                    row = self._from_child.recv() if arrived else None
                except (EOFError, OSError):
                    rows.append(CaseRow(index, dict(case), FAILED, CRASH_REASON))
                    pending.pop(0)
                    self.close()
                    break
                if row is None:
                    rows.append(CaseRow(index, dict(case), FAILED, time_limit_reason(time_limit or 0.0)))
                    pending.pop(0)
                    self.close()
                    break
                rows.append(row)
                pending.pop(0)
        return rows

    def close(self) -> None:
        for conn in (self._to_child, self._from_child):
            if conn is not None:
                conn.close()
        self._to_child = self._from_child = None
        if self._proc is not None:
            if self._proc.poll() is None:
                self._proc.kill()
            self._proc.wait()
            self._proc = None


def _die_with_parent() -> None:
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the closed pipe still ends the child
        pass


def _serve(read_fd: int, write_fd: int) -> None:
    _die_with_parent()
    inbox = Connection(read_fd, writable=False)
    outbox = Connection(write_fd, readable=False)
    factory, outputs, stop_time, workdir = inbox.recv()
    own_dir = Path(workdir) / f"case-process-{os.getpid()}"
    own_dir.mkdir(parents=True, exist_ok=True)
    try:
        runner = factory.create(own_dir)
    except Exception as error:
        outbox.send(("setup_error", f"{type(error).__name__}: {error}"))
        return
    outbox.send(("ready", None))
    while True:
        try:
            chunk = inbox.recv()
        except (EOFError, OSError):
            return
        for index, case in chunk:
            try:
                outbox.send(run_case(runner, index, case, outputs, stop_time))
            except (pickle.PicklingError, OSError, BrokenPipeError):
                return


if __name__ == "__main__":
    _serve(int(sys.argv[1]), int(sys.argv[2]))
