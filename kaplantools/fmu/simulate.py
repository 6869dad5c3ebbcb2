"""Simulate an FMU (Model Exchange, CVode) with fmpy and return plain numpy arrays."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from .errors import FmuSimulationError, ModelAssertionError, UnknownVariableError

InputSignal = float | tuple[Sequence[float], Sequence[float]]


@dataclass
class SimulationResult:
    model: str
    time: np.ndarray
    values: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.values:
            raise UnknownVariableError(f"{name!r} was not recorded in the simulation of {self.model}")
        return self.values[name]

    def __contains__(self, name: object) -> bool:
        return name in self.values

    @property
    def names(self) -> list[str]:
        return list(self.values)


def _is_assert_message(status: int, category: str) -> bool:
    # fmi2Error (3) or worse, in an assert category (ours: logAssert; OpenModelica: "assert").
    return status >= 3 and "assert" in category.lower()


def _input_array(signals: Mapping[str, InputSignal], input_names: Sequence[str], stop_time: float) -> np.ndarray:
    """fmpy's structured input array from {name: constant | (times, values)}.

    Signals that share one time vector keep it exactly (a repeated time point
    is a step, as fmpy interprets it); otherwise they are interpolated on the
    union of their time points.
    """
    series = {n: s for n, s in signals.items() if not np.isscalar(s)}
    times_list = [np.asarray(s[0], dtype=float) for s in series.values()]
    if times_list and all(len(t) == len(times_list[0]) and np.array_equal(t, times_list[0]) for t in times_list):
        grid = times_list[0]
    elif times_list:
        grid = np.unique(np.concatenate(times_list))
    else:
        grid = np.array([0.0, float(stop_time)])
    dtype = [("time", np.float64)] + [(n, np.float64) for n in signals]
    arr = np.zeros(len(grid), dtype=dtype)
    arr["time"] = grid
    for name, sig in signals.items():
        if np.isscalar(sig):
            arr[name] = float(sig)  # type: ignore[arg-type]
        else:
            t, v = np.asarray(sig[0], dtype=float), np.asarray(sig[1], dtype=float)
            arr[name] = v if np.array_equal(t, grid) else np.interp(grid, t, v)
    return arr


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

    path = Path(fmu_path)
    if not path.is_file():
        raise FmuSimulationError(f"FMU {path} does not exist")
    md = read_model_description(str(path))
    by_name = {v.name: v for v in md.modelVariables}
    start_values = dict(start_values or {})
    for name in start_values:
        if name not in by_name:
            raise UnknownVariableError(f"start value for unknown variable {name!r} in model {md.modelName}")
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
    messages: list[tuple[int, str, str]] = []

    def logger(env: Any, instance: Any, status: int, category: Any, message: Any) -> None:
        def text(x: Any) -> str:
            return x.decode("utf-8", "replace") if isinstance(x, bytes) else str(x)

        messages.append((int(status), text(category), text(message)))

    try:
        res = fmpy.simulate_fmu(
            str(path),
            validate=False,
            stop_time=stop_time,
            solver="CVode",
            relative_tolerance=rtol,
            output_interval=output_interval,
            fmi_type="ModelExchange",
            start_values=start_values,
            input=input_arr,
            output=list(outputs),
            logger=logger,
        )
    except Exception as exc:
        asserts = [m for s, c, m in messages if _is_assert_message(s, c)]
        if asserts:
            raise ModelAssertionError(asserts[0], model=md.modelName) from exc
        errors = "; ".join(m for s, c, m in messages if s >= 3)
        raise FmuSimulationError(f"simulation of {md.modelName} failed: {exc}" + (f" ({errors})" if errors else "")) from exc
    return SimulationResult(
        model=md.modelName,
        time=np.asarray(res["time"], dtype=float),
        values={name: np.asarray(res[name], dtype=float) for name in outputs},
    )
