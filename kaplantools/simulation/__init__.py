"""Running a model and holding its results: rumoca's native simulator, simulator back ends
with one signature, and the one result type every simulator returns.

- :mod:`.native`: compile and simulate with rumoca 0.10.2 (``simulate_native``, ``simulate_compiled``).
- :mod:`.simulators`: ``native_simulator`` and ``fmu_simulator`` behind one call signature.
- :mod:`.trajectories`: ``Trajectories`` (time and named signals) and response-time helpers.

The names below are imported from their modules on first use (:mod:`kaplantools.lazy`)."""
from __future__ import annotations

from kaplantools.lazy import lazy_exports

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

__all__, __getattr__ = lazy_exports(__name__, _EXPORTS)
