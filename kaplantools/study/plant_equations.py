"""Closed-form results of the library's plant equations (thesis chapter 3).

The steady pressure balance from dam to tailwater, with dQ/dt = dw/dt = 0,
gives the flow the plant passes at a level and gate angle, and the runner
torque at a flow; the experiment report and the control design use them
independently of any simulator.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: Optimal wicket-gate angle of the open-loop plant (thesis section 3.1.3) [rad].
DELTA_OPTIMAL: float = math.radians(25.0)


@dataclass(frozen=True)
class PlantParameters:
    """Parameters of the plant equations (thesis tables 3.1-3.2 and section 3.2.3)."""

    rho: float = 1000.0
    """Water density [kg/m3]."""
    g: float = 9.8
    """Gravitational acceleration [m/s2]."""
    A_dam: float = 190000.0
    """Reservoir surface area [m2]."""
    L_pen: float = 1000.0
    """Penstock length [m]."""
    A_pen: float = 28.0
    """Penstock cross-section [m2]."""
    Cf_pen: float = 1.0
    """Penstock friction coefficient [Pa s2/m6]."""
    Cf_gate: float = 0.5
    """Wicket-gate friction coefficient at the optimal angle [Pa s2/m6]."""
    delta0: float = math.radians(25.0)
    """Optimal vane angle [rad]."""
    Cf_tur: float = 0.05
    """Runner friction coefficient [Pa s2/m6]."""
    r: float = 2.0
    """Mean runner radius [m]."""
    A_runner: float = 12.6
    """Runner cross-section [m2]."""
    theta: float = math.radians(45.0)
    """Runner blade angle [rad]."""
    J: float = 12385.0
    """Inertia of turbine and rotor, also the generator-load law M_gen = J/2 w^2 [kg m2]."""
    Km: float = 1.0
    """Mechanical friction coefficient [N m s/rad]."""

    def __post_init__(self) -> None:
        for name in ("rho", "g", "A_dam", "L_pen", "A_pen", "r", "A_runner", "J"):
            if getattr(self, name) <= 0:
                raise ValueError(f"PlantParameters: {name} = {getattr(self, name)} must be positive")
        if not 0 < self.theta < math.pi / 2:
            raise ValueError(f"PlantParameters: blade angle theta = {self.theta} rad must lie in (0, pi/2)")

    @property
    def k_runner(self) -> float:
        """Runner factor k = 1/2 r sin(2 theta) A_runner [m2] of eqs 3.22 and 3.24 (Q = k w)."""
        return 0.5 * self.r * math.sin(2.0 * self.theta) * self.A_runner

    def quadratic_loss(self, delta: float) -> float:
        """Coefficient C(delta) of Q^2 in the steady pressure balance [Pa s2/m6].

        Friction of penstock, gate (eq 3.13) and runner, plus the generator
        load 1/2 J w^2 (eq 3.27) referred to the flow through w = Q/k and
        p_m = M/k.
        """
        k = self.k_runner
        gate = self.Cf_gate * (2.0 - math.cos(delta - self.delta0))
        return self.Cf_pen + gate + self.Cf_tur + 0.5 * self.J / k**3

    def linear_loss(self) -> float:
        """Coefficient of Q in the steady pressure balance: mechanical friction Km w / k [Pa s/m3]."""
        return self.Km / self.k_runner**2

    def flow_inertance(self) -> float:
        """Coefficient of dQ/dt in the pressure balance [Pa s2/m3]: water column plus rotor."""
        return self.rho * self.L_pen / self.A_pen + self.J / self.k_runner**2


def steady_flow(h: float, delta: float, plant: PlantParameters = PlantParameters()) -> float:
    """Flow Q(h, delta) that the plant passes in steady state at level h and gate angle delta.

    Solves rho g h = C(delta) Q^2 + b Q (dQ/dt = 0 in the penstock equation) for its
    positive root.
    """
    if h <= 0.0:
        raise ValueError(f"level h must be positive, got {h} m")
    c = plant.quadratic_loss(delta)
    b = plant.linear_loss()
    head = plant.rho * plant.g * h
    # Root written as 2a/(b + sqrt(...)) because b << sqrt(...) would cancel in the textbook form.
    return 2.0 * head / (b + math.sqrt(b * b + 4.0 * c * head))


def steady_torque(q: float, plant: PlantParameters = PlantParameters()) -> float:
    """Runner torque M_in [N.m] at steady flow q: load 1/2*J*w^2 plus friction Km*w, w = q/k (eqs 3.24-3.27)."""
    w = q / plant.k_runner
    return 0.5 * plant.J * w * w + plant.Km * w
