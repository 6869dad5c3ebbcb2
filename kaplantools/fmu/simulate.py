"""Simulate an FMU (Model Exchange, CVode) with fmpy and return plain numpy arrays."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ..simulation.trajectories import Trajectories
from .errors import FmuSimulationError, ModelAssertionError, UnknownVariableError
from .unzipped import unzipped_fmu

InputSignal = float | tuple[Sequence[float], Sequence[float]]

#: fmpy collects the result as a list of rows of Python floats (about 32 bytes a value with the
#: row's share of its tuple) before it becomes an array: a run whose rows would need more than this
#: is refused before it starts, instead of growing until the machine runs out of memory.
MAX_RESULT_BYTES = 2 ** 30
BYTES_PER_VALUE = 32


def check_horizon(stop_time: float, output_interval: float | None, n_outputs: int, model: str) -> None:
    """Refuse a horizon that cannot run: stop <= start (0), a non-positive or non-finite interval,
    or more output points than fit in :data:`MAX_RESULT_BYTES`."""
    if not (np.isfinite(stop_time) and stop_time > 0.0):
        raise FmuSimulationError(f"{model}: stop_time = {stop_time!r} must be a finite time after the start (0)")
    if output_interval is None:
        return  # fmpy chooses at most about 1000 points
    if not (np.isfinite(output_interval) and output_interval > 0.0):
        raise FmuSimulationError(f"{model}: output_interval = {output_interval!r} must be a positive, finite time")
    points = int(np.floor(stop_time / output_interval)) + 1
    need = points * (n_outputs + 1) * BYTES_PER_VALUE
    if need > MAX_RESULT_BYTES:
        coarser = stop_time * (n_outputs + 1) * BYTES_PER_VALUE / MAX_RESULT_BYTES
        raise FmuSimulationError(
            f"{model}: {points:.4g} output points ({stop_time:g} s every {output_interval:g} s) of {n_outputs} "
            f"variables would need about {need / 2 ** 30:.3g} GiB (limit {MAX_RESULT_BYTES / 2 ** 30:g} GiB): use a "
            f"coarser output_interval (at least {coarser:.3g} s), fewer outputs, or a driver that streams its "
            "results (kaplantools.sweep reduces each run to statistics)")


@dataclass(frozen=True)
class SimulationResult(Trajectories):
    """Trajectories of an FMU run, plus the messages of warning-level assertions."""

    # Messages of assertions with AssertionLevel.warning, in order, without repeats.
    warnings: tuple[str, ...] = ()

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.values:
            raise UnknownVariableError(f"{name!r} was not recorded in the simulation of {self.model}")
        return self.values[name]


def _is_assert_message(status: int, category: str) -> bool:
    # fmi2Error (3) or worse, in an assert category (ours: logAssert; OpenModelica: "assert").
    return status >= 3 and "assert" in category.lower()


def _limits(t: np.ndarray, v: np.ndarray, at: float) -> tuple[float, float]:
    """Left and right limit of a piecewise-linear signal; a repeated time point is a step."""
    hits = np.flatnonzero(t == at)
    if len(hits):
        return float(v[hits[0]]), float(v[hits[-1]])
    value = float(np.interp(at, t, v))
    return value, value


def _input_array(signals: Mapping[str, InputSignal], input_names: Sequence[str], stop_time: float) -> np.ndarray:
    """fmpy's structured input array from {name: constant | (times, values)}.

    The rows are the union of all time points; where any signal steps (a
    repeated time point, fmpy's convention) two rows carry the left and the
    right limits of every signal.
    """
    series = {n: (np.asarray(s[0], dtype=float), np.asarray(s[1], dtype=float))
              for n, s in signals.items() if not np.isscalar(s)}
    for name, (t, v) in series.items():
        if t.shape != v.shape or np.any(np.diff(t) < 0):
            raise ValueError(f"input {name!r}: times must be non-decreasing and match the values")
    times = np.unique(np.concatenate([t for t, _ in series.values()])) if series else np.array([0.0, float(stop_time)])
    steps = {float(x) for t, _ in series.values() for x in t[1:][np.diff(t) == 0]}
    rows: list[tuple[float, dict[str, float]]] = []
    for at in times:
        left, right = {}, {}
        for name, sig in signals.items():
            if np.isscalar(sig):
                left[name] = right[name] = float(sig)  # type: ignore[arg-type]
            else:
                left[name], right[name] = _limits(*series[name], float(at))
        rows.append((float(at), left))
        if float(at) in steps:
            rows.append((float(at), right))
    arr = np.zeros(len(rows), dtype=[("time", np.float64)] + [(n, np.float64) for n in signals])
    arr["time"] = [r[0] for r in rows]
    for name in signals:
        arr[name] = [r[1][name] for r in rows]
    return arr


def _apply_inputs_at_every_time(fmu: Any, md: Any, table: np.ndarray) -> None:
    """Set the interpolated inputs whenever the integrator sets the time.

    fmpy's CVode right-hand side sets time and states but not the inputs (it
    refreshes them only at communication points and in the root function), so
    between those points an input ramp would be seen as a staircase.
    """
    from fmpy.simulation import Input

    driver = Input(fmu, md, table)
    set_time = fmu.setTime

    def set_time_and_inputs(time: float) -> Any:
        status = set_time(time)
        driver.apply(time)
        return status

    fmu.setTime = set_time_and_inputs


def pass_tolerance(fmu: Any, rtol: float) -> None:
    """Make the instance's ``fmi2SetupExperiment`` carry ``rtol`` when the caller gives none.

    fmpy's Model Exchange loop calls it without a tolerance (CVode alone gets one), but the FMU derives
    the tolerance of its block convergence checks from the experiment's (docs/solver-failures.md).
    """
    setup = fmu.setupExperiment

    def setup_with_tolerance(tolerance: float | None = None, startTime: float = 0.0,  # noqa: N803 - fmpy's names
                             stopTime: float | None = None) -> Any:
        return setup(tolerance=rtol if tolerance is None else tolerance, startTime=startTime, stopTime=stopTime)

    fmu.setupExperiment = setup_with_tolerance


def simulate_fmu(
    fmu_path: Path | str,
    stop_time: float,
    output_interval: float | None = None,
    start_values: Mapping[str, Any] | None = None,
    inputs: Mapping[str, InputSignal] | np.ndarray | None = None,
    outputs: Sequence[str] | None = None,
    rtol: float = 1e-6,
) -> SimulationResult:
    """Simulate ``fmu_path`` from 0 to ``stop_time`` as Model Exchange with CVode.

    ``inputs`` is fmpy's structured array or ``{name: constant | (times, values)}``.
    ``outputs`` defaults to every state, output and local variable.
    Raises :class:`UnknownVariableError` for names the FMU does not have and
    :class:`ModelAssertionError` carrying the Modelica assert message.
    """
    import fmpy
    from fmpy import read_model_description
    from fmpy.simulation import instantiate_fmu

    path = Path(fmu_path)
    if not path.is_file():
        raise FmuSimulationError(f"FMU {path} does not exist")
    if not (rtol > 0.0 and np.isfinite(rtol)):
        raise FmuSimulationError(f"rtol = {rtol!r} must be a positive relative tolerance")
    md = read_model_description(str(path))
    by_name = {v.name: v for v in md.modelVariables}
    start_values = dict(start_values or {})
    for name in start_values:
        if name not in by_name:
            raise UnknownVariableError(f"start value for unknown variable {name!r} in model {md.modelName}")
        if by_name[name].variability == "constant":
            # Frozen when the FMU was built (a sample() argument or an event time a discrete variable reads).
            raise FmuSimulationError(f"{name!r} in model {md.modelName} is a constant of the FMU, fixed when it was "
                                     "built (it sets an event time); rebuild the FMU with the new value")
        if by_name[name].causality not in ("parameter", "input") and by_name[name].initial not in ("exact", "approx"):
            raise FmuSimulationError(f"{name!r} in model {md.modelName} is calculated and cannot be given a start value")
    input_names = [v.name for v in md.modelVariables if v.causality == "input"]
    input_arr = None
    if inputs is not None:
        names = list(inputs.dtype.names[1:]) if isinstance(inputs, np.ndarray) else list(inputs)
        for name in names:
            if name not in input_names:
                raise UnknownVariableError(f"{name!r} is not an input of model {md.modelName} (inputs: {input_names})")
        input_arr = inputs if isinstance(inputs, np.ndarray) else _input_array(inputs, input_names, stop_time)
        # Inputs not driven keep their start values (fmpy would warn and leave them unset).
        missing = [n for n in input_names if n not in input_arr.dtype.names]
        if missing:
            full = np.zeros(len(input_arr), dtype=list(input_arr.dtype.descr) + [(n, np.float64) for n in missing])
            for name in input_arr.dtype.names:
                full[name] = input_arr[name]
            for name in missing:
                full[name] = float(start_values.get(name, by_name[name].start or 0.0))
            input_arr = full
    if outputs is None:
        outputs = [
            v.name for v in md.modelVariables
            if v.type == "Real" and v.causality in ("local", "output") and v.variability == "continuous"
        ]
    else:
        for name in outputs:
            if name not in by_name:
                raise UnknownVariableError(f"unknown output variable {name!r} in model {md.modelName}")
    check_horizon(float(stop_time), None if output_interval is None else float(output_interval), len(outputs),
                  md.modelName)
    messages: list[tuple[int, str, str]] = []

    def logger(env: Any, instance: Any, status: int, category: Any, message: Any) -> None:
        def text(x: Any) -> str:
            return x.decode("utf-8", "replace") if isinstance(x, bytes) else str(x)

        messages.append((int(status), text(category), text(message)))

    unzipdir = unzipped_fmu(path)
    fmu = None
    try:
        fmu = instantiate_fmu(str(unzipdir), md, fmi_type="ModelExchange", logger=logger)
        pass_tolerance(fmu, rtol)
        if input_arr is not None:
            _apply_inputs_at_every_time(fmu, md, input_arr)
        res = fmpy.simulate_fmu(
            str(unzipdir),
            validate=False,
            stop_time=stop_time,
            solver="CVode",
            relative_tolerance=rtol,
            output_interval=output_interval,
            fmi_type="ModelExchange",
            start_values=start_values,
            input=input_arr,
            output=list(outputs),
            model_description=md,
            fmu_instance=fmu,
        )
    except Exception as exc:
        asserts = [m for s, c, m in messages if _is_assert_message(s, c)]
        if asserts:
            raise ModelAssertionError(asserts[0], model=md.modelName) from exc
        # An integrator retries a failed evaluation (CVode: "recoverable" right-hand-side errors), so
        # the FMU may log many errors on the way: the first and the last (where the run stopped) are kept.
        logged = list(dict.fromkeys(m for s, c, m in messages if s >= 3))
        if len(logged) > 3:
            logged = [logged[0], f"... {len(logged) - 2} more ...", logged[-1]]
        errors = "; ".join(logged)
        raise FmuSimulationError(f"simulation of {md.modelName} failed: {exc}" + (f" ({errors})" if errors else "")) from exc
    finally:
        if fmu is not None:
            fmu.freeInstance()
    return SimulationResult(
        model=md.modelName,
        time=np.asarray(res["time"], dtype=float),
        values={name: np.asarray(res[name], dtype=float) for name in outputs},
        warnings=tuple(dict.fromkeys(m for s, c, m in messages if s == 1 and "assert" in c.lower())),
    )
