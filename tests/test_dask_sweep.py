"""Sweeps on a dask.distributed LocalCluster (loopback only): same CSV as serial, lost workers, time limit.

The reference of every comparison is the serial sweep of :mod:`kaplantools.sweep.engine`
written by :func:`kaplantools.sweep.output.write_csv`: the dask sweep must give the same file.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("distributed")

from kaplantools.fmu.build import build_fmu
from kaplantools.paths import REPO_ROOT
from kaplantools.sweep.csv_stream import CsvRowWriter, DuplicateCase
from kaplantools.sweep.dask_engine import dask_client, run_cases_dask, run_sweep_dask
from kaplantools.sweep.engine import FAILED, OK, CaseRow, run_cases, run_sweep
from kaplantools.sweep.output import read_csv, write_csv
from kaplantools.sweep.spec import SweepSpec, random_cases
from sweep_fakes import FakeFactory, FakeFmuFactory, kaplan_folders_of_this_worker

OPEN_LOOP = "KaplanHydro.Examples.OpenLoopPlant"
OUTPUTS = ("dam.h", "penstock.Q", "turbine.M_in")
RANGES = {"source.Q_fixed": [50.0, 600.0], "dam.A": [1e4, 1e6], "turbine.r": [1.0, 6.0]}


@pytest.fixture(scope="module")
def client():
    with dask_client("local:2") as c:
        yield c


@pytest.fixture(scope="module")
def open_loop_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_fmu(OPEN_LOOP, tmp_path_factory.mktemp("dask_fmus"))


def test_dask_sweep_writes_the_serial_csv_byte_for_byte(client, open_loop_fmu, tmp_path):
    # Random cases and one the Dam's assert refuses; chunks of 3 so that both workers get several.
    cases = random_cases(20, RANGES, seed=11) + [{"dam.A": -5.0}]
    spec = SweepSpec(OPEN_LOOP, 20000.0, 200.0, tuple(cases), OUTPUTS)
    serial = write_csv(run_sweep(spec, workers=1, fmu_dir=open_loop_fmu.parent), spec.parameter_names,
                       spec.outputs, tmp_path / "serial.csv")
    summary = run_sweep_dask(spec, "", tmp_path / "dask.csv", fmu_dir=open_loop_fmu.parent, chunk_size=3,
                             client=client)
    assert summary.rows == 21 and summary.failed == 1
    assert (tmp_path / "dask.csv").read_bytes() == serial.read_bytes()
    assert not (tmp_path / "dask.csv.partial").exists()


def test_a_case_over_the_time_limit_is_a_failed_row_and_the_others_run(client):
    # Case 2 sleeps 30 s inside libc (C code, where no Python alarm acts); limit 1 s.
    cases = [{"a": 1.0}, {"a": 2.0}, {"a": 3.0, "sleep": 30.0}, {"a": 4.0}, {"a": 5.0}]
    rows: list[CaseRow] = []
    run_cases_dask(client, FakeFactory(), cases, ["y"], 10.0, rows.append, chunk_size=5, time_limit=1.0)
    assert [r.index for r in rows] == [0, 1, 2, 3, 4]
    assert [r.status for r in rows] == [OK, OK, FAILED, OK, OK]
    assert "time limit" in rows[2].error
    # The cases after the killed one ran in a new case process and equal the serial rows.
    serial = run_cases(FakeFactory(), [cases[3], cases[4]], ["y"], 10.0)
    assert [r.results for r in rows[3:]] == [r.results for r in serial]


def test_a_crashing_case_costs_its_own_row_only(client):
    cases = [{"a": 1.0}, {"a": 2.0, "crash": 1.0}, {"a": 3.0}]
    rows: list[CaseRow] = []
    run_cases_dask(client, FakeFactory(), cases, ["y"], 10.0, rows.append, chunk_size=3)
    assert [r.status for r in rows] == [OK, FAILED, OK]
    assert "terminated abruptly" in rows[1].error


def test_killing_a_worker_during_a_sweep_still_gives_every_row_once(tmp_path):
    # 150 cases of 20 ms in chunks of 5; one worker process is killed (SIGKILL) after the first
    # rows have arrived. The scheduler re-runs its tasks on the other worker (the nanny restarts
    # the killed one); the writer would raise DuplicateCase on a second row of any case.
    cases = [{"a": float(i), "sleep": 0.02} for i in range(150)]
    spec_rows = run_cases(FakeFactory(), cases, ["y"], 10.0)
    with dask_client("local:2") as c:
        pids = c.run(os.getpid)
        victim = sorted(pids.values())[0]
        killed: list[int] = []

        def progress(done: int, total: int, failed: int) -> None:
            if done >= 10 and not killed:
                os.kill(victim, signal.SIGKILL)
                killed.append(victim)

        out = tmp_path / "kill.csv"
        with CsvRowWriter(out, ["a", "sleep"], ["y"], len(cases)) as writer:
            run_cases_dask(c, FakeFactory(), cases, ["y"], 10.0, writer.write, chunk_size=5, progress=progress)
            assert writer.missing() == []
    assert killed == [victim]
    lines = read_csv(out)
    assert [int(line["case"]) for line in lines] == list(range(150))
    assert all(line["status"] == OK for line in lines)
    write_csv(spec_rows, ["a", "sleep"], ["y"], tmp_path / "serial.csv")
    assert out.read_bytes() == (tmp_path / "serial.csv").read_bytes()


def test_the_writer_refuses_a_case_twice_and_leaves_no_partial_file(tmp_path):
    rows = run_cases(FakeFactory(), [{"a": 1.0}, {"a": 2.0}], ["y"], 10.0)
    out = tmp_path / "rows.csv"
    with pytest.raises(DuplicateCase, match="case 1"):
        with CsvRowWriter(out, ["a"], ["y"], 2) as writer:
            writer.write(rows[1])
            writer.write(rows[1])
    assert not out.exists() and not (tmp_path / "rows.csv.partial").exists()


def test_cli_dask_local_cluster_writes_the_rows(open_loop_fmu, tmp_path):
    out = tmp_path / "sweep.csv"
    cmd = [sys.executable, str(REPO_ROOT / "scripts" / "sweep.py"), "--model", "OpenLoopPlant",
           "--stop-time", "2000", "--interval", "100", "--grid", "dam.A=1e5,-1,2e5",
           "--fmu-dir", str(open_loop_fmu.parent), "--dask", "local:2", "--chunk-size", "1",
           "--time-limit", "60", "--quiet", "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert [line["status"] for line in read_csv(out)] == [OK, FAILED, OK]
    assert "3 runs, 2 ok, 1 failed" in done.stdout


def test_cli_refuses_a_time_limit_without_dask_and_a_bad_local_address(tmp_path):
    base = [sys.executable, str(REPO_ROOT / "scripts" / "sweep.py"), "--model", "OpenLoopPlant",
            "--stop-time", "2000", "--interval", "100", "--grid", "dam.A=1e5", "--fmu-dir", str(tmp_path),
            "--quiet", "--out", str(tmp_path / "s.csv")]
    done = subprocess.run(base + ["--time-limit", "5"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "--time-limit needs --dask" in done.stderr
    with pytest.raises(ValueError, match="local:N"):
        with dask_client("local:zero"):
            pass


def test_dask_inflow_sweep_writes_the_serial_csv(client, tmp_path):
    # The inflow runner's factory reaches the workers with the FMU shipped, the indicators included.
    from kaplantools.sweep.spec import spec_from_dict

    build_fmu("KaplanHydro.Examples.DamLevelControlIO", tmp_path / "fmus")
    spec = spec_from_dict({"model": "DamLevelControlIO", "stop_time": 3 * 86400, "output_interval": 3600,
                           "outputs": ["dam.h"], "grid": {"inflow.seed": [4, 5, 6]},
                           "inflow": {"seasonal": {}}, "indicators": {"below": [5.5]}})
    serial = write_csv(run_sweep(spec, fmu_dir=tmp_path / "fmus"), spec.parameter_names, spec.outputs,
                       tmp_path / "serial.csv", spec.indicator_columns)
    run_sweep_dask(spec, "", tmp_path / "dask.csv", fmu_dir=tmp_path / "fmus", chunk_size=1, client=client)
    assert (tmp_path / "dask.csv").read_bytes() == serial.read_bytes()
    assert "energy_MWh" in read_csv(serial)[0]


def test_sweeps_on_a_long_lived_cluster_leave_no_folders_on_its_workers(client, tmp_path):
    """Before: each worker kept the shipped FMU's copy (kaplan-fmu-*) for as long as it lived."""
    shipped = tmp_path / "Fake.fmu"
    shipped.write_bytes(b"the bytes of an FMU, shipped to the workers as one")
    for _ in range(2):
        rows: list[CaseRow] = []
        cases = [{"a": float(k)} for k in range(1, 5)]
        assert run_cases_dask(client, FakeFmuFactory(shipped), cases, ["y"], 10.0, rows.append, chunk_size=1)
        assert [r.status for r in rows] == [OK] * 4
        left = client.run(kaplan_folders_of_this_worker)
        assert all(names == [] for names in left.values()), left
