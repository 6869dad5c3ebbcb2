"""Runs a sweep's cases in child processes that the parent can kill: time limits, crashes, dead parents.

A hanging case usually hangs inside compiled code (the FMU's C functions, CVode), where
neither a Python timeout nor a signal handler runs until the C call returns. The only
limit that acts there is the end of the process: a :class:`CaseChild` runs the back end
in a child (``python -m kaplantools.sweep.case_process``) that the parent kills with SIGKILL
when a case overruns its time limit. A child that dies on its own (a segfault in the FMU,
the kernel's OOM killer) costs its current case only: that case is run once more on a fresh
child, and recorded as failed with the cause (:func:`death_cause`) if it kills that one too.
The child builds its runner once and keeps it for every case it is sent, so the set-up
(unzipping an FMU) is paid once per child, not per case.

:class:`CaseProcess` drives one child synchronously (a Dask worker thread uses one);
:class:`kaplantools.sweep.pool.WorkerPool` drives several at once for the local process pool.

Messages are pickles over a pair of pipes of their own (not stdin/stdout, which an FMU may
print to). The child ignores SIGINT (a Ctrl-C reaches the whole process group; the parent
decides what happens to the running cases), asks the kernel for SIGKILL when its parent dies
(Linux ``PR_SET_PDEATHSIG``), checks its parent's pid once a second as well (the death signal
follows the parent *thread*, and a parent that died before the request was made sends none),
and exits when its pipe closes: a killed sweep leaves no orphans.
"""
from __future__ import annotations

import ctypes
import os
import pickle
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection
from pathlib import Path

from kaplantools.sweep.engine import FAILED, CaseRow, SweepSetupError, run_case, run_chunk_rows
from kaplantools.sweep.runners import RunnerFactory
from kaplantools.sweep.spec import Case

CRASH_REASON = "case process terminated abruptly (simulator crash)"

#: The cgroup v2 file whose ``oom_kill`` count tells a kernel OOM kill from any other SIGKILL.
MEMORY_EVENTS = Path("/sys/fs/cgroup/memory.events")

# Bytes of the progress file: int64 case running + 1 (0: none yet), int64 stop request.
_PROGRESS_SIZE = 16

#: A child sends the rows it has at least this often [s] while it runs a chunk of slow cases.
ROW_FLUSH_PERIOD = 0.2

#: How often a child looks whether its parent is still the process that started it [s].
WATCHDOG_PERIOD = 1.0


def time_limit_reason(limit: float) -> str:
    return f"time limit of {limit:g} s exceeded (case process killed)"


def oom_kill_count(events: Path = MEMORY_EVENTS) -> int | None:
    """The kernel's count of OOM kills in this cgroup, None where it is not available."""
    try:
        for line in events.read_text().splitlines():
            key, _, value = line.partition(" ")
            if key == "oom_kill":
                return int(value)
    except (OSError, ValueError):
        pass
    return None


def death_cause(returncode: int | None, oom_before: int | None, oom_after: int | None) -> str:
    """Why a child ended: its signal or exit status; "out of memory" only when the OOM-kill count rose."""
    if returncode is not None and returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:
            name = f"signal {-returncode}"
        if (-returncode == signal.SIGKILL and oom_before is not None and oom_after is not None
                and oom_after > oom_before):
            return f"out of memory (killed by the kernel's OOM killer, {name})"
        return f"killed by {name}"
    if returncode is None:
        return "ended without a status"
    return f"exit status {returncode}"


def crash_reason(cause: str) -> str:
    """The row of a case that killed its process twice (first run and the retry)."""
    return f"{CRASH_REASON}: {cause}, also when run again on a fresh process"


# Drops the working folder that `python -c` puts first on sys.path, then runs this module.
_BOOTSTRAP = ("import sys, runpy; sys.path.pop(0); "
              "runpy.run_module('kaplantools.sweep.case_process', run_name='__main__', alter_sys=True)")


class CaseChild:
    """One child process holding one runner; the low-level handle (start, send, receive, kill)."""

    def __init__(self, factory: RunnerFactory, outputs: Sequence[str], stop_time: float, workdir: Path) -> None:
        self._init = (factory, list(outputs), float(stop_time), str(workdir), os.getpid())
        parent_read, child_write = os.pipe()
        child_read, parent_write = os.pipe()
        # Shared with the child (an unlinked file): which case it runs, and the request to stop. The child
        # sends its rows a chunk at a time, so that this process wakes once per chunk, not per case.
        self._progress = tempfile.TemporaryFile()
        self._progress.write(bytes(_PROGRESS_SIZE))
        self._progress.flush()
        progress_fd = self._progress.fileno()
        env = dict(os.environ)
        # The child imports what this process imports (kaplantools, a test's back end) from the same places,
        # and not what happens to lie in the working folder: `python -m` would put that first.
        env["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) if p else os.getcwd() for p in sys.path)
        self.oom_at_start = oom_kill_count()
        try:
            self.proc: subprocess.Popen = subprocess.Popen(
                [sys.executable, "-c", _BOOTSTRAP, str(child_read), str(child_write), str(progress_fd)],
                pass_fds=(child_read, child_write, progress_fd), env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                close_fds=True)
        finally:
            os.close(child_read)
            os.close(child_write)
        self.inbox = Connection(parent_read, writable=False)
        self.outbox = Connection(parent_write, readable=False)
        self.ready = False
        #: The runner takes a whole chunk in one call (told by the child when it is ready).
        self.batched = False
        self.outbox.send(self._init)

    @property
    def pid(self) -> int:
        return self.proc.pid

    def send(self, chunk: Sequence[tuple[int, Case]]) -> None:
        """Run ``chunk``; its rows come back as one list (shorter when the child was asked to stop)."""
        self.outbox.send(list(chunk))

    def running(self) -> int | None:
        """The case the child runs or ran last (None before its first); the first of a chunk run in one call."""
        value = struct.unpack("q", os.pread(self._progress.fileno(), 8, 0))[0]
        return value - 1 if value > 0 else None

    def request_stop(self) -> None:
        """The child finishes the case it runs, sends the rows it has and starts no other case."""
        os.pwrite(self._progress.fileno(), struct.pack("q", 1), 8)

    def recv(self):
        return self.inbox.recv()

    def cause(self) -> str:
        """Why the child ended (it is reaped first)."""
        try:
            code = self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            code = self.proc.wait()
        return death_cause(code, self.oom_at_start, oom_kill_count())

    def close(self) -> None:
        for conn in (self.outbox, self.inbox):
            try:
                conn.close()
            except OSError:
                pass
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()
        self._progress.close()


class CaseProcessClosed(RuntimeError):
    """:meth:`CaseProcess.close` was called (the sweep ended) while, or before, a chunk ran."""


#: How often :meth:`CaseProcess.run_chunk` looks at the time limit and the stop request while a case runs [s].
POLL_PERIOD = 0.2


class CaseProcess:
    """One child for a Dask worker thread; ``run_chunk`` gives a row per case, whatever happens.

    ``workdir`` (the child's unzipped FMU) is removed by :meth:`close`. :meth:`close` may come
    from another thread while :meth:`run_chunk` runs (the sweep ends while a task is still on
    the worker): it then kills the child, the running call raises CaseProcessClosed and does the
    clean-up itself, and no child is started after ``close`` (it would be left behind with its folder).
    """

    def __init__(self, factory: RunnerFactory, outputs: Sequence[str], stop_time: float, workdir: Path) -> None:
        self._args = (factory, list(outputs), float(stop_time), workdir)
        self._workdir = workdir
        self._child: CaseChild | None = None
        self._lock = threading.Lock()
        self._closed = False
        self._busy = False

    def _start(self) -> CaseChild:
        try:
            child = CaseChild(*self._args)
        except OSError as error:
            raise SweepSetupError(f"the case process did not start: {error}") from error
        with self._lock:
            if self._closed:
                child.close()
                raise CaseProcessClosed("the sweep ended")
            self._child = child
        try:
            kind, message = child.recv()
        except (EOFError, OSError) as error:
            if self._closed:
                raise CaseProcessClosed("the sweep ended") from error
            self._drop()
            raise SweepSetupError(f"the case process did not start: {error}") from error
        if kind != "ready":
            self._drop()
            raise SweepSetupError(message)
        child.ready, child.batched = True, bool(message)
        return child

    def _drop(self) -> str:
        assert self._child is not None
        cause = self._child.cause()
        self._child.close()
        self._child = None
        return cause

    def run_chunk(self, chunk: Sequence[tuple[int, Case]], time_limit: float | None,
                  stop: Callable[[], float | None] | None = None) -> list[CaseRow]:
        """Rows of ``chunk`` in its order; SweepSetupError when the runner cannot be built.

        The cases go to the child one at a time, so that the time limit is per case and a
        crash is charged to the case that caused it. ``stop()`` returns None, or the time
        (``time.monotonic``) after which a running case is abandoned once the sweep is stopping:
        no case is started after a stop, and the rows so far are returned (fewer than the chunk).
        """
        with self._lock:
            if self._closed:
                raise CaseProcessClosed("the sweep ended")
            self._busy = True
        try:
            return self._run(chunk, time_limit, stop)
        finally:
            with self._lock:
                self._busy = False
                cleanup = self._closed
            if cleanup:
                self._cleanup()

    def _run(self, chunk: Sequence[tuple[int, Case]], time_limit: float | None,
             stop: Callable[[], float | None] | None) -> list[CaseRow]:
        rows: list[CaseRow] = []
        crashed_once: set[int] = set()
        pending = list(chunk)
        while pending:
            if self._closed:
                raise CaseProcessClosed("the sweep ended")
            if stop is not None and stop() is not None:
                break
            index, case = pending[0]
            if self._child is None or self._child.proc.poll() is not None:
                if self._child is not None:
                    self._drop()
                self._start()
            child = self._child
            assert child is not None
            try:
                child.send([(index, case)])
                answer, abandoned = self._await(child, time_limit, stop)
            except (EOFError, OSError):
                if self._closed:
                    raise CaseProcessClosed("the sweep ended") from None
                cause = self._drop()
                if index in crashed_once:
                    rows.append(CaseRow(index, dict(case), FAILED, crash_reason(cause)))
                    pending.pop(0)
                else:  # run once more on a fresh process
                    crashed_once.add(index)
                continue
            if abandoned:
                child.close()
                self._child = None
                if answer:  # its row came just before the limit
                    rows.extend(answer)
                elif abandoned == "stop":
                    break  # unfinished: a resumed sweep runs it
                else:
                    rows.append(CaseRow(index, dict(case), FAILED, time_limit_reason(time_limit or 0.0)))
            else:
                rows.extend(answer)
            pending.pop(0)
        return rows

    @staticmethod
    def _await(child: CaseChild, time_limit: float | None,
               stop: Callable[[], float | None] | None) -> tuple[list[CaseRow], str]:
        """The rows of the case sent, up to the child's end-of-chunk message; and "time"/"stop" if given up."""
        started = time.monotonic()
        rows: list[CaseRow] = []
        while True:
            if child.inbox.poll(POLL_PERIOD):
                _kind, batch, end = child.recv()
                rows.extend(batch)
                if end:
                    return rows, ""
                continue
            now = time.monotonic()
            if time_limit is not None and now - started > time_limit:
                return rows, "time"
            deadline = stop() if stop is not None else None
            if deadline is not None and now > deadline:
                return rows, "stop"

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
            busy, child = self._busy, self._child
        if busy:
            # The running call sees the child die, raises CaseProcessClosed and cleans up.
            if child is not None and child.proc.poll() is None:
                child.proc.kill()
            return
        self._cleanup()

    def _cleanup(self) -> None:
        if self._child is not None:
            self._child.close()
            self._child = None
        shutil.rmtree(self._workdir, ignore_errors=True)


def _die_with_parent(parent: int) -> None:
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the watchdog and the closed pipe still end the child
        pass

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(WATCHDOG_PERIOD)

    threading.Thread(target=watch, name="parent-watchdog", daemon=True).start()


def _serve(read_fd: int, write_fd: int, progress_fd: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    inbox = Connection(read_fd, writable=False)
    outbox = Connection(write_fd, readable=False)
    factory, outputs, stop_time, workdir, parent = inbox.recv()
    _die_with_parent(parent)
    own_dir = Path(workdir) / f"case-process-{os.getpid()}"
    try:
        own_dir.mkdir(parents=True, exist_ok=True)
        runner = factory.create(own_dir)
    except Exception as error:
        outbox.send(("setup_error", f"{type(error).__name__}: {error}"))
        return
    batched = hasattr(runner, "summarise_cases")
    outbox.send(("ready", batched))

    def stop_requested() -> bool:
        return struct.unpack("q", os.pread(progress_fd, 8, 8))[0] != 0

    # Rows of finished cases of the current chunk that the parent does not have yet. A thread sends
    # them every ROW_FLUSH_PERIOD: the case after them may run for long inside C code (which releases
    # the GIL), and a row held here would be lost with this process if the sweep stopped meanwhile.
    unsent: list[CaseRow] = []
    lock = threading.Lock()
    alive = threading.Event()
    alive.set()

    def flush(end: bool) -> bool:
        with lock:
            if not unsent and not end:
                return True
            message = ("rows", list(unsent), end)
            unsent.clear()
            if not _send(outbox, message):
                alive.clear()
                return False
            return True

    def flush_periodically() -> None:
        while alive.is_set():
            time.sleep(ROW_FLUSH_PERIOD)
            flush(False)

    threading.Thread(target=flush_periodically, name="row-flusher", daemon=True).start()
    while True:
        try:
            chunk = inbox.recv()
        except (EOFError, OSError):
            return
        if chunk and not stop_requested():
            if batched:
                # The compiled loop runs a whole chunk in one C call.
                os.pwrite(progress_fd, struct.pack("q", chunk[0][0] + 1), 0)
                rows = run_chunk_rows(runner, chunk, outputs, stop_time)
                with lock:
                    unsent.extend(rows)
            else:
                for index, case in chunk:
                    if stop_requested():
                        break
                    os.pwrite(progress_fd, struct.pack("q", index + 1), 0)
                    row = run_case(runner, index, case, outputs, stop_time)
                    with lock:
                        unsent.append(row)
        # The last message of a chunk; its cases without a row were not started (a stop request).
        if not flush(True):
            return


def _send(outbox: Connection, message: object) -> bool:
    try:
        outbox.send(message)
    except (pickle.PicklingError, OSError, BrokenPipeError):
        return False
    return True


if __name__ == "__main__":
    _serve(int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]))
