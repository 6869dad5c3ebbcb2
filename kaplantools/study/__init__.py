"""The thesis's simulation study (section 3.3), the main job of ``scripts/reproduce.py``.

Pipeline: :mod:`.experiments` (the runs) → :mod:`.claims` (each thesis claim against the model's
numbers) → :mod:`.report` (figures, results.json, report.md) → :mod:`.run` (``reproduce``: all of it,
written through a staging folder). :mod:`.plant_equations` holds the closed-form steady state of the
thesis plant that claims, tests and the control identification compare with.

The names below are imported from their modules on first use (:mod:`kaplantools.lazy`)."""
from __future__ import annotations

from kaplantools.lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "EXPERIMENTS": ".experiments",
    "Experiment": ".experiments",
    "experiment": ".experiments",
    "run_experiments": ".experiments",
    "Claim": ".claims",
    "evaluate_claims": ".claims",
    "write_report": ".report",
    "write_results_json": ".report",
    "plot_experiment": ".report",
    "reproduce": ".run",
    "PlantParameters": ".plant_equations",
    "steady_flow": ".plant_equations",
    "steady_torque": ".plant_equations",
}

__all__, __getattr__ = lazy_exports(__name__, _EXPORTS)
