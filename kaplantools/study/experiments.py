"""The simulation study of thesis section 3.3 as parameter variants of OpenLoopPlant.

Each experiment changes one parameter of the open-loop plant (thesis section
3.2.3 data otherwise) and compares two cases, as in thesis Figs 3.12-3.20. The
variants are applied as FMU start values (or native parameter overrides), so
one FMU of ``KaplanHydro.Examples.OpenLoopPlant`` serves them all.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from kaplantools.simulation.trajectories import Simulator, Trajectories

PLANT_MODEL = "KaplanHydro.Examples.OpenLoopPlant"
OUTPUTS: tuple[str, ...] = ("dam.h", "penstock.Q", "turbine.M_in", "turbine.w", "source.Q")


@dataclass(frozen=True)
class Case:
    """One simulation: a label for plots and the start values that differ from the defaults."""

    label: str
    start_values: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Experiment:
    """One experiment of thesis section 3.3."""

    key: str
    section: str
    figures: str
    title: str
    cases: tuple[Case, ...]
    stop_time: float = 200000.0
    interval: float = 100.0


EXPERIMENTS: tuple[Experiment, ...] = (
    Experiment("open_loop", "3.3", "Fig. 3.12", "Open loop, Q_in = 200 m3/s, delta = 25 deg, theta = 45 deg",
               (Case("Q_in = 200 m3/s"),)),
    Experiment("inflow", "3.3.1", "Figs 3.13-3.14", "Different water inflows",
               (Case("Q_in = 300 m3/s", {"source.Q_fixed": 300.0}),
                Case("Q_in = 500 m3/s", {"source.Q_fixed": 500.0}))),
    Experiment("dam_area", "3.3.2", "Figs 3.15-3.16", "Different dam areas (Q_in = 200 m3/s)",
               (Case("A_dam = 100 000 m2", {"dam.A": 1.0e5}),
                Case("A_dam = 500 000 m2", {"dam.A": 5.0e5}))),
    # A finer output grid: the torque transient of the 10 km penstock lasts a few hundred seconds.
    Experiment("penstock_length", "3.3.3", "Figs 3.17-3.18", "Different penstock lengths (Q_in = 200 m3/s)",
               (Case("L = 10 000 m", {"penstock.L": 1.0e4}),
                Case("L = 100 000 m", {"penstock.L": 1.0e5})), interval=10.0),
    Experiment("runner_radius", "3.3.4", "Figs 3.19-3.20", "Different mean runner radii (Q_in = 200 m3/s)",
               (Case("r = 2 m", {"turbine.r": 2.0}),
                Case("r = 5 m", {"turbine.r": 5.0}))),
)


def experiment(key: str) -> Experiment:
    """The experiment called ``key``; a clear error listing the known ones otherwise."""
    for candidate in EXPERIMENTS:
        if candidate.key == key:
            return candidate
    raise KeyError(f"no experiment {key!r}; known: {[e.key for e in EXPERIMENTS]}")


ExperimentResults = dict[str, dict[str, Trajectories]]


def run_experiments(
    simulator: Simulator,
    experiments: tuple[Experiment, ...] = EXPERIMENTS,
    progress: Callable[[str], None] | None = None,
) -> ExperimentResults:
    """Run every case of every experiment; ``progress`` receives one line per run."""
    results: ExperimentResults = {}
    for exp in experiments:
        results[exp.key] = {}
        for case in exp.cases:
            trajectories = simulator(PLANT_MODEL, exp.stop_time, exp.interval, case.start_values, OUTPUTS)
            results[exp.key][case.label] = trajectories
            if progress is not None:
                h = trajectories["dam.h"]
                progress(f"[{exp.section}] {case.label}: dam.h {h[0]:.2f} -> {h[-1]:.2f} m, "
                         f"M_in(end) {trajectories['turbine.M_in'][-1] / 1e6:.3f} MN.m")
    return results
