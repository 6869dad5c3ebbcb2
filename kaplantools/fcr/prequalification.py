"""The whole prequalification of a unit on its FCR test-bench FMUs: cases, runs, evaluation.

Products: FCR-N (sine tests at the ten prescribed periods, the step sequence), FCR-D upwards ("FCR-D": sine
tests around 49.7 Hz at 10-70 s, the ramp 49.9 -> 49.0 Hz with return) and FCR-D downwards ("FCR-D down":
sine tests around 50.3 Hz, the ramp 50.1 -> 51.0 Hz with return), both FCR-D directions on the FCRDTest bench. Operating conditions (the document's four,
section 5.1 of its 2023 edition): high and low load (gate ``y_op``) times high and low droop. Our choice
of the two droops: the settings' capacity (high droop) and ``low_droop_capacity_factor`` times it (low droop,
1.5 by default: a third less droop); of the loads: gate 0.7 and 0.4 of the reference unit, which leave
headroom for the FCR-D capacity. All are arguments.

The evaluation (:func:`evaluate_product`) normalises the sine fits with the measured steady activation
(FCR-N: the mean magnitude of the 49.9 Hz and 50.1 Hz steps; FCR-D: the activation held at 49.0 Hz),
checks the steady state against the theoretical capacity, and applies the criteria of
:mod:`kaplantools.fcr.criteria`, :mod:`kaplantools.fcr.activation` and :mod:`kaplantools.fcr.capacity`.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from kaplantools.fcr.activation import fcrd_capacity
from kaplantools.fcr.capacity import capacity_reduction, headroom_check
from kaplantools.fcr.criteria import fcrn_performance, stability_margin, step_steady_state
from kaplantools.fcr.errors import FcrInputError, require_positive
from kaplantools.fcr.grid import grid_model
from kaplantools.fcr.limits import entity_limits, linearity_check
from kaplantools.fcr.normalise import normalised_response
from kaplantools.fcr.runner import PERIODS_KEY, STOP_KEY, FcrRunnerFactory, sine_stop_time
from kaplantools.sweep.engine import run_cases

FCRN_PERIODS: dict[float, int] = {10: 5, 15: 5, 25: 5, 40: 5, 50: 5, 60: 5, 70: 5, 90: 5, 150: 3, 300: 2}
"""FCR-N sine periods [s] and the stationary periods fitted at each."""
FCRD_PERIODS: dict[float, int] = {10: 5, 15: 5, 25: 5, 40: 5, 50: 5, 60: 5, 70: 5}
"""FCR-D sine periods [s] and stationary periods."""
P_RATED_MW = 30.0
"""Rated power of the reference unit (Data.ReferenceKaplanUnit.P_r) [MW]."""
PRODUCTS: dict[str, dict[str, Any]] = {
    "FCR-N": {"model": "FCRNTest", "df": 0.1, "capacity": 0.05, "grid": "FCR-N", "centre": 50.0},
    "FCR-D": {"model": "FCRDTest", "df": 0.4, "capacity": 0.2, "grid": "FCR-D", "centre": 49.7,
              "ramp": (49.9, 49.0), "deadband": 0.1, "levels": (49.8, 49.7, 49.6, 49.5, 50.0)},
    "FCR-D down": {"model": "FCRDTest", "df": 0.4, "capacity": 0.2, "grid": "FCR-D", "centre": 50.3,
                   "ramp": (50.1, 51.0), "deadband": 0.1, "levels": (50.2, 50.3, 50.4, 50.5, 50.0)}}
"""Bench model, full-activation deviation [Hz], default capacity [pu] (Control.Governors.FCRN/FCRD), grid model,
sine centre [Hz] and, for FCR-D, the ramp (from the edge of the normal band to 1 Hz off nominal) [Hz], the
deadband [Hz] (Control.Governors.FCRD: activation beyond 49.9/50.1 Hz) and the levels of the linearity step
sequence [Hz] (docs/fcr.md section 3: a quarter, half, three quarters and all of the activation range beyond the
deadband, then back to 50 Hz)."""
DEFAULT_PRODUCTS = ("FCR-N", "FCR-D", "FCR-D down")


@dataclass(frozen=True)
class Condition:
    name: str
    y_op: float
    capacity_factor: float = 1.0

    def __post_init__(self) -> None:
        if not 0 < self.y_op < 1:
            raise FcrInputError(f"operating condition {self.name!r}: y_op = {self.y_op!r} lies outside the unit's "
                                "gate range (0, 1)")
        require_positive(f"operating condition {self.name!r}: capacity_factor", self.capacity_factor)


def default_conditions(high_load: float = 0.7, low_load: float = 0.4,
                       low_droop_capacity_factor: float = 1.5) -> list[Condition]:
    return [Condition("high load, high droop", high_load, 1.0),
            Condition("high load, low droop", high_load, low_droop_capacity_factor),
            Condition("low load, high droop", low_load, 1.0),
            Condition("low load, low droop", low_load, low_droop_capacity_factor)]


@dataclass(frozen=True)
class FcrTestPlan:
    amplitude: float = 0.1
    t_transient: float = 600.0
    t_hold: float = 1000.0
    ramp_rate: float = 0.24
    fcrn_periods: dict[float, int] = field(default_factory=lambda: dict(FCRN_PERIODS))
    fcrd_periods: dict[float, int] = field(default_factory=lambda: dict(FCRD_PERIODS))

    def __post_init__(self) -> None:
        require_positive("sine amplitude", self.amplitude)
        require_positive("t_transient", self.t_transient)
        require_positive("t_hold", self.t_hold)
        require_positive("ramp rate", self.ramp_rate)
        for periods in (self.fcrn_periods, self.fcrd_periods):
            for period, n in periods.items():
                require_positive("sine test period", period)
                if int(n) != n or n < 2:
                    raise FcrInputError(f"stationary periods n = {n!r} at period {period} s must be a whole number >= 2")


def base_capacity(product: str, settings: Mapping[str, float] | None = None) -> float:
    """The product's capacity at high droop [pu]: ``settings['fcr.capacity']`` where given, else the record's."""
    return float((settings or {}).get("fcr.capacity", PRODUCTS[product]["capacity"]))


def product_cases(product: str, condition: Condition, plan: FcrTestPlan,
                  settings: Mapping[str, float] | None = None) -> list[dict[str, float]]:
    """The FMU cases of one product in one operating condition: the sines, then the step/ramp test.
    ``settings`` are start values of the bench's settings record (``fcr.*``) applied to every case."""
    if product not in PRODUCTS:
        raise FcrInputError(f"product = {product!r} must be one of {sorted(PRODUCTS)}")
    base = {**dict(settings or {}), "y_op": condition.y_op,
            "fcr.capacity": base_capacity(product, settings) * condition.capacity_factor}
    cases: list[dict[str, float]] = []
    centre = PRODUCTS[product]["centre"]
    periods = plan.fcrn_periods if product == "FCR-N" else plan.fcrd_periods
    for period, n in sorted(periods.items()):
        cases.append({**base, "signal.shape": 1, "signal.T_period": float(period), "signal.A": plan.amplitude,
                      "signal.f_centre": centre, STOP_KEY: sine_stop_time(period, n, plan.t_transient),
                      PERIODS_KEY: float(n)})
    if product == "FCR-N":
        cases.append({**base, "signal.shape": 2, "signal.T_hold": plan.t_hold, STOP_KEY: 10.0 + 5 * plan.t_hold})
    else:
        # Linearity: each level held t_hold, as the FCR-N steps, then the ramp.
        levels = {f"signal.f_levels[{k + 1}]": float(f) for k, f in enumerate(PRODUCTS[product]["levels"])}
        cases.append({**base, **levels, "signal.shape": 2, "signal.T_hold": plan.t_hold,
                      STOP_KEY: 10.0 + 5 * plan.t_hold})
        # The level 49.0 Hz is held t_hold, long enough for the steady activation dP_ss to settle.
        t_ramp, t_hold = 10.0, plan.t_hold
        f_from, f_to = PRODUCTS[product]["ramp"]
        cases.append({**base, "signal.shape": 3, "signal.rate": plan.ramp_rate, "signal.t_ramp": t_ramp,
                      "signal.f_from": f_from, "signal.f_to": f_to, "signal.f_return": 50.0,
                      "signal.t_return": t_ramp + 0.9 / plan.ramp_rate + t_hold,
                      STOP_KEY: t_ramp + 0.9 / plan.ramp_rate + t_hold + 1.0 / plan.ramp_rate + 60.0})
    return cases


def evaluate_product(product: str, condition: Condition, rows: Sequence[Any], p_rated: float = P_RATED_MW,
                     k_min: float = 0.1, settings: Mapping[str, float] | None = None) -> dict[str, Any]:
    """Figures and pass/fail of one product in one condition from its sweep rows (see the module)."""
    failed = [r for r in rows if not r.ok]
    if failed:
        return {"product": product, "condition": condition.name, "error": "; ".join(r.error for r in failed)}
    sines = [r for r in rows if int(r.parameters["signal.shape"]) == 1]
    steps = [r.results for r in rows if int(r.parameters["signal.shape"]) == 2]
    # FCR-N: the step sequence; FCR-D: the ramp (its step sequence is the linearity test).
    other = [r for r in rows if int(r.parameters["signal.shape"]) == (2 if product == "FCR-N" else 3)][0].results
    df = PRODUCTS[product]["df"]
    capacity = base_capacity(product, settings) * condition.capacity_factor * p_rated
    out: dict[str, Any] = {"product": product, "condition": condition.name, "y_op": condition.y_op,
                           "capacity_theoretical_MW": capacity, "p0_MW": other["p0"]}
    if product == "FCR-N":
        dp_ss = 0.5 * (abs(other["step3_dP"]) + abs(other["step4_dP"]))
        expected = {1: 0.5 * capacity, 3: capacity, 4: -capacity}
        steps = {k: step_steady_state(other[f"step{k}_dP"], v) for k, v in expected.items()}
        out["steps"] = {f"step{k}": {"measured_MW": s.measured, "theoretical_MW": s.theoretical,
                                     "deviation": s.deviation, "passed": s.passed} for k, s in steps.items()}
        steady_ok = all(s.passed for s in steps.values())
        # Linearity from the same holds: 49.95, 49.9 and 50.1 Hz against the droop's straight line.
        lin = linearity_check([-0.05, -0.1, 0.1], [other["step1_dP"], other["step3_dP"], other["step4_dP"]],
                              capacity, df)
        out["linearity"] = {"deviations": list(lin.deviations), "worst": lin.worst, "tolerance": lin.tolerance,
                            "passed": lin.passed}
    else:
        dp_ss = abs(other["dP_ss"])
        s = step_steady_state(other["dP_ss"], -capacity if product == "FCR-D down" else capacity)
        out["steady_state"] = {"measured_MW": s.measured, "theoretical_MW": s.theoretical, "deviation": s.deviation,
                               "passed": s.passed}
        steady_ok = s.passed
        out["activation"] = {"power_MW": other["power_7p5"], "power_required_MW": 0.86 * dp_ss,
                             "energy_MWs": other["energy_7p5"], "energy_required_MWs": 3.2 * dp_ss,
                             "power_passed": other["power_7p5"] >= 0.86 * dp_ss,
                             "energy_passed": other["energy_7p5"] >= 3.2 * dp_ss}
        out["deactivation"] = {"remaining_MW": other["remaining_7p5"], "allowed_MW": 0.14 * dp_ss,
                               "passed": other["remaining_7p5"] <= 0.14 * dp_ss}
        if not steps:
            raise FcrInputError(f"{product} in {condition.name!r}: no linearity step run (signal.shape = 2) among the rows")
        out["linearity"] = fcrd_linearity(product, steps[0], capacity)
        # The capacity the response qualifies for where the activation falls short (activation.fcrd_capacity).
        c_act = fcrd_capacity(dp_ss, other["power_7p5"], other["energy_7p5"])
        out["activation"]["capacity_MW"] = c_act
        out["activation"]["capacity_share"] = c_act / dp_ss
    out["dP_ss_MW"] = dp_ss
    periods = np.array([r.parameters["signal.T_period"] for r in sines])
    ratios = np.array([complex(r.results["ratio_re"], r.results["ratio_im"]) for r in sines])
    F = np.array([normalised_response(z, df, dp_ss) for z in ratios])
    omega = 2 * math.pi / periods
    out["sine"] = [{"period_s": float(T), "gain": float(abs(f)), "phase_deg": float(math.degrees(np.angle(f))),
                    "settled": bool(r.results["settled"]), "gain_spread": r.results["gain_spread"]}
                   for T, f, r in zip(periods, F, sines)]
    grid = PRODUCTS[product]["grid"]
    stab = stability_margin(omega, F, grid_model(grid, "stability"))
    out["stability"] = {"margin": stab.margin, "radius": stab.radius, "period_at_min_s": stab.period_at_min,
                        "passed": stab.passed}
    checks = {"steady state": steady_ok, "stability": stab.passed,
              "settled": all(s["settled"] for s in out["sine"])}
    if product == "FCR-N":
        perf = fcrn_performance(omega, F, grid_model("FCR-N", "performance"))
        out["performance"] = {"worst_ratio": perf.worst_ratio, "period_at_worst_s": 2 * math.pi / perf.omega_at_worst,
                              "passed": perf.passed}
        red = capacity_reduction(omega, F, grid_model("FCR-N", "performance"), grid_model("FCR-N", "stability"),
                                 k_min=k_min)
        out["k_red"] = red.k_red
        checks["performance"] = perf.passed
        checks["linearity"] = out["linearity"]["passed"]
    else:
        checks["linearity"] = out["linearity"]["passed"]
        checks["activation"] = out["activation"]["power_passed"] and out["activation"]["energy_passed"]
        checks["deactivation"] = out["deactivation"]["passed"]
        # Reduced to the activation's capacity, the response per MW procured is F/k: stability is checked with it,
        # and the deactivation against the reduced capacity.
        k_act = c_act / capacity
        reduced_ok = (c_act > 0 and stability_margin(omega, F * dp_ss / c_act, grid_model(grid, "stability")).passed
                      and other["remaining_7p5"] <= 0.14 * c_act)
        out["k_red"] = k_act if reduced_ok else None
    k = out["k_red"] or 0.0
    up = product != "FCR-D down"
    room = headroom_check(other["p0"], max(k * capacity, 1e-9), 0.0, p_rated, upward=up,
                          downward=(product != "FCR-D"))
    checks["headroom"] = room.passed
    out["checks"] = checks
    reducible = {"FCR-N": ("performance",), "FCR-D": ("activation", "deactivation"),
                 "FCR-D down": ("activation", "deactivation")}[product]
    out["prequalified_capacity_MW"] = k * capacity if all(
        v for n, v in checks.items() if n not in reducible) and out["k_red"] is not None else 0.0
    out["passed"] = all(checks.values())
    return out


def fcrd_linearity(product: str, steps: Mapping[str, float], capacity: float) -> dict[str, Any]:
    """The linearity requirement (:func:`kaplantools.fcr.limits.linearity_check`) on the stationary activations
    of an FCR-D product's step sequence (``steps``: the runner's ``step1_dP`` ... ``step5_dP`` [MW]) against the
    droop's line with the product's deadband; ``capacity`` [MW]."""
    spec = PRODUCTS[product]
    levels = spec["levels"]
    lin = linearity_check([f - 50.0 for f in levels], [steps[f"step{k + 1}_dP"] for k in range(len(levels))],
                          capacity, spec["df"], spec["deadband"])
    return {"levels_Hz": list(levels), "activations_MW": [steps[f"step{k + 1}_dP"] for k in range(len(levels))],
            "deviations": list(lin.deviations), "worst": lin.worst, "tolerance": lin.tolerance, "passed": lin.passed}


def run_prequalification(fmu_dir: Path, conditions: Sequence[Condition], plan: FcrTestPlan, workers: int = 2,
                         products: Sequence[str] = DEFAULT_PRODUCTS,
                         settings: Mapping[str, Mapping[str, float]] | None = None) -> list[dict[str, Any]]:
    """``settings[product]``: start values of the settings record (``fcr.*``) for that product's bench."""
    """Every test of ``products`` in every condition, run in parallel through the sweep engine per product."""
    results: list[dict[str, Any]] = []
    for product in products:
        fmu = Path(fmu_dir) / f"{PRODUCTS[product]['model']}.fmu"
        if not fmu.is_file():
            raise FcrInputError(f"no FMU of the {product} bench at {fmu} (build it: kaplantools.fmu.build)")
        cases, owners = [], []
        for c in conditions:
            cs = product_cases(product, c, plan, (settings or {}).get(product))
            cases += cs
            owners += [c.name] * len(cs)
        rows = run_cases(FcrRunnerFactory(fmu), cases, (), 0.0, workers=workers)
        for c in conditions:
            results.append(evaluate_product(product, c, [r for r, o in zip(rows, owners) if o == c.name],
                                            settings=(settings or {}).get(product)))
    return results


def entity_summary(results: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The per-entity limits (:func:`kaplantools.fcr.limits.entity_limits`) on the prequalified capacities of
    each operating condition that has all three products; a product that failed counts 0 MW."""
    by: dict[str, dict[str, float]] = {}
    for r in results:
        by.setdefault(r["condition"], {})[r["product"]] = float(r.get("prequalified_capacity_MW", 0.0))
    out = []
    for cond, caps in by.items():
        if set(caps) != set(DEFAULT_PRODUCTS):
            continue
        lim = entity_limits(caps["FCR-N"], caps["FCR-D"], caps["FCR-D down"])
        out.append({"condition": cond, "upward_MW": lim.upward_MW, "downward_MW": lim.downward_MW,
                    "products_passed": lim.products_passed, "combined_passed": lim.combined_passed,
                    "passed": lim.passed})
    return out
