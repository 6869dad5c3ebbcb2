"""The thesis's section 3.3 claims as assertions on FMU results.

The expected directions come from the plant equations (kaplantools.study.plant_equations:
outflow capacity at the start level, steady torque), or from the thesis's own
statements where the model agrees with them; the numbers are FMU trajectories.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from kaplantools.study.claims import evaluate_claims, level_response_time, torque_response_time
from kaplantools.study.experiments import ExperimentResults, experiment, run_experiments
from kaplantools.study.plant_equations import DELTA_OPTIMAL, PlantParameters, steady_flow, steady_torque
from kaplantools.simulation.simulators import fmu_simulator
from kaplantools.study.run import reproduce
from kaplantools.library import short_name
from fmu_support import built_fmus

PLANT = "KaplanHydro.Examples.OpenLoopPlant"


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # The session's example FMUs, shared with the FMU tests (built once).
    return built_fmus(tmp_path_factory).directory


@pytest.fixture(scope="module")
def results(fmu_dir: Path) -> ExperimentResults:
    return run_experiments(fmu_simulator(fmu_dir, build_missing=False))


def runs(results: ExperimentResults, key: str):
    cases = experiment(key).cases
    return [results[key][c.label] for c in cases]


def test_open_loop_level_direction_follows_inflow_minus_outflow_capacity(results: ExperimentResults) -> None:
    (run,) = runs(results, "open_loop")
    h = run["dam.h"]
    capacity = steady_flow(float(h[0]), DELTA_OPTIMAL)  # closed-form, eqs 3.1-3.27 at dQ/dt = dw/dt = 0
    expected_sign = np.sign(200.0 - capacity)
    assert expected_sign != 0
    assert np.sign(h[-1] - h[0]) == expected_sign


def test_inflow_lowest_level_and_rise(results: ExperimentResults) -> None:
    low, high = runs(results, "inflow")
    h_start = float(low["dam.h"][0])
    capacity = steady_flow(h_start, DELTA_OPTIMAL)  # closed-form outflow capacity at the start level
    # Thesis Fig. 3.13 says the lowest level is higher with 500 m3/s. With both inflows above the
    # capacity from the start the equations say the level never falls: both minima are the start.
    assert capacity < 300.0
    assert np.min(low["dam.h"]) == pytest.approx(h_start, abs=1e-6)
    assert np.min(high["dam.h"]) == pytest.approx(h_start, abs=1e-6)
    (claim,) = [c for c in evaluate_claims(results) if c.experiment == "inflow" and "lowest" in c.thesis]
    assert not claim.agrees and "never falls below its start value" in claim.model
    # Inflow above the outflow capacity at the start level: the level must end above its start.
    assert high["dam.h"][-1] > high["dam.h"][0]


def test_torque_increases_with_inflow(results: ExperimentResults) -> None:
    low, high = runs(results, "inflow")
    assert high["turbine.M_in"][-1] > low["turbine.M_in"][-1]
    assert np.mean(high["turbine.M_in"]) > np.mean(low["turbine.M_in"])


def test_larger_dam_changes_level_more_slowly_same_final_torque(results: ExperimentResults) -> None:
    small, large = runs(results, "dam_area")
    assert level_response_time(large) > level_response_time(small)
    # Thesis §3.3.2: the torque is not influenced by the dam area (taken as equal within 1 %).
    assert large["turbine.M_in"][-1] == pytest.approx(small["turbine.M_in"][-1], rel=0.01)


def test_longer_penstock_delays_torque_response(results: ExperimentResults) -> None:
    short, long_ = runs(results, "penstock_length")
    assert torque_response_time(long_) > torque_response_time(short)


def test_larger_runner_radius_lowers_torque_as_the_equations_imply(results: ExperimentResults) -> None:
    r2, r5 = runs(results, "runner_radius")
    # Direction from the closed-form steady torque 1/2*J*w^2 + Km*w with w = Q/k, k ~ r (eqs 3.24-3.27).
    implied = np.sign(steady_torque(200.0, PlantParameters(r=5.0)) - steady_torque(200.0, PlantParameters(r=2.0)))
    assert implied < 0
    assert np.sign(r5["turbine.M_in"][-1] - r2["turbine.M_in"][-1]) == implied


def test_claims_report_the_torque_difference_next_to_the_thesis_value(results: ExperimentResults) -> None:
    r2, r5 = runs(results, "runner_radius")
    drop = r2["turbine.M_in"][-1] - r5["turbine.M_in"][-1]
    (claim,) = [c for c in evaluate_claims(results) if c.experiment == "runner_radius" and "90 000" in c.thesis]
    assert f"{drop:,.0f} N.m" in claim.model
    assert claim.agrees == (drop > 90000)


def test_reproduce_writes_every_figure_json_and_report(tmp_path: Path, fmu_dir: Path) -> None:
    report = reproduce(tmp_path / "results", fmu_dir)
    out = report.parent
    for number in range(12, 21):
        assert (out / f"fig_3_{number}.png").stat().st_size > 10_000
    data = json.loads((out / "results.json").read_text())
    assert set(data["experiments"]) == {"open_loop", "inflow", "dam_area", "penstock_length", "runner_radius"}
    text = report.read_text()
    for number in range(12, 21):
        assert f"fig_3_{number}.png" in text
    direction = "rises" if data["experiments"]["open_loop"]["cases"]["Q_in = 200 m3/s"]["h_end_m"] > 18.0 else "falls"
    assert f"The level {direction}" in text
    # The control chapter (thesis chapter 4) joins the main report.
    assert "# Dam-level PI control (thesis chapter 4)" in text
    for name in ("step_identification", "loop_bode", "sensitivities", "closed_loop_designed"):
        assert (out / f"{name}.png").stat().st_size > 10_000
        assert f"({name}.png)" in text
    # The control test benches are built into (and reused from) the FMU folder given to reproduce.
    assert sorted(p.name.split("_")[0] for p in (fmu_dir / "control").glob("*.fmu")) == \
        ["DamLevelControl"] * 3 + ["GateStepResponse"]
    # The waterway chapter (native simulator): its figures and every closed-form check within tolerance.
    assert "# Elastic waterway: water hammer, surge tank, rigid against elastic" in text
    for name in ("waterway_hammer", "waterway_surge", "waterway_rigid_elastic"):
        assert (out / f"{name}.png").stat().st_size > 10_000
        assert f"({name}.png)" in text
    assert data["waterway_simulator"] == "native"
    assert len(data["waterway"]["checks"]) == 6 and all(c["passed"] for c in data["waterway"]["checks"])
    # The river chapter (native simulator): on a diffusive reach the flood's peak must fall and come later
    # from station to station (Saint-Venant with friction; the closed-form celerity and routing checks are
    # in tests/test_river.py).
    assert "# River reach: a flood wave along 30 km" in text
    assert (out / "river_flood_wave.png").stat().st_size > 10_000 and "(river_flood_wave.png)" in text
    peaks = data["river"]["peaks"]
    assert [p["station"] for p in peaks] == ["upper end", "10 km", "20 km", "30 km (pond)"]
    assert peaks[0]["peak_m3_s"] == pytest.approx(800.0, rel=1e-3)  # FloodWaveReach.Q_peak at t_peak = 8 h
    assert data["river"]["attenuated_and_delayed"]
    # The Kaplan unit's section: efficiency curves (Kaplan against propeller) and the double-regulation step.
    assert "## Double-regulated Kaplan unit" in text and "| 40%" not in text and "| 30% |" in text
    for name in ("fig_kaplan_efficiency", "fig_kaplan_double_regulation"):
        assert (out / f"{name}.png").stat().st_size > 10_000
        assert f"({name}.png)" in text
    # The governor section: the tuning table always, and every governor example the library has (or its name).
    assert "## Speed governors: tuning, island load step, load rejection, HYGOV" in text
    assert "| 2 | 5 | 10 | 0.43 | 9 |" in text  # Kundur's rule by hand: Rt = 2.15*2/10, Tr = 4.5*2
    from kaplantools.study.governor import available_examples
    governor_figures = ["fig_governor_bode", "fig_governor_linear_step"] + [
        {"IslandLoadStep": "fig_governor_island", "LoadRejectionGoverned": "fig_governor_load_rejection",
         "GridConnectedHYGOV": "fig_governor_hygov"}[short_name(m)] for m in available_examples()]
    for name in governor_figures:
        assert (out / f"{name}.png").stat().st_size > 10_000
        assert f"({name}.png)" in text
    assert set(data["governor"]["examples"]) == {short_name(m) for m in available_examples()}
    # The FCR section: the reference unit's prequalification in one operating condition, all three products.
    assert "## Frequency containment reserves: prequalification for FCR-N, FCR-D upwards and FCR-D downwards" in text
    assert {r["product"] for r in data["fcr"]} == {"FCR-N", "FCR-D", "FCR-D down"}
    assert not any("error" in r for r in data["fcr"])
    for name in ("bode_FCR-N", "nyquist_FCR-N", "performance_FCR-N", "bode_FCR-D", "nyquist_FCR-D", "bode_FCR-D_down",
                 "nyquist_FCR-D_down"):
        assert (out / f"{name}.png").stat().st_size > 10_000
        assert f"({name}.png)" in text
    design = data["control"]["design"]
    assert design["thesis_model_design"]["K"] == pytest.approx(7.4, rel=0.01)  # thesis section 4.2.3
    assert design["thesis_model_design"]["Ti_s"] == pytest.approx(1467.7, rel=0.01)


def test_a_failed_study_leaves_the_output_folder_untouched(tmp_path: Path, fmu_dir: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "results"
    out.mkdir()
    (out / "report.md").write_text("previous report")

    def failing_design_study(**_: object) -> None:
        raise RuntimeError("DamLevelControl: simulation failed")

    monkeypatch.setattr("kaplantools.study.run.run_design_study", failing_design_study)
    with pytest.raises(RuntimeError, match="DamLevelControl"):
        reproduce(out, fmu_dir)
    assert [p.name for p in out.iterdir()] == ["report.md"]
    assert (out / "report.md").read_text() == "previous report"
    assert [p.name for p in tmp_path.iterdir()] == ["results"]  # no staging folder left behind


def test_unknown_simulator_is_refused_before_anything_runs(tmp_path: Path, fmu_dir: Path) -> None:
    with pytest.raises(ValueError, match="unknown simulator 'dymola'"):
        reproduce(tmp_path / "results", fmu_dir, simulator="dymola")
    assert not (tmp_path / "results").exists()
