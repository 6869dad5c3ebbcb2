"""The river chapter of the main report: a flood wave along the reach of ``Examples.FloodWaveReach`` and the
lower pond's level in ``Examples.CascadeOfTwoPlants`` with and without feedforward of the upper release.

Runs the examples through a simulator back end (rumoca's native simulator in the main job, as the
closed-form tests of tests/test_river.py do), reads the peak discharge and its time at the upper end and
at the 10, 20 and 30 km stations, the lower pond's largest deviation in both cascade runs and the delay
the feedforward used, draws them against time, and writes the chapter.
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
from kaplantools.simulation.trajectories import Simulator, Trajectories  # noqa: E402

FLOOD_WAVE_REACH = "KaplanHydro.Examples.FloodWaveReach"
#: The example's stations: discharge variable, level variable, distance from the upper end [km] as
#: FloodWaveReach.mo documents them at its default N = 15 (faces every 2 km, cell centres 1 km off).
STATIONS: tuple[tuple[str, str, str], ...] = (
    ("upper end", "Q_in", ""),
    ("10 km", "Q_10km", "z_10km"),
    ("20 km", "Q_20km", "z_20km"),
    ("30 km (pond)", "Q_30km", "pond.z"),
)
#: The example's own experiment (FloodWaveReach.mo: StopTime = 86400, Interval = 300).
STOP_TIME, INTERVAL = 86400.0, 300.0
CASCADE = "KaplanHydro.Examples.CascadeOfTwoPlants"
#: CascadeOfTwoPlants.mo's experiment; reach.Q[9] is the discharge into the lower pond at its N = 8.
CASCADE_STOP_TIME, CASCADE_INTERVAL = 43200.0, 300.0
CASCADE_OUTPUTS = ("dz_lower", "upperPlant.Q", "reach.Q[9]", "feedforward.Q_ff", "lowerPlant.Q", "T_feedforward")


@dataclass(frozen=True)
class StationPeak:
    station: str
    peak: float  # m3/s
    time: float  # s

    def to_dict(self) -> dict[str, Any]:
        return {"station": self.station, "peak_m3_s": self.peak, "time_s": self.time}


@dataclass(frozen=True)
class CascadeResponse:
    """CascadeOfTwoPlants with (``with_ff``) and without (``without_ff``) the feedforward of the upper release."""

    with_ff: Trajectories
    without_ff: Trajectories

    @property
    def largest_with(self) -> float:
        return float(np.max(np.abs(self.with_ff["dz_lower"])))

    @property
    def largest_without(self) -> float:
        return float(np.max(np.abs(self.without_ff["dz_lower"])))

    @property
    def reduction(self) -> float:
        """1 - largest deviation with / without feedforward (the issue asks for at least 0.5)."""
        return 1.0 - self.largest_with / self.largest_without

    @property
    def delay(self) -> float:
        """The feedforward's mean delay L/c_k [s], as the model computed it."""
        return float(self.with_ff["T_feedforward"][0])

    def to_dict(self) -> dict[str, Any]:
        return {"largest_deviation_with_feedforward_m": self.largest_with,
                "largest_deviation_without_feedforward_m": self.largest_without,
                "reduction": self.reduction, "delay_L_over_ck_s": self.delay}


def run_cascade_response(simulate: Simulator) -> CascadeResponse:
    runs = {ff: simulate(CASCADE, CASCADE_STOP_TIME, CASCADE_INTERVAL, {"use_feedforward": ff}, list(CASCADE_OUTPUTS))
            for ff in (True, False)}
    return CascadeResponse(runs[True], runs[False])


@dataclass(frozen=True)
class RiverStudy:
    flood: Trajectories
    peaks: tuple[StationPeak, ...]
    cascade: CascadeResponse | None = None

    @property
    def attenuated_and_delayed(self) -> bool:
        """Each station's peak is lower and later than the one above it (a diffusive reach)."""
        return all(b.peak < a.peak and b.time > a.time for a, b in zip(self.peaks, self.peaks[1:]))


def run_river_study(simulate: Simulator) -> RiverStudy:
    outputs = [q for _, q, _ in STATIONS] + [z for _, _, z in STATIONS if z]
    flood = simulate(FLOOD_WAVE_REACH, STOP_TIME, INTERVAL, {}, outputs)
    peaks = []
    for name, q, _ in STATIONS:
        k = int(np.argmax(flood[q]))
        peaks.append(StationPeak(name, float(flood[q][k]), float(flood.time[k])))
    return RiverStudy(flood, tuple(peaks), run_cascade_response(simulate))


def write_river_figures(study: RiverStudy, out_dir: Path) -> list[Path]:
    """river_flood_wave.png in ``out_dir``: discharge and level at the stations against time."""
    f = study.flood
    hours = f.time / 3600.0
    fig, (ax_q, ax_z) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for name, q, z in STATIONS:
        (line,) = ax_q.plot(hours, f[q], label=name)
        if z:  # the same colour for a station in both panels
            ax_z.plot(hours, f[z], label=name, color=line.get_color())
    ax_q.set_ylabel("discharge [m³/s]")
    ax_q.set_title("FloodWaveReach: a flood along a 30 km reach into a weir pond")
    ax_q.legend()
    ax_z.set_ylabel("water level [m a.s.l.]")
    ax_z.legend()
    path = _save_over_time(fig, (ax_q, ax_z), out_dir / "river_flood_wave.png")
    return [path] + ([_cascade_figure(study.cascade, out_dir)] if study.cascade is not None else [])


def _save_over_time(fig: plt.Figure, axes: tuple[plt.Axes, ...], path: Path) -> Path:
    """The figure of panels against time in hours (the last one labelled), gridded, written atomically to ``path``."""
    axes[-1].set_xlabel("time [h]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
    return path


def _cascade_figure(cascade: CascadeResponse, out_dir: Path) -> Path:
    """river_cascade_feedforward.png: the flows and the lower pond's deviation with and without feedforward."""
    fig, (ax_q, ax_z) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    w = cascade.with_ff
    hours = w.time / 3600.0
    ax_q.plot(hours, w["upperPlant.Q"], label="upper plant's release")
    ax_q.plot(hours, w["reach.Q[9]"], label="reach into the lower pond")
    ax_q.plot(hours, w["feedforward.Q_ff"], "--", label=f"feedforward (mean delay {cascade.delay / 3600:.2f} h)")
    ax_q.plot(hours, w["lowerPlant.Q"], label="lower plant, with feedforward")
    ax_q.plot(cascade.without_ff.time / 3600.0, cascade.without_ff["lowerPlant.Q"], label="lower plant, without")
    ax_q.set_ylabel("discharge [m³/s]")
    ax_q.set_title("CascadeOfTwoPlants: a step of the upper release through a 15 km reach")
    ax_q.legend(fontsize=8)
    ax_z.plot(hours, 100 * w["dz_lower"], label="with feedforward")
    ax_z.plot(cascade.without_ff.time / 3600.0, 100 * cascade.without_ff["dz_lower"], label="level feedback only")
    ax_z.set_ylabel("lower pond - normal level [cm]")
    ax_z.legend()
    return _save_over_time(fig, (ax_q, ax_z), out_dir / "river_cascade_feedforward.png")


def river_numbers(study: RiverStudy) -> dict[str, Any]:
    numbers = {"peaks": [p.to_dict() for p in study.peaks], "attenuated_and_delayed": study.attenuated_and_delayed}
    if study.cascade is not None:
        numbers["cascade"] = study.cascade.to_dict()
    return numbers


def cascade_markdown(cascade: CascadeResponse) -> list[str]:
    verdict = ("at least 50 % smaller, as the issue asks" if cascade.reduction >= 0.5
               else "**less than 50 % smaller: the issue's criterion is not met**")
    return ["## Cascade of two plants: the lower pond with and without feedforward", "",
            "KaplanHydro.Examples.CascadeOfTwoPlants: the river into the upper pond steps from 300 to 400 m³/s at "
            "1 h, the upper plant passes it on within its ramp limit, and the release runs down a 15 km "
            "OpenChannel (8 cells) into the lower pond. The lower plant's level controller is given either the "
            "upper release through ReleaseFeedforward (four equal lags of mean delay L/c_k, c_k the kinematic "
            "celerity at 300 m³/s) or the base flow only.", "",
            "| lower plant's control | largest deviation of the lower pond [cm] |", "|---|---|",
            f"| level feedback only | {100 * cascade.largest_without:.2f} |",
            f"| with feedforward | {100 * cascade.largest_with:.2f} |", "",
            f"Delay used L/c_k = {cascade.delay:.0f} s ({cascade.delay / 3600:.2f} h). With feedforward the largest "
            f"deviation is {100 * cascade.reduction:.0f} % smaller: {verdict}.", ""]


def river_markdown(study: RiverStudy, figures: list[Path]) -> str:
    top = study.peaks[0]
    lines = ["# River reach: a flood wave along 30 km", "",
             "KaplanHydro.Examples.FloodWaveReach: a 30 km Saint-Venant reach (OpenChannel, 15 cells) between a "
             "flood hydrograph at its upper end and a pond held by a weir, one day, rumoca's native simulator. "
             "The closed-form checks of the reach (normal depth, backwater, wave celerities, Muskingum–Cunge "
             "against Hayami) are in tests/test_river.py and docs/river.md.", "",
             "| station | peak discharge [m³/s] | time of the peak [h] | peak / inflow peak "
             "| lag behind the inflow [min] |",
             "|---|---|---|---|---|"]
    for p in study.peaks:
        lines.append(f"| {p.station} | {p.peak:.1f} | {p.time / 3600:.2f} | {p.peak / top.peak:.3f} | "
                     f"{(p.time - top.time) / 60:.0f} |")
    verdict = ("each station's peak is lower and later than the one above it"
               if study.attenuated_and_delayed else "**the peaks are not attenuated and delayed station by station**")
    lines += ["", f"Along the reach {verdict}.", ""]
    lines += [f"![{p.stem}]({p.name})" for p in figures if p.stem == "river_flood_wave"]
    if study.cascade is not None:
        lines += [""] + cascade_markdown(study.cascade)
        lines += [f"![{p.stem}]({p.name})" for p in figures if p.stem == "river_cascade_feedforward"]
    return "\n".join(lines)
