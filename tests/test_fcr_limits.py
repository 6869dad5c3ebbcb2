"""FCR-D capacity where the activation falls short, the linearity requirement and the per-entity limits.

Expected values: the closed form of a first-order unit's response to the FCR-D ramp with a saturating droop
(the same derivation as tests/test_fcr_analysis.py), synthetic stationary activations built a small margin
inside and outside the linearity tolerance, capacities a small margin inside and outside the per-entity limits
(70 MW per product, 100 MW combined, docs/fcr.md section 6), and a synthetic set of sweep rows whose FCR-D
capacity follows by hand from min(dP_ss, a/0.86, E/3.2 s).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from kaplantools.fcr.activation import fcrd_activation, fcrd_capacity
from kaplantools.fcr.errors import FcrInputError
from kaplantools.fcr.limits import entity_limits, linear_activation, linearity_check
from kaplantools.fcr.prequalification import Condition, FcrTestPlan, evaluate_product, product_cases
from kaplantools.sweep.engine import CaseRow


def _first_order_ramp(C: float, tau: float, rate: float = 0.24) -> tuple[np.ndarray, np.ndarray, float, float]:
    """A first-order unit (time constant tau) behind a droop saturating 0.4 Hz beyond 49.9 Hz, on the ramp from
    49.9 Hz at ``rate``: samples of t and P, and the closed forms of P(7.5 s) and of its integral."""
    ts = 0.4 / rate
    dt = 1 / 600
    t = np.arange(-3000, 7800 + 1) * dt
    f = np.where(t < 0, 49.9, np.maximum(49.9 - rate * t, 49.0))
    _, P, _ = signal.lsim(([1.0], [tau, 1.0]), C * np.clip((49.9 - f) / 0.4, 0, 1), t - t[0])
    p_ts = C / ts * (ts - tau * (1 - math.exp(-ts / tau)))
    power = C + (p_ts - C) * math.exp(-(7.5 - ts) / tau)
    energy = (C / ts * (ts ** 2 / 2 - tau * ts + tau ** 2 * (1 - math.exp(-ts / tau)))
              + C * (7.5 - ts) + (p_ts - C) * tau * (1 - math.exp(-(7.5 - ts) / tau)))
    return t, P, power, energy


@pytest.mark.parametrize("tau", [1.0, 4.0, 20.0])
def test_fcrd_capacity_of_a_slow_unit_matches_closed_form(tau: float) -> None:
    # tau = 1 s passes in full (capacity = dP_ss); 4 s is limited by the power at 7.5 s, 20 s by the energy
    # (for a first-order unit the energy limits from tau of about 11 s on).
    C = 10.0
    t, P, power, energy = _first_order_ramp(C, tau)
    act = fcrd_activation(t, 100.0 + P, 100.0, 0.0, C)
    expected = min(C, power / 0.86, energy / 3.2)
    cap = fcrd_capacity(C, act.power, act.energy)
    assert cap == pytest.approx(expected, rel=1e-6)
    # At the reduced capacity both criteria hold; 0.1 % above it one of them fails.
    assert fcrd_activation(t, 100.0 + P, 100.0, 0.0, cap * (1 - 1e-9)).passed
    assert (cap == C) or not fcrd_activation(t, 100.0 + P, 100.0, 0.0, cap * 1.001).passed
    assert {1.0: C, 4.0: power / 0.86, 20.0: energy / 3.2}[tau] == pytest.approx(expected, rel=1e-12)


def test_fcrd_capacity_bad_input_and_no_activation() -> None:
    with pytest.raises(FcrInputError, match=r"dp_ss .* = 0"):
        fcrd_capacity(0.0, 1.0, 1.0)
    assert fcrd_capacity(5.0, -1.0, 3.0) == 0.0  # power against the required direction


def _rows(product: str, power_share: float, energy_s: float, step_offset: float = 0.0) -> tuple[Condition, list[CaseRow]]:
    """Sweep rows of an FCR-D product: sines of a first-order response (T = 2 s, F(0) = 1), the linearity steps on
    the droop's line (closed form, linear_activation) with the third level off by step_offset of the capacity, and
    a ramp with the given activation a = power_share dP_ss, E = energy_s dP_ss at 7.5 s."""
    cond = Condition("c", 0.7)
    plan = FcrTestPlan(fcrd_periods={10: 5, 40: 5, 70: 5})
    cases = product_cases(product, cond, plan)
    dp = 6.0 if product == "FCR-D" else -6.0
    rows = []
    for i, c in enumerate(cases):
        if c["signal.shape"] == 1:
            w = 2 * math.pi / c["signal.T_period"]
            z = -(abs(dp) / 0.4) / (1 + 2j * w)
            res = {"ratio_re": z.real, "ratio_im": z.imag, "settled": 1.0, "gain_spread": 0.0}
        elif c["signal.shape"] == 2:
            res = {"p0": 20.0, **{f"step{k}_dP": linear_activation(c[f"signal.f_levels[{k}]"] - 50.0, 6.0, 0.4, 0.1)
                                  + (step_offset * dp if k == 3 else 0.0) for k in range(1, 6)}}
        else:
            res = {"p0": 20.0, "dP_ss": dp, "power_7p5": power_share * abs(dp), "energy_7p5": energy_s * abs(dp),
                   "remaining_7p5": 0.0}
        rows.append(CaseRow(i, c, "ok", "", res))
    return cond, rows


@pytest.mark.parametrize("product", ["FCR-D", "FCR-D down"])
def test_evaluation_reduces_the_fcrd_capacity_to_what_the_ramp_qualifies_for(product: str) -> None:
    cond, rows = _rows(product, 0.5, 2.0)
    out = evaluate_product(product, cond, rows)
    # By hand: min(6, 0.5*6/0.86, 2*6/3.2) = min(6, 3.4884, 3.75) MW.
    assert out["activation"]["capacity_MW"] == pytest.approx(3.0 / 0.86, rel=1e-12)
    assert out["prequalified_capacity_MW"] == pytest.approx(3.0 / 0.86, rel=1e-12)
    assert not out["passed"] and out["checks"]["stability"]
    cond, rows = _rows(product, 0.9, 3.3)
    out = evaluate_product(product, cond, rows)
    assert out["passed"] and out["prequalified_capacity_MW"] == pytest.approx(6.0, rel=1e-12)


@pytest.mark.parametrize("product", ["FCR-D", "FCR-D down"])
@pytest.mark.parametrize("offset, passes", [(0.099, True), (0.101, False)])
def test_evaluation_checks_the_fcrd_linearity_steps(product: str, offset: float, passes: bool) -> None:
    # The steps at a quarter, half, three quarters and all of the range beyond the 0.1 Hz deadband and back to 50 Hz,
    # on the droop's line but for the third, off by offset of the 6 MW capacity (tolerance 0.1): a capacity that
    # fails linearity is not prequalified, the activation passing in full.
    cond, rows = _rows(product, 0.9, 3.3, offset)
    out = evaluate_product(product, cond, rows)
    assert out["linearity"]["levels_Hz"] == ([49.8, 49.7, 49.6, 49.5, 50.0] if product == "FCR-D"
                                             else [50.2, 50.3, 50.4, 50.5, 50.0])
    assert out["linearity"]["worst"] == pytest.approx(offset, rel=1e-9)
    assert out["checks"]["linearity"] is passes and out["passed"] is passes
    assert out["prequalified_capacity_MW"] == (pytest.approx(6.0, rel=1e-12) if passes else 0.0)


def test_fcrd_downward_cases_ramp_up_and_centre_on_50_3_hz() -> None:
    cases = product_cases("FCR-D down", Condition("c", 0.7), FcrTestPlan())
    assert {c["signal.f_centre"] for c in cases if c["signal.shape"] == 1} == {50.3}
    ramp = [c for c in cases if c["signal.shape"] == 3][0]
    assert (ramp["signal.f_from"], ramp["signal.f_to"], ramp["signal.f_return"]) == (50.1, 51.0, 50.0)


# ---- linearity ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("offset, passes", [(0.099, True), (0.101, False)])
def test_linearity_small_margin(offset: float, passes: bool) -> None:
    # FCR-D upwards (deadband 0.1 Hz, full 0.4 Hz beyond it), capacity 6 MW: the linear activations at
    # -0.2, -0.3, -0.5 Hz are 1.5, 3 and 6 MW; one level is off by offset*C.
    levels = [-0.2, -0.3, -0.5]
    lin = [6.0 * 0.25, 6.0 * 0.5, 6.0]
    assert [linear_activation(df, 6.0, 0.4, 0.1) for df in levels] == pytest.approx(lin, rel=1e-12)
    meas = [lin[0], lin[1] - offset * 6.0, lin[2]]
    res = linearity_check(levels, meas, 6.0, 0.4, 0.1)
    assert res.worst == pytest.approx(offset, rel=1e-9)
    assert res.passed is passes
    # FCR-N (no deadband), downward side: -0.05 Hz deviation above nominal gives -C/2.
    res = linearity_check([0.05, 0.1], [-0.75 + offset * 1.5, -1.5], 1.5, 0.1)
    assert res.passed is passes


def test_linearity_bad_input() -> None:
    with pytest.raises(FcrInputError, match=r"deadband = -0.1"):
        linearity_check([0.1], [1.0], 1.0, 0.1, -0.1)
    with pytest.raises(FcrInputError, match=r"capacity = 0"):
        linearity_check([0.1], [1.0], 0.0, 0.1)
    with pytest.raises(FcrInputError, match=r"2 levels and 1 activations"):
        linearity_check([0.1, 0.2], [1.0], 1.0, 0.1)


# ---- per-entity limits -------------------------------------------------------------------------------------

@pytest.mark.parametrize("fcrn, up, down, products, combined", [
    (30.0, 69.9, 50.0, True, True),      # 99.9 MW upwards, every product below 70 MW
    (30.0, 70.1, 50.0, False, False),    # FCR-D up 0.1 MW above 70 MW (and 100.1 MW combined)
    (40.0, 60.1, 50.0, True, False),     # every product inside, 100.1 MW combined upwards
    (40.0, 50.0, 59.9, True, True),      # 99.9 MW downwards
    (40.0, 50.0, 60.1, True, False),     # 100.1 MW combined downwards
])
def test_entity_limits_small_margin(fcrn: float, up: float, down: float, products: bool, combined: bool) -> None:
    res = entity_limits(fcrn, up, down)
    assert (res.products_passed, res.combined_passed) == (products, combined)
    assert res.passed is (products and combined)
    assert res.upward_MW == pytest.approx(fcrn + up) and res.downward_MW == pytest.approx(fcrn + down)


def test_entity_limits_bad_input() -> None:
    with pytest.raises(FcrInputError, match=r"fcrd_up_MW = -1"):
        entity_limits(1.0, -1.0, 0.0)


@pytest.mark.parametrize("offset, passes", [(0.099, True), (0.101, False)])
def test_fcrn_evaluation_checks_linearity_on_the_step_holds(offset: float, passes: bool) -> None:
    # FCR-N at 0.05 pu of 30 MW: 1.5 MW at 49.9 Hz and 50.1 Hz on the line; the 49.95 Hz hold (0.75 MW on the
    # line) is offset*C below it, so the worst deviation is the offset and the check is decided by 0.1.
    cond = Condition("c", 0.7)
    cases = product_cases("FCR-N", cond, FcrTestPlan(fcrn_periods={10: 5, 60: 5, 300: 2}))
    rows = []
    for i, c in enumerate(cases):
        if c["signal.shape"] == 1:
            w = 2 * math.pi / c["signal.T_period"]
            z = -(1.5 / 0.1) / (1 + 2j * w)
            res = {"ratio_re": z.real, "ratio_im": z.imag, "settled": 1.0, "gain_spread": 0.0}
        else:
            res = {"p0": 20.0, "step1_dP": 0.75 - offset * 1.5, "step2_dP": 0.0, "step3_dP": 1.5, "step4_dP": -1.5,
                   "step5_dP": 0.0}
        rows.append(CaseRow(i, c, "ok", "", res))
    out = evaluate_product("FCR-N", cond, rows)
    assert out["linearity"]["worst"] == pytest.approx(offset, rel=1e-9)
    assert out["checks"]["linearity"] is passes


def test_entity_summary_of_three_products() -> None:
    from kaplantools.fcr.prequalification import entity_summary

    res = [{"condition": "c", "product": "FCR-N", "prequalified_capacity_MW": 40.0},
           {"condition": "c", "product": "FCR-D", "prequalified_capacity_MW": 60.1},
           {"condition": "c", "product": "FCR-D down", "prequalified_capacity_MW": 10.0},
           {"condition": "only one", "product": "FCR-N", "prequalified_capacity_MW": 1.0}]
    (s,) = entity_summary(res)
    assert s["upward_MW"] == pytest.approx(100.1) and s["products_passed"] and not s["passed"]


def test_downward_ramp_evaluation_of_a_synthetic_record() -> None:
    # The mirror of tests/test_fcr_prequalification.py's upward record: 50.1 -> 51.0 Hz at 0.24 Hz/s from t = 10 s,
    # back to 50 Hz from 70 s; an instantaneous droop of -10 MW per 0.4 Hz beyond 50.1 Hz, saturating at 50.5 Hz:
    # activation 10 MW at 7.5 s, E = 10 (7.5 - 0.5 (0.4/0.24)) MWs (closed form of the saturating ramp).
    from kaplantools.fcr.runner import evaluate_run

    t = np.arange(0, 150.0001, 1 / 600)
    f = 50.1 + 0.24 * np.clip(t - 10, 0, 0.9 / 0.24) - 1.0 * np.clip((t - 70) / (1.0 / 0.24), 0, 1)
    p = 20.0 - 10 * np.clip((f - 50.1) / 0.4, 0, 1)
    out = evaluate_run({"signal.shape": 3, "signal.f_from": 50.1, "signal.f_to": 51.0}, t, f, p)
    assert out["t0"] == pytest.approx(10.0, abs=1e-9)
    assert out["dP_ss"] == pytest.approx(-10.0)
    assert out["power_7p5"] == pytest.approx(10.0)
    assert out["energy_7p5"] == pytest.approx(10 * (7.5 - 0.5 * (0.4 / 0.24)), rel=1e-6)
    assert out["t1"] == pytest.approx(70 + 0.9 / 0.24, abs=1e-6)
    assert out["remaining_7p5"] == pytest.approx(0.0, abs=1e-9)
    assert fcrd_capacity(out["dP_ss"], out["power_7p5"], out["energy_7p5"]) == pytest.approx(10.0)
