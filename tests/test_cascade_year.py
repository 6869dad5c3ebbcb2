"""The year study of the three-plant cascade on a few short scenarios (ThreePlantCascadeYear's FMU).

Expected values: the energy and spill columns are Simpson integrals of the recorded power and spillway
flow; they are checked against the model's own integrals E[i] and V_spill[i], which the solver takes
with the states (an independent integration of the same quantities), and the spill against the volume
balance of the units' capacity: a plant spills only while its discharge exceeds Q_capacity.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.fmu.build import build_fmu
from kaplantools.river.cascade_year import (MODEL, CascadeYearSetup, plot_cascade_year, read_cascade_results,
                                            run_cascade_year, write_cascade_report)
from kaplantools.sweep.inflow import Hydrograph
from time_limit import time_limit

# Ten days in early January with a high mean flow, so that the units' capacity (400 m3/s) is exceeded on some
# days: the seasonal curve is at 0.86 of the mean then, the daily factor log-normal with sigma 0.3.
SETUP = CascadeYearSetup(scenarios=3, days=10.0, hydrograph=Hydrograph(mean=480.0, sigma=0.3))


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    out = tmp_path_factory.mktemp("cascade_year")
    build_fmu(MODEL, out, tool="rumoca")  # through the shared FMU cache
    with time_limit(180):
        csv_path = run_cascade_year(SETUP, out / "rows.csv", out, workers=1)
    return out, csv_path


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
