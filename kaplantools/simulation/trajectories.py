"""Simulation results as plain arrays, whatever simulator produced them."""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

#: Fraction of the final change that defines the time constant of a first-order response (1 - 1/e).
TAU_FRACTION: float = 1.0 - math.exp(-1.0)


@dataclass(frozen=True)
class Trajectories:
    """Output grid and the trajectories of the recorded variables of one run."""

    time: np.ndarray
    values: Mapping[str, np.ndarray]
    model: str = ""

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[name]
        except KeyError:
            raise KeyError(f"{self.model or 'result'}: no variable {name!r} recorded "
                           f"(have {sorted(self.values)})") from None

    def __contains__(self, name: object) -> bool:
        return name in self.values

    @property
    def names(self) -> list[str]:
        return list(self.values)


# (model name, stop time [s], output interval [s], start values, outputs) -> trajectories
Simulator = Callable[[str, float, float, Mapping[str, float], Sequence[str]], Trajectories]


def time_to_fraction(time: np.ndarray, values: np.ndarray, fraction: float = TAU_FRACTION) -> float:
    """First time at which ``values`` has completed ``fraction`` of its change from the first to the last sample."""
    change = values[-1] - values[0]
    if change == 0:
        raise ValueError("the trajectory does not change: no response time")
    progress = (values - values[0]) / change
    reached = np.nonzero(progress >= fraction)[0]
    return float(time[reached[0]])


def time_to_extremum_fraction(time: np.ndarray, values: np.ndarray, fraction: float = TAU_FRACTION) -> float:
    """First time at which ``values`` has made ``fraction`` of its excursion to its farthest point from the start.

    Measures how fast the initial transient of a response develops, when the
    response overshoots or later returns (as the turbine torque does).
    """
    excursion = values - values[0]
    far = int(np.argmax(np.abs(excursion)))
    if excursion[far] == 0:
        raise ValueError("the trajectory does not change: no response time")
    progress = excursion / excursion[far]
    reached = np.nonzero(progress[: far + 1] >= fraction)[0]
    return float(time[reached[0]])
