"""Sweeps that lose nothing and corrupt nothing: concurrent runs, interrupts, kills, dead workers, bad outputs.

The sweep CLI runs as a subprocess on the cheap fake back end of :mod:`sweep_fakes`
(:mod:`sweep_cli_fake`: the real ``scripts/sweep.py``, only ``factory_for`` replaced), so
every signal, lock and file operation is the real one while a case costs microseconds or
the ``sleep`` it is given. The expected rows are those of an uninterrupted run of the same
sweep (an independent run, not the code under test echoing itself), and of y = a t on
[0, 10] for the values (closed form: final 10 a, integral 50 a).
"""
from __future__ import annotations

import csv
import errno
import io
import os
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import psutil
import pytest

from sweep_fakes import FakeFactory
from time_limit import time_limit

from kaplantools.outputs import OutputBusy, OutputLocationError, OutputLock, atomic_write_text, check_output_location
from kaplantools.sweep.engine import FAILED, OK, run_cases
from kaplantools.sweep.output import write_csv

TESTS = Path(__file__).resolve().parent
FAKE_CLI = TESTS / "sweep_cli_fake.py"
ROOT = TESTS.parent


def _env(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(TESTS), env.get("PYTHONPATH", "")])
    env["KAPLAN_FAKE_MARKERS"] = str(tmp_path)
    env["TMPDIR"] = str(tmp_path / "tmp")
    (tmp_path / "tmp").mkdir(exist_ok=True)
    return env


def _args(out: Path, n: int = 40, sleep: float = 0.0, *extra: str) -> list[str]:
    grid = ",".join(str(float(k + 1)) for k in range(n))
    args = ["--model", "OpenLoopPlant", "--stop-time", "10", "--interval", "1", "--output", "y",
            "--grid", f"a={grid}", "--workers", "2", "--quiet", "--out", str(out)]
    if sleep:
        args += ["--set", f"sleep={sleep}"]
    return args + list(extra)


def _run(tmp_path: Path, args: list[str], timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(FAKE_CLI), *args], capture_output=True, text=True,
                          timeout=timeout, env=_env(tmp_path), cwd=tmp_path)


def _start(tmp_path: Path, args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(FAKE_CLI), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=_env(tmp_path), cwd=tmp_path)


def _rows_in(path: Path) -> int:
    try:
        return max(0, path.read_bytes().count(b"\r\n") - 1)
    except FileNotFoundError:
        return 0


def _wait_rows(path: Path, rows: int, proc: subprocess.Popen, timeout: float = 30) -> None:
    deadline = time.monotonic() + timeout
    while _rows_in(path) < rows:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, f"{path} did not reach {rows} rows"
        time.sleep(0.02)


#: Wall-clock bound of every test here [s]; the subprocesses have their own timeouts below it.
TEST_TIME_LIMIT = 150


@pytest.fixture(autouse=True)
def _time_bound():
    with time_limit(TEST_TIME_LIMIT):
        yield


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory):
    """The table of an uninterrupted run of each sweep asked for: bytes of the CSV (one run per sweep and module)."""
    cache: dict[tuple, bytes] = {}

    def get(n: int, sleep: float) -> bytes:
        if (n, sleep) not in cache:
            folder = tmp_path_factory.mktemp("reference")
            done = _run(folder, _args(folder / "full.csv", n, sleep))
            assert done.returncode == 0, done.stderr
            cache[(n, sleep)] = (folder / "full.csv").read_bytes()
        return cache[(n, sleep)]

    return get


# --- one writer per output --------------------------------------------------------------------


def test_a_second_sweep_to_the_same_output_is_refused_and_the_first_completes(tmp_path, reference):
    """Before: both ran, the last writer won and both exited 0."""
    out = tmp_path / "shared.csv"
    first = _start(tmp_path, _args(out, 30, 0.3))
    try:
        _wait_rows(out.with_name("shared.csv.partial"), 2, first)
        second = _run(tmp_path, _args(out, 30, 0.3))
        assert second.returncode == 2, second.stderr
        assert "another process" in second.stderr and str(out) in second.stderr, second.stderr
        # The Dask route takes the same lock before it starts a cluster.
        dask = _run(tmp_path, _args(out, 30, 0.3, "--dask", "local:1"))
        assert dask.returncode == 2 and "another process" in dask.stderr, dask.stderr
    finally:
        stdout, stderr = first.communicate(timeout=60)
    assert first.returncode == 0, stderr
    assert out.read_bytes() == reference(30, 0.3)
    assert not out.with_name("shared.csv.lock").exists()


def test_the_lock_is_exclusive_and_released_by_a_killed_holder(tmp_path):
    out = tmp_path / "x.csv"
    with OutputLock(out):
        with pytest.raises(OutputBusy, match="another process"):
            OutputLock(out).acquire()
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time\nfrom kaplantools.outputs import OutputLock\n"
                               f"OutputLock({str(out)!r}).acquire(); print('held', flush=True); time.sleep(60)"],
                              stdout=subprocess.PIPE, text=True, env=_env(tmp_path))
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(OutputBusy):
            OutputLock(out).acquire()
        holder.kill()
        holder.wait(timeout=10)
        OutputLock(out).acquire().release()  # the kernel dropped the dead holder's lock
    finally:
        holder.kill()


# --- interrupts, kills and resume ---------------------------------------------------------------


def _assert_closed_form(row: dict[str, str], may_crash: frozenset[int] = frozenset()) -> None:
    if int(row["case"]) in may_crash and row["status"] == FAILED:
        assert "killed by SIGKILL, also when run again" in row["error"], row
        return
    a = float(row["a"])
    assert row["status"] == OK, row
    assert float(row["y:final"]) == pytest.approx(10 * a) and float(row["y:integral"]) == pytest.approx(50 * a)


def _assert_prefix(partial: Path, full: bytes | None, may_crash: frozenset[int] = frozenset()) -> int:
    """The partial output is the first rows of the complete table, row by row; their number.

    ``full`` None: no complete table to compare with; the rows are checked against the closed form only.
    """
    data = partial.read_bytes()
    assert full is None or full.startswith(data), "the partial output is not a prefix of the complete table"
    rows = list(csv.DictReader(data.decode().splitlines()))
    for k, row in enumerate(rows):
        assert row["case"] == str(k)
        _assert_closed_form(row, may_crash)
    return len(rows)


def _journal(out: Path) -> Path:
    return out.with_name(out.name + ".partial.rows")


def _assert_kept(out: Path, full: bytes | None, may_crash: frozenset[int] = frozenset()) -> tuple[int, set[int]]:
    """The prefix in <out>.partial and the cases in the journal past it, each line that case's line of the table."""
    prefix = _assert_prefix(out.with_name(out.name + ".partial"), full, may_crash)
    journal = _journal(out)
    if not journal.exists():
        return prefix, set()
    data = journal.read_bytes()
    header = out.with_name(out.name + ".partial").read_bytes().split(b"\r\n")[0]
    assert data.startswith(header + b"\r\n") and data.endswith(b"\r\n")
    lines = data.split(b"\r\n")[1:-1]
    table = set(full.split(b"\r\n")) if full is not None else None
    ids: set[int] = set()
    for line, row in zip(lines, csv.DictReader(data.decode().splitlines())):
        case = int(row["case"])
        assert case >= prefix and case not in ids, "a journal row in the prefix or twice"
        assert table is None or line in table, f"journal row of case {case} differs from the complete table"
        _assert_closed_form(row, may_crash)
        ids.add(case)
    assert len(ids) == len(lines)
    return prefix, ids


def _runs_logged(folder: Path) -> list[int]:
    """Cases that finished a run (the fake back end's log, ``--set log=1``): a = case + 1."""
    try:
        text = (folder / "runs.log").read_text()
    except FileNotFoundError:
        return []
    return [int(float(a)) - 1 for a in text.split()]


def _leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.parent.glob(out.name + ".*"))


@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupt_half_way_keeps_the_finished_rows_and_resume_completes_the_same_table(
        tmp_path, reference, sig, status):
    """Before: Ctrl-C ran every queued case, then discarded all rows; nothing could be resumed."""
    n, sleep = 40, 0.1
    out = tmp_path / "sweep.csv"
    partial = out.with_name("sweep.csv.partial")
    proc = _start(tmp_path, _args(out, n, sleep))
    _wait_rows(partial, n // 2, proc)
    t0 = time.monotonic()
    proc.send_signal(sig)
    _stdout, stderr = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 10, "the interrupted sweep went on running its queued cases"
    assert proc.returncode == status, stderr
    summary = [line for line in stderr.splitlines() if line.startswith("sweep:")]
    assert len(summary) == 1 and signal.Signals(sig).name in summary[0] and "--resume" in summary[0], stderr
    assert not out.exists()
    prefix, journaled = _assert_kept(out, reference(n, sleep))
    kept = prefix + len(journaled)
    assert n // 2 <= prefix <= kept < n
    assert f": {kept} of {n} cases done" in summary[0], summary
    resumed = _run(tmp_path, _args(out, n, sleep, "--resume"))
    assert resumed.returncode == 0, resumed.stderr
    assert f"({kept} from the earlier run)" in resumed.stdout
    assert out.read_bytes() == reference(n, sleep)
    assert not partial.exists() and not out.with_name("sweep.csv.partial.json").exists()


def test_a_killed_sweep_leaves_no_orphans_and_a_resumable_prefix(tmp_path, reference):
    """Before: SIGKILL of the sweep left its workers orphaned and blocked for ever."""
    n, sleep = 40, 0.1
    out = tmp_path / "sweep.csv"
    partial = out.with_name("sweep.csv.partial")
    proc = _start(tmp_path, _args(out, n, sleep))
    _wait_rows(partial, n // 2, proc)
    workers = psutil.Process(proc.pid).children(recursive=True)
    assert workers, "the sweep has no worker processes"
    proc.kill()
    proc.communicate(timeout=10)
    gone, alive = psutil.wait_procs(workers, timeout=10)
    assert not alive, f"orphaned workers: {[p.pid for p in alive]}"
    _assert_prefix(partial, reference(n, sleep))
    resumed = _run(tmp_path, _args(out, n, sleep, "--resume"))
    assert resumed.returncode == 0, resumed.stderr
    assert out.read_bytes() == reference(n, sleep)


def _start_in_own_group(folder: Path, args: list[str]) -> subprocess.Popen:
    """The sweep in a process group of its own, as a shell runs it in a terminal (Ctrl-C reaches the whole group)."""
    return subprocess.Popen([sys.executable, str(FAKE_CLI), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=_env(folder), cwd=folder, start_new_session=True)


def _wait_steady(path: Path, rows: int, proc: subprocess.Popen, timeout: float = 60, still: float = 1.0) -> int:
    """Wait for ``rows`` rows in ``path`` and then until none arrives for ``still`` s; the number of rows."""
    _wait_rows(path, rows, proc, timeout)
    deadline = time.monotonic() + timeout
    count, since = _rows_in(path), time.monotonic()
    while time.monotonic() - since < still:
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.05)
        if _rows_in(path) != count:
            count, since = _rows_in(path), time.monotonic()
    return count


@pytest.mark.parametrize("route", ["pool", "dask"])
def test_ctrl_c_keeps_the_rows_finished_past_a_slow_case_and_resume_runs_only_the_unfinished(tmp_path, route):
    """Before: the rows that finished after the first unfinished case were dropped and run again.

    Case 1 sleeps 60 s the first time it runs (its retry does not: a marker remembers it), so the
    other cases finish while it runs. Ctrl-C goes to the whole process group, as in a terminal.
    Every case that finished (the fake back end logs it) must be kept, the partial output must be
    a prefix of the complete table and the journal hold the later rows as that table has them;
    ``--resume`` must run exactly the cases without a row and give the table of an uninterrupted run.
    """
    n, sleep = 24, 0.05
    extra = ["--chunk-size", "2", "--grace", "1", "--set", "slow_once_a=2.0", "--set", "log=1"]
    # The reference: an uninterrupted run of the same sweep on the pool (the table does not depend on
    # the route), in which case 1 has been slow once already.
    ref = tmp_path / "ref"
    ref.mkdir()
    (ref / "slow-2.0").touch()
    done = _run(ref, _args(ref / "full.csv", n, sleep, *extra), timeout=120)
    if route == "dask":
        extra += ["--dask", "local:2"]
    assert done.returncode == 0, done.stderr
    full = (ref / "full.csv").read_bytes()
    (ref / "runs.log").unlink()

    work = tmp_path / "work"
    work.mkdir()
    out = work / "sweep.csv"
    proc = _start_in_own_group(work, _args(out, n, sleep, *extra))
    try:
        # Pool: the other worker runs every case but 1-3 (2 and 3 wait behind case 1 on its worker); Dask:
        # the chunks within the window that another worker takes.
        _wait_steady(_journal(out), 6, proc)
        descendants = psutil.Process(proc.pid).children(recursive=True)
        assert descendants, "the sweep has no worker processes"
        os.killpg(proc.pid, signal.SIGINT)
        _stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, stderr
    _gone, alive = psutil.wait_procs(descendants, timeout=15)
    assert not alive, f"processes left behind: {[(p.pid, p.name()) for p in alive]}"
    assert not list((work / "tmp").rglob("kaplan-*")), "temporary folders left by the interrupted sweep"
    prefix, journaled = _assert_kept(out, full)
    assert prefix <= 1 and journaled and 1 not in journaled, (prefix, journaled)
    first = _runs_logged(work)
    assert len(first) == len(set(first)) and set(first) == set(range(prefix)) | journaled, \
        "a case that finished was not kept"
    (work / "runs.log").unlink()

    resumed = _run(work, _args(out, n, sleep, *extra, "--resume"), timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert f"({prefix + len(journaled)} from the earlier run)" in resumed.stdout, resumed.stdout
    second = _runs_logged(work)
    assert sorted(second) == sorted(set(range(n)) - set(first)), "--resume ran a case that was done, or missed one"
    assert out.read_bytes() == full
    assert _leftovers(out) == []
    assert not list((work / "tmp").rglob("kaplan-*"))


@pytest.mark.parametrize("route", ["pool", "dask"])
def test_a_worker_that_cannot_start_mid_sweep_is_an_incomplete_sweep_with_its_rows_kept(tmp_path, route):
    """Before: a set-up failure after work had started was a usage error (status 2) without a resume hint.

    Case 10 kills its worker and breaks the back end's start for every later worker (a lost
    licence, a deleted FMU): the fresh worker for its retry cannot start.
    """
    n, sleep = 20, 0.05
    extra = ["--chunk-size", "2", "--set", "break_setup_a=11.0"]
    if route == "dask":
        extra += ["--dask", "local:1"]
    out = tmp_path / "s.csv"
    done = _run(tmp_path, _args(out, n, sleep, *extra), timeout=120)
    assert done.returncode == 3, done.stderr
    summary = [line for line in done.stderr.splitlines() if line.startswith("sweep:")]
    assert len(summary) == 1 and "did not complete" in summary[0] and "--resume" in summary[0], done.stderr
    assert "cannot start any more" in summary[0], summary
    # Case 10 may have killed a second worker, one started before the breakage: then it is a crashed row.
    crash = frozenset({10})
    prefix, journaled = _assert_kept(out, None, crash)
    assert prefix + len(journaled) >= 5
    assert not out.exists() and not list((tmp_path / "tmp").rglob("kaplan-*"))
    # Repaired (the back end starts again; the case that broke it does not break it twice): resume completes.
    (tmp_path / "setup-broken").unlink()
    (tmp_path / "setup-broken").with_name("setup-broken-once").touch()
    resumed = _run(tmp_path, _args(out, n, sleep, *extra, "--resume"), timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [r["case"] for r in rows] == [str(k) for k in range(n)]
    for row in rows:
        _assert_closed_form(row, crash)
    assert _leftovers(out) == []


def test_resume_of_a_torn_partial_output_gives_the_uninterrupted_table(tmp_path, reference):
    n = 12
    out = tmp_path / "sweep.csv"
    partial = out.with_name("sweep.csv.partial")
    full = reference(n, 0.0)
    # Interrupt a real run at its first rows, then tear its last row as a kill during a write would.
    proc = _start(tmp_path, _args(out, n, 0.3))
    _wait_rows(partial, 3, proc)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=30)
    data = partial.read_bytes()
    partial.write_bytes(data[:-7])
    # Without --resume the rows of the interrupted run are not overwritten.
    fresh = _run(tmp_path, _args(out, n, 0.3))
    assert fresh.returncode == 2 and "--resume" in fresh.stderr, fresh.stderr
    assert partial.read_bytes() == data[:-7]
    resumed = _run(tmp_path, _args(out, n, 0.0, "--resume"))
    # A different sweep (other --set) cannot continue it; the same sweep gives the uninterrupted table.
    assert resumed.returncode == 2 and "different sweep" in resumed.stderr, resumed.stderr
    resumed = _run(tmp_path, _args(out, n, 0.3, "--resume"))
    assert resumed.returncode == 0, resumed.stderr
    assert out.read_bytes() == reference(n, 0.3)


def test_the_journal_keeps_rows_past_a_gap_and_resume_takes_them_over_or_refuses_a_foreign_one(tmp_path):
    """In-process: rows 3 and 5 finish before 1, 2 and 4; after a stop they must survive in the journal,
    a resumed sweep must leave only 1, 2, 4 to run and give the table written from the serial rows;
    a journal row whose values are not those of the sweep's case is refused."""
    from kaplantools.sweep.stream import PartialOutput, ResumeError

    cases = [{"a": float(k)} for k in range(6)]
    rows = run_cases(FakeFactory(), cases, ("y",), 10.0)
    serial = write_csv(rows, ["a"], ["y"], tmp_path / "serial.csv").read_bytes()

    def partial(out: Path, resume: bool) -> PartialOutput:
        return PartialOutput(out, ["a"], ["y"], cases, "Model@digest", {"stop_time": "10.0"}, resume=resume)

    out = tmp_path / "t.csv"
    first = partial(out, False)
    for k in (0, 3, 5):
        first.add(rows[k])
    assert first.kept == 3 and not first.complete
    first.suspend()
    prefix, journaled = _assert_kept(out, serial)
    assert (prefix, journaled) == (1, {3, 5})
    again = partial(out, True)
    assert [i for i, _ in again.remaining()] == [1, 2, 4] and again.taken_over == 3
    for k in (4, 2, 1):
        again.add(rows[k])
    again.finish()
    assert out.read_bytes() == serial and _leftovers(out) == []

    other = tmp_path / "u.csv"
    first = partial(other, False)
    first.add(rows[0])
    first.add(rows[3])
    first.suspend()
    journal = _journal(other)
    journal.write_bytes(journal.read_bytes().replace(b",3.0,", b",3.5,"))
    with pytest.raises(ResumeError, match="parameters of case 3"):
        partial(other, True)


# --- dead workers ---------------------------------------------------------------------------


def test_a_killed_pool_worker_costs_its_own_case_only(tmp_path, monkeypatch):
    """Before: one killed worker broke the process pool and turned most queued cases into failures."""
    monkeypatch.setenv("KAPLAN_FAKE_MARKERS", str(tmp_path))
    cases = [{"a": float(k + 1), "sleep": 0.01} for k in range(60)]
    cases[20] = {"a": 21.0, "sleep": 0.01, "kill": 1.0}       # kills every process it runs on
    cases[40] = {"a": 41.0, "sleep": 0.01, "kill_once": 1.0}  # kills the first only: its retry succeeds
    rows = run_cases(FakeFactory(), cases, ("y",), 10.0, workers=2)
    assert [r.index for r in rows] == list(range(60))
    failed = [r for r in rows if not r.ok]
    assert [r.index for r in failed] == [20]
    assert "SIGKILL" in failed[0].error and "again" in failed[0].error
    assert all(r.results["y:final"] == pytest.approx(10 * r.parameters["a"]) for r in rows if r.ok)


def test_a_killed_case_process_on_dask_costs_its_own_case_only(tmp_path, monkeypatch):
    from kaplantools.sweep.dask_engine import dask_client, run_cases_dask

    monkeypatch.setenv("KAPLAN_FAKE_MARKERS", str(tmp_path))
    cases = [{"a": float(k + 1)} for k in range(30)]
    cases[7] = {"a": 8.0, "kill": 1.0}
    cases[15] = {"a": 16.0, "kill_once": 1.0}
    rows = []
    with dask_client("local:2") as client:
        assert run_cases_dask(client, FakeFactory(), cases, ["y"], 10.0, rows.append, chunk_size=4)
    assert [r.index for r in rows] == list(range(30))
    failed = [r for r in rows if not r.ok]
    assert [r.index for r in failed] == [7] and "SIGKILL" in failed[0].error


def test_closing_a_case_process_while_it_runs_ends_the_run_and_leaves_no_process_or_folder(tmp_path, monkeypatch):
    """Before: close() from the sweep's end (another thread) while a Dask task ran a case closed the pipes
    under the running call, which failed on an assert in its crash handling (the task was retried and
    started a new case process nobody closed), or started a fresh child after close, with its folder."""
    import threading

    from kaplantools.sweep.case_process import CaseProcess, CaseProcessClosed

    monkeypatch.setenv("KAPLAN_FAKE_MARKERS", str(tmp_path))
    workdir = tmp_path / "kaplan-dask-test"
    workdir.mkdir()
    # Other processes of this test process (e.g. multiprocessing's resource tracker after a Dask test) are not ours.
    others = {p.pid for p in psutil.Process().children()}
    process = CaseProcess(FakeFactory(), ["y"], 10.0, workdir)
    assert [r.ok for r in process.run_chunk([(0, {"a": 1.0})], None)] == [True]
    outcome: dict[str, object] = {}

    def run() -> None:
        try:
            outcome["rows"] = process.run_chunk([(1, {"a": 2.0, "sleep": 30.0}), (2, {"a": 3.0})], None)
        except Exception as error:  # the outcome is checked below
            outcome["error"] = error

    children = [p for p in psutil.Process().children() if p.pid not in others]
    assert len(children) == 1
    runner = threading.Thread(target=run)
    runner.start()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        # The child runs case 1 once its progress file says so (case + 1 = 2).
        if process._child is not None and process._child.running() == 1:
            break
        time.sleep(0.05)
    assert process._child is not None and process._child.running() == 1
    t0 = time.monotonic()
    process.close()
    runner.join(20)
    assert not runner.is_alive() and time.monotonic() - t0 < 10, "the running call did not end"
    assert isinstance(outcome.get("error"), CaseProcessClosed), outcome
    _gone, alive = psutil.wait_procs(children, timeout=10)
    assert not alive and {p.pid for p in psutil.Process().children()} <= others, "a case process outlived close()"
    assert not workdir.exists()
    with pytest.raises(CaseProcessClosed):
        process.run_chunk([(3, {"a": 4.0})], None)
    assert {p.pid for p in psutil.Process().children()} <= others and not workdir.exists()


def test_a_dask_task_that_outlives_its_sweep_starts_no_case_process(tmp_path, monkeypatch):
    """Before: a task still queued on a worker when its sweep ended made a new case process and a
    kaplan-dask-* folder that nobody would close."""
    import tempfile

    pytest.importorskip("distributed")
    from kaplantools.sweep import dask_engine

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    others = {p.pid for p in psutil.Process().children()}
    sweep = "ended-sweep"
    dask_engine._close_case_processes(sweep)
    result = dask_engine._run_chunk_task([(0, {"a": 1.0})], FakeFactory(), None, "", sweep, ["y"], 10.0, None)
    assert result == ("closed", None)
    assert list(tmp_path.iterdir()) == [] and {p.pid for p in psutil.Process().children()} <= others


def test_a_killed_dask_worker_process_during_a_cli_sweep_costs_no_case(tmp_path, reference):
    """SIGKILL of a Dask worker process itself (not of a case process) half-way through a streamed sweep.

    The scheduler runs the lost worker's chunks again elsewhere: every case exactly once, at most
    one failed (with the cause), and its case process ends with it (no orphan).
    """
    n, sleep = 40, 0.05
    extra = ["--chunk-size", "2", "--dask", "local:2"]
    out = tmp_path / "k.csv"
    proc = _start(tmp_path, _args(out, n, sleep, *extra))
    try:
        _wait_rows(out.with_name("k.csv.partial"), 6, proc, timeout=90)
        tree = psutil.Process(proc.pid).children(recursive=True)
        case_processes = [p for p in tree if "kaplantools.sweep.case_process" in " ".join(p.cmdline())]
        workers = [p for p in tree if any(c.pid in {q.pid for q in p.children()} for c in case_processes)]
        assert workers, [p.cmdline() for p in tree]
        victim = workers[0]
        orphans = victim.children(recursive=True)
        victim.kill()
        _stdout, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, stderr
    _gone, alive = psutil.wait_procs(orphans, timeout=15)
    assert not alive, "the killed worker's case process was left behind"
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [r["case"] for r in rows] == [str(k) for k in range(n)]
    failed = [r for r in rows if r["status"] != OK]
    assert len(failed) <= 1 and all(r["error"] for r in failed), failed
    if not failed:
        assert out.read_bytes() == reference(n, sleep)
    assert _leftovers(out) == [] and not list((tmp_path / "tmp").rglob("kaplan-*"))


def test_out_of_memory_is_said_only_when_the_kernel_counted_an_oom_kill(tmp_path):
    """The rule of the cause: a SIGKILL is "out of memory" only if the cgroup's oom_kill count rose."""
    from kaplantools.sweep.case_process import death_cause, oom_kill_count

    events = tmp_path / "memory.events"
    events.write_text("low 0\nhigh 0\nmax 7\noom 2\noom_kill 2\n")  # the layout of cgroup v2's file
    assert oom_kill_count(events) == 2 and oom_kill_count(tmp_path / "missing") is None
    assert death_cause(-signal.SIGKILL, 2, 3).startswith("out of memory")
    assert death_cause(-signal.SIGKILL, 2, 2) == "killed by SIGKILL"
    assert death_cause(-signal.SIGKILL, None, None) == "killed by SIGKILL"
    assert death_cause(-signal.SIGSEGV, 2, 3) == "killed by SIGSEGV"
    assert death_cause(3, None, None) == "exit status 3"


# --- outputs that cannot be written -----------------------------------------------------------


def test_a_full_disk_leaves_the_previous_table_untouched(tmp_path, monkeypatch):
    """Before: the CSV was written in place; on a full disk a good table became a torn 8 KB file."""
    rows = run_cases(FakeFactory(), [{"a": float(k)} for k in range(200)], ("y",), 10.0)
    out = tmp_path / "table.csv"
    write_csv(rows[:3], ["a"], ["y"], out)
    before = out.read_bytes()
    written = {"n": 0}
    original = csv.DictWriter.writerow

    def full_disk(self, row):  # the fake: the file system fills up after 50 rows
        written["n"] += 1
        if written["n"] > 50:
            raise OSError(errno.ENOSPC, "No space left on device")
        return original(self, row)

    monkeypatch.setattr(csv.DictWriter, "writerow", full_disk)
    with pytest.raises(OSError, match="No space"):
        write_csv(rows, ["a"], ["y"], out)
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table.csv"]


def test_a_streamed_sweep_on_a_full_disk_keeps_the_old_table_and_its_finished_rows(tmp_path, monkeypatch):
    from kaplantools.sweep import engine
    from kaplantools.sweep.spec import SweepSpec
    from kaplantools.sweep.stream import run_sweep_to_csv

    monkeypatch.setattr(engine, "factory_for", lambda *_a, **_k: FakeFactory())
    out = tmp_path / "table.csv"
    atomic_write_text(out, "the earlier result\n")
    spec = SweepSpec("OpenLoopPlant", 10.0, 1.0, tuple({"a": float(k)} for k in range(100)), ("y",))
    original = csv.writer
    count = {"n": 0}

    class FullDisk:  # the fake: a CSV writer on a file whose file system fills up after 30 rows
        def __init__(self, handle):
            self._writer = original(handle)

        def writerow(self, row):
            count["n"] += 1
            if count["n"] > 30:
                raise OSError(errno.ENOSPC, "No space left on device")
            return self._writer.writerow(row)

    monkeypatch.setattr(csv, "writer", lambda f, *a, **k: original(f, *a, **k) if isinstance(f, io.StringIO)
                        else FullDisk(f))
    with pytest.raises(OSError, match="No space"):
        run_sweep_to_csv(spec, out, workers=2)
    assert out.read_text() == "the earlier result\n"
    # 30 lines reached the disk, a row at most twice (journal, then the table): at least 15 rows kept.
    prefix, journaled = _assert_kept(out, None)
    assert prefix + len(journaled) >= 15


def test_too_little_free_space_is_refused_before_any_work(tmp_path, monkeypatch):
    import shutil
    from collections import namedtuple

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda _p: usage(10 << 20, 10 << 20, 1000))
    with pytest.raises(OutputLocationError, match="not enough free space"):
        check_output_location(tmp_path / "x.csv", expected_bytes=5000)


def test_a_file_as_parent_is_refused_before_any_work_in_every_script(tmp_path):
    """Before: the traceback came after all the work (101 s in reproduce.py)."""
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    sweep = _run(tmp_path, _args(blocker / "sub" / "out.csv", 4, 5.0))
    assert sweep.returncode == 2 and "is a file" in sweep.stderr, sweep.stderr
    for script in ("reproduce.py", "design_pi.py", "design_governor.py", "build_fmus.py", "inflow_study.py"):
        t0 = time.monotonic()
        done = subprocess.run([sys.executable, str(ROOT / "scripts" / script), "--out", str(blocker / "sub")],
                              capture_output=True, text=True, timeout=60, env=_env(tmp_path))
        assert done.returncode == 2 and "is a file" in done.stderr, (script, done.stderr)
        assert time.monotonic() - t0 < 20, script


@contextmanager
def _read_only(folder: Path):
    """``folder`` made read-only for this user: chmod, and for root (who may write anyway) the immutable flag."""
    folder.chmod(0o555)
    immutable = False
    if os.geteuid() == 0:
        done = subprocess.run(["chattr", "+i", str(folder)], capture_output=True, text=True)
        if done.returncode != 0:
            folder.chmod(0o755)
            pytest.skip(f"root cannot make a read-only folder here: chattr +i: {done.stderr.strip()}")
        immutable = True
    try:
        yield folder
    finally:
        if immutable:
            subprocess.run(["chattr", "-i", str(folder)], check=True)
        folder.chmod(0o755)


def test_a_read_only_folder_is_refused_before_any_work(tmp_path):
    """Before: the traceback came after every case had run."""
    with _read_only(tmp_path / "readonly") if (tmp_path / "readonly").mkdir() is None else None as folder:
        sweep = _run(tmp_path, _args(folder / "out.csv", 4, 5.0))
        assert sweep.returncode == 2 and "not writable" in sweep.stderr, sweep.stderr
        done = subprocess.run([sys.executable, str(ROOT / "scripts" / "design_pi.py"), "--out", str(folder / "figs")],
                              capture_output=True, text=True, timeout=60, env=_env(tmp_path))
        assert done.returncode == 2 and "not writable" in done.stderr, done.stderr
        assert list(folder.iterdir()) == []


def test_a_read_only_parent_of_an_output_folder_is_checked_before_the_work(tmp_path):
    """Before: design_governor.py and the report staged their files beside --out, in its parent folder;
    with --out writable in a read-only folder the traceback came after all the work."""
    from kaplantools.study.run import reproduce

    parent = tmp_path / "parent"
    parent.mkdir()
    (parent / "figs").mkdir()
    script = [sys.executable, str(ROOT / "scripts" / "design_governor.py"), "--no-fmu", "--out"]
    with _read_only(parent):
        done = subprocess.run(script + [str(parent / "figs")], capture_output=True, text=True, timeout=120,
                              env=_env(tmp_path))
        assert done.returncode == 0, done.stderr
        assert sorted(p.name for p in (parent / "figs").iterdir()) == [
            "governor.json", "governor.md", "governor_bode.png", "governor_load_step.png"]
        # A folder that does not exist yet there is refused before any work (the scripts: the read-only test above).
        with pytest.raises(OutputLocationError, match="not writable"):
            reproduce(parent / "report", tmp_path / "no-fmus")  # raised before its minutes of work
        assert sorted(p.name for p in parent.iterdir()) == ["figs"]


# --- bounds and conflicting options --------------------------------------------------------------


@pytest.mark.parametrize("extra, message", [
    (["--random", "5", "--range", "b=0:1"], "--grid and --random exclude each other"),
    (["--range", "b=0:1"], "--range needs --random"),
    (["--set", "a=3"], "--set a contradicts"),
    (["--set", "b=x"], "--set b=x: expected a number"),
])
def test_conflicting_options_and_non_numbers_are_usage_errors(tmp_path, extra, message):
    """Before: the second option was silently ignored; a non-number gave "could not convert" without the option."""
    done = _run(tmp_path, _args(tmp_path / "o.csv", 3) + extra)
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert not list(tmp_path.glob("o.csv*"))


def test_a_non_numeric_grid_value_names_its_option(tmp_path):
    args = _args(tmp_path / "o.csv", 3)
    args[args.index("--grid") + 1] = "a=1,x"
    done = _run(tmp_path, args)
    assert done.returncode == 2 and "--grid a=1,x: expected a number, got 'x'" in done.stderr, done.stderr


def test_too_many_output_points_are_refused_with_the_number_and_the_remedy(tmp_path):
    """Before: --stop-time 1e12 --interval 1 grew the memory until the machine ran out."""
    args = _args(tmp_path / "o.csv", 3)
    args[args.index("--stop-time") + 1] = "1e12"
    done = _run(tmp_path, args)
    assert done.returncode == 2, done.stderr
    assert "1000000000001 output points" in done.stderr and "output interval of at least" in done.stderr


def test_strict_and_help_document_the_exit_status(tmp_path):
    done = _run(tmp_path, ["--help"])
    assert "Exit status" in done.stdout and "--strict" in done.stdout and "130" in done.stdout
    grid = _args(tmp_path / "g.csv", 3)
    grid[grid.index("--grid") + 1] = "a=1,-1,2"
    assert _run(tmp_path, grid).returncode == 0  # a failed model is a row
    assert _run(tmp_path, grid + ["--strict"]).returncode == 1
    rows = list(csv.DictReader((tmp_path / "g.csv").read_text().splitlines()))
    assert [r["status"] for r in rows] == [OK, FAILED, OK]


# --- temporary folders --------------------------------------------------------------------------


def test_a_dask_sweep_leaves_no_temporary_folders_also_when_interrupted(tmp_path, reference):
    """Before: every Dask sweep left a kaplan-dask-* folder (the unzipped FMU); Ctrl-C deleted the partial rows."""
    n, sleep = 24, 0.2
    out = tmp_path / "d.csv"
    partial = out.with_name("d.csv.partial")
    proc = _start(tmp_path, _args(out, n, sleep, "--dask", "local:2", "--chunk-size", "1"))
    _wait_rows(partial, 6, proc, timeout=60)
    proc.send_signal(signal.SIGINT)
    _stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    _assert_prefix(partial, reference(n, sleep))
    resumed = _run(tmp_path, _args(out, n, sleep, "--dask", "local:2", "--chunk-size", "1", "--resume"), timeout=90)
    assert resumed.returncode == 0, resumed.stderr
    assert out.read_bytes() == reference(n, sleep)
    left = [p for p in (tmp_path / "tmp").rglob("kaplan-*")]
    assert not left, left
