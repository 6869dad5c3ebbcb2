"""The dam-level control study of thesis chapter 4.

Pipeline: :mod:`.simulation` (test-bench variants on FMUs or natively) → :mod:`.identification`
(first-order model from a gate step, analytic linearisation) → :mod:`.experiments` (identification
and closed-loop runs) → :mod:`.design` (PI loop shaping, eqs 4.2–4.8) → :mod:`.plots` →
:mod:`.report` (``run_design_study``, figures and the report chapter).

The names below are imported from their modules on first use (:mod:`kaplantools.lazy`)."""
from __future__ import annotations

from kaplantools.lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "Backend": ".simulation",
    "ControlSimulationError": ".simulation",
    "simulate": ".simulation",
    "FirstOrderModel": ".identification",
    "Linearisation": ".identification",
    "identify_first_order": ".identification",
    "linearise_level_response": ".identification",
    "AntiWindup": ".experiments",
    "identify_gate_step": ".experiments",
    "run_dam_level_control": ".experiments",
    "PIParameters": ".design",
    "design_pi_loop_shaping": ".design",
    "analyse_loop": ".design",
    "run_design_study": ".report",
    "write_figures": ".report",
    "control_markdown": ".report",
}

__all__, __getattr__ = lazy_exports(__name__, _EXPORTS)
