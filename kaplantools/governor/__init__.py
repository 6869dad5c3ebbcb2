"""Speed-governor tuning of a hydro unit (Kundur section 9.2) and its check on the linear loop and the FMU.

Pipeline: :mod:`.tuning` (temporary droop Rt, Tr from Tw and Tm = 2H; the HYGOV names and the equivalent
PI gains) → :mod:`.linear` (the HYGOV loop in python-control: margins, Bode data, load step) →
:mod:`.design` (both for one unit, and the tuning table) → :mod:`.island` (the island load step of the
library's example with the designed gains) → :mod:`.figures`.

The names below are imported from their modules on first use (:mod:`kaplantools.lazy`)."""
from __future__ import annotations

from kaplantools.lazy import lazy_exports

_EXPORTS: dict[str, str] = {
    "TemporaryDroopSettings": ".tuning",
    "TuningRuleError": ".tuning",
    "temporary_droop_settings": ".tuning",
    "LoopParameters": ".linear",
    "Margins": ".linear",
    "open_loop": ".linear",
    "load_disturbance": ".linear",
    "margins": ".linear",
    "steady_speed_deviation": ".linear",
    "load_step_response": ".linear",
    "bode_data": ".linear",
    "PlantData": ".design",
    "GovernorDesign": ".design",
    "design_governor": ".design",
    "tuning_table_markdown": ".design",
    "tuning_table_text": ".design",
    "IslandResult": ".island",
    "IslandModelMissing": ".island",
    "simulate_island": ".island",
    "governor_start_values": ".island",
    "tunable_simulator": ".island",
    "tunable_source": ".island",
    "settling_time": ".design",
    "plot_bode": ".figures",
    "plot_load_steps": ".figures",
}

__all__, __getattr__ = lazy_exports(__name__, _EXPORTS)
