"""The waterway chapter of the main report: water hammer, surge tank and rigid against elastic.

Runs the three waterway examples through a simulator back end (rumoca's native simulator by
default: on this branch the FMU route does not yet compile the arrays of ElasticPenstock), compares
them with the closed forms of :mod:`kaplantools.study.hydraulics`, draws the figures and writes the
chapter's markdown.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from kaplantools.simulation.trajectories import Simulator, Trajectories  # noqa: E402
from kaplantools.study.hydraulics import (  # noqa: E402
    crossing_time, joukowsky_rise, surge_amplitude, surge_period, upward_crossings)

WATER_HAMMER = "KaplanHydro.Examples.WaterHammer"
SURGE_TANK = "KaplanHydro.Examples.SurgeTankOscillation"
GATE_STEP_ELASTIC = "KaplanHydro.Examples.GateStepElastic"
RHO, G = 1000.0, 9.8  # KaplanHydro.Environment defaults (thesis table 3.1)

#: Parameters passed to the water-hammer example, so that the closed forms use exactly what ran.
HAMMER = {"H0": 300.0, "L": 600.0, "a": 1000.0, "v0": 2.0, "T_c": 0.3, "t_close": 0.1}
HAMMER_CELLS = 20  # WaterHammer.mo: penstock(N=20)
#: Parameters passed to the surge-tank example.
SURGE = {"H0": 50.0, "L_tunnel": 2000.0, "A_tunnel": 20.0, "A_shaft": 200.0, "Q0": 40.0, "T_c": 5.0, "t_close": 10.0}
SURGE_RESERVOIR_AREA = 1e6  # SurgeTankOscillation.mo: dam(A=1e6)


@dataclass(frozen=True)
class Check:
    """One closed-form check: what was measured against what the closed form gives."""

    name: str
    closed_form: str
    expected: float
    measured: float
    unit: str
    tolerance: float

    @property
    def deviation(self) -> float:
        return self.measured / self.expected - 1.0

    @property
    def passed(self) -> bool:
        return abs(self.deviation) <= self.tolerance

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "closed_form": self.closed_form, "expected": self.expected,
                "measured": self.measured, "unit": self.unit, "deviation": self.deviation,
                "tolerance": self.tolerance, "passed": self.passed}


@dataclass(frozen=True)
class WaterwayStudy:
    hammer: Trajectories
    surge: Trajectories
    gate_step: Trajectories
    checks: list[Check]


def run_waterway_study(simulate: Simulator) -> WaterwayStudy:
    """Run the three examples with ``simulate`` and evaluate the closed-form checks."""
    n = HAMMER_CELLS
    hammer = simulate(WATER_HAMMER, 10.0, 0.002, HAMMER, [f"penstock.p[{n}]", f"penstock.p[{n // 2}]"])
    surge = simulate(SURGE_TANK, 600.0, 0.1, SURGE, ["surgeTank.h", "tunnel.Q", "valve.Q"])
    gate_step = simulate(GATE_STEP_ELASTIC, 60.0, 0.02, {},
                         ["gate.port_a.p", "penstockElastic.p[20]", "penstock.Q", "penstockElastic.Q"])
    return WaterwayStudy(hammer, surge, gate_step, hammer_checks(hammer) + surge_checks(surge))


def _rise(run: Trajectories, cell: int) -> np.ndarray:
    p = run[f"penstock.p[{cell}]"]
    return p - p[0]


def hammer_checks(run: Trajectories) -> list[Check]:
    length, a, v0, t0 = HAMMER["L"], HAMMER["a"], HAMMER["v0"], HAMMER["t_close"]
    n = HAMMER_CELLS
    jump = joukowsky_rise(RHO, a, v0)
    valve, mid = _rise(run, n), _rise(run, n // 2)
    t = run.time
    peak = float(np.max(valve[t < t0 + 2 * length / a]))
    t_half = crossing_time(t, valve, jump / 2, t0)
    arrival = crossing_time(t, mid, jump / 2, t0) - t_half
    back = crossing_time(t, valve, jump / 2, t_half + 0.05, rising=False) - crossing_time(t, valve, jump / 4, t0)
    ups = upward_crossings(t, mid, jump / 2, t0)
    return [
        Check("Joukowsky peak rise at the valve", "rho*a*v0", jump, peak, "Pa", 0.03),
        Check("front travel valve -> mid-pipe (half amplitude)", "L/(2a)", length / (2 * a), arrival, "s", 0.02),
        Check("reflection back at the valve", "2L/a", 2 * length / a, back, "s", 0.02),
        Check("period of the pressure oscillation (mid-pipe)", "4L/a", 4 * length / a, ups[1] - ups[0], "s", 0.02),
    ]


def surge_checks(run: Trajectories) -> list[Check]:
    length, a_t, a_s = SURGE["L_tunnel"], SURGE["A_tunnel"], SURGE["A_shaft"]
    v0, h0 = SURGE["Q0"] / a_t, SURGE["H0"]
    period = surge_period(length, a_t, a_s, G)
    ups = upward_crossings(run.time, run["surgeTank.h"], h0, SURGE["t_close"] + SURGE["T_c"])
    return [
        Check("surge-tank period", "2*pi*sqrt(L*A_s/(g*A_t))", period, ups[1] - ups[0], "s", 0.02),
        Check("surge-tank amplitude", "v0*sqrt(L*A_t/(g*A_s))", surge_amplitude(length, a_t, a_s, G, v0),
              float(np.max(run["surgeTank.h"]) - h0), "m", 0.02),
    ]


def write_waterway_figures(study: WaterwayStudy, out_dir: Path) -> list[Path]:
    """waterway_hammer.png, waterway_surge.png, waterway_rigid_elastic.png in ``out_dir``."""
    paths = []
    n = HAMMER_CELLS
    fig, ax = plt.subplots(figsize=(7, 4))
    h = study.hammer
    p0 = h[f"penstock.p[{n}]"][0]
    ax.plot(h.time, h[f"penstock.p[{n}]"] / 1e6, label="pressure at the valve")
    ax.plot(h.time, h[f"penstock.p[{n // 2}]"] / 1e6, label="pressure at mid-pipe", alpha=0.7)
    jump = joukowsky_rise(RHO, HAMMER["a"], HAMMER["v0"])
    ax.axhline((p0 + jump) / 1e6, color="k", ls="--", lw=1, label="Joukowsky p0 + rho*a*v0")
    ax.axhline((p0 - jump) / 1e6, color="k", ls=":", lw=1, label="p0 - rho*a*v0")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("absolute pressure [MPa]")
    ax.set_title(f"WaterHammer: valve closes in {HAMMER['T_c']} s (2L/a = {2 * HAMMER['L'] / HAMMER['a']:.1f} s)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    paths.append(_save(fig, out_dir / "waterway_hammer.png"))

    fig, ax = plt.subplots(figsize=(7, 4))
    s = study.surge
    ax.plot(s.time, s["surgeTank.h"], label="surge-tank level")
    period = surge_period(SURGE["L_tunnel"], SURGE["A_tunnel"], SURGE["A_shaft"], G)
    start = upward_crossings(s.time, s["surgeTank.h"], SURGE["H0"], SURGE["t_close"] + SURGE["T_c"])[0]
    for k in range(int((s.time[-1] - start) / period) + 1):
        ax.axvline(start + k * period, color="k", ls="--", lw=1,
                   label="closed-form period 2*pi*sqrt(L*A_s/(g*A_t))" if k == 0 else None)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("level above the junction [m]")
    ax.set_title(f"SurgeTankOscillation: T = {period:.1f} s (closed form)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    paths.append(_save(fig, out_dir / "waterway_surge.png"))

    fig, (ax_p, ax_q) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    g = study.gate_step
    ax_p.plot(g.time, g["gate.port_a.p"] / 1e3, label="rigid Penstock")
    ax_p.plot(g.time, g["penstockElastic.p[20]"] / 1e3, label="ElasticPenstock (a = 1000 m/s)", alpha=0.8)
    ax_p.set_ylabel("pressure at the gate [kPa]")
    ax_q.plot(g.time, g["penstock.Q"], label="rigid Penstock")
    ax_q.plot(g.time, g["penstockElastic.Q"], label="ElasticPenstock, inlet", alpha=0.8)
    ax_q.set_ylabel("penstock flow [m3/s]")
    ax_q.set_xlabel("time [s]")
    for ax in (ax_p, ax_q):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("GateStepElastic: gate step of 0.1 rad at t = 10 s, rigid against elastic")
    paths.append(_save(fig, out_dir / "waterway_rigid_elastic.png"))
    return paths


def _save(fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def waterway_numbers(study: WaterwayStudy) -> dict[str, Any]:
    g = study.gate_step
    before = g.time < 10.0  # GateStepElastic.t_step
    after = (g.time > 10.0) & (g.time < 10.5)
    rigid, elastic = g["gate.port_a.p"], g["penstockElastic.p[20]"]
    return {
        "checks": [c.to_dict() for c in study.checks],
        "gate_step_rigid_pressure_jump_Pa": float(np.max(rigid[after]) - rigid[before][-1]),
        "gate_step_elastic_pressure_jump_Pa": float(np.max(elastic[after]) - elastic[before][-1]),
        "gate_step_max_pressure_gap_Pa": float(np.max(np.abs(elastic - rigid))),
    }


def waterway_markdown(study: WaterwayStudy, figures: list[Path]) -> str:
    lines = ["# Elastic waterway: water hammer, surge tank, rigid against elastic", "",
             "KaplanHydro.Examples.WaterHammer (H0 = 300 m, L = 600 m, a = 1000 m/s, v0 = 2 m/s, valve closing "
             "linearly in 0.3 s, ElasticPenstock with N = 20), SurgeTankOscillation (frictionless tunnel "
             "2000 m x 20 m2, shaft 200 m2, v0 = 2 m/s) and GateStepElastic (the thesis plant at 6 m with the "
             "rigid and an elastic penstock side by side), against the closed forms of frictionless hydraulics.",
             "", "| check | closed form | expected | measured | deviation | within |", "|---|---|---|---|---|---|"]
    for c in study.checks:
        lines.append(f"| {c.name} | {c.closed_form} | {_fmt(c.expected, c.unit)} | {_fmt(c.measured, c.unit)} | "
                     f"{c.deviation:+.2%} | {'yes' if c.passed else '**no**'} (±{c.tolerance:.0%}) |")
    lines.append("")
    for fig in figures:
        lines += [f"![{fig.stem}]({fig.name})", ""]
    numbers = waterway_numbers(study)
    lines += [f"At the gate step the rigid column's pressure at the gate jumps at once by "
              f"{numbers['gate_step_rigid_pressure_jump_Pa'] / 1e3:.2f} kPa; the elastic column's first rises by "
              f"{numbers['gate_step_elastic_pressure_jump_Pa'] / 1e3:.2f} kPa (the step's water hammer) and then "
              f"rings about the rigid response with the period 4L/a = 4 s, damped by the pipe friction; the largest "
              f"difference between the two is {numbers['gate_step_max_pressure_gap_Pa'] / 1e3:.2f} kPa. The thesis's "
              f"gate changes its loss by little, so for its slow level dynamics the rigid penstock is adequate.", ""]
    return "\n".join(lines)


def _fmt(value: float, unit: str) -> str:
    if unit == "Pa":
        return f"{value / 1e6:.4f} MPa"
    return f"{value:.4g} {unit}"

