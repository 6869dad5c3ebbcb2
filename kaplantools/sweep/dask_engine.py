"""Sweeps on a dask.distributed cluster: chunks of cases per task, rows streamed into the CSV.

- **Shipping the FMU.** Its bytes are scattered to every worker once (``broadcast=True``);
  each task names them by their SHA-256, and the worker writes them to its local folder
  the first time only. The tasks themselves carry a chunk of cases and a small factory.
- **Where cases run.** Each worker thread keeps one :class:`~kaplantools.sweep.case_process.CaseProcess`
  (a child process holding the runner) for the whole sweep, so an FMU is unzipped once per
  thread, and a case over the time limit is stopped by killing that child: the limit acts
  inside compiled code. See that module.
- **Lost workers.** The scheduler runs the tasks of a worker that dies again elsewhere (its
  ``allowed-failures``), and tasks that raise are retried (``retries``); a chunk that still
  fails becomes failed rows with the reason. The writer refuses a case id twice.
- **Order and memory.** Chunks are submitted in case order and at most ``window`` chunks
  ahead of the oldest one not yet written; finished chunks wait in a buffer until every
  earlier chunk is written. The CSV is therefore in case order, byte for byte the serial
  sweep's, and at most ``window`` chunks of rows (never a trajectory) are held at a time,
  however many cases the sweep has.
"""
from __future__ import annotations

import hashlib
import itertools
import logging
import os
import shutil
import tempfile
import threading
import time
import uuid
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from threading import Event
from typing import Any

from kaplantools.sweep.case_process import CaseProcess, CaseProcessClosed
from kaplantools.sweep.engine import FAILED, CaseRow, ProgressCallback, SweepSetupError
from kaplantools.sweep.runners import FmuRunnerFactory, RunnerFactory
from kaplantools.sweep.spec import Case

LOCAL_PREFIX = "local:"

#: Task retries for a chunk whose task raised (not for a lost worker: the scheduler re-runs those).
TASK_RETRIES = 2

#: After a stop, how much longer than the grace the client waits for the chunks' rows [s]: the
#: workers abandon their running cases at the grace, then the rows still have to travel back.
STOP_MARGIN = 5.0


@dataclass(frozen=True)
class SweepSummary:
    """What a streamed sweep reports once its CSV is written."""

    path: Path
    rows: int
    failed: int
    failures: dict[str, int]


@contextmanager
def dask_client(address: str) -> Iterator[Any]:
    """A client of the scheduler at ``address``, or of a new ``local:N`` cluster of N one-thread workers.

    A local cluster listens on the loopback interface only and has no dashboard. By default
    every connection of distributed keeps its last 1000 messages for debugging
    (``distributed.admin.low-level-log-length``): the client's to the scheduler and a local
    scheduler's to each worker would keep the tasks sent with their chunks of cases, memory
    that grows with the sweep up to that bound. The connections made here keep none; a
    remote scheduler's own configuration decides for its side.
    """
    import dask
    from distributed import Client, LocalCluster

    if address.startswith(LOCAL_PREFIX):
        text = address[len(LOCAL_PREFIX):]
        if not text.isdigit() or int(text) < 1:
            raise ValueError(f"--dask {address!r}: expected local:N with N >= 1 workers")
        # Read when a connection to a worker opens, i.e. while the cluster starts. The scheduler's
        # HTTP server (health checks) on any free loopback port, the dashboard off: the default
        # port 8787 may already be taken by another cluster on the machine.
        with dask.config.set({"distributed.admin.low-level-log-length": 0}):
            cluster = LocalCluster(n_workers=int(text), threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR,
                                   scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
            client = Client(cluster)
        with cluster, client:
            # The workers of a local cluster share the terminal's process group: a Ctrl-C reaches them
            # too, and distributed turns it into a KeyboardInterrupt that ends the worker with the rows
            # of its running chunk. The sweep decides what an interrupt does; also for restarted workers.
            client.register_plugin(_IgnoreInterrupt(), name="kaplan-ignore-sigint")
            yield client
    else:
        with dask.config.set({"distributed.admin.low-level-log-length": 0}):
            client = Client(address, timeout=30)
        with client:
            yield client


# --- worker side ------------------------------------------------------------------------


try:  # this module is imported for Dask sweeps only; the import keeps working without the extra
    from distributed import WorkerPlugin as _WorkerPlugin
except ImportError:  # pragma: no cover
    _WorkerPlugin = object  # type: ignore[misc,assignment]


class _IgnoreInterrupt(_WorkerPlugin):  # type: ignore[misc,valid-type]
    """A worker plugin: the worker process ignores SIGINT."""

    def setup(self, worker: Any) -> None:
        import signal

        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        else:  # signal handlers are set from the main thread only: the worker's event loop runs there
            worker.loop.add_callback(signal.signal, signal.SIGINT, signal.SIG_IGN)


# One case process per worker thread and sweep, kept between the sweep's tasks in the worker's process.
_case_processes: dict[tuple[str, int], CaseProcess] = {}
_cache_lock = threading.Lock()
# Sweeps that ended (a late task of theirs must not start a case process nobody would close): ids, a few bytes each.
_closed_sweeps: set[str] = set()
# The sweeps using each FMU copy in this worker's folder.
_fmu_users: dict[Path, set[str]] = {}
# Sweeps asked to stop: the time (time.monotonic on the worker) after which a running case is abandoned.
_stop_requests: dict[str, float] = {}


def _worker_folder() -> Path:
    """The Dask worker's own folder (removed with the worker), else the temporary folder."""
    try:
        from distributed import get_worker

        return Path(get_worker().local_directory)
    except (ImportError, ValueError):
        return Path(tempfile.gettempdir())


def _local_fmu(fmu_bytes: bytes, digest: str, name: str, sweep_id: str) -> Path:
    """The FMU written once into this worker's folder (atomically: threads may race), for the sweeps using it.

    The copy is removed when the last sweep using it ends (:func:`_close_case_processes`): a worker of
    a long-lived cluster would otherwise keep a copy of every FMU it was ever sent.
    """
    base = _worker_folder()
    folder = base / f"kaplan-fmu-{digest[:16]}"
    path = folder / name
    with _cache_lock:
        if not path.is_file():
            folder.mkdir(parents=True, exist_ok=True)
            partial = folder / f"{name}.{os.getpid()}.partial"
            partial.write_bytes(fmu_bytes)
            partial.replace(path)
        _fmu_users.setdefault(folder, set()).add(sweep_id)
    return path


def _run_chunk_task(chunk: Sequence[tuple[int, Case]], factory: RunnerFactory, fmu_bytes: bytes | None,
                    digest: str, sweep_id: str, outputs: Sequence[str], stop_time: float,
                    time_limit: float | None) -> tuple[str, Any]:
    """("rows", rows), ("setup_error", message) (retrying it is pointless) or ("closed", None).

    After a stop request the rows may be fewer than the chunk's cases: the others did not finish.
    """
    key = (sweep_id, threading.get_ident())
    with _cache_lock:
        if sweep_id in _closed_sweeps:  # a task that outlived its sweep starts nothing
            return "closed", None
        process = _case_processes.get(key)
    if process is None:
        if fmu_bytes is not None:
            factory = replace(factory, fmu_path=_local_fmu(fmu_bytes, digest, factory.fmu_path.name, sweep_id))  # type: ignore[attr-defined]
        workdir = Path(tempfile.mkdtemp(prefix="kaplan-dask-", dir=_worker_folder()))
        process = CaseProcess(factory, outputs, stop_time, workdir)
        with _cache_lock:
            closed = sweep_id in _closed_sweeps
            if not closed:
                _case_processes[key] = process
        if closed:
            process.close()
            return "closed", None
    try:
        return "rows", process.run_chunk(chunk, time_limit, lambda: _stop_requests.get(sweep_id))
    except SweepSetupError as error:
        return "setup_error", str(error)
    except CaseProcessClosed:
        return "closed", None


def _request_stop(sweep_id: str, grace: float) -> bool:
    """No case of this sweep starts any more on this worker; a running one is abandoned after ``grace`` s."""
    with _cache_lock:
        _stop_requests.setdefault(sweep_id, time.monotonic() + grace)
    return True


def _close_case_processes(sweep_id: str) -> int:
    """End this sweep's case processes, also those of tasks still running, and the FMU copies no other sweep uses."""
    with _cache_lock:
        _closed_sweeps.add(sweep_id)
        _stop_requests.pop(sweep_id, None)
        closing = [_case_processes.pop(k) for k in [k for k in _case_processes if k[0] == sweep_id]]
        unused = []
        for folder, users in list(_fmu_users.items()):
            users.discard(sweep_id)
            if not users:
                del _fmu_users[folder]
                unused.append(folder)
    for process in closing:
        process.close()
    with _cache_lock:
        for folder in unused:
            if folder not in _fmu_users:  # no sweep took it up meanwhile
                shutil.rmtree(folder, ignore_errors=True)
    return len(closing)


# --- client side ------------------------------------------------------------------------


def _setup_digest(factory: RunnerFactory, fmu_bytes: bytes | None, outputs: Sequence[str], stop_time: float) -> str:
    import pickle

    h = hashlib.sha256(pickle.dumps((factory, tuple(outputs), stop_time)))
    if fmu_bytes is not None:
        h.update(fmu_bytes)
    return h.hexdigest()


def run_cases_dask(
    client: Any,
    factory: RunnerFactory,
    cases: Sequence[Case] | Iterable[tuple[int, Case]],
    outputs: Sequence[str],
    stop_time: float,
    write: Callable[[CaseRow], None],
    chunk_size: int = 16,
    time_limit: float | None = None,
    window: int | None = None,
    progress: ProgressCallback | None = None,
    stop: Event | None = None,
    grace: float = 10.0,
    total: int | None = None,
    in_order: bool = True,
) -> bool:
    """Run ``cases`` on the cluster of ``client``, calling ``write(row)`` once per case in case order.

    ``cases``: a sequence of cases (numbered from 0) or ``(index, case)`` pairs in index order
    (the cases a resumed sweep has left). ``in_order=False``: each chunk's rows are written as
    soon as it finishes, for a writer that orders them itself (:class:`~kaplantools.sweep.stream.PartialOutput`),
    so that none is held back when the sweep stops. When ``stop`` is set no chunk is submitted
    any more and the workers start no other case; the cases running get ``grace`` seconds, and
    the rows finished by then are written (in case order: as far as they follow on each other).
    Returns whether every case was written.
    """
    from distributed import wait

    if chunk_size < 1:
        raise ValueError(f"chunk_size must be at least 1, got {chunk_size}")
    if time_limit is not None and not time_limit > 0:
        raise ValueError(f"time_limit must be positive, got {time_limit}")
    fmu_bytes = None
    if isinstance(factory, FmuRunnerFactory) or hasattr(factory, "fmu_path"):
        fmu_bytes = Path(factory.fmu_path).read_bytes()  # type: ignore[attr-defined]
    digest = _setup_digest(factory, fmu_bytes, outputs, stop_time)
    sweep_id = uuid.uuid4().hex
    shipped = client.scatter(fmu_bytes, broadcast=True, hash=False) if fmu_bytes is not None else None
    if isinstance(cases, Sequence):
        source: Iterator[tuple[int, Case]] = iter(enumerate(cases))  # type: ignore[arg-type]
        total = len(cases)
    else:
        source = iter(cases)
    if window is None:
        threads = sum(client.nthreads().values()) or 1
        window = max(4, 4 * threads)

    chunks: dict[int, list[tuple[int, Case]]] = {}

    def submit(k: int) -> bool:
        chunk = list(itertools.islice(source, chunk_size))
        if not chunk:
            return False
        chunks[k] = chunk
        future = client.submit(_run_chunk_task, chunk, factory, shipped, digest, sweep_id, list(outputs), stop_time,
                               time_limit, pure=False, retries=TASK_RETRIES)
        in_flight[future] = k
        return True

    in_flight: dict[Any, int] = {}
    finished: dict[int, list[CaseRow]] = {}
    next_submit = next_write = done = failed = 0
    exhausted = False
    deadline: float | None = None
    short: int | None = None  # in order: the first chunk that came back without all its rows (a stop)
    try:
        while True:
            stopping = stop is not None and stop.is_set()
            if stopping and deadline is None:
                deadline = time.monotonic() + grace + STOP_MARGIN
                try:
                    client.run(_request_stop, sweep_id, grace)
                except Exception:  # workers that are gone run nothing any more
                    pass
            while not stopping and not exhausted and next_submit - next_write < window:
                if submit(next_submit):
                    next_submit += 1
                else:
                    exhausted = True
            if not in_flight:
                return exhausted and not stopping and next_write == next_submit
            if deadline is not None and time.monotonic() > deadline:
                return False
            try:
                # Wakes up twice a second to look at the stop flag and the grace deadline.
                ready = wait(list(in_flight), timeout=0.5, return_when="FIRST_COMPLETED").done
            except TimeoutError:
                ready = set()
            for future in ready:
                k = in_flight.pop(future)
                try:
                    kind, value = future.result()
                except Exception as error:  # retries used up, or the task lost on too many workers
                    if stopping:  # e.g. a worker that the interrupt reached; a resumed sweep runs it
                        future.release()
                        continue
                    reason = f"task failed on the cluster: {type(error).__name__}: {error}"
                    kind, value = "rows", [CaseRow(i, dict(c), FAILED, reason) for i, c in chunks[k]]
                future.release()
                if kind == "setup_error":
                    raise SweepSetupError(value)
                if kind != "rows" or (len(value) < len(chunks[k]) and not stopping):
                    raise RuntimeError(f"chunk {k} came back without its rows ({kind}, "
                                       f"{len(value or ())} of {len(chunks[k])})")
                if in_order:
                    finished[k] = value
                    if len(value) < len(chunks[k]) and (short is None or k < short):
                        short = k
                else:
                    for row in value:
                        write(row)
                        done += 1
                        failed += not row.ok
                    finished[k] = []
            # In order, nothing after a chunk with missing rows: the rows written must stay a prefix.
            while next_write in finished and (short is None or next_write <= short):
                for row in finished.pop(next_write):
                    write(row)
                    done += 1
                    failed += not row.ok
                chunks.pop(next_write, None)
                next_write += 1
            if progress and ready:
                progress(done, total or done, failed)
    finally:
        for future in list(in_flight):
            future.cancel()
        try:
            client.run(_close_case_processes, sweep_id)
        except Exception:  # a cluster going down takes its case processes with it
            pass


def run_sweep_dask(spec, address: str, out: Path, backend: str = "fmu", fmu_dir: Path | None = None,
                   driver: str = "lean", chunk_size: int = 16, time_limit: float | None = None,
                   progress: ProgressCallback | None = None, client: Any = None) -> SweepSummary:
    """All cases of ``spec`` on the cluster at ``address`` (or ``client``), written to ``out`` as they finish.

    The output is locked, streamed and renamed into place as described in :mod:`kaplantools.sweep.stream`.
    """
    from kaplantools.sweep.stream import run_sweep_to_csv

    outcome = run_sweep_to_csv(spec, out, backend=backend, fmu_dir=fmu_dir, driver=driver,
                               dask=client if client is not None else address, chunk_size=chunk_size,
                               time_limit=time_limit, progress=progress)
    return SweepSummary(outcome.path, outcome.rows, outcome.failed, outcome.failures)
