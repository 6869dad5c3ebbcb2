"""Native simulation of library models with the rumoca compiler.

Every call compiles in a fresh rumoca session: a session that has already
resolved the library refuses to load it a second time.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import rumoca

from kaplantools.paths import LIBRARY_PACKAGE
from kaplantools.simulation.trajectories import Trajectories


class NativeSimulationError(RuntimeError):
    """The native simulation stopped; the message is the simulator's, e.g. a Modelica assert."""


def compile_model(model: str) -> rumoca.Model:
    """Compile a library class with rumoca."""
    return rumoca.Session().load(str(LIBRARY_PACKAGE), model=model)


def simulate_native(
    model: str,
    stop_time: float,
    interval: float,
    params: Mapping[str, float] | None = None,
    outputs: Sequence[str] | None = None,
    rtol: float | None = None,
) -> Trajectories:
    """Simulate the library class ``model`` from 0 to ``stop_time`` with output every ``interval`` seconds.

    ``rtol`` (also used as the absolute tolerance) overrides the simulator's default.
    """
    return simulate_compiled(compile_model(model), model, stop_time, interval, params, outputs, rtol)


def simulate_compiled(
    compiled: rumoca.Model,
    label: str,
    stop_time: float,
    interval: float,
    params: Mapping[str, float] | None = None,
    outputs: Sequence[str] | None = None,
    rtol: float | None = None,
) -> Trajectories:
    """Simulate a compiled model; ``label`` names it in results and errors."""
    if stop_time <= 0 or interval <= 0:
        raise ValueError(f"{label}: stop_time ({stop_time}) and interval ({interval}) must be positive")
    try:
        config = rumoca.SimConfig(rtol=rtol, atol=rtol) if rtol is not None else None
        result = compiled.simulate(t=(0.0, stop_time), dt=interval, params=dict(params or {}), config=config)
    except rumoca.SimulationError as error:
        raise NativeSimulationError(f"{label}: {error}") from error
    names = list(outputs) if outputs is not None else list(result.names)
    missing = [n for n in names if n not in result]
    if missing:
        raise KeyError(f"{label}: no variable(s) {missing} in the native result")
    return Trajectories(np.asarray(result.time, dtype=float),
                        {n: np.asarray(result[n], dtype=float) for n in names}, label)
