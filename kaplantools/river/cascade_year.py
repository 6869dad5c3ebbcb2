"""The year study of a three-plant cascade: energy and spill of each plant per inflow scenario.

Each scenario is a seeded seasonal hydrograph of the inflow tooling
(:func:`kaplantools.sweep.inflow.seasonal_hydrograph`, seeds 0 .. N-1) on the input ``Q_in`` of
``KaplanHydro.Examples.ThreePlantCascadeYear`` (Muskingum-Cunge reaches, rating-curve tailwaters).
The sweep's CSV gets one row per scenario; a plant's energy is the integral of its power ``plant<i>.P``
and its spill the integral of its spillway flow ``plant<i>.Q_spill``, both by Simpson's rule on the
output grid (the sweep's ``:integral`` statistic). The model's own integrals ``E[i]`` and
``V_spill[i]`` (taken by the solver) are recorded beside them as a check.
"""
from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from threading import Event

import numpy as np

from kaplantools.outputs import atomic_path, atomic_write_text
from kaplantools.sweep.inflow import JOULES_PER_MWH, SECONDS_PER_DAY, Hydrograph, InflowSpec
from kaplantools.sweep.spec import SweepSpec
from kaplantools.sweep.stream import StreamOutcome, run_sweep_to_csv

MODEL = "KaplanHydro.Examples.ThreePlantCascadeYear"
PLANTS = (1, 2, 3)
POWER = tuple(f"plant{i}.P" for i in PLANTS)
SPILL = tuple(f"plant{i}.Q_spill" for i in PLANTS)
#: The solver's integrals of the same quantities, recorded for the check of the Simpson integrals.
SOLVER_ENERGY = tuple(f"E[{i}]" for i in PLANTS)
SOLVER_SPILL = tuple(f"V_spill[{i}]" for i in PLANTS)
#: The cascade's mean flow (ThreePlantCascade.Q_mean) as the hydrograph's mean; the other arguments are the
#: inflow tooling's defaults (seasonal swing 30 %, spring peak on day 120, log-normal daily factor).
DEFAULT_HYDROGRAPH = Hydrograph(mean=300.0)


@dataclass(frozen=True)
class CascadeYearSetup:
    scenarios: int = 1000
    days: float = 365.0
    output_interval: float = 3600.0
    """Hourly output: the daily inflow series is resolved and Simpson's integral is close to the solver's."""
    hydrograph: Hydrograph = DEFAULT_HYDROGRAPH
    relative_tolerance: float | None = None

    def spec(self) -> SweepSpec:
        if self.scenarios < 1:
            raise ValueError(f"cascade year study: scenarios must be at least 1, got {self.scenarios}")
        if not (math.isfinite(self.days) and self.days > 0):
            raise ValueError(f"cascade year study: days must be positive, got {self.days}")
        cases = tuple({"inflow.seed": float(seed)} for seed in range(self.scenarios))
        return SweepSpec(MODEL, self.days * SECONDS_PER_DAY, self.output_interval, cases,
                         POWER + SPILL + SOLVER_ENERGY + SOLVER_SPILL, self.relative_tolerance,
                         InflowSpec("Q_in", hydrograph=self.hydrograph))


def run_cascade_year(setup: CascadeYearSetup, out_csv: Path, fmu_dir: Path, workers: int = 1,
                     progress=None, *, resume: bool = False, stop: Event | None = None,
                     grace: float = 10.0) -> StreamOutcome:
    """The scenarios' table at ``out_csv`` (``<fmu_dir>/ThreePlantCascadeYear.fmu``, ``workers`` processes).

    Streamed, locked and resumable as :func:`kaplantools.sweep.stream.run_sweep_to_csv` describes:
    ``stop`` ends the study early with its finished rows in ``<out_csv>.partial``, and ``resume``
    continues such a study to the table of an uninterrupted run.
    """
    # The lean loop: a sweep with an inflow series runs in it whatever the driver (the compiled loop has no
    # inputs). One case per chunk: a scenario runs about a second, so a chunk of several would leave one
    # worker idle at the end and keep a finished row waiting in its child.
    return run_sweep_to_csv(setup.spec(), out_csv, fmu_dir=fmu_dir, driver="lean", workers=workers,
                            chunk_size=1, resume=resume, stop=stop, grace=grace, progress=progress)


@dataclass(frozen=True)
class CascadeYearResults:
    seeds: np.ndarray
    energy_MWh: np.ndarray
    """Scenarios x plants: integral of plant<i>.P by Simpson's rule [MWh]."""
    spill_m3: np.ndarray
    """Scenarios x plants: integral of plant<i>.Q_spill by Simpson's rule [m3]."""
    solver_energy_MWh: np.ndarray
    solver_spill_m3: np.ndarray
    failed: int = 0
    failures: dict[str, int] = field(default_factory=dict)


def read_cascade_results(csv_path: Path) -> CascadeYearResults:
    seeds, energy, spill, e_solver, s_solver = [], [], [], [], []
    failed, failures = 0, {}
    with csv_path.open(newline="", encoding="utf-8") as handle:
        for line in csv.DictReader(handle):
            if line["status"] != "ok":
                failed += 1
                failures[line["error"]] = failures.get(line["error"], 0) + 1
                continue
            seeds.append(int(float(line["inflow.seed"])))
            energy.append([float(line[f"{p}:integral"]) / JOULES_PER_MWH for p in POWER])
            spill.append([float(line[f"{q}:integral"]) for q in SPILL])
            e_solver.append([float(line[f"{e}:final"]) / JOULES_PER_MWH for e in SOLVER_ENERGY])
            s_solver.append([float(line[f"{v}:final"]) for v in SOLVER_SPILL])
    shape = (-1, len(PLANTS))
    return CascadeYearResults(np.array(seeds, dtype=int), np.array(energy).reshape(shape),
                              np.array(spill).reshape(shape), np.array(e_solver).reshape(shape),
                              np.array(s_solver).reshape(shape), failed, failures)


def plot_cascade_year(results: CascadeYearResults, setup: CascadeYearSetup, out_dir: Path) -> list[Path]:
    """cascade_year_energy_spill.png: the spread of each plant's energy and spill over the scenarios."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    fig, (ax_e, ax_s) = plt.subplots(1, 2, figsize=(9.0, 4.0))
    labels = [f"plant {i}" for i in PLANTS]
    # Tick labels set apart: boxplot's own keyword for them was renamed between matplotlib releases.
    ax_e.boxplot([results.energy_MWh[:, k] / 1000.0 for k in range(len(PLANTS))])
    ax_e.set_ylabel("energy over the run [GWh]")
    ax_s.boxplot([results.spill_m3[:, k] / 1e6 for k in range(len(PLANTS))])
    ax_s.set_ylabel("spilled volume over the run [hm³]")
    for ax in (ax_e, ax_s):
        ax.set_xticks(range(1, len(PLANTS) + 1), labels)
        ax.set_xlabel("plant (upstream to downstream)")
    fig.suptitle(f"ThreePlantCascadeYear: {results.seeds.size} inflow scenarios of {setup.days:g} days")
    fig.tight_layout()
    path = out_dir / "cascade_year_energy_spill.png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
    return [path]


def _quantiles(values: np.ndarray, scale: float) -> str:
    if values.size == 0:
        return "– | – | –"
    return " | ".join(f"{v / scale:.6g}" for v in np.quantile(values, [0.05, 0.5, 0.95]))


def write_cascade_report(results: CascadeYearResults, setup: CascadeYearSetup, csv_path: Path,
                         figures: Sequence[Path], path: Path, seconds: float | None = None,
                         workers: int | None = None, resumed: int = 0) -> Path:
    """The study's markdown report; ``seconds`` the wall clock of the run that completed the table, which
    took ``resumed`` rows over from an interrupted run."""
    h = setup.hydrograph
    lines = [
        "# Year study of a three-plant cascade",
        "",
        f"{setup.scenarios} scenarios of {setup.days:g} days of `{MODEL}` (three plants, Muskingum–Cunge reaches "
        f"of 20 and 30 km, tailwaters from rating curves), each driven by a seasonal hydrograph with random "
        f"variation (seeds 0–{setup.scenarios - 1}): mean {h.mean:g} m³/s, swing ±{100 * h.amplitude:g} % "
        f"peaking on day {h.peak_day:g}, log-normal daily factor (σ = {h.sigma:g}, correlation "
        f"{h.correlation_days:g} days). Energy = ∫P dt and spill = ∫Q_spill dt per plant, Simpson's rule on "
        f"the {setup.output_interval:g} s output grid.",
        "",
        f"{results.seeds.size} runs succeeded, {results.failed} failed."
        + (f" Wall clock {seconds:.1f} s on {workers} worker(s)" + (
            f" for the {setup.scenarios - resumed} scenarios left by an interrupted run." if resumed else ".")
           if seconds is not None else ""),
        "",
        "| plant | energy 5 % [MWh] | median | 95 % | spill 5 % [hm³] | median | 95 % |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for k, i in enumerate(PLANTS):
        lines.append(f"| {i} | {_quantiles(results.energy_MWh[:, k], 1.0)} | "
                     f"{_quantiles(results.spill_m3[:, k], 1e6)} |")
    if results.seeds.size:
        worst = float(np.max(np.abs(results.energy_MWh - results.solver_energy_MWh)
                             / np.maximum(results.solver_energy_MWh, 1e-12)))
        lines += ["", f"Largest relative difference of the Simpson energy from the solver's integral E[i]: "
                      f"{worst:.2e}."]
    if results.failures:
        lines += ["", "Failures:", ""] + [f"- {n} × {reason}" for reason, n in results.failures.items()]
    lines += [""] + [f"![{fig.stem}]({fig.name})" for fig in figures]
    lines += ["", f"Rows: `{csv_path.name}`.", ""]
    return atomic_write_text(path, "\n".join(lines))
