"""Report section of the speed governors: tuning table, island load step, load rejection, HYGOV on a grid.

The tuning table is the linear design of :mod:`kaplantools.governor` (Kundur section 9.2) for the
reference unit and for Kundur's Tw = 2 s, H = 5 s. The three examples are simulated with the main
job's simulator when the library has them; which ones it has is decided from the library's files
(:func:`kaplantools.library.example_models`), and the section names every example it could not run.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from kaplantools.governor.design import GovernorDesign, design_governor, settling_time, tuning_table_markdown  # noqa: E402
from kaplantools.governor.figures import plot_bode  # noqa: E402
from kaplantools.library import example_models, experiment_annotation, short_name  # noqa: E402
from kaplantools.paths import LIBRARY_DIR  # noqa: E402
from kaplantools.simulation.trajectories import Simulator, Trajectories  # noqa: E402
from kaplantools.turbine.reference import reference_unit  # noqa: E402

ISLAND_MODEL = "KaplanHydro.Examples.IslandLoadStep"
REJECTION_MODEL = "KaplanHydro.Examples.LoadRejectionGoverned"
HYGOV_MODEL = "KaplanHydro.Examples.GridConnectedHYGOV"

#: Variables recorded per example.
OUTPUTS: dict[str, tuple[str, ...]] = {
    ISLAND_MODEL: ("generator.f", "generator.dw", "governor.gate", "turbine.P_shaft", "generator.P_el",
                   "load.t_step", "load.dP_step", "governor.Rp", "governor.g_start"),
    REJECTION_MODEL: ("generator.w", "n_pu", "dh_pu", "governor.gate", "bladeServo.x", "breaker.t_open"),
    HYGOV_MODEL: ("hygov.PMECH", "generator.w", "grid.delta", "hygov.At", "hygov.R", "dnref", "t_step"),
}

#: Rated angular velocity of the reference unit [rad/s] (3000/22 rpm), the per-unit base of the speed.
W_RATED: float = reference_unit().w_r
F_RATED: float = 50.0

#: The designs of the tuning table: (Tw [s], H [s]).
TUNING_CASES: tuple[tuple[float, float], ...] = ((2.0, 5.0), (round(reference_unit().Tw, 3), reference_unit().H_inertia))


@dataclass(frozen=True)
class GovernorStudy:
    designs: list[GovernorDesign]
    runs: dict[str, Trajectories] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    """Examples the library does not have (not simulated, named in the report)."""


def available_examples(package_dir: Path = LIBRARY_DIR) -> list[str]:
    examples = set(example_models(package_dir))
    return [m for m in OUTPUTS if m in examples]


def run_governor_study(run: Simulator, package_dir: Path = LIBRARY_DIR) -> GovernorStudy:
    """The tuning designs, and a run of each governor example the library has (at its experiment annotation)."""
    designs = [design_governor(Tw, H) for Tw, H in TUNING_CASES]
    have = available_examples(package_dir)
    runs = {}
    for model in have:
        experiment = experiment_annotation(model, package_dir)
        runs[model] = run(model, experiment["StopTime"], experiment["Interval"], {}, list(OUTPUTS[model]))
    return GovernorStudy(designs=designs, runs=runs, missing=[m for m in OUTPUTS if m not in have])


def _first(traj: Trajectories, name: str) -> float:
    return float(np.asarray(traj[name])[0])


def island_numbers(traj: Trajectories) -> dict[str, Any]:
    """Frequency before the step, nadir, final value, settling (2 % band) and the droop check of the governor.

    The DroopPIDGovernor's integrator drives its error -dw - Rp*(g - g_start) to zero, so at the end
    dw = -Rp*(g_end - g_start) exactly; the report gives both sides.
    """
    t = np.asarray(traj.time)
    f = np.asarray(traj["generator.f"])
    t_step = _first(traj, "load.t_step")
    after = t >= t_step
    f_before = float(f[~after][-1]) if (~after).any() else float(f[0])
    settle = settling_time(t[after], f[after], float(f[-1])) - t_step
    gate = np.asarray(traj["governor.gate"])
    droop = -_first(traj, "governor.Rp") * (float(gate[-1]) - _first(traj, "governor.g_start"))
    return {"t_step_s": t_step, "dP_step_W": _first(traj, "load.dP_step"), "f_before_Hz": f_before,
            "nadir_Hz": float(np.min(f[after])), "dip_Hz": f_before - float(np.min(f[after])),
            "final_Hz": float(f[-1]), "settling_time_2pc_s": settle if math.isfinite(settle) else None,
            "final_dw_pu": float(np.asarray(traj["generator.dw"])[-1]), "droop_dw_pu": droop,
            "gate_start": float(gate[0]), "gate_end": float(gate[-1])}


def rejection_numbers(traj: Trajectories) -> dict[str, Any]:
    """Largest speed [pu of the rated 14.28 rad/s] and largest turbine-inlet pressure rise [% of the static head]
    after the breaker opens (the example's n_pu = generator.w/w_r and dh_pu, the inlet pressure head over H_r, less 1)."""
    t = np.asarray(traj.time)
    n = np.asarray(traj["n_pu"])
    dh = np.asarray(traj["dh_pu"])
    gate, blade = np.asarray(traj["governor.gate"]), np.asarray(traj["bladeServo.x"])
    t_open = _first(traj, "breaker.t_open")
    closed = np.nonzero(gate <= max(float(gate.min()), 0.0) + 1e-3)[0]
    return {"t_open_s": t_open, "w_max_pu": float(np.max(n)), "t_w_max_s": float(t[np.argmax(n)]),
            "w_max_check_pu": float(np.max(np.asarray(traj["generator.w"]))) / W_RATED,
            "w_end_pu": float(n[-1]), "pressure_rise_max_pc": 100.0 * float(np.max(dh)),
            "t_pressure_max_s": float(t[np.argmax(dh)]), "pressure_rise_start_pc": 100.0 * float(dh[0]),
            "gate_start": float(gate[0]), "gate_end": float(gate[-1]), "t_gate_below_0.001_s": float(t[closed[0]]),
            "blade_start": float(blade[0]), "blade_end": float(blade[-1])}


def hygov_numbers(traj: Trajectories) -> dict[str, Any]:
    """PMECH before and after the speed-reference step, with the closed form At*dnref/R of its steady change."""
    pm = np.asarray(traj["hygov.PMECH"])
    w = np.asarray(traj["generator.w"]) / W_RATED
    delta = np.asarray(traj["grid.delta"])
    t = np.asarray(traj.time)
    before = t < _first(traj, "t_step")
    p0 = float(pm[before][-1]) if before.any() else float(pm[0])
    return {"t_step_s": _first(traj, "t_step"), "dnref_pu": _first(traj, "dnref"),
            "PMECH_start_pu": p0, "PMECH_end_pu": float(pm[-1]), "PMECH_min_pu": float(np.min(pm[~before])),
            "PMECH_max_pu": float(np.max(pm)),
            "dPMECH_closed_form_pu": _first(traj, "hygov.At") * _first(traj, "dnref") / _first(traj, "hygov.R"),
            "w_max_pu": float(np.max(w)), "w_min_pu": float(np.min(w)),
            "delta_start_rad": float(delta[0]), "delta_end_rad": float(delta[-1])}


NUMBERS = {ISLAND_MODEL: island_numbers, REJECTION_MODEL: rejection_numbers, HYGOV_MODEL: hygov_numbers}


def governor_numbers(study: GovernorStudy) -> dict[str, Any]:
    return {"tuning": [d.to_dict() for d in study.designs],
            "examples": {short_name(m): NUMBERS[m](traj) for m, traj in study.runs.items()},
            "not_in_library": [short_name(m) for m in study.missing]}


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _panels(traj: Trajectories, title: str, rows: Sequence[tuple[str, float, str]], path: Path) -> Path:
    t = np.asarray(traj.time)
    fig, axes = plt.subplots(len(rows), 1, figsize=(6.4, 2.3 * len(rows)), sharex=True)
    for ax, (name, scale, label) in zip(axes, rows):
        ax.plot(t, np.asarray(traj[name]) * scale)
        ax.set_ylabel(label)
        ax.grid(True)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    return _save(fig, path)


def write_governor_figures(study: GovernorStudy, out_dir: Path) -> list[Path]:
    paths = [plot_bode(study.designs, out_dir / "fig_governor_bode.png")]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for design in study.designs:
        s = design.settings
        ax.plot(design.step.time, F_RATED * design.step.dw, label=f"Tw = {s.Tw:g} s, H = {s.H:g} s")
    ax.set_xlabel("time after the load step [s]")
    ax.set_ylabel("frequency deviation [Hz]")
    ax.set_title(f"Linear HYGOV loop, load step {study.designs[0].plant.dP:g} pu, Kundur's settings")
    ax.grid(True)
    ax.legend()
    paths.append(_save(fig, out_dir / "fig_governor_linear_step.png"))
    runs = study.runs
    if ISLAND_MODEL in runs:
        paths.append(_panels(runs[ISLAND_MODEL], "Island load step: frequency dip and droop recovery",
                             [("generator.f", 1.0, "frequency [Hz]"), ("governor.gate", 1.0, "gate [-]"),
                              ("turbine.P_shaft", 1e-6, "shaft power [MW]")], out_dir / "fig_governor_island.png"))
    if REJECTION_MODEL in runs:
        paths.append(_panels(runs[REJECTION_MODEL], "Load rejection with governor: overspeed and pressure rise",
                             [("n_pu", 1.0, "speed [pu of 14.28 rad/s]"),
                              ("dh_pu", 100.0, "inlet pressure rise [% of H_r]"),
                              ("governor.gate", 1.0, "gate [-]"), ("bladeServo.x", 1.0, "blade [-]")],
                             out_dir / "fig_governor_load_rejection.png"))
    if HYGOV_MODEL in runs:
        paths.append(_panels(runs[HYGOV_MODEL], "HYGOV on an infinite bus",
                             [("hygov.PMECH", 1.0, "PMECH [pu]"), ("generator.w", 1.0 / W_RATED, "speed [pu]"),
                              ("grid.delta", 180.0 / math.pi, "rotor angle delta [deg]")],
                             out_dir / "fig_governor_hygov.png"))
    return paths


def governor_markdown(study: GovernorStudy, figures: list[Path]) -> str:
    numbers = governor_numbers(study)
    lines = ["## Speed governors: tuning, island load step, load rejection, HYGOV", "",
             "Temporary-droop settings by Kundur's rule (Power System Stability and Control, section 9.2: "
             "Rt = [2.3 - (Tw - 1)0.15]Tw/Tm, Tr = [5.0 - (Tw - 1)0.5]Tw, Tm = 2H), equivalent PI gains "
             "Kp = 1/Rt, Ki = 1/(Rt Tr), and the margins of the linearised HYGOV loop (R = "
             f"{study.designs[0].plant.R:g}, Tg = {study.designs[0].plant.Tg:g} s, Tf = {study.designs[0].plant.Tf:g} s, "
             "classical turbine (1 - Tw s)/(1 + Tw s/2), no load damping):", "",
             tuning_table_markdown(study.designs), ""]
    for design in study.designs:
        load = design.to_dict()["load_step"]
        lines.append(f"- Tw = {design.settings.Tw:g} s, H = {design.settings.H:g} s: linear load step "
                     f"{design.plant.dP:g} pu gives a nadir of {load['nadir_Hz']:+.3f} Hz and settles at "
                     f"{F_RATED * load['steady_dw_pu']:+.3f} Hz (droop -dP/(At/R + D)).")
    lines.append("")
    examples = numbers["examples"]
    if "IslandLoadStep" in examples:
        n = examples["IslandLoadStep"]
        settle = n["settling_time_2pc_s"]
        lines.append(f"Island load step ({n['dP_step_W'] / 1e6:.3g} MW at t = {n['t_step_s']:g} s): frequency "
                     f"{n['f_before_Hz']:.3f} Hz before, nadir {n['nadir_Hz']:.3f} Hz (dip {n['dip_Hz']:.3f} Hz), "
                     f"{n['final_Hz']:.3f} Hz at the end, settled (2 %) "
                     + ("never within the run" if settle is None else f"{settle:.1f} s after the step")
                     + f"; speed deviation at the end {n['final_dw_pu']:.5f} pu against the droop "
                     f"-Rp(g_end - g_start) = {n['droop_dw_pu']:.5f} pu.")
    if "LoadRejectionGoverned" in examples:
        n = examples["LoadRejectionGoverned"]
        lines.append(f"Load rejection (breaker opens at t = {n['t_open_s']:g} s): largest speed {n['w_max_pu']:.3f} pu "
                     f"of the rated 14.28 rad/s at t = {n['t_w_max_s']:.1f} s, {n['w_end_pu']:.3f} pu at the end; largest "
                     f"turbine-inlet pressure rise {n['pressure_rise_max_pc']:.1f} % of the static head at "
                     f"t = {n['t_pressure_max_s']:.2f} s; gate {n['gate_start']:.3f} -> {n['gate_end']:.3f} (within 0.001 "
                     f"of closed from t = {n['t_gate_below_0.001_s']:.1f} s), blade {n['blade_start']:.3f} -> {n['blade_end']:.3f}.")
    if "GridConnectedHYGOV" in examples:
        n = examples["GridConnectedHYGOV"]
        lines.append(f"HYGOV on an infinite bus, speed reference +{n['dnref_pu']:g} pu at t = {n['t_step_s']:g} s: PMECH "
                     f"{n['PMECH_start_pu']:.4f} -> {n['PMECH_end_pu']:.4f} pu (change {n['PMECH_end_pu'] - n['PMECH_start_pu']:.4f} pu "
                     f"against the closed form At*dnref/R = {n['dPMECH_closed_form_pu']:.4f} pu; lowest {n['PMECH_min_pu']:.4f} pu "
                     f"just after the step, the water column's inverse response), speed within [{n['w_min_pu']:.5f}, "
                     f"{n['w_max_pu']:.5f}] pu, rotor angle {n['delta_start_rad']:.4f} -> {n['delta_end_rad']:.4f} rad.")
    if numbers["not_in_library"]:
        lines.append("Not simulated, the library has no example " + ", ".join(f"`{m}`" for m in numbers["not_in_library"])
                     + " (decided from the library's Examples package).")
    lines.append("")
    lines += [f"![{p.stem}]({p.name})" for p in figures]
    return "\n".join(lines)
