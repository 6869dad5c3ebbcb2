"""A Monte Carlo study of the dam-level-controlled plant over one-year inflow scenarios.

Each scenario is a seeded seasonal hydrograph (:func:`kaplantools.sweep.inflow.seasonal_hydrograph`,
seeds 0 .. N-1) driving ``KaplanHydro.Examples.DamLevelControlIO`` for a year; the sweep's CSV
gets one row per scenario with the annual energy, the lowest level and the hours below a level.
The figures (histograms of annual energy and of the lowest level) and a short markdown report
are made from that CSV, read line by line, so the study's size is bounded by the disk only.
"""
from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from threading import Event

import numpy as np

from kaplantools.sweep.inflow import SECONDS_PER_DAY, Hydrograph, Indicators, InflowSpec
from kaplantools.outputs import atomic_path, atomic_write_text
from kaplantools.sweep.spec import SweepSpec
from kaplantools.sweep.stream import StreamOutcome, run_sweep_to_csv

MODEL = "KaplanHydro.Examples.DamLevelControlIO"
LEVEL = "dam.h"


@dataclass(frozen=True)
class StudySetup:
    scenarios: int = 1000
    days: float = 365.0
    output_interval: float = 3600.0
    """Hourly output: Simpson's energy integral is then within ~1e-4 of a fine grid's (daily: 2e-3)."""
    level_below: float = 5.5
    """Level [m] whose hours-below are counted (h_set = 6 m in DamLevelControl)."""
    hydrograph: Hydrograph = Hydrograph()
    relative_tolerance: float | None = None

    def spec(self) -> SweepSpec:
        if self.scenarios < 1:
            raise ValueError(f"inflow study: scenarios must be at least 1, got {self.scenarios}")
        if not self.days > 0:
            raise ValueError(f"inflow study: days must be positive, got {self.days}")
        cases = tuple({"inflow.seed": float(seed)} for seed in range(self.scenarios))
        return SweepSpec(MODEL, self.days * SECONDS_PER_DAY, self.output_interval, cases, (LEVEL, "source.Q"),
                         self.relative_tolerance, InflowSpec("Q_in", hydrograph=self.hydrograph),
                         Indicators(below=(self.level_below,)))


def run_study(setup: StudySetup, out_csv: Path, fmu_dir: Path, workers: int = 1, dask: str | None = None,
              progress=None, *, resume: bool = False, stop: Event | None = None,
              grace: float = 10.0) -> StreamOutcome:
    """The scenarios' table at ``out_csv``, on ``workers`` local processes or on a dask cluster.

    Streamed, locked and resumable as :func:`kaplantools.sweep.stream.run_sweep_to_csv` describes:
    ``stop`` ends the study early with its finished rows in ``<out_csv>.partial``, and ``resume``
    continues such a study to the table of an uninterrupted run.
    """
    # The lean loop: a sweep with an inflow series runs in it whatever the driver (the compiled loop has no
    # inputs). A year's scenario runs about a second: one case per local chunk keeps both workers busy to
    # the end; four per dask task, as before, spare the scheduler a task per second.
    return run_sweep_to_csv(setup.spec(), out_csv, fmu_dir=fmu_dir, driver="lean", workers=workers, dask=dask,
                            chunk_size=4 if dask is not None else 1, resume=resume, stop=stop, grace=grace,
                            progress=progress)


@dataclass(frozen=True)
class StudyResults:
    energy_MWh: np.ndarray
    lowest_level: np.ndarray
    hours_below: np.ndarray
    failed: int
    failures: dict[str, int]


def read_results(csv_path: Path, level_below: float) -> StudyResults:
    energy, lowest, below = [], [], []
    failed = 0
    failures: dict[str, int] = {}
    column = f"hours_below_{level_below:g}m"
    with csv_path.open(newline="", encoding="utf-8") as handle:
        for line in csv.DictReader(handle):
            if line["status"] != "ok":
                failed += 1
                failures[line["error"]] = failures.get(line["error"], 0) + 1
                continue
            energy.append(float(line["energy_MWh"]))
            lowest.append(float(line[f"{LEVEL}:min"]))
            below.append(float(line[column]))
    return StudyResults(np.array(energy), np.array(lowest), np.array(below), failed, failures)


def plot_histograms(results: StudyResults, setup: StudySetup, out_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    out_dir.mkdir(parents=True, exist_ok=True)
    figures = []
    for values, label, name in ((results.energy_MWh / 1000.0, "Energy to the shaft over the run [GWh]",
                                 "inflow_energy_histogram.png"),
                                (results.lowest_level, "Lowest dam level over the run [m]",
                                 "inflow_lowest_level_histogram.png")):
        fig, ax = plt.subplots(figsize=(6.0, 4.0))
        ax.hist(values, bins=max(5, min(50, int(np.sqrt(max(len(values), 1))))), color="#3070b0",
                edgecolor="white")
        ax.set_xlabel(label)
        ax.set_ylabel("Scenarios [-]")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(f"{len(values)} inflow scenarios of {setup.days:g} days, DamLevelControlIO")
        fig.tight_layout()
        path = out_dir / name
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120, format="png")
        plt.close(fig)
        figures.append(path)
    return figures


def format_quantity(value: float) -> str:
    """Six significant digits, without an exponent below 10^6 (a year's MWh, levels, hours)."""
    return f"{value:.6g}"


def _quantiles(values: np.ndarray) -> str:
    if values.size == 0:
        return "– | – | – | – | –"
    q = np.quantile(values, [0.0, 0.05, 0.5, 0.95, 1.0])
    return " | ".join(format_quantity(v) for v in q)


def write_report(results: StudyResults, setup: StudySetup, csv_path: Path, figures: Sequence[Path],
                 path: Path) -> Path:
    h = setup.hydrograph
    ok = results.energy_MWh.size
    lines = [
        "# Inflow scenarios of the dam-level-controlled plant",
        "",
        f"{setup.scenarios} scenarios of {setup.days:g} days of `{MODEL}`, each driven by a seasonal "
        f"hydrograph with random variation (seeds 0–{setup.scenarios - 1}): mean {h.mean:g} m³/s, seasonal "
        f"swing ±{100 * h.amplitude:g} % peaking on day {h.peak_day:g}, log-normal daily factor "
        f"(σ = {h.sigma:g}, correlation time {h.correlation_days:g} days), floor {100 * h.floor:g} % of the mean. "
        f"Output every {setup.output_interval:g} s; energy = ∫P_shaft dt by Simpson's rule.",
        "",
        f"{ok} runs succeeded, {results.failed} failed.",
        "",
        "| quantity | min | 5 % | median | 95 % | max |",
        "| --- | --- | --- | --- | --- | --- |",
        f"| energy to the shaft [MWh] | {_quantiles(results.energy_MWh)} |",
        f"| lowest level [m] | {_quantiles(results.lowest_level)} |",
        f"| hours below {setup.level_below:g} m [h] | {_quantiles(results.hours_below)} |",
        "",
    ]
    if results.failures:
        lines += ["Failures:", ""] + [f"- {count} × {reason}" for reason, count in results.failures.items()] + [""]
    lines += [f"![{fig.stem}]({fig.name})" for fig in figures]
    lines += ["", f"Rows: `{csv_path.name}`.", ""]
    return atomic_write_text(path, "\n".join(lines))
