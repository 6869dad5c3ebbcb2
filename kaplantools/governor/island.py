"""The island load step on the library's example, with the designed governor settings.

The example (``KaplanHydro.Examples.IslandLoadStep`` by default) feeds an island load from the
reference Kaplan unit; its ``governor`` is the PID governor with permanent droop, whose PI part is
set to the HYGOV-equivalent gains Kp = 1/Rt, Ki = 1/(Rt Tr) of the designed temporary droop
(:mod:`kaplantools.governor.tuning`), and its derivative gain to zero. Any simulator with the
project's signature runs it (:func:`kaplantools.simulation.simulators.fmu_simulator` builds the FMU
on first use); the result is the frequency trajectory with its nadir and settling time.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kaplantools.governor.design import settling_time
from kaplantools.governor.tuning import TemporaryDroopSettings
from kaplantools.library import example_models, experiment_annotation
from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.trajectories import Simulator, Trajectories

ISLAND_MODEL = "KaplanHydro.Examples.IslandLoadStep"
FREQUENCY = "generator.f"
"""Generator (island) frequency [Hz]."""
RECORDED = (FREQUENCY, "generator.dw", "generator.P_el", "turbine.P_shaft", "governor.gate")
STEP_TIME = "load.t_step"
STEP_SIZE = "load.dP_step"


class IslandModelMissing(LookupError):
    """The library has no such example (yet): the island run cannot be made."""


@dataclass(frozen=True)
class IslandResult:
    model: str
    time: np.ndarray
    """Time [s]."""
    frequency: np.ndarray
    """Island frequency [Hz]."""
    t_step: float
    """Time of the load step [s]."""
    f_rated: float
    """Frequency before the step [Hz]."""
    trajectories: Trajectories

    @property
    def after(self) -> np.ndarray:
        return self.time >= self.t_step

    @property
    def nadir_Hz(self) -> float:
        """Lowest frequency after the step [Hz]."""
        return float(np.min(self.frequency[self.after]))

    @property
    def final_Hz(self) -> float:
        return float(self.frequency[-1])

    @property
    def settling_time_s(self) -> float:
        """Time from the step until the frequency stays within 2 % of its largest excursion from the final value [s]."""
        t = self.time[self.after]
        return settling_time(t, self.frequency[self.after], self.final_Hz) - self.t_step

    def to_dict(self) -> dict[str, float | str | None]:
        settle = self.settling_time_s
        return {"model": self.model, "t_step_s": self.t_step, "f_before_Hz": self.f_rated,
                "nadir_Hz": self.nadir_Hz, "dip_Hz": self.f_rated - self.nadir_Hz, "final_Hz": self.final_Hz,
                "settling_time_2pc_s": settle if math.isfinite(settle) else None}


def has_example(model: str = ISLAND_MODEL, package_dir: Path = LIBRARY_DIR) -> bool:
    """Whether the library's Examples package has ``model`` (decided from the library's files)."""
    return model in example_models(package_dir)


def governor_start_values(settings: TemporaryDroopSettings, R: float | None = None) -> dict[str, float]:
    """Start values that give the example's PID governor the HYGOV-equivalent PI of ``settings`` (Kd = 0).

    ``R`` [pu] also sets the permanent droop ``governor.Rp``; None keeps the example's.
    """
    values = {"governor.Kp": settings.Kp, "governor.Ki": settings.Ki, "governor.Kd": 0.0}
    if R is not None:
        values["governor.Rp"] = R
    return values


def simulate_island(settings: TemporaryDroopSettings, run: Simulator, model: str = ISLAND_MODEL,
                    R: float | None = None, start_values: Mapping[str, float] | None = None,
                    stop_time: float | None = None, interval: float | None = None) -> IslandResult:
    """Run ``model`` with the designed governor; stop time and interval default to its experiment annotation.

    Raises :class:`IslandModelMissing` when the library has no ``model``.
    """
    if not has_example(model):
        raise IslandModelMissing(f"{model}: the library has no such example, so the island load step "
                                 "cannot be simulated")
    experiment = experiment_annotation(model)
    stop = stop_time if stop_time is not None else experiment["StopTime"]
    step = interval if interval is not None else experiment.get("Interval", stop / 1000.0)
    values = {**governor_start_values(settings, R), **dict(start_values or {})}
    result = run(model, stop, step, values, [*RECORDED, STEP_TIME])
    time = np.asarray(result.time)
    f = np.asarray(result[FREQUENCY])
    t_step = float(np.asarray(result[STEP_TIME])[0])
    before = time < t_step
    f_before = float(f[before][-1]) if before.any() else float(f[0])
    return IslandResult(model=model, time=time, frequency=f, t_step=t_step, f_rated=f_before, trajectories=result)
