"""The year study of the three-plant cascade on a few short scenarios (ThreePlantCascadeYear's FMU).

Expected values: the energy and spill columns are Simpson integrals of the recorded power and spillway
flow; they are checked against the model's own integrals E[i] and V_spill[i], which the solver takes
with the states (an independent integration of the same quantities), and the spill against the volume
balance of the units' capacity: a plant spills only while its discharge exceeds Q_capacity. An
interrupted and resumed study is compared with the bytes of an uninterrupted run of the same study
(run separately, not the code under test echoing itself).
"""
from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from kaplantools.fmu.build import build_fmu
from kaplantools.outputs import OutputBusy
from kaplantools.paths import REPO_ROOT
from kaplantools.river.cascade_year import (MODEL, CascadeYearSetup, plot_cascade_year, read_cascade_results,
                                            run_cascade_year, write_cascade_report)
from kaplantools.sweep.inflow import Hydrograph
from time_limit import time_limit

# Ten days in early January with a high mean flow, so that the units' capacity (400 m3/s) is exceeded on some
# days: the seasonal curve is at 0.86 of the mean then, the daily factor log-normal with sigma 0.3.
SETUP = CascadeYearSetup(scenarios=3, days=10.0, hydrograph=Hydrograph(mean=480.0, sigma=0.3))


# Many short scenarios for the interrupted studies: enough that a stop after the first row leaves work undone.
RESUME_SETUP = CascadeYearSetup(scenarios=12, days=20.0)


@pytest.fixture(scope="module")
def fmu_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cascade_year_fmu")
    build_fmu(MODEL, out, tool="rumoca")  # through the shared FMU cache
    return out


@pytest.fixture(scope="module")
def study(fmu_folder: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    out = tmp_path_factory.mktemp("cascade_year")
    with time_limit(180):
        outcome = run_cascade_year(SETUP, out / "rows.csv", fmu_folder, workers=1)
    assert outcome.complete
    return out, outcome.path


@pytest.fixture(scope="module")
def uninterrupted(fmu_folder: Path, tmp_path_factory: pytest.TempPathFactory) -> bytes:
    """The table of RESUME_SETUP run from start to end in one go."""
    out = tmp_path_factory.mktemp("cascade_year_reference") / "rows.csv"
    with time_limit(180):
        outcome = run_cascade_year(RESUME_SETUP, out, fmu_folder, workers=2)
    assert outcome.complete and outcome.failed == 0
    return out.read_bytes()


def test_energy_and_spill_per_plant_are_the_integrals_of_power_and_gate_flow(study: tuple[Path, Path]) -> None:
    out, csv_path = study
    results = read_cascade_results(csv_path)
    assert results.failed == 0 and results.seeds.tolist() == [0, 1, 2]
    assert results.energy_MWh.shape == (3, 3)
    # Simpson on the hourly grid against the solver's integral: the power has kinks that fall between output
    # points (the daily inflow series' corners, the units reaching their capacity), where Simpson's rule is only
    # first-order accurate; measured 1.5e-4 at most, bound 5e-4 relative.
    np.testing.assert_allclose(results.energy_MWh, results.solver_energy_MWh, rtol=5e-4)
    np.testing.assert_allclose(results.spill_m3, results.solver_spill_m3, rtol=1e-3, atol=1e3)
    assert np.all(results.spill_m3.max(axis=0) > 1e6)  # the capacity is exceeded: the spill is not trivially zero
    # Energy at the head and capacity: at most eta*rho*g*Q_capacity*H_max over the run (H < 12 m, static heads).
    bound = 0.88 * 1000 * 9.8 * 400 * 12 * SETUP.days * 86400 / 3.6e9
    assert np.all(results.energy_MWh > 0) and np.all(results.energy_MWh < bound)
    figures = plot_cascade_year(results, SETUP, out)
    assert figures[0].stat().st_size > 10_000
    report = write_cascade_report(results, SETUP, csv_path, figures, out / "report.md")
    text = report.read_text(encoding="utf-8")
    assert "| 1 |" in text and "(cascade_year_energy_spill.png)" in text


def test_study_refuses_bad_setups_before_any_run() -> None:
    with pytest.raises(ValueError, match="scenarios must be at least 1, got 0"):
        CascadeYearSetup(scenarios=0).spec()
    with pytest.raises(ValueError, match="days must be positive, got -1"):
        CascadeYearSetup(days=-1).spec()


def test_benchmark_refuses_a_bad_scenario_count_before_any_work(capsys: pytest.CaptureFixture[str]) -> None:
    import importlib.util

    from kaplantools.paths import REPO_ROOT

    spec = importlib.util.spec_from_file_location("benchmark_script", REPO_ROOT / "scripts" / "benchmark.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    with pytest.raises(SystemExit) as exit_info:
        module.main(["--section", "river", "--river-scenarios", "0"])
    assert exit_info.value.code == 2
    assert "--river-scenarios: a scenario count must be at least 1, got [0]" in capsys.readouterr().err


def test_a_second_writer_is_refused_and_an_interrupted_study_resumes_to_the_uninterrupted_table(
        fmu_folder: Path, uninterrupted: bytes, tmp_path: Path) -> None:
    out = tmp_path / "rows.csv"
    stop = threading.Event()
    second: list[BaseException] = []

    def on_progress(done: int, total: int, failed: int) -> None:
        if not stop.is_set():
            # While the first study holds its output: the same study into the same table.
            try:
                run_cascade_year(RESUME_SETUP, out, fmu_folder, workers=1)
            except BaseException as error:  # noqa: BLE001 - whatever it raised is checked below
                second.append(error)
            stop.set()

    with time_limit(180):
        first = run_cascade_year(RESUME_SETUP, out, fmu_folder, workers=2, progress=on_progress, stop=stop,
                                 grace=60.0)
        assert len(second) == 1 and isinstance(second[0], OutputBusy), second
        assert "another process" in str(second[0]) and str(out) in str(second[0])
        assert not first.complete and 0 < first.rows < RESUME_SETUP.scenarios, first
        assert not out.exists()
        partial = out.with_name("rows.csv.partial").read_bytes()
        # The rows written so far are the first rows of the uninterrupted table.
        assert partial.count(b"\n") >= 2 and uninterrupted.startswith(partial)
        resumed = run_cascade_year(RESUME_SETUP, out, fmu_folder, workers=2, resume=True)
    assert resumed.complete and resumed.resumed == first.rows
    assert out.read_bytes() == uninterrupted
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rows.csv"]


def _script(*args: str) -> list[str]:
    return [sys.executable, str(REPO_ROOT / "scripts" / "cascade_year_study.py"), *args]


def test_the_script_stopped_by_ctrl_c_keeps_its_rows_and_resume_completes_the_study(
        fmu_folder: Path, uninterrupted: bytes, tmp_path: Path) -> None:
    """SIGINT, a run without --resume (refused: it would discard the kept rows), then --resume."""
    out = tmp_path / "study"
    options = ["--scenarios", str(RESUME_SETUP.scenarios), "--days", f"{RESUME_SETUP.days:g}", "--workers", "1",
               "--fmu-dir", str(fmu_folder), "--quiet", "--out", str(out)]
    partial = out / "cascade_year_scenarios.csv.partial"
    with time_limit(240):
        proc = subprocess.Popen(_script(*options), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        while not (partial.is_file() and partial.read_bytes().count(b"\n") >= 2):
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.01)
        proc.send_signal(signal.SIGINT)
        _stdout, stderr = proc.communicate(timeout=120)
        assert proc.returncode == 130, stderr
        assert "interrupted by SIGINT" in stderr and "--resume" in stderr, stderr
        assert not (out / "cascade_year_scenarios.csv").exists()
        assert uninterrupted.startswith(partial.read_bytes())
        again = subprocess.run(_script(*options), capture_output=True, text=True, timeout=120)
        assert again.returncode == 2 and "--resume" in again.stderr, again.stderr
        resumed = subprocess.run(_script(*options, "--resume"), capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert (out / "cascade_year_scenarios.csv").read_bytes() == uninterrupted
    assert f"{RESUME_SETUP.scenarios} scenarios ok, 0 failed" in resumed.stdout
    assert "left by an interrupted run" in (out / "cascade_year_study.md").read_text(encoding="utf-8")
    assert not partial.exists()
