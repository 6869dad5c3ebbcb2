"""Running a model and holding its results: rumoca's native simulator, simulator back ends
with one signature, and the one result type every simulator returns.

- :mod:`.native`: compile and simulate with rumoca 0.10.2 (``simulate_native``, ``simulate_compiled``).
- :mod:`.simulators`: ``native_simulator`` and ``fmu_simulator`` behind one call signature.
- :mod:`.trajectories`: ``Trajectories`` (time and named signals) and response-time helpers.

The names below are imported from their modules on first use, so that importing one
module of this package does not load the others."""
from __future__ import annotations

import importlib
from typing import Any

_EXPORTS: dict[str, str] = {
    "NativeSimulationError": ".native",
    "compile_model": ".native",
    "simulate_native": ".native",
    "simulate_compiled": ".native",
    "native_simulator": ".simulators",
    "fmu_simulator": ".simulators",
    "Trajectories": ".trajectories",
    "time_to_fraction": ".trajectories",
    "time_to_extremum_fraction": ".trajectories",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name], __name__), name)
