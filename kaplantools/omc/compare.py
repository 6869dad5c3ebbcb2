"""Deviation of two simulators' trajectories, as a fraction of each variable's range.

deviation = max |other - reference| / (max(reference) - min(reference)) over a common grid,
leaving out the output points next to an event (a step of an input): there both
simulators record a left and a right limit at almost the same time, and interpolating
across the jump compares different sides of it.
"""
from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from ..simulation.trajectories import Trajectories

#: Variables compared between simulators, where a model has them: the plant's states and its torque,
#: and the two set-points a controller or an input drives.
KEY_VARIABLES: tuple[str, ...] = ("dam.h", "penstock.Q", "turbine.w", "turbine.M_in", "gate.delta", "turbine.theta")

#: The thesis plant's states and its torque, compared for every example that has no entry below.
PLANT_KEY_VARIABLES: tuple[str, ...] = ("dam.h", "penstock.Q", "turbine.w", "turbine.M_in")
#: Per example, where it differs: the waterway examples have no turbine (or a second, elastic plant): their own key variables.
KEY_VARIABLES_BY_EXAMPLE: dict[str, list[str]] = {
    "KaplanHydro.Examples.WaterHammer": ["dam.h", "penstock.p[20]", "penstock.Q", "valve.Q"],
    # The mass oscillation (the penstock's pressure waves ride on it; test_waterway.py checks those).
    "KaplanHydro.Examples.SurgeTankOscillation": ["surgeTank.h", "tunnel.Q", "valve.Q"],
    "KaplanHydro.Examples.GateStepElastic": [*PLANT_KEY_VARIABLES, "penstockElastic.Q", "penstockElastic.p[20]", "turbineElastic.w"],
    # Examples without the thesis plant's dam and penstock compare their own states and outputs.
    "KaplanHydro.Examples.KaplanEfficiencyCurve": ["turbine.Q", "turbine.w", "turbine.M_in", "turbine.eta"],
    "KaplanHydro.Examples.IEEETurbineGateStep": ["turbine.q", "turbine.Pm", "kaplan.q", "kaplan.Pm", "kaplan.B"],
    "KaplanHydro.Examples.GridConnectedHYGOV": ["hygov.PMECH", "hygov.c", "hygov.g", "hygov.turbine.q", "generator.w",
                                                "grid.delta"],
    # The governed reference unit: rotor, water column, governor and blade servo states and the shaft power.
    "KaplanHydro.Examples.IslandLoadStep": ["generator.w", "generator.P_mech", "penstock.Q", "governor.gate",
                                            "governor.I", "bladeServo.x"],
    "KaplanHydro.Examples.LoadRejectionGoverned": ["generator.w", "generator.P_mech", "generator.P_el", "penstock.Q",
                                                   "penstock.p[10]", "governor.gate", "bladeServo.x"],
    # The river reach: the flood along it and the pond it fills.
    "KaplanHydro.Examples.FloodWaveReach": ["Q_10km", "Q_30km", "z_10km", "pond.z", "weir.Q"],
    # The cascade: the upper release, the reach's outflow, the feedforward and the lower pond's response.
    "KaplanHydro.Examples.CascadeOfTwoPlants": ["upperPlant.Q", "reach.Q[9]", "feedforward.Q_ff", "lowerPlant.Q",
                                                "lowerPond.z", "upperPond.z"],
    # The three-plant chain for the year study (at rest at its defaults; the energy and spill integrals).
    "KaplanHydro.Examples.ThreePlantCascade": ["plant1.P", "plant3.Q", "pond2.z", "E[3]", "V_spill[1]"],
    "KaplanHydro.Examples.ThreePlantCascadeYear": ["plant1.P", "plant3.Q", "pond2.z", "E[3]", "V_spill[1]"],
    # One unit on a fixed tailwater and one on a rating curve, swept across the flow range.
    "KaplanHydro.Examples.TailwaterEffect": ["Q_fixed", "Q_rated", "H_fixed", "H_rated", "P_fixed", "P_rated",
                                             "unitFixed.y", "unitRated.y"],
    # The run-of-river plant's first hour: pond level, the plant's outflow command, the units' flows and power.
    "KaplanHydro.Examples.RunOfRiverPlant": ["pond.level", "level.Q_out", "Q_turbines", "P_plant",
                                             "powerhouse.units[1].y", "powerhouse.units[2].y"],
    # The FCR test benches: the measured electrical power and the states between test signal and power.
    "KaplanHydro.Examples.FCR.FCRNTest": ["generator.P_el", "generator.w", "penstock.Q", "governor.gate", "governor.I",
                                          "bladeServo.x"],
    "KaplanHydro.Examples.FCR.FCRDTest": ["generator.P_el", "generator.w", "penstock.Q", "governor.gate", "governor.I",
                                          "bladeServo.x"],
}
#: Top-level inputs cannot be driven in rumoca's native simulator: an example with inputs is compared with
#: its twin without them. OpenLoopPlantIO is OpenLoopPlant with its set-points as inputs.
#: Likewise DamLevelControlIO, run at its input's start value (Q_in = 110.665683 m3/s, Q_op of
#: DamLevelControl to nine digits), is compared with DamLevelControl.
NATIVE_TWIN: dict[str, str] = {"KaplanHydro.Examples.OpenLoopPlantIO": "KaplanHydro.Examples.OpenLoopPlant",
                               "KaplanHydro.Examples.DamLevelControlIO": "KaplanHydro.Examples.DamLevelControl",
                               "KaplanHydro.Examples.ThreePlantCascadeYear": "KaplanHydro.Examples.ThreePlantCascade"}


def example_key_variables(model: str, recorded: Iterable[str] | None = None) -> list[str]:
    """The example's own key variables, then the set-points of KEY_VARIABLES (gate and blade angle) among
    ``recorded``. Not the plant's other states: an example with its own list leaves them out on purpose
    (KaplanEfficiencyCurve's 1e9 m2 head pond holds dam.h constant to within solver noise)."""
    own = list(KEY_VARIABLES_BY_EXAMPLE.get(model, PLANT_KEY_VARIABLES))
    recorded = set(recorded) if recorded is not None else set()
    return own + [n for n in KEY_VARIABLES if n not in own and n not in PLANT_KEY_VARIABLES and n in recorded]


def key_variables(*results: Trajectories, candidates: Sequence[str] = KEY_VARIABLES) -> list[str]:
    """The candidates every result recorded."""
    return [n for n in candidates if all(n in r for r in results)]


def event_times(result: Trajectories, stop_time: float) -> np.ndarray:
    """Times at which the result recorded (almost) the same instant twice."""
    t = np.asarray(result.time, dtype=float)
    return t[1:][np.diff(t) <= 1e-9 * stop_time]


def comparison_grid(results: Iterable[Trajectories], start: float, stop: float, interval: float) -> np.ndarray:
    """Output points start, start+interval, ..., stop, minus those within one interval of an event of any result."""
    results = list(results)
    grid = np.linspace(start, stop, int(round((stop - start) / interval)) + 1)
    events = np.concatenate([event_times(r, stop) for r in results] or [np.empty(0)])
    if events.size:
        near = np.abs(grid[:, None] - events[None, :]).min(axis=1) <= interval * (1 + 1e-9)
        grid = grid[~near]
    return grid


def range_deviation(reference: Trajectories, other: Trajectories, name: str, grid: np.ndarray) -> float:
    """max |other - reference| / range(reference) of ``name`` on ``grid``.

    A variable that stays constant has no range; its deviation is taken relative to its size.
    """
    ref = _on(reference, name, grid)
    got = _on(other, name, grid)
    span = float(ref.max() - ref.min())
    scale = max(span, 1e-6 * float(np.abs(ref).max()), 1e-300)
    return float(np.abs(got - ref).max() / scale)


def deviations(reference: Trajectories, other: Trajectories, names: Sequence[str], grid: np.ndarray) -> dict[str, float]:
    return {name: range_deviation(reference, other, name, grid) for name in names}


def _on(result: Trajectories, name: str, grid: np.ndarray) -> np.ndarray:
    t = np.asarray(result.time, dtype=float)
    if grid.min() < t[0] - 1e-9 * abs(t[-1]) or grid.max() > t[-1] * (1 + 1e-9):
        raise ValueError(f"{result.model}: {name} recorded on [{t[0]}, {t[-1]}], not over the grid [{grid.min()}, {grid.max()}]")
    return np.interp(grid, t, np.asarray(result[name], dtype=float))
