"""The FCR prequalification on the test-bench FMUs: runner evaluation, cases, the script.

Expected values: synthetic records built in closed form for the run evaluation (steps, ramp); on the FMU,
the steady state of the power-feedback droop, dP = capacity * P_r at full activation (the governor's
integrator at rest forces P = P_ref - dw/Rp with Rp = (df_full/f_n)/capacity, and the deviation saturates
at df_full; Control.Governors.FCRSettings), and the sine fit of the same bench at two amplitudes.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from fmu_support import built_fmus
from kaplantools.fcr.errors import FcrInputError
from kaplantools.fcr.prequalification import Condition, FcrTestPlan, product_cases
from kaplantools.fcr.runner import PERIODS_KEY, STOP_KEY, FcrRunnerFactory, evaluate_run, sine_stop_time
from kaplantools.sweep.engine import run_cases

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "fcr_prequalification.py"


@pytest.fixture(scope="module")
def fcr_fmu_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder of the session's example FMUs (tests/fmu_support.py builds them once), the benches among them."""
    fmus = built_fmus(tmp_path_factory)
    for model in ("FCRNTest", "FCRDTest"):
        fmus.path(f"KaplanHydro.Examples.FCR.{model}")  # fails with the build's error if the bench did not build
    return fmus.directory


def test_step_sequence_evaluation_of_a_synthetic_record() -> None:
    # Levels held 100 s from t = 10 s; the power settles to 2, 0, 4, -4, 0 MW above 20 MW within each hold.
    t = np.arange(0, 510.0001, 0.1)
    levels = [2.0, 0.0, 4.0, -4.0, 0.0]
    # A chain of first-order moves (time constant 5 s) from the previous level (closed form per hold).
    p = np.full_like(t, 20.0)
    prev = 0.0
    for k, lv in enumerate(levels):
        m = (t >= 10 + 100 * k)
        p[m] = 20.0 + lv + (prev - lv) * np.exp(-(t[m] - 10 - 100 * k) / 5.0)
        prev = lv
    out = evaluate_run({"signal.shape": 2, "signal.T_hold": 100.0}, t, np.full_like(t, 50.0), p)
    for k, lv in enumerate(levels):
        # Averaged over the last 10 s of each hold, where the move's remainder is below 8 MW * e^-18.
        assert out[f"step{k + 1}_dP"] == pytest.approx(lv, abs=8 * math.exp(-90 / 5))


def test_ramp_evaluation_of_a_synthetic_record() -> None:
    # Frequency 49.9 -> 49.0 Hz at 0.24 Hz/s from t = 10 s, back to 50 Hz from 70 s; power: an instantaneous
    # droop 10 MW per 0.4 Hz beyond 49.9 Hz, saturating at 10 MW (49.5 Hz): P(7.5 s) = 10 MW, E = 10*(7.5 - 5/6) MWs.
    t = np.arange(0, 150.0001, 1 / 600)
    f = 49.9 - 0.24 * np.clip(t - 10, 0, 0.9 / 0.24) + 1.0 * np.clip((t - 70) / (1.0 / 0.24), 0, 1)
    a = 10 * np.clip((49.9 - f) / 0.4, 0, 1)
    out = evaluate_run({"signal.shape": 3}, t, f, 20.0 + a)
    assert out["t0"] == pytest.approx(10.0, abs=1e-9)
    assert out["dP_ss"] == pytest.approx(10.0)
    assert out["power_7p5"] == pytest.approx(10.0)
    assert out["energy_7p5"] == pytest.approx(10 * (7.5 - 0.5 * (0.4 / 0.24)), rel=1e-6)
    # Back through 49.9 Hz at t1 = 70 + 0.9/0.24 s; 7.5 s later the droop has deactivated fully.
    assert out["t1"] == pytest.approx(70 + 0.9 / 0.24, abs=1e-6)
    assert out["remaining_7p5"] == pytest.approx(0.0, abs=1e-9)


def test_cases_and_bad_input() -> None:
    cases = product_cases("FCR-N", Condition("c", 0.6), FcrTestPlan())
    sines = [c for c in cases if c["signal.shape"] == 1]
    assert sorted(c["signal.T_period"] for c in sines) == [10, 15, 25, 40, 50, 60, 70, 90, 150, 300]
    c300 = [c for c in sines if c["signal.T_period"] == 300][0]
    assert c300[PERIODS_KEY] == 2 and c300[STOP_KEY] == sine_stop_time(300, 2, 600) == 1200
    with pytest.raises(FcrInputError, match=r"y_op = 1.2"):
        Condition("bad", 1.2)
    with pytest.raises(FcrInputError, match=r"sine amplitude = -0.1"):
        FcrTestPlan(amplitude=-0.1)
    with pytest.raises(FcrInputError, match=r"sine test period = 0"):
        FcrTestPlan(fcrn_periods={0: 5})
    with pytest.raises(FcrInputError, match=r"product = 'FCR-X'"):
        product_cases("FCR-X", Condition("c", 0.6), FcrTestPlan())


def test_fcrn_step_activation_on_the_fmu_equals_the_droop_capacity(fcr_fmu_dir: Path) -> None:
    # Holds of 1000 s: about 10 of the loop's slowest time constants (about 100 s with the FCRN settings).
    case = {"signal.shape": 2, "signal.T_hold": 1000.0, STOP_KEY: 10.0 + 5 * 1000.0}
    t0 = time.perf_counter()
    rows = run_cases(FcrRunnerFactory(fcr_fmu_dir / "FCRNTest.fmu", output_interval=0.5), [case], (), 0.0)
    assert time.perf_counter() - t0 < 120
    assert rows[0].ok, rows[0].error
    r = rows[0].results
    capacity = 0.05 * 30.0  # FCRN: capacity 0.05 pu of 30 MW at 0.1 Hz
    assert r["step1_dP"] == pytest.approx(0.5 * capacity, rel=2e-3)   # 49.95 Hz
    assert r["step2_dP"] == pytest.approx(0.0, abs=2e-3 * capacity)  # back to 50 Hz
    assert r["step3_dP"] == pytest.approx(capacity, rel=2e-3)        # 49.9 Hz: full activation
    assert r["step4_dP"] == pytest.approx(-capacity, rel=2e-3)       # 50.1 Hz


def test_sine_gain_at_small_and_prescribed_amplitude_on_the_fmu(fcr_fmu_dir: Path) -> None:
    # Without deadband and backlash the bench is linear in the small: the fit at 10 mHz and at 100 mHz must agree
    # (the saturation at 0.1 Hz is just reached at the sine's peaks, the rate limits are far).
    cases = [{"signal.shape": 1, "signal.T_period": 40.0, "signal.A": a, STOP_KEY: sine_stop_time(40, 3, 600),
              PERIODS_KEY: 3.0} for a in (0.01, 0.1)]
    rows = run_cases(FcrRunnerFactory(fcr_fmu_dir / "FCRNTest.fmu", output_interval=0.1), cases, (), 0.0, workers=2)
    assert all(r.ok for r in rows), [r.error for r in rows]
    z = [complex(r.results["ratio_re"], r.results["ratio_im"]) for r in rows]
    assert all(r.results["settled"] for r in rows)
    assert abs(z[1] / z[0] - 1) < 0.01


def test_script_refuses_bad_amplitude(tmp_path: Path) -> None:
    proc = subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path), "--amplitude", "0"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "sine amplitude = 0" in proc.stderr


#: The operating point of the linearised-against-simulated comparisons: gate 0.65 at the head 18 m, with the gains
#: of rule inputs Tw = 1.5 s, Tm = 20 s (10/3 of the reference gains).
OFF_NODE_POINT = {"H_op": 18.0, "y_op": 0.65, "fcr.Tw": 1.5, "fcr.Tm": 20.0}
#: Each table input of the runner and the cam, and the bench parameters that hold its table's nodes.
TABLE_INPUTS = {"turbine.n11": ("chart.n11",), "turbine.b_in": ("chart.b",), "turbine.y_in": ("chart.y", "cam.gate"),
                "turbine.H_net": ("cam.head",)}


@pytest.fixture(scope="module")
def off_node_sines(fcr_fmu_dir: Path) -> list:
    """The FCR-N sine tests at +-10 mHz (the issue's amplitude) at every prescribed period, at OFF_NODE_POINT, with
    the range of every table input (TABLE_INPUTS) over each run; shared by the comparisons below.

    Why this point: it must not lie within the sine's excursion of a node of the hill chart's or the cam's tables,
    where a table's slope changes and a linearisation is not defined (PartialFCRBench, "Operating head and the
    chart's nodes"). At the rated head n11 = 143.3116 is 8.1e-5 above the kT node 143.3, and with these gains the
    head swings enough at the short periods for n11 to cross it at +-10 mHz (the margins then differed by 1.5 %, the
    gain at T = 10 s by 1.15 %). At 18 m n11 = 151.1, but at gate 0.7 the blades sit 9e-5 above the chart's node
    b = 0.625 (measured: the gain 4-7 % off the linearisation). At gate 0.65 and 18 m every input is inside a cell:
    n11 151.1, blade 0.571, gate 0.65, head 18 m (the cam's nodes 16 and 20 m)."""
    from kaplantools.fcr.prequalification import FCRN_PERIODS

    cases = [{**OFF_NODE_POINT, "signal.shape": 1, "signal.T_period": float(T), "signal.A": 0.01,
              STOP_KEY: sine_stop_time(T, n, 600), PERIODS_KEY: float(n)} for T, n in sorted(FCRN_PERIODS.items())]
    rows = run_cases(FcrRunnerFactory(fcr_fmu_dir / "FCRNTest.fmu", output_interval=0.1, ranges=tuple(TABLE_INPUTS)),
                     cases, (), 0.0, workers=2)
    assert all(r.ok for r in rows), [r.error for r in rows]
    assert all(r.results["settled"] for r in rows)
    return rows


def _table_nodes(fmu: Path, axis: str) -> list[float]:
    """The nodes of a table axis of the bench (``chart.n11``, ``cam.head``, ...), as the FMU holds them."""
    from fmpy import read_model_description

    found = {v.name: float(v.start) for v in read_model_description(str(fmu)).modelVariables
             if v.name.startswith(f"{axis}[") and v.start is not None}
    return [found[k] for k in sorted(found, key=lambda k: int(k[len(axis) + 1:-1]))]


def _omega() -> np.ndarray:
    from kaplantools.fcr.prequalification import FCRN_PERIODS

    return np.array([2 * math.pi / T for T in sorted(FCRN_PERIODS)])


def test_no_node_of_a_table_lies_inside_the_sines_excursion(fcr_fmu_dir: Path, off_node_sines: list) -> None:
    """The premise of the comparisons below, from every run's recorded table inputs (over the whole run, start
    included): no node of the chart's or the cam's axes lies inside the range an input swept."""
    n11_op = 3000 / 22 * 4.7 / math.sqrt(OFF_NODE_POINT["H_op"])  # n_r D / sqrt(H_op), Data.ReferenceKaplanUnit
    at_rest = {"turbine.n11": n11_op, "turbine.y_in": OFF_NODE_POINT["y_op"], "turbine.H_net": OFF_NODE_POINT["H_op"]}
    for name, axes in TABLE_INPUTS.items():
        lo = min(r.results[f"{name}.min"] for r in off_node_sines)
        hi = max(r.results[f"{name}.max"] for r in off_node_sines)
        assert lo < hi and (name not in at_rest or lo < at_rest[name] < hi), (name, lo, hi)  # measured, not empty
        for axis in axes:
            nodes = _table_nodes(fcr_fmu_dir / "FCRNTest.fmu", axis)
            assert len(nodes) >= 5 and not [n for n in nodes if lo <= n <= hi], (name, lo, hi, axis, nodes)


def test_stability_margin_of_the_linearised_unit_matches_the_simulated_sine_tests(fcr_fmu_dir: Path,
                                                                                  off_node_sines: list) -> None:
    """Independent routes to the same number: the FMU's state equations linearised at rest (python-control) and
    the sine tests simulated on the nonlinear FMU at +-10 mHz, both normalised with the theoretical activation
    1.5 MW (0.05 pu of 30 MW at 0.1 Hz), give the FCR-N stability margin within 1 % of the margin."""
    from kaplantools.fcr.criteria import stability_margin
    from kaplantools.fcr.grid import grid_model
    from kaplantools.fcr.linear import frequency_ratio, linearise_bench
    from kaplantools.fcr.normalise import normalised_response

    fmu = fcr_fmu_dir / "FCRNTest.fmu"
    omega = _omega()
    sim = np.array([normalised_response(complex(r.results["ratio_re"], r.results["ratio_im"]), 0.1, 1.5)
                    for r in off_node_sines])
    lin = np.array([normalised_response(z, 0.1, 1.5)
                    for z in frequency_ratio(linearise_bench(fmu, OFF_NODE_POINT), omega)])
    grid = grid_model("FCR-N", "stability")
    m_sim = stability_margin(omega, sim, grid).margin
    m_lin = stability_margin(omega, lin, grid).margin
    assert abs(m_lin - m_sim) < 0.01 * m_sim, (m_lin, m_sim)


def test_tuning_on_the_linearised_unit_is_confirmed_on_the_fmu(fcr_fmu_dir: Path, off_node_sines: list) -> None:
    """The reference gains (rule inputs Tw = 1.5 s, Tm = 6 s) fail the FCR-N performance requirement, as the
    nonlinear prequalification finds too; a 10/3 times larger Tm (both gains) passes on the linearised unit, and the
    sine tests simulated on the FMU at +-10 mHz with that setting confirm it, margin and performance within 1 % of
    the linear prediction. At the off-node operating point of ``off_node_sines`` (gate 0.65, head 18 m)."""
    from kaplantools.fcr.criteria import fcrn_performance, stability_margin
    from kaplantools.fcr.grid import grid_model
    from kaplantools.fcr.normalise import normalised_response
    from kaplantools.fcr.linear import frequency_ratio, linearise_bench
    from kaplantools.fcr.tuning import rule_gains, tune_fcrn

    fmu = fcr_fmu_dir / "FCRNTest.fmu"
    res = tune_fcrn(fmu, 0.65, capacities=(0.05,), tws=(1.5,), tms=(6.0, 20.0), extra={"H_op": 18.0})
    reference, faster = res["candidates"]
    assert (reference.Kp, reference.Ki) == pytest.approx(rule_gains(1.5, 6.0))
    assert rule_gains(1.5, 6.0) == pytest.approx((1 / 0.55625, 1 / (0.55625 * 7.125)))  # Kundur's rule by hand
    assert reference.worst_ratio > 1 and not reference.admissible
    assert res["best"] == faster and faster.admissible
    assert {**faster.settings(), "y_op": 0.65, "H_op": 18.0} == {**OFF_NODE_POINT, "fcr.capacity": 0.05}
    omega = _omega()
    # Normalised as the tuning does, with the linearised unit's steady activation for 0.1 Hz.
    dp = abs(frequency_ratio(linearise_bench(fmu, OFF_NODE_POINT), [1e-7])[0]) * 0.1
    F = np.array([normalised_response(complex(r.results["ratio_re"], r.results["ratio_im"]), 0.1, dp)
                  for r in off_node_sines])
    margin = stability_margin(omega, F, grid_model("FCR-N", "stability")).margin
    worst = fcrn_performance(omega, F, grid_model("FCR-N", "performance")).worst_ratio
    # Confirmed on the nonlinear FMU: the requirements hold there too.
    assert margin > 0.43 and worst < 1
    assert margin == pytest.approx(faster.margin, rel=0.01)
    assert worst == pytest.approx(faster.worst_ratio, rel=0.01)


def _ramp_case(settings: dict[str, float], hold: float = 40.0) -> dict[str, float]:
    t_return = 10.0 + 0.9 / 0.24 + hold
    return {**settings, "y_op": 0.7, "signal.shape": 3, "signal.rate": 0.24, "signal.t_ramp": 10.0,
            "signal.t_return": t_return, STOP_KEY: t_return + 1.0 / 0.24 + 60.0}


def test_fcrd_activation_is_limited_by_the_pi_gains_not_by_the_servo_rates(fcr_fmu_dir: Path) -> None:
    """The cause of the FCR-D activation shortfall: with the gains of the FCR-N tuning (rule inputs Tw = 1 s,
    Tm = 8.81 s) the ramp's activation at 7.5 s is the same with the gate and blade servos ten times faster (so
    their rate limits do not bind), and far below the document's 0.86 dP_ss; with nine times the gains (Tm = 80 s,
    the reset time unchanged) both criteria of the document (0.86 dP_ss, 3.2 s dP_ss) hold at the same servo
    rates."""
    slow = {"fcr.Tw": 1.0, "fcr.Tm": 8.81}
    fast_servos = {**slow, "governor.rate_open": 1.0, "governor.rate_close": 1.0, "bladeServo.rate_open": 10 / 30,
                   "bladeServo.rate_close": 10 / 30}
    strong = {"fcr.Tw": 1.0, "fcr.Tm": 80.0}
    rows = run_cases(FcrRunnerFactory(fcr_fmu_dir / "FCRDTest.fmu", output_interval=0.1),
                     [_ramp_case(s) for s in (slow, fast_servos, strong)], (), 0.0, workers=2)
    assert all(r.ok for r in rows), [r.error for r in rows]
    a = [r.results for r in rows]
    capacity = 0.2 * 30.0  # FCRD: 0.2 pu of 30 MW at full activation (49.5 Hz and below)
    assert a[1]["power_7p5"] == pytest.approx(a[0]["power_7p5"], rel=1e-3)
    assert a[0]["power_7p5"] < 0.5 * 0.86 * capacity
    # With the strong gains the droop's steady state is reached within the 40 s hold (integrator at rest).
    assert a[2]["dP_ss"] == pytest.approx(capacity, rel=2e-3)
    assert a[2]["power_7p5"] >= 0.86 * capacity and a[2]["energy_7p5"] >= 3.2 * capacity


def test_fcrd_linearity_steps_on_the_fmu_follow_the_droop_beyond_its_deadband(fcr_fmu_dir: Path) -> None:
    """The FCR-D linearity step sequence of both directions (kaplantools.fcr.prequalification: a quarter, half, three
    quarters and all of the range beyond the 0.1 Hz deadband, then back to 50 Hz) with the gains of the FCR-D tuning
    (rule inputs Tw = 1 s, Tm = 80 s). Expected from the settings record in closed form: with the integrator at rest
    the power-feedback droop holds dP = C clip((|df| - 0.1 Hz)/0.4 Hz, 0, 1), C = 0.2 pu of 30 MW = 6 MW, so
    1.5, 3, 4.5, 6 and 0 MW (negative downwards); the linearity requirement holds with that margin."""
    from kaplantools.fcr.prequalification import fcrd_linearity

    strong = {"fcr.Tw": 1.0, "fcr.Tm": 80.0}
    plan = FcrTestPlan(t_hold=100.0)
    cases = [c for product in ("FCR-D", "FCR-D down")
             for c in product_cases(product, Condition("high load", 0.7), plan, strong) if c["signal.shape"] == 2]
    assert [c["signal.f_levels[1]"] for c in cases] == [49.8, 50.2]
    rows = run_cases(FcrRunnerFactory(fcr_fmu_dir / "FCRDTest.fmu", output_interval=0.5), cases, (), 0.0, workers=2)
    assert all(r.ok for r in rows), [r.error for r in rows]
    capacity = 0.2 * 30.0
    for sign, product, row in ((1, "FCR-D", rows[0]), (-1, "FCR-D down", rows[1])):
        for k, share in enumerate((0.25, 0.5, 0.75, 1.0)):
            assert row.results[f"step{k + 1}_dP"] == pytest.approx(sign * share * capacity, rel=2e-3), (product, k)
        assert row.results["step5_dP"] == pytest.approx(0.0, abs=2e-3 * capacity)
        lin = fcrd_linearity(product, row.results, capacity)
        assert lin["passed"] and lin["worst"] < 2e-3
