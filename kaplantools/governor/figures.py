"""Figures of the governor design: Bode of the open loop with its margins, and the load-step responses."""
from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from kaplantools.governor.design import F_RATED, GovernorDesign  # noqa: E402
from kaplantools.governor.island import IslandResult  # noqa: E402


def _label(design: GovernorDesign) -> str:
    s = design.settings
    return f"Tw = {s.Tw:g} s, H = {s.H:g} s (Rt = {s.Rt:.3g}, Tr = {s.Tr:.3g} s)"


def plot_bode(designs: Sequence[GovernorDesign], path: Path) -> Path:
    """|L| and arg L of each design, the gain crossover and the phase margin marked."""
    fig, (ax_mag, ax_phase) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    for i, design in enumerate(designs):
        b, m = design.bode, design.margins
        (line,) = ax_mag.loglog(b.omega, b.magnitude, label=_label(design))
        ax_phase.semilogx(b.omega, b.phase_deg, color=line.get_color())
        wc = m.crossover_rad_per_s
        if math.isfinite(wc):
            phase_at_wc = float(np.interp(np.log(wc), np.log(b.omega), b.phase_deg))
            ax_mag.plot([wc], [1.0], "o", color=line.get_color())
            ax_phase.vlines(wc, -180.0, phase_at_wc, color=line.get_color(), linestyles=":")
            ax_phase.annotate(f"PM = {m.phase_margin_deg:.1f} deg\nwc = {wc:.3g} rad/s", (wc, phase_at_wc),
                              textcoords="offset points", xytext=(8, 6 + 26 * i), fontsize=8, color=line.get_color())
        if math.isfinite(m.gain_margin) and math.isfinite(m.phase_crossover_rad_per_s):
            ax_mag.vlines(m.phase_crossover_rad_per_s, 1.0 / m.gain_margin, 1.0, color=line.get_color(),
                          linestyles="--")
            ax_mag.annotate(f"GM = {m.gain_margin:.2f} ({m.gain_margin_db:.1f} dB)",
                            (m.phase_crossover_rad_per_s, 1.0 / m.gain_margin), textcoords="offset points",
                            xytext=(6, -12 - 11 * i), fontsize=8, color=line.get_color())
    ax_mag.axhline(1.0, color="k", lw=0.6)
    ax_phase.axhline(-180.0, color="k", lw=0.6)
    ax_mag.set_ylabel("|L| [-]")
    ax_phase.set_ylabel("arg L [deg]")
    ax_phase.set_xlabel("angular frequency [rad/s]")
    ax_mag.set_title("Speed-governing loop L = governor * servo * turbine * rotor")
    for ax in (ax_mag, ax_phase):
        ax.grid(True, which="both", alpha=0.4)
    ax_mag.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_load_steps(designs: Sequence[GovernorDesign], path: Path, island: IslandResult | None = None) -> Path:
    """Frequency after the load step: the linear loop of each design and, if given, the FMU's island run."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for design in designs:
        ax.plot(design.step.time, F_RATED * design.step.dw,
                label=f"linear loop, dP = {design.plant.dP:g} pu, {_label(design)}")
        ax.axhline(F_RATED * design.steady_dw, ls=":", lw=0.8, color="grey")
    if island is not None:
        ax.plot(island.time - island.t_step, island.frequency - island.f_rated, "k--",
                label=f"FMU {island.model.rsplit('.', 1)[-1]}")
    ax.set_xlabel("time after the load step [s]")
    ax.set_ylabel("frequency deviation [Hz]")
    ax.set_title("Island load step (dotted: droop steady state -dP/(At/R + D))")
    ax.grid(True)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
