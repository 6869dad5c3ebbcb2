"""The run-of-river chapter of the main report: the flood passage of ``Examples.RunOfRiverPlant`` and the plant
characteristic of the same plant (kaplantools.plant).

The flood passage is two simulated days of the example (its own experiment is the first hour only) on the
project's FMU route: rumoca's native simulator does not get through the two days (docs/run-of-river.md). The
chapter reads the pond level against its set-point and band, the inflow, the units' and gates' flows, the
plant's power and the units generating, and tabulates what the plant's tests check (tests/test_run_of_river_plant.py).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from kaplantools.outputs import atomic_path  # noqa: E402
from kaplantools.plant.characteristic import Plant, Point, characteristic  # noqa: E402
from kaplantools.plant.output import write_characteristic  # noqa: E402
from kaplantools.simulation.trajectories import Simulator, Trajectories  # noqa: E402

RUN_OF_RIVER_PLANT = "KaplanHydro.Examples.RunOfRiverPlant"
#: Two days (the flood passage) at a 60 s output interval; RunOfRiverPlant.mo documents the horizon.
STOP_TIME, INTERVAL = 172800.0, 60.0
#: RunOfRiverPlant.mo's band half width [m] and the start of the trip of unit 2 [s].
BAND, T_TRIP = 0.1, 72000.0
OUTPUTS = ("pond.level", "level.z_set", "Q_inflow", "Q_turbines", "Q_spill", "Q_outflow", "P_plant", "n_generating",
           "level.Q_out", "capacity")
#: The example's plant for the characteristic: its rating curve 78 m + 0.11*Q^0.5 at the normal pond level 100 m.
EXAMPLE_PLANT = Plant(n_units=3, z_pond=100.0, z0=78.0, c=0.11, b=0.5)


@dataclass(frozen=True)
class FloodPassage:
    run: Trajectories
    characteristic: tuple[Point, ...]

    @property
    def largest_deviation(self) -> float:
        """Largest |level - set-point| over the two days [m]."""
        return float(np.max(np.abs(self.run["pond.level"] - self.run["level.z_set"])))

    def to_dict(self) -> dict[str, Any]:
        r = self.run
        return {"stop_time_s": STOP_TIME, "output_interval_s": INTERVAL,
                "largest_level_deviation_m": self.largest_deviation,
                "peak_inflow_m3_s": float(np.max(r["Q_inflow"])),
                "peak_spill_m3_s": float(np.max(r["Q_spill"])),
                "peak_power_MW": float(np.max(r["P_plant"])) / 1e6,
                "energy_MWh": float(np.trapezoid(r["P_plant"], r.time)) / 3.6e9,
                "largest_units_generating": int(round(float(np.max(r["n_generating"])))),
                "characteristic_capacity_m3_s": max(p.Q for p in self.characteristic),
                "characteristic_eta_range": [min(p.eta for p in self.characteristic),
                                             max(p.eta for p in self.characteristic)]}


def run_ror_study(simulate: Simulator, n_points: int = 60) -> FloodPassage:
    run = simulate(RUN_OF_RIVER_PLANT, STOP_TIME, INTERVAL, {}, list(OUTPUTS))
    return FloodPassage(run, tuple(characteristic(EXAMPLE_PLANT, n_points)))


def write_ror_figures(study: FloodPassage, out_dir: Path) -> list[Path]:
    """ror_flood_passage.png and the plant characteristic (plant_characteristic.csv/.png) in ``out_dir``."""
    r = study.run
    hours = r.time / 3600.0
    fig, (ax_z, ax_q, ax_p) = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    ax_z.plot(hours, r["pond.level"], label="pond level")
    ax_z.plot(hours, r["level.z_set"], "--", label="set-point")
    ax_z.fill_between(hours, r["level.z_set"] - BAND, r["level.z_set"] + BAND, alpha=0.2, label="±0.1 m band")
    ax_z.set_ylabel("level [m a.s.l.]")
    ax_z.set_title("RunOfRiverPlant: a two-day flood, unit 2 trips at 20 h")
    ax_z.legend(fontsize=8)
    ax_q.plot(hours, r["Q_inflow"], label="inflow")
    ax_q.plot(hours, r["Q_turbines"], label="units")
    ax_q.plot(hours, r["Q_spill"], label="gates")
    ax_q.plot(hours, r["Q_outflow"], ":", label="total outflow")
    ax_q.set_ylabel("discharge [m³/s]")
    ax_q.legend(fontsize=8)
    ax_p.plot(hours, r["P_plant"] / 1e6, label="plant power")
    ax_p.set_ylabel("power [MW]")
    ax_n = ax_p.twinx()
    ax_n.step(hours, r["n_generating"], where="post", color="tab:red", label="units generating")
    ax_n.set_ylabel("units generating [-]")
    ax_n.set_ylim(-0.2, 3.5)
    ax_p.set_xlabel("time [h]")
    for ax in (ax_z, ax_q, ax_p):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    path = out_dir / "ror_flood_passage.png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)
    return [path] + write_characteristic(study.characteristic, out_dir)


def ror_numbers(study: FloodPassage) -> dict[str, Any]:
    return study.to_dict()


def ror_markdown(study: FloodPassage, figures: list[Path]) -> str:
    n = study.to_dict()
    lines = ["# Run-of-river plant: a flood passage and the plant characteristic", "",
             "KaplanHydro.Examples.RunOfRiverPlant: three reference Kaplan units, a 2 km² pond (stage–storage "
             "table), the tailwater on the rating curve 78 m + 0.11·Q^0.5, two radial gates, a residual flow of "
             "20 m³/s and a ramp limit of 0.1 m³/s per second on the commanded outflow. The inflow rises from "
             "300 m³/s to 1000 m³/s (about twice the units' capacity) at 18 h and falls over the two days; unit 2 "
             "trips at 20 h. Two days on the project's FMU route (fmpy, CVode), 60 s output interval.", "",
             "| quantity | value |", "|---|---|",
             f"| largest \\|level − set-point\\| [m] | {n['largest_level_deviation_m']:.3f} |",
             f"| peak inflow [m³/s] | {n['peak_inflow_m3_s']:.0f} |",
             f"| peak spill [m³/s] | {n['peak_spill_m3_s']:.0f} |",
             f"| peak power [MW] | {n['peak_power_MW']:.1f} |",
             f"| energy over the two days [MWh] | {n['energy_MWh']:.0f} |",
             f"| most units generating at once | {n['largest_units_generating']} |", ""]
    lines += [f"![{p.stem}]({p.name})" for p in figures if p.stem == "ror_flood_passage"]
    lo, hi = n["characteristic_eta_range"]
    lines += ["", "## Plant characteristic", "",
              "The same plant at the normal pond level (kaplantools.plant, scripts/plant_characteristic.py): for "
              "each plant discharge the dispatcher's count and split of the largest power, each unit at its own "
              "net head. The plant passes up to about "
              f"{n['characteristic_capacity_m3_s']:.0f} m³/s through the units at a plant efficiency of "
              f"{100 * lo:.1f}–{100 * hi:.1f} % (plant_characteristic.csv).", ""]
    lines += [f"![{p.stem}]({p.name})" for p in figures if p.stem == "plant_characteristic"]
    return "\n".join(lines)
