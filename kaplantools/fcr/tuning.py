"""Governor settings for FCR-N found on the linearised unit (python-control), to be confirmed on the FMU.

The settings record derives the PI gains from Kundur's temporary-droop rule, Kp = 1/Rt, Ki = 1/(Rt Tr) with
Rt = [2.3 - 0.15 (Tw - 1)] Tw/Tm and Tr = [5 - 0.5 (Tw - 1)] Tw; the rule's inputs Tw and Tm are the
parameters a built bench FMU lets change, so the search runs over them (Tm scales both gains, Tw sets the
reset time) and over the capacity (the droop). For every candidate the bench FMU is linearised
(:func:`kaplantools.fcr.linear.linearise_bench`); a candidate is admissible when the linearised unit is
stable (every eigenvalue's real part below ``stable_below``; the head pond's level integrator sits at
zero) and its normalised response, F = -H(jw) df/|H(0) df| at the FCR-N periods, meets the stability and
performance requirements. The result is the admissible candidate of the largest capacity and, among those,
the one with the smallest proportional gain (then the smallest integral gain): the linearised unit knows
nothing of the servos' rate limits, so of two settings that meet the requirements the gentler one keeps
the large-signal tests (100 mHz, the FCR-D ramp) closest to the linear prediction.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from kaplantools.fcr.criteria import fcrn_performance, stability_margin
from kaplantools.fcr.errors import FcrInputError
from kaplantools.fcr.grid import grid_model
from kaplantools.fcr.linear import frequency_ratio, linearise_bench
from kaplantools.fcr.prequalification import FCRD_PERIODS, FCRN_PERIODS, PRODUCTS


@dataclass(frozen=True)
class Setting:
    """A governor setting (the rule's inputs, the capacity and the gains they give) and the linearised unit's
    verdict on it: stable, and the stability margin of the product's requirement."""
    Tw: float
    Tm: float
    capacity: float
    Kp: float
    Ki: float
    stable: bool
    margin: float

    def settings(self) -> dict[str, float]:
        return {"fcr.Tw": self.Tw, "fcr.Tm": self.Tm, "fcr.capacity": self.capacity}


@dataclass(frozen=True)
class Candidate(Setting):
    """An FCR-N setting with the performance requirement's worst ratio on the linearised unit."""
    worst_ratio: float

    @property
    def admissible(self) -> bool:
        return self.stable and self.margin > 0.43 and self.worst_ratio < 1


@dataclass(frozen=True)
class LinearEvaluation:
    setting: Setting
    omega: np.ndarray
    """The product's sine-test frequencies [rad/s]."""
    F: np.ndarray
    """The normalised response there, F = -H(jw)/|H(0)|: the power per frequency over its steady value."""


def evaluate_linearised(fmu_path: Path, product: str, y_op: float, Tw: float, Tm: float, capacity: float,
                        extra: dict[str, float] | None = None, stable_below: float = 1e-4) -> LinearEvaluation:
    """One candidate setting on the linearised bench: stable (every eigenvalue's real part below
    ``stable_below``), normalised response at the product's periods and its stability margin. ``extra``: further
    start values of the bench (FCR-D: the deadband set to 0)."""
    spec = PRODUCTS[product]
    periods = FCRN_PERIODS if product == "FCR-N" else FCRD_PERIODS
    sv = {"y_op": y_op, "fcr.Tw": Tw, "fcr.Tm": float(Tm), "fcr.capacity": capacity, **dict(extra or {})}
    sys = linearise_bench(fmu_path, sv)
    stable = bool(np.max(np.linalg.eigvals(sys.A).real) < stable_below)
    omega = np.array([2 * math.pi / T for T in sorted(periods)])
    F = -frequency_ratio(sys, omega) / abs(frequency_ratio(sys, [1e-7])[0])
    Kp, Ki = rule_gains(Tw, float(Tm))
    margin = stability_margin(omega, F, grid_model(spec["grid"], "stability")).margin
    return LinearEvaluation(Setting(Tw, float(Tm), capacity, Kp, Ki, stable, margin), omega, F)


def rule_gains(Tw: float, Tm: float) -> tuple[float, float]:
    Rt = (2.3 - (Tw - 1) * 0.15) * Tw / Tm
    Tr = (5.0 - (Tw - 1) * 0.5) * Tw
    return 1 / Rt, 1 / (Rt * Tr)


def tune_fcrn(fmu_path: Path, y_op: float, capacities: Sequence[float] = (0.05, 0.075, 0.1),
              tws: Sequence[float] = (0.5, 0.75, 1.0, 1.5, 2.0, 3.0),
              tms: Sequence[float] = tuple(np.geomspace(6, 60, 7)), stable_below: float = 1e-4,
              extra: dict[str, float] | None = None) -> dict[str, Any]:
    """All candidates and the chosen one (None when none is admissible). ``extra``: further start values of the
    bench for every candidate (e.g. the operating head ``H_op``)."""
    if not tws or not tms or not capacities:
        raise FcrInputError("tune_fcrn: tws, tms and capacities must not be empty")
    gp = grid_model("FCR-N", "performance")
    cands: list[Candidate] = []
    for cap in capacities:
        for Tw in tws:
            for Tm in tms:
                ev = evaluate_linearised(fmu_path, "FCR-N", y_op, Tw, float(Tm), cap, extra, stable_below)
                worst = fcrn_performance(ev.omega, ev.F, gp).worst_ratio
                cands.append(Candidate(**asdict(ev.setting), worst_ratio=worst))
    ok = [c for c in cands if c.admissible]
    best = min(ok, key=lambda c: (-c.capacity, c.Kp, c.Ki)) if ok else None
    return {"candidates": cands, "best": best}


@dataclass(frozen=True)
class FcrdCandidate(Setting):
    """An FCR-D setting: the linearised unit's stability margin and the ramp test on the FMU."""
    dp_ss: float = float("nan")
    """Steady activation of the ramp test [MW] (nan where the ramp was not run)."""
    power: float = float("nan")
    energy: float = float("nan")
    remaining: float = float("nan")
    qualified_MW: float = 0.0
    """The capacity the ramp qualifies for, activation.fcrd_capacity, where every other criterion holds; else 0."""


def tune_fcrd(fmu_path: Path, y_op: float, capacities: Sequence[float] = (0.2, 0.225, 0.25),
              tws: Sequence[float] = (1.0,), tms: Sequence[float] = (40.0, 60.0, 80.0, 120.0),
              ramp: tuple[float, float] = (49.9, 49.0), ramp_rate: float = 0.24, t_hold: float = 100.0,
              p_rated: float = 30.0, workers: int = 2, stable_below: float = 1e-4) -> dict[str, Any]:
    """FCR-D settings of the largest qualifying capacity (see the module and docs/fcr.md section 8).

    The PI gains of the power-feedback droop act through the droop: the loop gain is Rp Kp dP/dg, so gains
    derived for a gate droop (Kundur's rule) make the loop far too slow for FCR-D. The search runs over the
    rule's inputs Tw (the reset time) and Tm (both gains) and the capacity. Each candidate is linearised on the
    FMU for the FCR-D stability requirement at the FCR-D sine periods (deadband set to 0 there: the sines run in
    the linear band beyond it, where the slope is the same); the stable ones that meet it run the ramp test on
    the FMU through the sweep engine. A candidate qualifies for activation.fcrd_capacity of its ramp when its
    steady activation is within -5 %/+20 % of the theoretical one, the deactivation leaves at most 14 % of that
    capacity and P0 +- capacity stays inside [0, p_rated]. Chosen: the largest qualified capacity, then the
    smallest gains.
    """
    from kaplantools.fcr.activation import fcrd_capacity
    from kaplantools.fcr.criteria import step_steady_state
    from kaplantools.fcr.runner import STOP_KEY, FcrRunnerFactory
    from kaplantools.sweep.engine import run_cases

    if not tws or not tms or not capacities:
        raise FcrInputError("tune_fcrd: tws, tms and capacities must not be empty")
    f_from, f_to = ramp
    linear: list[FcrdCandidate] = []
    for cap in capacities:
        for Tw in tws:
            for Tm in tms:
                ev = evaluate_linearised(fmu_path, "FCR-D", y_op, Tw, float(Tm), cap, {"fcr.df_db": 0.0},
                                         stable_below)
                linear.append(FcrdCandidate(**asdict(ev.setting)))
    to_run = [c for c in linear if c.stable and c.margin > 0.43]
    t_ramp = 10.0
    t_return = t_ramp + abs(f_to - f_from) / ramp_rate + t_hold
    cases = [{**c.settings(), "y_op": y_op, "signal.shape": 3, "signal.rate": ramp_rate, "signal.t_ramp": t_ramp,
              "signal.f_from": f_from, "signal.f_to": f_to, "signal.f_return": 50.0, "signal.t_return": t_return,
              STOP_KEY: t_return + abs(f_to - 50.0) / ramp_rate + 60.0} for c in to_run]
    rows = run_cases(FcrRunnerFactory(Path(fmu_path), output_interval=0.1), cases, (), 0.0,
                     workers=workers) if cases else []
    done: dict[tuple[float, float, float], FcrdCandidate] = {}
    for c, row in zip(to_run, rows):
        if not row.ok:
            continue
        r = row.results
        dp_ss = r["dP_ss"]
        q = fcrd_capacity(dp_ss, r["power_7p5"], r["energy_7p5"]) if abs(dp_ss) > 0 else 0.0
        ok = (step_steady_state(dp_ss, math.copysign(c.capacity * p_rated, dp_ss)).passed
              and r["remaining_7p5"] <= 0.14 * q and 0.0 <= r["p0"] - q and r["p0"] + q <= p_rated)
        done[(c.capacity, c.Tw, c.Tm)] = replace(c, dp_ss=dp_ss, power=r["power_7p5"], energy=r["energy_7p5"],
                                                 remaining=r["remaining_7p5"], qualified_MW=q if ok and q > 0 else 0.0)
    cands = [done.get((c.capacity, c.Tw, c.Tm), c) for c in linear]
    ok = [c for c in cands if c.qualified_MW > 0]
    best = min(ok, key=lambda c: (-round(c.qualified_MW, 3), c.Kp, c.Ki)) if ok else None
    return {"candidates": cands, "best": best}
