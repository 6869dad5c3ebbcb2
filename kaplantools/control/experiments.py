"""Experiments of the dam-level controller design (thesis section 4.2.3).

The open-loop step of :mod:`KaplanHydro.Examples.GateStepResponse` is identified
as a first-order model, the PI controller is designed on it, and
:mod:`KaplanHydro.Examples.DamLevelControl` is run closed loop with the
designed and the thesis's tunings, with and without anti-windup.

Every run goes through :func:`kaplantools.control.simulation.simulate`; the
``backend`` argument chooses between the FMU and the native rumoca simulator.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

import numpy as np

from kaplantools.control.simulation import CONTROL_FMU_DIR, Backend, simulate
from kaplantools.control.identification import FirstOrderModel, Linearisation, identify_first_order, linearise_level_response

GATE_STEP_MODEL = "KaplanHydro.Examples.GateStepResponse"
DAM_LEVEL_MODEL = "KaplanHydro.Examples.DamLevelControl"


class AntiWindup(Enum):
    """Literals of ``KaplanHydro.Types.AntiWindup``."""

    NONE = "None"
    BACK_CALCULATION = "BackCalculation"
    CONDITIONAL_INTEGRATION = "ConditionalIntegration"


# --------------------------------------------------------------------------- identification


@dataclass(frozen=True)
class StepIdentification:
    """First-order model from the simulated gate step next to the analytic linearisation."""

    identified: FirstOrderModel
    analytic: Linearisation
    delta_step: float
    t_step: float
    backend: Backend
    time: np.ndarray = field(repr=False)
    delta: np.ndarray = field(repr=False)
    level: np.ndarray = field(repr=False)

    @property
    def gain_error(self) -> float:
        """Relative deviation of the identified k from the analytic one."""
        return self.identified.k / self.analytic.model.k - 1.0

    @property
    def tau_error(self) -> float:
        """Relative deviation of the identified tau from the analytic one."""
        return self.identified.tau / self.analytic.model.tau - 1.0


def identify_gate_step(
    delta_step: float = 0.1,
    t_step: float = 50000.0,
    stop_time: float = 300000.0,
    interval: float = 50.0,
    h_op: float = 6.0,
    delta_op: float = 1.247,
    backend: Backend = Backend.FMU,
    fmu_dir: Path = CONTROL_FMU_DIR,
) -> StepIdentification:
    """Run GateStepResponse and identify k, tau of Delta h / Delta delta (thesis Figs 4.3-4.4)."""
    if stop_time - t_step < 5.0 * 20000.0:
        # The final value is read at the end of the record; the dam's time constant is about 20 600 s.
        raise ValueError(f"the record must extend at least 1e5 s beyond the step, got {stop_time - t_step} s")
    result = simulate(
        GATE_STEP_MODEL,
        stop_time,
        interval,
        params={"delta_step": delta_step, "t_step": t_step, "h_op": h_op, "delta_op": delta_op},
        outputs=["gate.delta", "dam.level"],
        backend=backend,
        fmu_dir=fmu_dir,
    )
    identified = identify_first_order(result.time, result["gate.delta"], result["dam.level"], t_step)
    return StepIdentification(
        identified=identified,
        analytic=linearise_level_response(h_op, delta_op),
        delta_step=delta_step,
        t_step=t_step,
        backend=backend,
        time=result.time,
        delta=result["gate.delta"],
        level=result["dam.level"],
    )


# --------------------------------------------------------------------------- closed loop


@dataclass(frozen=True)
class LoopMetrics:
    """Figures of merit of a dam-level run against its setpoint."""

    settling_time: float
    """Time after which the level stays within the band around the setpoint [s] (inf: never)."""
    overshoot: float
    """Largest excess of the level over the setpoint after it first reaches it [m] (0: never reached)."""
    final_error: float
    """Level minus setpoint at the end of the run [m]."""
    delta_min: float
    """Smallest controller output (commanded gate angle) [rad]."""
    delta_max: float
    """Largest controller output (commanded gate angle) [rad]."""
    saturated_time: float
    """Total time the controller output sits on a limit [s]."""


@dataclass(frozen=True)
class ClosedLoopRun:
    """One DamLevelControl run."""

    label: str
    K: float
    Ti: float
    anti_windup: AntiWindup
    backend: Backend
    metrics: LoopMetrics
    time: np.ndarray = field(repr=False)
    level: np.ndarray = field(repr=False)
    command: np.ndarray = field(repr=False)
    """Controller output pi.y [rad]."""
    gate_angle: np.ndarray = field(repr=False)
    """Effective vane angle gate.delta after the gate's end stops [rad]."""


def settling_time(time: np.ndarray, values: np.ndarray, target: float, band: float) -> float:
    """First time after which ``values`` stays within ``target +- band`` (inf if the last sample is outside)."""
    if band <= 0:
        raise ValueError(f"band must be positive, got {band}")
    outside = np.nonzero(np.abs(np.asarray(values) - target) > band)[0]
    if outside.size == 0:
        return float(time[0])
    last = int(outside[-1])
    if last == len(values) - 1:
        return math.inf
    return float(time[last + 1])


def overshoot(values: np.ndarray, target: float, start: float) -> float:
    """Largest excursion beyond ``target`` on the far side from ``start``, after first reaching it."""
    direction = 1.0 if target >= start else -1.0
    excess = direction * (np.asarray(values) - target)
    reached = np.nonzero(excess >= 0.0)[0]
    if reached.size == 0:
        return 0.0
    return float(np.max(excess[reached[0]:]))


def loop_metrics(
    time: np.ndarray,
    level: np.ndarray,
    command: np.ndarray,
    setpoint: float,
    limits: tuple[float, float],
    band: float = 0.01,
) -> LoopMetrics:
    """Settling (within ``band``), overshoot and saturation figures of one run."""
    lo, hi = limits
    # Saturation measured on the output itself; a relative tolerance absorbs solver round-off at the clamp.
    tol = 1e-9 * max(1.0, abs(hi - lo))
    on_limit = (command <= lo + tol) | (command >= hi - tol)
    dt = np.diff(time)
    return LoopMetrics(
        settling_time=settling_time(time, level, setpoint, band),
        overshoot=overshoot(level, setpoint, float(level[0])),
        final_error=float(level[-1] - setpoint),
        delta_min=float(np.min(command)),
        delta_max=float(np.max(command)),
        saturated_time=float(np.sum(dt[on_limit[:-1]])),
    )


def run_dam_level_control(
    K: float,
    Ti: float,
    anti_windup: AntiWindup = AntiWindup.BACK_CALCULATION,
    label: str = "",
    stop_time: float = 400000.0,
    interval: float = 100.0,
    h_start: float = 5.5,
    h_set: float = 6.0,
    limits: tuple[float, float] = (0.43, 1.4),
    band: float = 0.01,
    backend: Backend = Backend.FMU,
    fmu_dir: Path = CONTROL_FMU_DIR,
) -> ClosedLoopRun:
    """Run DamLevelControl with the PI (K, Ti) and the given anti-windup scheme."""
    if Ti <= 0:
        raise ValueError(f"integral time Ti must be positive, got {Ti} s")
    result = simulate(
        DAM_LEVEL_MODEL,
        stop_time,
        interval,
        params={"pi.K": K, "pi.Ti": Ti, "h_start": h_start, "h_set": h_set,
                "pi.y_min": limits[0], "pi.y_max": limits[1]},
        outputs=["dam.level", "pi.y", "gate.delta"],
        modifiers={"pi": f"antiWindup=KaplanHydro.Types.AntiWindup.{anti_windup.value}"},
        backend=backend,
        fmu_dir=fmu_dir,
    )
    metrics = loop_metrics(result.time, result["dam.level"], result["pi.y"], h_set, limits, band)
    return ClosedLoopRun(
        label=label or f"K={K:g}, Ti={Ti:g} s, anti-windup {anti_windup.value}",
        K=K,
        Ti=Ti,
        anti_windup=anti_windup,
        backend=backend,
        metrics=metrics,
        time=result.time,
        level=result["dam.level"],
        command=result["pi.y"],
        gate_angle=result["gate.delta"],
    )
