"""Simulator back ends with one signature (see :data:`kaplantools.simulation.trajectories.Simulator`)."""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from kaplantools.library import short_name
from kaplantools.simulation.native import simulate_native
from kaplantools.simulation.trajectories import Simulator, Trajectories


def native_simulator(model: str, stop_time: float, interval: float,
                     start_values: Mapping[str, float], outputs: Sequence[str]) -> Trajectories:
    """rumoca 0.10.2's native simulator, parameters overridden by ``start_values``."""
    return simulate_native(model, stop_time, interval, params=start_values, outputs=outputs)


def fmu_simulator(fmu_dir: Path, build_missing: bool = True, tool: str = "rumoca") -> Simulator:
    """A simulator that runs ``<fmu_dir>/<ModelName>.fmu`` in fmpy (ME, CVode), building it with ``tool``
    ('rumoca' or 'omc') if it is missing or was built by the other tool."""
    from kaplantools.fmu.build import build_fmu
    from kaplantools.fmu.provenance import built_with
    from kaplantools.fmu.simulate import simulate_fmu

    def run(model: str, stop_time: float, interval: float,
            start_values: Mapping[str, float], outputs: Sequence[str]) -> Trajectories:
        fmu = fmu_dir / f"{short_name(model)}.fmu"
        if not fmu.is_file() or built_with(fmu) != tool:
            if not build_missing:
                raise FileNotFoundError(f"{model}: no FMU built with {tool} at {fmu}")
            build_fmu(model, fmu_dir, tool=tool)
        return simulate_fmu(fmu, stop_time, output_interval=interval,
                            start_values=dict(start_values), outputs=list(outputs))

    return run
