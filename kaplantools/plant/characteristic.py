"""Plant power, plant efficiency, units in service and net head against plant discharge at the normal pond level.

Each unit i passing q_i sees its own net head (IEC 60041, as KaplanUnit computes it)
H_i = z_pond - z_tw(Q) - (zeta/A_intake^2 + 1/A_out^2)*q_i^2/(2g), the tailwater z_tw(Q) = z0 + c*Q^b raised by the
plant discharge Q; its on-cam efficiency eta(q_i/(D^2*sqrt(H_i)), H_i) is read bilinearly from the table that
kaplantools.turbine.oncam builds (the source of KaplanHydro.Data.OnCamEfficiency). For each count k of units the
candidate splits are the dispatcher's (BestSplit): one odd unit at Q_min + m/n_split*(Q/k - Q_min), the others
equal; a split is feasible when every unit lies within [Q_min, Q_max(H_i)] and below the generator rating. The
plant's point is the feasible count and split of the largest power P = sum(rho*g*H_i*q_i*eta_i), its efficiency
P/(rho*g*(z_pond - z_tw(Q))*Q) (intake and exit losses count against the plant) and its net head the
flow-weighted mean of the H_i.

The default plant is the one of the library's run-of-river tests and of Examples.TailwaterEffect: three reference
units (kaplantools.turbine.reference), pond at 100 m, rating 78 m + 0.25*Q^0.5, KaplanUnit's default intake and
draft tube.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from kaplantools.turbine.oncam import Q11_NODES, OnCamUnit, reference_on_cam_unit

RHO, G = 1000.0, 9.81


@dataclass(frozen=True)
class Plant:
    """A run-of-river plant of ``n_units`` identical units (defaults: see the module docstring)."""

    n_units: int = 3
    z_pond: float = 100.0  # normal pond level [m]
    z0: float = 78.0  # rating curve z0 + c*Q^b [m]
    c: float = 0.25
    b: float = 0.5
    zeta_intake: float = 0.3  # KaplanUnit's defaults
    A_intake: float = 60.0  # [m2]
    A_out: float = 70.0  # [m2]
    Q_min_fraction: float = 0.3  # of the rated flow
    P_max: float = 30e6  # generator rating [W] (ReferenceKaplanUnit.P_r)
    Q_rated: float = 166.37  # rated flow of a unit [m3/s] (ReferenceKaplanUnit.Q_r)

    def __post_init__(self) -> None:
        if self.n_units < 1:
            raise ValueError(f"Plant: number of units n_units = {self.n_units} must be at least 1")
        for name in ("A_intake", "A_out", "P_max", "Q_rated"):
            if not getattr(self, name) > 0:
                raise ValueError(f"Plant: {name} = {getattr(self, name)} must be positive")
        if not 0 < self.Q_min_fraction < 1:
            raise ValueError(f"Plant: Q_min_fraction = {self.Q_min_fraction} must lie in (0, 1)")
        if self.c < 0 or not 0 < self.b <= 2:
            raise ValueError(f"Plant: rating coefficient c = {self.c} must not be negative and b = {self.b} must lie in (0, 2]")

    @property
    def Q_min(self) -> float:
        return self.Q_min_fraction * self.Q_rated

    def tailwater(self, q_plant: float) -> float:
        return self.z0 + self.c * max(q_plant, 0.0) ** self.b

    def loss_coefficient(self) -> float:
        """Intake and exit loss per unit flow squared [m/(m3/s)^2]."""
        return (self.zeta_intake / self.A_intake ** 2 + 1.0 / self.A_out ** 2) / (2 * G)


@dataclass(frozen=True)
class Point:
    Q: float  # plant discharge through the units [m3/s]
    units: int  # units in service (0: none feasible)
    P: float  # plant power [W]
    eta: float  # plant efficiency [1]
    H_net: float  # flow-weighted net head of the units [m]
    flows: tuple[float, ...]  # flow of each unit in service [m3/s]


class OnCamTable:
    """The on-cam efficiency table of kaplantools.turbine.oncam (Q11 nodes x cam heads), read bilinearly."""

    def __init__(self, unit: OnCamUnit) -> None:
        self.unit = unit
        heads = np.asarray(unit.cam.head, dtype=float)
        table = np.array([[unit.efficiency(float(q11), float(h)) for h in heads] for q11 in Q11_NODES])
        self._eta = RegularGridInterpolator((Q11_NODES, heads), table)
        self._heads = heads

    def __call__(self, q: float, head: float) -> float:
        q11 = q / (self.unit.D ** 2 * math.sqrt(head))
        return float(self._eta([[np.clip(q11, Q11_NODES[0], Q11_NODES[-1]),
                                 np.clip(head, self._heads[0], self._heads[-1])]])[0])

    def q_max(self, head: float) -> float:
        return self.unit.q11_max(head) * self.unit.D ** 2 * math.sqrt(head)


def _evaluate(plant: Plant, table: OnCamTable, q_plant: float, flows: tuple[float, ...]) -> Point | None:
    z_tw = plant.tailwater(q_plant)
    heads = [plant.z_pond - z_tw - plant.loss_coefficient() * q ** 2 for q in flows]
    power = 0.0
    for q, h in zip(flows, heads):
        if h <= 0 or q < plant.Q_min - 1e-9 or q > table.q_max(h) + 1e-9:
            return None
        p = RHO * G * h * q * table(q, h)
        if p > plant.P_max * (1 + 1e-9):
            return None
        power += p
    gross = plant.z_pond - z_tw
    return Point(q_plant, len(flows), power, power / (RHO * G * gross * q_plant),
                 sum(q * h for q, h in zip(flows, heads)) / q_plant, flows)


def best_point(plant: Plant, table: OnCamTable, q_plant: float, n_split: int = 40) -> Point:
    """The count and split of the largest plant power at ``q_plant`` (units = 0 when none is feasible)."""
    if not q_plant > 0:
        raise ValueError(f"plant discharge {q_plant} m3/s must be positive")
    best: Point | None = None
    for k in range(1, plant.n_units + 1):
        for m in range(n_split + 1):
            if k == 1:
                flows: tuple[float, ...] = (q_plant,)
            else:
                last = plant.Q_min + m / n_split * (q_plant / k - plant.Q_min)
                flows = ((q_plant - last) / (k - 1),) * (k - 1) + (last,)
            point = _evaluate(plant, table, q_plant, flows)
            if point is not None and (best is None or point.P > best.P):
                best = point
            if k == 1:
                break
    return best or Point(q_plant, 0, 0.0, 0.0, float("nan"), ())


def characteristic(plant: Plant = Plant(), n_points: int = 60, unit: OnCamUnit | None = None) -> list[Point]:
    """The plant's best point at up to ``n_points`` discharges from one unit's minimum to about the units' capacity
    (estimated from the gate-open flow at the tailwater of n_units*Q_rated; discharges above the capacity are left
    out)."""
    if n_points < 2:
        raise ValueError(f"n_points = {n_points} must be at least 2")
    table = OnCamTable(unit or reference_on_cam_unit())
    q_top = plant.n_units * table.q_max(plant.z_pond - plant.tailwater(plant.n_units * plant.Q_rated))
    points = [best_point(plant, table, float(q)) for q in np.linspace(plant.Q_min, q_top, n_points)]
    # Discharges beyond what the units can pass (the spillway takes those) have no operating point.
    return [p for p in points if p.units > 0]
