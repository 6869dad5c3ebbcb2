"""Governor design of one unit: Kundur's temporary-droop settings, the linear loop's margins and responses."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from kaplantools.governor.linear import (BodeData, LoopParameters, Margins, StepResponse, bode_data, load_step_response,
                                         margins, open_loop, steady_speed_deviation)
from kaplantools.governor.tuning import TemporaryDroopSettings, temporary_droop_settings

#: Grid (rated) frequency [Hz] that converts the per-unit speed deviation into Hz.
F_RATED: float = 50.0


@dataclass(frozen=True)
class PlantData:
    """The unit and governor data the rule does not set (HYGOV names; defaults: typical HYGOV data)."""

    R: float = 0.05
    """Permanent droop [pu]."""
    Tg: float = 0.5
    """Gate servo time constant [s]."""
    Tf: float = 0.05
    """Speed filter time constant [s]."""
    At: float = 1.0
    """Turbine gain [pu power / pu flow]."""
    q0: float = 1.0
    """Flow at the operating point [pu]."""
    qNL: float = 0.0
    """No-load flow [pu]."""
    D: float = 0.0
    """Damping of rotor and load [pu power / pu speed]."""
    droop_on_gate: bool = False
    """Permanent droop from the gate position (DroopPIDGovernor) instead of the gate setpoint (HYGOV)."""
    dP: float = 0.1
    """Load step [pu of rating]."""
    stop_time: float = 100.0
    """Length of the step response [s]."""


@dataclass(frozen=True)
class GovernorDesign:
    """Settings, loop, margins and responses of :func:`design_governor`."""

    settings: TemporaryDroopSettings
    loop: LoopParameters
    plant: PlantData
    margins: Margins
    bode: BodeData = field(repr=False)
    step: StepResponse = field(repr=False)
    steady_dw: float
    """Closed-form steady speed deviation -dP/(At/R + D) [pu]."""

    @property
    def nadir_dw(self) -> float:
        """Lowest speed deviation after the load step [pu]."""
        return float(np.min(self.step.dw))

    def settling_time(self, band: float = 0.02) -> float:
        """Time [s] after which dw stays within ``band`` of the largest excursion around its final value."""
        return settling_time(self.step.time, self.step.dw, self.steady_dw, band)

    def to_dict(self) -> dict[str, Any]:
        m = self.margins
        return {
            "settings": self.settings.to_dict(),
            "plant": {k: getattr(self.plant, k) for k in self.plant.__dataclass_fields__},
            "margins": {"phase_margin_deg": m.phase_margin_deg, "gain_margin": _finite(m.gain_margin),
                        "gain_margin_db": _finite(m.gain_margin_db), "crossover_rad_per_s": m.crossover_rad_per_s,
                        "phase_crossover_rad_per_s": _finite(m.phase_crossover_rad_per_s),
                        "stability_margin": m.stability_margin},
            "load_step": {"dP_pu": self.plant.dP, "nadir_dw_pu": self.nadir_dw, "nadir_Hz": self.nadir_dw * F_RATED,
                          "steady_dw_pu": self.steady_dw, "final_dw_pu": float(self.step.dw[-1]),
                          "settling_time_2pc_s": _finite(self.settling_time())},
        }


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def settling_time(time: np.ndarray, values: np.ndarray, final: float, band: float = 0.02) -> float:
    """First time after which ``values`` stays within band*max|values - final| of ``final`` (inf if never)."""
    error = np.abs(np.asarray(values) - final)
    limit = band * float(np.max(error))
    outside = np.nonzero(error > limit)[0]
    if outside.size == 0:
        return float(time[0])
    if outside[-1] == len(time) - 1:
        return math.inf
    return float(time[outside[-1] + 1])


def design_governor(Tw: float, H: float, plant: PlantData = PlantData()) -> GovernorDesign:
    """Kundur's settings for (Tw, H), then the HYGOV loop with them: margins, Bode data and the load step.

    Raises :class:`kaplantools.governor.tuning.TuningRuleError` where the rule refuses (Tw, H).
    """
    settings = temporary_droop_settings(Tw, H)
    loop = LoopParameters(H=H, Tw=Tw, r=settings.Rt, Tr=settings.Tr, R=plant.R, Tg=plant.Tg, Tf=plant.Tf,
                          At=plant.At, q0=plant.q0, qNL=plant.qNL, D=plant.D,
                          droop_on_gate=plant.droop_on_gate)
    L = open_loop(loop)
    return GovernorDesign(settings=settings, loop=loop, plant=plant, margins=margins(L), bode=bode_data(L),
                          step=load_step_response(loop, plant.dP, plant.stop_time),
                          steady_dw=steady_speed_deviation(loop, plant.dP))


TABLE_COLUMNS: tuple[tuple[str, str], ...] = (
    ("Tw [s]", "Tw"), ("H [s]", "H"), ("Tm [s]", "Tm"), ("Rt [pu]", "Rt"), ("Tr [s]", "Tr"),
    ("Kp [pu/pu]", "Kp"), ("Ki [1/s]", "Ki"), ("phase margin [deg]", "pm"), ("gain margin [-]", "gm"),
    ("crossover [rad/s]", "wc"))


def table_row(design: GovernorDesign) -> dict[str, float]:
    s, m = design.settings, design.margins
    return {"Tw": s.Tw, "H": s.H, "Tm": s.Tm, "Rt": s.Rt, "Tr": s.Tr, "Kp": s.Kp, "Ki": s.Ki,
            "pm": m.phase_margin_deg, "gm": m.gain_margin, "wc": m.crossover_rad_per_s}


def tuning_table_markdown(designs: list[GovernorDesign]) -> str:
    """The tuning table (one row per design) as a markdown table."""
    lines = ["| " + " | ".join(h for h, _ in TABLE_COLUMNS) + " |", "|" + "---|" * len(TABLE_COLUMNS)]
    for design in designs:
        row = table_row(design)
        lines.append("| " + " | ".join(_fmt(row[k]) for _, k in TABLE_COLUMNS) + " |")
    return "\n".join(lines)


def tuning_table_text(designs: list[GovernorDesign]) -> str:
    """The tuning table as aligned plain text."""
    widths = [max(len(h), 9) for h, _ in TABLE_COLUMNS]
    lines = ["  ".join(h.rjust(w) for (h, _), w in zip(TABLE_COLUMNS, widths))]
    for design in designs:
        row = table_row(design)
        lines.append("  ".join(_fmt(row[k]).rjust(w) for (_, k), w in zip(TABLE_COLUMNS, widths)))
    return "\n".join(lines)


def _fmt(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:.4g}"
