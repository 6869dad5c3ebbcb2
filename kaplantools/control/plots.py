"""Time-domain figures of the dam-level controller design (thesis Figs 4.3-4.4, 4.6-4.9).

Figures are built with the object API of matplotlib (no pyplot state), so they
work with any backend and in parallel test runs.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from kaplantools.control.experiments import ClosedLoopRun, StepIdentification

_HOUR = 3600.0


def plot_step_identification(step: StepIdentification) -> Figure:
    """Gate-angle step and level response with the identified and analytic first-order models."""
    fig = Figure(figsize=(7.5, 6.0))
    ax_u, ax_y = fig.subplots(2, 1, sharex=True)
    t_h = step.time / _HOUR
    ax_u.plot(t_h, step.delta, color="C0")
    ax_u.set_ylabel("Gate angle δ [rad]")
    ax_u.set_title(f"Gate-angle step of {step.delta_step:g} rad (cf. thesis Figs 4.3-4.4)")
    ax_u.grid(True, alpha=0.3)

    ax_y.plot(t_h, step.level, color="C0", label="simulated level")
    after = step.time >= step.t_step
    h0 = float(np.interp(step.t_step, step.time, step.level))
    tt = step.time[after] - step.t_step
    for model, style, name in (
        (step.identified, "--", "identified"),
        (step.analytic.model, ":", "analytic linearisation"),
    ):
        fit = h0 + model.k * step.delta_step * (1.0 - np.exp(-tt / model.tau))
        ax_y.plot(t_h[after], fit, style, label=f"{name}: k = {model.k:.4f} m/rad, τ = {model.tau:.0f} s")
    ax_y.axvline((step.t_step + step.identified.tau) / _HOUR, color="0.5", linewidth=0.8)
    ax_y.set_xlabel("Time t [h]")
    ax_y.set_ylabel("Dam level h [m]")
    ax_y.legend(loc="lower right", fontsize="small")
    ax_y.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_closed_loop(runs: Sequence[ClosedLoopRun], setpoint: float, limits: tuple[float, float], title: str) -> Figure:
    """Level (thesis Figs 4.6, 4.8) and controller output (Figs 4.7, 4.9) of several closed-loop runs."""
    if not runs:
        raise ValueError("no runs to plot")
    fig = Figure(figsize=(7.5, 6.5))
    ax_h, ax_d = fig.subplots(2, 1, sharex=True)
    for i, run in enumerate(runs):
        color = f"C{i}"
        t_h = run.time / _HOUR
        ax_h.plot(t_h, run.level, color=color, label=run.label)
        ax_d.plot(t_h, run.command, color=color, label=run.label)
    ax_h.axhline(setpoint, color="0.4", linewidth=0.8, linestyle="--")
    ax_h.axhspan(setpoint - 0.01, setpoint + 0.01, color="0.85", zorder=0)
    ax_h.set_ylabel("Dam level h [m]")
    ax_h.set_title(title)
    ax_h.legend(loc="lower right", fontsize="small")
    ax_h.grid(True, alpha=0.3)
    for limit in limits:
        ax_d.axhline(limit, color="C3", linewidth=0.8, linestyle=":")
    ax_d.set_xlabel("Time t [h]")
    ax_d.set_ylabel("Controller output δ [rad]")
    ax_d.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig
