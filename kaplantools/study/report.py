"""Figures, key numbers and the markdown report of the simulation study."""
from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from kaplantools.study.claims import Claim, level_response_time, torque_response_time  # noqa: E402
from kaplantools.study.experiments import EXPERIMENTS, Experiment, ExperimentResults  # noqa: E402
from kaplantools.simulation.trajectories import Trajectories  # noqa: E402

HOUR = 3600.0


def _figure_numbers(exp: Experiment) -> tuple[str, str | None]:
    """Thesis figure numbers of the level plot and the torque plot of an experiment."""
    numbers = exp.figures.replace("Figs ", "").replace("Fig. ", "").split("-")
    return numbers[0], numbers[1] if len(numbers) > 1 else None


def plot_experiment(exp: Experiment, runs: dict[str, Trajectories], out_dir: Path) -> list[Path]:
    """One PNG per thesis figure: dam level and turbine torque against time, all cases on one axis."""
    level_fig, torque_fig = _figure_numbers(exp)
    written: list[Path] = []
    if torque_fig is None:
        fig, (ax_h, ax_m) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
        panels = [(fig, ax_h, "dam.h", level_fig), (fig, ax_m, "turbine.M_in", level_fig)]
    else:
        fig_h, ax_h = plt.subplots(figsize=(7, 4))
        fig_m, ax_m = plt.subplots(figsize=(7, 4))
        panels = [(fig_h, ax_h, "dam.h", level_fig), (fig_m, ax_m, "turbine.M_in", torque_fig)]
    for _, ax, variable, _ in panels:
        for label, run in runs.items():
            scale = 1e-6 if variable == "turbine.M_in" else 1.0
            ax.plot(run.time / HOUR, run[variable] * scale, label=label)
        ax.set_ylabel("dam level h [m]" if variable == "dam.h" else "turbine torque M_in [MN·m]")
        ax.grid(True, alpha=0.3)
        ax.legend()
        ax.set_xlabel("time [h]")
    for fig, ax, variable, number in panels:
        quantity = "dam level" if variable == "dam.h" else "turbine torque"
        if torque_fig is None:
            fig.suptitle(f"Thesis Fig. {number}: {exp.title}")
        else:
            ax.set_title(f"Thesis Fig. {number}: {quantity}, {exp.title}")
    for fig, _, _, number in panels:
        path = out_dir / f"fig_{number.replace('.', '_')}.png"
        if path not in written:
            fig.tight_layout()
            fig.savefig(path, dpi=110)
            written.append(path)
    for fig in {id(p[0]): p[0] for p in panels}.values():
        plt.close(fig)
    return written


def key_numbers(run: Trajectories) -> dict[str, float]:
    """The numbers of one run that the report and results.json give."""
    h, m = run["dam.h"], run["turbine.M_in"]
    return {
        "h_start_m": float(h[0]), "h_min_m": float(np.min(h)), "h_end_m": float(h[-1]),
        "Q_end_m3_s": float(run["penstock.Q"][-1]),
        "M_in_start_Nm": float(m[0]), "M_in_min_Nm": float(np.min(m)), "M_in_end_Nm": float(m[-1]),
        "level_t63_s": level_response_time(run),
        "torque_t63_s": torque_response_time(run),
    }


def write_results_json(results: ExperimentResults, claims: Sequence[Claim], path: Path,
                       extra: dict[str, object]) -> None:
    data = {
        "experiments": {
            exp.key: {"section": exp.section, "figures": exp.figures, "title": exp.title,
                      "stop_time_s": exp.stop_time,
                      "cases": {label: key_numbers(run) for label, run in results[exp.key].items()}}
            for exp in EXPERIMENTS if exp.key in results
        },
        "claims": [c.to_dict() for c in claims],
        **extra,
    }
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")


def write_report(results: ExperimentResults, claims: Sequence[Claim], figures: dict[str, list[Path]],
                 path: Path, preamble: str, appendix: str = "") -> None:
    """``report.md``: per experiment its figures and a thesis-vs-model table."""
    lines = ["# KaplanHydro: the simulation study of thesis section 3.3", "", preamble, ""]
    for exp in EXPERIMENTS:
        if exp.key not in results:
            continue
        lines += [f"## §{exp.section} {exp.title} ({exp.figures})", ""]
        lines += ["| case | h(0) [m] | lowest h [m] | h(end) [m] | M_in(end) [MN·m] | level t63 [h] | torque t63 [s] |",
                  "|---|---|---|---|---|---|---|"]
        for label, run in results[exp.key].items():
            k = key_numbers(run)
            lines.append(f"| {label} | {k['h_start_m']:.2f} | {k['h_min_m']:.3f} | {k['h_end_m']:.3f} | "
                         f"{k['M_in_end_Nm'] / 1e6:.4f} | {k['level_t63_s'] / HOUR:.2f} | {k['torque_t63_s']:.0f} |")
        lines.append("")
        for fig in figures.get(exp.key, []):
            lines += [f"![{fig.stem}]({fig.name})", ""]
        lines += ["| thesis claims | the model gives | agrees |", "|---|---|---|"]
        for claim in claims:
            if claim.experiment == exp.key:
                lines.append(f"| {claim.thesis} | {claim.model} | {'yes' if claim.agrees else '**no**'} |")
        lines.append("")
    disagreements = [c for c in claims if not c.agrees]
    lines += ["## Where the model and the thesis disagree", ""]
    if disagreements:
        lines += [
            "The thesis's Dymola model is not fully specified (its turbine equations repeat the gate's, "
            "and its results cannot be reproduced from the printed equations and parameters); the library's "
            "equations are (see the class documentation of `KaplanHydro.Components`). The model "
            "disagrees with these claims:", ""]
        lines += [f"- §{next(e.section for e in EXPERIMENTS if e.key == c.experiment)}: {c.thesis} "
                  f"The model: {c.model}" for c in disagreements]
    else:
        lines.append("None.")
    lines.append("")
    if appendix:
        lines += [appendix, ""]
    path.write_text("\n".join(lines), encoding="utf-8")
