"""The island load step on the library's example, with the designed governor settings.

The example (``KaplanHydro.Examples.IslandLoadStep`` by default) feeds an island load from the
reference Kaplan unit; its ``governor`` is the PID governor with permanent droop, whose PI part is
set to the HYGOV-equivalent gains Kp = 1/Rt, Ki = 1/(Rt Tr) of the designed temporary droop
(:mod:`kaplantools.governor.tuning`), and its derivative gain to zero.

The example binds ``governor.Kp`` and ``governor.Ki`` to its own Rt and Tr, so in its FMU they are
calculated parameters that cannot be given start values. :func:`tunable_simulator` therefore builds
the FMU of a two-line model that extends the example and binds them to the free parameters
``Kp_design`` and ``Ki_design`` (:func:`tunable_source`); everything else is the example. The result
is the frequency trajectory with its nadir and settling time.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kaplantools.governor.design import settling_time
from kaplantools.governor.tuning import TemporaryDroopSettings
from kaplantools.library import example_models, experiment_annotation, short_name
from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.trajectories import Simulator, Trajectories

ISLAND_MODEL = "KaplanHydro.Examples.IslandLoadStep"
FREQUENCY = "generator.f"
"""Generator (island) frequency [Hz]."""
RECORDED = (FREQUENCY, "generator.dw", "generator.P_el", "turbine.P_shaft", "governor.gate", "governor.Kp",
            "governor.Ki", "governor.Rp")
STEP_TIME = "load.t_step"
STEP_SIZE = "load.dP_step"
KP = "Kp_design"
"""Free parameter of the tunable model bound to governor.Kp [pu gate / pu speed]."""
KI = "Ki_design"
"""Free parameter of the tunable model bound to governor.Ki [pu gate / (pu speed s)]."""
TUNABLE_SUFFIX = "Tunable"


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
    """Start values of the tunable model that give its PID governor the HYGOV-equivalent PI of ``settings``
    (Kd = 0). ``R`` [pu] also sets the permanent droop ``governor.Rp``; None keeps the example's."""
    values = {KP: settings.Kp, KI: settings.Ki, "governor.Kd": 0.0}
    if R is not None:
        values["governor.Rp"] = R
    return values


def tunable_name(model: str) -> str:
    """Short name of the tunable model of ``model``: ``IslandLoadStep`` -> ``IslandLoadStepTunable``."""
    return short_name(model) + TUNABLE_SUFFIX


def tunable_source(model: str, settings: TemporaryDroopSettings | None = None) -> str:
    """Modelica text of a model extending ``model`` with governor.Kp = Kp_design, governor.Ki = Ki_design."""
    kp, ki = (settings.Kp, settings.Ki) if settings is not None else (1.0, 0.1)
    name = tunable_name(model)
    return (f'model {name} "{short_name(model)} with free governor gains (kaplantools.governor.island)"\n'
            f"  extends {model}(governor(Kp={KP}, Ki={KI}));\n"
            f'  parameter Real {KP} = {kp!r} "Proportional gain of the governor [pu gate per pu speed]";\n'
            f'  parameter Real {KI} = {ki!r} "Integral gain of the governor [pu gate per pu speed and second]";\n'
            f"end {name};\n")


def _library_stamp(package_dir: Path = LIBRARY_DIR) -> float:
    return max(p.stat().st_mtime for p in package_dir.rglob("*.mo"))


def build_tunable_fmu(model: str, fmu_dir: Path) -> Path:
    """``<fmu_dir>/<Short>Tunable.fmu``, built (rumoca route) if missing or older than the library's files."""
    from kaplantools.fmu.user_model import build_user_fmu

    if not has_example(model):
        raise IslandModelMissing(f"{model}: the library has no such example, so the island load step "
                                 "cannot be simulated")
    fmu_dir = Path(fmu_dir)
    fmu = fmu_dir / f"{tunable_name(model)}.fmu"
    if fmu.is_file() and fmu.stat().st_mtime > _library_stamp():
        return fmu
    fmu_dir.mkdir(parents=True, exist_ok=True)
    source = fmu_dir / f"{tunable_name(model)}.mo"
    source.write_text(tunable_source(model), encoding="utf-8")
    return build_user_fmu(source, tunable_name(model), fmu_dir)


def tunable_simulator(fmu_dir: Path) -> Simulator:
    """A simulator that runs the tunable model of the example it is given (built on first use in ``fmu_dir``)."""
    from kaplantools.fmu.simulate import simulate_fmu

    def run(model: str, stop_time: float, interval: float, start_values: Mapping[str, float],
            outputs: Sequence[str]) -> Trajectories:
        fmu = build_tunable_fmu(model, fmu_dir)
        return simulate_fmu(fmu, stop_time, output_interval=interval, start_values=dict(start_values),
                            outputs=list(outputs))

    return run


def simulate_island(settings: TemporaryDroopSettings, run: Simulator, model: str = ISLAND_MODEL,
                    R: float | None = None, start_values: Mapping[str, float] | None = None,
                    stop_time: float | None = None, interval: float | None = None) -> IslandResult:
    """Run ``model`` (with ``run``, e.g. :func:`tunable_simulator`) with the designed governor; stop time and
    interval default to the example's experiment annotation.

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
