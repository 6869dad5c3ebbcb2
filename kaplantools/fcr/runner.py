"""Runs the FCR tests on a test-bench FMU through the sweep engine and reduces each run to its figures.

A case is a dict of FMU start values plus the keys of :data:`CASE_KEYS` (``case.stop_time``,
``case.n_periods``), which the runner takes out: each test has its own horizon, and the sweep engine's
runner has one per sweep. Each row's results are the evaluation of that run (:func:`evaluate_run`):
the sine fit for shape 1, the steady activations of the step sequence for shape 2, the FCR-D activation
and deactivation for shape 3. The engine (:func:`kaplantools.sweep.engine.run_cases`) runs the cases over
the cores.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kaplantools.fcr.activation import crossing_time, fcrd_activation, fcrd_deactivation
from kaplantools.fcr.errors import FcrInputError
from kaplantools.fcr.sine import fit_sine_response
from kaplantools.simulation.trajectories import Trajectories
from kaplantools.sweep.runners import CaseFailure, FmuRunner

STOP_KEY = "case.stop_time"
PERIODS_KEY = "case.n_periods"
CASE_KEYS = (STOP_KEY, PERIODS_KEY)
OUTPUTS = ("f_test", "P_MW")
"""The recorded signals: the test frequency [Hz] and the measured electrical power [MW]."""
STEP_SETTLED_SHARE = 0.1
"""Share of each hold of the step sequence (its end) over which the steady activation is averaged."""

# Defaults of Control.Governors.FCRTestSignal, used where a case does not set the parameter.
SIGNAL_DEFAULTS = {"signal.f_n": 50.0, "signal.t_first": 10.0, "signal.T_hold": 300.0, "signal.f_from": 49.9,
                   "signal.f_to": 49.0, "signal.t_ramp": 10.0, "signal.t_return": 70.0}


def _p(case: Mapping[str, float], name: str) -> float:
    return float(case[name]) if name in case else SIGNAL_DEFAULTS[name]


def evaluate_run(case: Mapping[str, float], time: np.ndarray, f: np.ndarray, p: np.ndarray) -> dict[str, float]:
    """The figures of one test run (see the module description); ``case`` holds the shape and its parameters."""
    shape = int(case.get("signal.shape", 1))
    if shape == 1:
        fit = fit_sine_response(time, f, p, float(case["signal.T_period"]), int(case.get(PERIODS_KEY, 5)))
        return {"ratio_re": fit.ratio.real, "ratio_im": fit.ratio.imag, "amplitude_f": fit.amplitude_in,
                "amplitude_p": fit.amplitude_out, "settled": float(fit.settled), "gain_spread": fit.gain_spread,
                "phase_spread_deg": fit.phase_spread_deg}
    p0 = float(p[0])
    if shape == 2:
        t_first, hold = _p(case, "signal.t_first"), _p(case, "signal.T_hold")
        out: dict[str, float] = {"p0": p0}
        for k in range(5):
            t_end = t_first + (k + 1) * hold
            m = (time >= t_end - STEP_SETTLED_SHARE * hold) & (time <= t_end)
            if np.count_nonzero(m) < 2:
                raise CaseFailure(f"the record ends before the hold of level {k + 1} (t = {t_end:.6g} s)")
            out[f"step{k + 1}_dP"] = float(np.mean(p[m]) - p0)
        return out
    if shape == 3:
        f_from, f_to = _p(case, "signal.f_from"), _p(case, "signal.f_to")
        t_return = _p(case, "signal.t_return")
        direction = -1 if f_to < f_from else 1
        t0 = crossing_time(time, f, f_from, direction)
        m = (time >= t_return - 10.0) & (time <= t_return)
        dp_ss = float(np.mean(p[m]) - p0)
        act = fcrd_activation(time, p, p0, t0, dp_ss)
        after = time > t_return
        t1 = crossing_time(time[after], f[after], f_from, -direction)
        deact = fcrd_deactivation(time, p, p0, t1, dp_ss)
        return {"p0": p0, "dP_ss": dp_ss, "t0": t0, "power_7p5": act.power, "energy_7p5": act.energy,
                "t1": t1, "remaining_7p5": deact.remaining}
    raise FcrInputError(f"signal.shape = {shape!r} must be 1 (sine), 2 (steps) or 3 (ramp)")


class FcrRunner(FmuRunner):
    """The sweep engine's FMU runner with a horizon per case and the FCR evaluation as its indicators."""

    def __init__(self, fmu_path: Path, workdir: Path, output_interval: float, relative_tolerance: float | None,
                 ranges: tuple[str, ...] = ()) -> None:
        super().__init__(fmu_path, workdir, 1.0, output_interval, OUTPUTS + tuple(ranges), relative_tolerance)
        self._case: dict[str, float] = {}
        self._ranges = tuple(ranges)

    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        case = dict(parameters)
        if STOP_KEY not in case or not case[STOP_KEY] > 0:
            raise CaseFailure(f"{STOP_KEY} = {case.get(STOP_KEY)!r} must be given and > 0")
        self._stop_time = float(case[STOP_KEY])
        self._case = case
        traj = super().run({k: v for k, v in case.items() if k not in CASE_KEYS})
        if traj.time[-1] < self._stop_time * (1 - 1e-9):
            raise CaseFailure(f"simulation stopped early at t = {traj.time[-1]:.6g} s (stop {self._stop_time:.6g} s)")
        return traj

    def indicators(self, traj: Trajectories) -> dict[str, float]:
        try:
            out = evaluate_run(self._case, np.asarray(traj.time), np.asarray(traj["f_test"]),
                               np.asarray(traj["P_MW"]))
        except FcrInputError as error:
            raise CaseFailure(str(error)) from error
        for name in self._ranges:
            values = np.asarray(traj[name], dtype=float)
            out[f"{name}.min"], out[f"{name}.max"] = float(values.min()), float(values.max())
        return out


@dataclass(frozen=True)
class FcrRunnerFactory:
    fmu_path: Path
    output_interval: float = 0.05
    relative_tolerance: float | None = 1e-6
    ranges: tuple[str, ...] = ()
    """Further variables recorded, each reduced to its smallest and largest value over the whole run
    (results ``<name>.min`` and ``<name>.max``)."""

    def create(self, workdir: Path) -> FcrRunner:
        return FcrRunner(self.fmu_path, workdir, self.output_interval, self.relative_tolerance, self.ranges)


def sine_stop_time(period: float, n_periods: int, t_transient: float) -> float:
    """Horizon of a sine test: the transient, then n whole periods, ending on a whole period."""
    return math.ceil(t_transient / period) * period + n_periods * period
