"""Report section of the double-regulated Kaplan unit: efficiency curves and the double-regulation step."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from kaplantools.simulation.trajectories import Simulator, Trajectories  # noqa: E402
from kaplantools.turbine.cam import derive_cam  # noqa: E402
from kaplantools.turbine.hillchart import default_hill_chart  # noqa: E402
from kaplantools.turbine.performance import efficiency_curves  # noqa: E402
from kaplantools.turbine.reference import reference_unit  # noqa: E402

CURVE_MODEL = "KaplanHydro.Examples.KaplanEfficiencyCurve"
STEP_MODEL = "KaplanHydro.Examples.DoubleRegulationStep"
TABLE_FRACTIONS = (0.3, 0.5, 0.7, 1.0)


def run_kaplan_study(run: Simulator) -> dict[str, Trajectories]:
    return {
        "curve": run(CURVE_MODEL, 300.0, 0.5, {}, ["turbine.eta", "Q_relative", "sweep"]),
        "step": run(STEP_MODEL, 150.0, 0.1, {}, ["turbine.eta", "turbine.P_shaft", "gateServo.x", "bladeServo.x",
                                                   "combinator.blade"]),
    }


def efficiency_table(curve: Trajectories) -> dict[str, list[float]]:
    """Efficiency at TABLE_FRACTIONS of the rated flow from the simulated sweeps, and from the chart."""
    eta, q, sweep = (np.asarray(curve[n]) for n in ("turbine.eta", "Q_relative", "sweep"))
    out: dict[str, list[float]] = {"fraction": list(TABLE_FRACTIONS)}
    for key, k in (("kaplan", 1), ("propeller", 2)):
        sel = sweep == k
        order = np.argsort(q[sel])
        out[key] = [float(np.interp(f, q[sel][order], eta[sel][order])) for f in TABLE_FRACTIONS]
    unit = reference_unit()
    chart = default_hill_chart()
    ref = efficiency_curves(chart, derive_cam(chart, unit.n_r, unit.D, unit.H_r), unit.n_r, unit.D, unit.H_r,
                            unit.Q_r, TABLE_FRACTIONS)
    out["kaplan_chart"] = [float(v) for v in ref["kaplan"]]
    out["propeller_chart"] = [float(v) for v in ref["propeller"]]
    return out


def write_kaplan_figures(results: dict[str, Trajectories], out_dir: Path) -> list[Path]:
    curve, step = results["curve"], results["step"]
    eta, q, sweep = (np.asarray(curve[n]) for n in ("turbine.eta", "Q_relative", "sweep"))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, label in ((1, "Kaplan, on cam"), (2, "propeller, blades fixed at b = 0.84"), (3, "fixed gate 0.7, blades swept")):
        sel = (sweep == k) & (eta > 0)
        ax.plot(q[sel], eta[sel], label=label)
    ax.set_xlabel("flow Q / Q_r [-]")
    ax.set_ylabel("efficiency [-]")
    ax.set_ylim(0.3, 1.0)
    ax.set_title("Reference Kaplan unit at 20 m and grid speed")
    ax.grid(True)
    ax.legend()
    paths = [out_dir / "fig_kaplan_efficiency.png"]
    fig.tight_layout()
    fig.savefig(paths[0], dpi=110)
    plt.close(fig)

    t = np.asarray(step.time)
    fig, axes = plt.subplots(3, 1, figsize=(6.4, 7.0), sharex=True)
    axes[0].plot(t, step["gateServo.x"], label="gate y")
    axes[0].plot(t, step["combinator.blade"], "--", label="blade command (cam)")
    axes[0].plot(t, step["bladeServo.x"], label="blade b")
    axes[0].set_ylabel("opening [-]")
    axes[0].legend()
    axes[1].plot(t, np.asarray(step["turbine.P_shaft"]) / 1e6)
    axes[1].set_ylabel("shaft power [MW]")
    axes[2].plot(t, step["turbine.eta"])
    axes[2].set_ylabel("efficiency [-]")
    axes[2].set_xlabel("time [s]")
    for a in axes:
        a.grid(True)
    axes[0].set_title("Double regulation: gate step 0.6 -> 0.7, blades through cam and servo")
    paths.append(out_dir / "fig_kaplan_double_regulation.png")
    fig.tight_layout()
    fig.savefig(paths[1], dpi=110)
    plt.close(fig)
    return paths


def kaplan_markdown(results: dict[str, Trajectories], figures: list[Path]) -> str:
    table = efficiency_table(results["curve"])
    step = results["step"]
    eta = np.asarray(step["turbine.eta"])
    t = np.asarray(step.time)
    lines = ["## Double-regulated Kaplan unit (reference unit, default hill chart)", "",
             "| flow / rated | on-cam Kaplan | propeller | on-cam (chart) | propeller (chart) |",
             "|---|---|---|---|---|"]
    for i, f in enumerate(table["fraction"]):
        lines.append(f"| {f:.0%} | {table['kaplan'][i]:.3f} | {table['propeller'][i]:.3f} | "
                     f"{table['kaplan_chart'][i]:.3f} | {table['propeller_chart'][i]:.3f} |")
    after = t > 20.0
    lines += ["", f"Double-regulation step: efficiency {eta[np.argmin(np.abs(t - 19.0))]:.4f} before the step, "
              f"minimum {eta[after].min():.4f} while the blades lag, {eta[-1]:.4f} at the end.", ""]
    lines += [f"![{p.stem}]({p.name})" for p in figures]
    return "\n".join(lines)
