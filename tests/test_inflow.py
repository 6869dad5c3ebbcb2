"""Inflow scenarios of sweeps: series on the FMU input, the hydrograph generator, the indicators."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from kaplantools.fmu.build import build_fmu
from kaplantools.paths import REPO_ROOT
from kaplantools.sweep.engine import SweepSetupError, factory_for, run_sweep
from kaplantools.sweep.inflow import (
    SECONDS_PER_DAY,
    Hydrograph,
    Indicators,
    InflowSeries,
    InflowSpec,
    read_inflow_csv,
    seasonal_hydrograph,
    time_below,
    write_inflow_csv,
)
from kaplantools.sweep.output import read_csv, write_csv
from kaplantools.sweep.spec import SweepSpec, load_spec

EX = "KaplanHydro.Examples."
OUTPUTS = ("dam.h", "penstock.Q", "turbine.P_shaft")
RTOL = 1e-8


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("inflow_fmus")
    for model in ("OpenLoopPlant", "OpenLoopPlantIO", "DamLevelControl", "DamLevelControlIO"):
        build_fmu(EX + model, folder)
    return folder


def _constant(value: float, stop_time: float) -> InflowSpec:
    return InflowSpec("Q_in", series=InflowSeries(np.array([0.0, stop_time]), np.array([value, value])))


def test_a_constant_series_equals_the_constant_inflow_run_of_the_open_loop_plant(fmu_dir):
    # OpenLoopPlantIO driven by Q_in = 200 m3/s is OpenLoopPlant with source.Q_fixed = 200 (its
    # other inputs stay at their start values, the set-points of OpenLoopPlant).
    stop = 20 * SECONDS_PER_DAY
    [ref] = run_sweep(SweepSpec(EX + "OpenLoopPlant", stop, 3600.0, ({},), OUTPUTS, RTOL), fmu_dir=fmu_dir)
    [io] = run_sweep(SweepSpec(EX + "OpenLoopPlantIO", stop, 3600.0, ({},), OUTPUTS, RTOL, _constant(200.0, stop)),
                     fmu_dir=fmu_dir)
    assert ref.ok and io.ok, (ref.error, io.error)
    for key, value in ref.results.items():
        assert io.results[key] == pytest.approx(value, rel=10 * RTOL, abs=1e-9), key


def test_a_constant_series_equals_the_dam_level_control_run(fmu_dir):
    # DamLevelControl's inflow is its parameter Q_op; read it from that run (source.Q) and feed
    # it to DamLevelControlIO. The rows agree within 10x the solver tolerance.
    stop = 20 * SECONDS_PER_DAY
    outputs = (*OUTPUTS, "source.Q")
    [ref] = run_sweep(SweepSpec(EX + "DamLevelControl", stop, 3600.0, ({},), outputs, RTOL), fmu_dir=fmu_dir)
    q_op = ref.results["source.Q:initial"]
    assert q_op == pytest.approx(110.67, abs=0.01)  # DamLevelControl.mo's documentation
    [io] = run_sweep(SweepSpec(EX + "DamLevelControlIO", stop, 3600.0, ({},), outputs, RTOL, _constant(q_op, stop)),
                     fmu_dir=fmu_dir)
    assert io.ok, io.error
    for key, value in ref.results.items():
        assert io.results[key] == pytest.approx(value, rel=10 * RTOL, abs=1e-9), key


def test_energy_equals_the_trapezoid_integral_of_p_shaft_on_a_fine_grid(fmu_dir, tmp_path):
    # The summary: Simpson's rule on the sweep's 600 s grid, J -> MWh. Independent: numpy's
    # trapezoid rule over a 30 s grid of the same case (error ~ (30 s)^2/12 |P''|, below 1e-6 here).
    stop = 10 * SECONDS_PER_DAY
    series = seasonal_hydrograph(stop, Hydrograph(seed=3))
    spec = SweepSpec(EX + "DamLevelControlIO", stop, 600.0, ({},), ("dam.h",), RTOL,
                     InflowSpec("Q_in", series=series), Indicators(below=(5.6,)))
    [row] = run_sweep(spec, fmu_dir=fmu_dir)
    assert row.ok, row.error
    fine_spec = SweepSpec(spec.model, stop, 30.0, ({},), ("dam.h",), RTOL, spec.inflow, Indicators(below=(5.6,)))
    fine = factory_for(fine_spec, fmu_dir=fmu_dir).create(tmp_path).run({})
    energy = np.trapezoid(fine.values["turbine.P_shaft"], fine.time) / 3.6e9
    assert row.results["energy_MWh"] == pytest.approx(energy, rel=1e-5)
    # Hours below 5.6 m, counting whole 30 s steps of the fine run (error <= one step per crossing).
    level = fine.values["dam.h"]
    below = np.sum(np.diff(fine.time)[level[:-1] < 5.6]) / 3600.0
    assert row.results["hours_below_5.6m"] == pytest.approx(below, abs=0.1)
    assert 1 < below < stop / 3600.0 - 1  # the scenario crosses the level

    # Cross-check of the input path with fmpy's own loop, the series sampled every 60 s. fmpy holds
    # an ME input between its communication points (and resets it in the event search), which
    # moves the energy by a few 1e-5 here: hence the looser bound.
    grid = np.arange(0.0, stop + 1.0, 60.0)
    signal = np.zeros(len(grid), dtype=[("time", np.float64), ("Q_in", np.float64)])
    signal["time"], signal["Q_in"] = grid, series.at(grid)
    ref = simulate_fmu(str(fmu_dir / "DamLevelControlIO.fmu"), stop_time=stop, output_interval=60.0, input=signal,
                       output=["turbine.P_shaft"], relative_tolerance=RTOL)
    assert row.results["energy_MWh"] == pytest.approx(np.trapezoid(ref["turbine.P_shaft"], ref["time"]) / 3.6e9,
                                                      rel=1e-4)


def test_seeded_hydrograph_cases_from_a_spec_file_and_their_csv(fmu_dir, tmp_path):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({"model": "DamLevelControlIO", "stop_time": 5 * SECONDS_PER_DAY,
                                "output_interval": 3600, "outputs": ["dam.h"], "grid": {"inflow.seed": [1, 2, 1]},
                                "inflow": {"seasonal": {"sigma": 0.3}}, "indicators": {"below": [5.5]}}))
    spec = load_spec(path)
    rows = run_sweep(spec, fmu_dir=fmu_dir)
    assert all(r.ok for r in rows), [r.error for r in rows]
    assert rows[0].results == rows[2].results != rows[1].results  # the seed decides the scenario
    out = write_csv(rows, spec.parameter_names, spec.outputs, tmp_path / "rows.csv", spec.indicator_columns)
    lines = read_csv(out)
    assert list(lines[0])[-2:] == ["energy_MWh", "hours_below_5.5m"]
    assert [float(line["inflow.seed"]) for line in lines] == [1.0, 2.0, 1.0]


def test_a_csv_series_is_read_scaled_per_case_and_must_cover_the_run(fmu_dir, tmp_path):
    stop = 2 * SECONDS_PER_DAY
    csv_path = write_inflow_csv(InflowSeries(np.array([0.0, stop / 2, stop]), np.array([100.0, 150.0, 120.0])),
                                tmp_path / "inflow.csv")
    spec = SweepSpec(EX + "DamLevelControlIO", stop, 3600.0, ({}, {"inflow.scale": 0.0}, {"inflow.scale": 2.0}),
                     ("dam.h", "source.Q"), None, InflowSpec("Q_in", series=read_inflow_csv(csv_path)))
    rows = run_sweep(spec, fmu_dir=fmu_dir)
    assert rows[0].ok and rows[0].results["source.Q:max"] == pytest.approx(150.0, rel=1e-12)
    assert rows[2].ok and rows[2].results["source.Q:final"] == pytest.approx(240.0, rel=1e-12)
    # No inflow: the reservoir drains; the Dam's assert names the reason.
    assert not rows[1].ok and "run dry" in rows[1].error
    short = SweepSpec(EX + "DamLevelControlIO", 2 * stop, 3600.0, ({},), ("dam.h",), None, spec.inflow)
    [row] = run_sweep(short, fmu_dir=fmu_dir)
    assert not row.ok and "covers [0, 172800] s" in row.error


def test_an_inflow_into_a_model_without_that_input_is_a_setup_error(fmu_dir):
    spec = SweepSpec(EX + "DamLevelControl", 1000.0, 100.0, ({},), ("dam.h",), None, _constant(100.0, 1000.0))
    with pytest.raises(SweepSetupError, match="'Q_in'"):
        run_sweep(spec, fmu_dir=fmu_dir)


def test_hydrograph_is_reproducible_positive_and_seasonal():
    year = 365 * SECONDS_PER_DAY
    h = Hydrograph(mean=100.0, amplitude=0.4, peak_day=100.0, sigma=0.2, seed=5)
    a, b = seasonal_hydrograph(year, h), seasonal_hydrograph(year, h)
    assert np.array_equal(a.Q, b.Q) and len(a.time) == 366 and a.time[-1] == year
    assert not np.array_equal(a.Q, seasonal_hydrograph(year, Hydrograph(mean=100.0, seed=6)).Q)
    assert a.Q.min() >= h.floor * h.mean
    # Without noise the curve is the cosine: maximum mean (1 + amplitude) on day 100.
    smooth = seasonal_hydrograph(year, Hydrograph(mean=100.0, amplitude=0.4, peak_day=100.0, sigma=0.0))
    assert int(np.argmax(smooth.Q)) == 100 and smooth.Q.max() == pytest.approx(140.0, rel=1e-12)
    # The log-normal factor has mean 1: over 200 years of daily values the mean is that of the curve.
    many = seasonal_hydrograph(200 * year, Hydrograph(mean=100.0, amplitude=0.0, sigma=0.2, floor=0.0, seed=1))
    assert np.mean(many.Q) == pytest.approx(100.0, rel=0.01)


def test_time_below_a_level_of_piecewise_linear_samples():
    # y falls linearly from 2 to 0 over [0, 2] and rises back over [2, 4]: below 1 on (1, 3), 2 s.
    t = np.array([0.0, 2.0, 4.0])
    assert time_below(np.array([2.0, 0.0, 2.0]), t, 1.0) == pytest.approx(2.0, rel=1e-15)
    assert time_below(np.array([2.0, 3.0, 2.0]), t, 1.0) == 0.0
    assert time_below(np.array([0.0, 0.5, 0.0]), t, 1.0) == 4.0


@pytest.mark.parametrize("text, reason", [
    ("time,Q\n0,1\n1,2\n", "needs the columns 'time' and 'Q_in'"),
    ("time,Q_in\n0,1\n1,x\n", "line 3: not a number"),
    ("time,Q_in\n0,1\n0,2\n", "time must increase strictly"),
    ("time,Q_in\n0,1\n1,-2\n", "Q_in = -2 m3/s at t = 1 s must not be negative"),
])
def test_a_bad_inflow_csv_is_refused_naming_the_file_and_the_reason(tmp_path, text, reason):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match=f"bad.csv.*{reason}"):
        read_inflow_csv(path)


def test_bad_hydrograph_arguments_are_refused():
    with pytest.raises(ValueError, match="amplitude = 1.5"):
        Hydrograph(amplitude=1.5)
    with pytest.raises(ValueError, match="mean = -1"):
        Hydrograph(mean=-1.0)
    assert math.isclose(Hydrograph().mean, 110.665683)


def test_inflow_study_script_writes_rows_figures_and_a_report_of_them(fmu_dir, tmp_path):
    out = tmp_path / "study"
    done = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "inflow_study.py"), "--scenarios", "3",
                           "--days", "20", "--workers", "1", "--fmu-dir", str(fmu_dir), "--quiet", "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = read_csv(out / "inflow_scenarios.csv")
    assert [float(line["inflow.seed"]) for line in lines] == [0.0, 1.0, 2.0]
    assert all(line["status"] == "ok" for line in lines)
    for name in ("inflow_energy_histogram.png", "inflow_lowest_level_histogram.png"):
        assert (out / name).stat().st_size > 1000
    report = (out / "inflow_study.md").read_text(encoding="utf-8")
    # The report's medians are those of the CSV's columns.
    energy = np.median([float(line["energy_MWh"]) for line in lines])
    lowest = np.median([float(line["dam.h:min"]) for line in lines])
    assert f"| {energy:.6g} |" in report and f"| {lowest:.6g} |" in report
    assert "3 runs succeeded, 0 failed" in report


def test_cli_inflow_csv_option_feeds_the_series_and_adds_the_energy(fmu_dir, tmp_path):
    stop = SECONDS_PER_DAY
    series = write_inflow_csv(InflowSeries(np.array([0.0, stop]), np.array([120.0, 120.0])), tmp_path / "q.csv")
    out = tmp_path / "sweep.csv"
    done = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "sweep.py"), "--model", "DamLevelControlIO",
                           "--stop-time", str(stop), "--interval", "3600", "--grid", "pi.K=36.9,10",
                           "--output", "source.Q", "--inflow-csv", str(series), "--fmu-dir", str(fmu_dir),
                           "--workers", "1", "--quiet", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = read_csv(out)
    assert [float(line["source.Q:min"]) for line in lines] == [120.0, 120.0]
    assert all(float(line["energy_MWh"]) > 0 for line in lines)


def test_spilled_volume_is_the_integral_of_the_named_spill_flow(fmu_dir):
    # The library's plants have no spillway; any flow variable can stand in for the column's
    # arithmetic: the source's flow under a constant 120 m3/s series moves 120 * 86400 m3 a day.
    stop = SECONDS_PER_DAY
    spec = SweepSpec(EX + "DamLevelControlIO", stop, 3600.0, ({},), ("dam.h",), None, _constant(120.0, stop),
                     Indicators(spill="source.Q"))
    assert spec.indicator_columns == ["energy_MWh", "spilled_m3"]
    [row] = run_sweep(spec, fmu_dir=fmu_dir)
    assert row.results["spilled_m3"] == pytest.approx(120.0 * stop, rel=1e-12)


def test_an_interrupted_inflow_study_resumed_gives_the_table_of_an_uninterrupted_one(fmu_dir, tmp_path):
    """The reference is a separate uninterrupted run of the same study; the resumed table must equal its bytes."""
    import threading

    from kaplantools.sweep.inflow_study import StudySetup, run_study

    setup = StudySetup(scenarios=10, days=20.0)
    full = run_study(setup, tmp_path / "full" / "rows.csv", fmu_dir, workers=2)
    assert full.complete and full.failed == 0
    out = tmp_path / "stopped" / "rows.csv"
    stop = threading.Event()
    first = run_study(setup, out, fmu_dir, workers=2, progress=lambda *_counts: stop.set(), stop=stop, grace=60.0)
    assert not first.complete and 0 < first.rows < setup.scenarios, first
    assert full.path.read_bytes().startswith(out.with_name("rows.csv.partial").read_bytes())
    with pytest.raises(ValueError, match="--resume"):
        run_study(setup, out, fmu_dir, workers=1)  # a fresh run would overwrite the kept rows: refused
    resumed = run_study(setup, out, fmu_dir, workers=2, resume=True)
    assert resumed.complete and resumed.resumed == first.rows
    assert out.read_bytes() == full.path.read_bytes()


def test_scenario_options_are_the_hydrographs_fields_and_bad_values_are_refused_with_their_name(capsys):
    """One helper declares the studies' options; its defaults are the given hydrograph's, bad values name the option."""
    import argparse

    from kaplantools.sweep.inflow import add_scenario_options, hydrograph_from_options

    base = Hydrograph(mean=300.0, peak_day=100.0)
    parser = argparse.ArgumentParser()
    add_scenario_options(parser, base, workers=3)
    args = parser.parse_args([])
    assert (args.scenarios, args.days, args.workers) == (1000, 365.0, 3)
    assert hydrograph_from_options(args, base) == base
    args = parser.parse_args(["--mean", "120", "--sigma", "0.1"])
    assert hydrograph_from_options(args, base) == Hydrograph(mean=120.0, peak_day=100.0, sigma=0.1)
    with pytest.raises(ValueError, match="amplitude = 1.5 must lie in"):
        hydrograph_from_options(parser.parse_args(["--amplitude", "1.5"]), base)
    with pytest.raises(SystemExit):
        parser.parse_args(["--workers", "0"])
    assert "--workers: must be at least 1, got 0" in capsys.readouterr().err
