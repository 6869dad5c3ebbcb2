"""Closed-form results of the library's plant equations (thesis chapter 3).

Used by the experiment report to state what the equations imply (outflow
capacity, steady state), independently of any simulator.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class PlantParameters:
    """Parameters of the open-loop plant with the defaults of thesis tables 3.1-3.2, section 3.2.3."""

    g: float = 9.8
    rho: float = 1000.0
    A_dam: float = 190000.0
    L: float = 1000.0
    A_pen: float = 28.0
    Cf_pen: float = 1.0
    Cf_gate: float = 0.5
    delta: float = math.radians(25)
    delta0: float = math.radians(25)
    Cf_tur: float = 0.05
    r: float = 2.0
    A_runner: float = 12.6
    theta: float = math.radians(45)
    J: float = 12385.0
    Km: float = 1.0

    def __post_init__(self) -> None:
        for name in ("g", "rho", "A_dam", "L", "A_pen", "r", "A_runner", "J"):
            if getattr(self, name) <= 0:
                raise ValueError(f"PlantParameters: {name} = {getattr(self, name)} must be positive")
        if not 0 < self.theta < math.pi / 2:
            raise ValueError(f"PlantParameters: theta = {self.theta} rad must lie in (0, pi/2)")

    @property
    def k_runner(self) -> float:
        """1/2*r*sin(2*theta)*A_runner [m2] (eqs 3.22, 3.24)."""
        return 0.5 * self.r * math.sin(2 * self.theta) * self.A_runner

    @property
    def hydraulic_loss(self) -> float:
        """Sum of the quadratic loss coefficients [Pa.s2/m6] (eqs 3.7, 3.13, 3.18)."""
        gate = self.Cf_gate * (2 - math.cos(self.delta - self.delta0))
        return self.Cf_pen + gate + self.Cf_tur

    def steady_flow(self, h: float) -> float:
        """Steady flow [m3/s] the plant passes at dam level h [m].

        With dQ/dt = dw/dt = 0 the pressure balance from the dam to the tailwater
        is rho*g*h = (loss + J/(2k^3))*Q^2 + Km/k^2*Q, a quadratic in Q >= 0.
        """
        k = self.k_runner
        a = self.hydraulic_loss + 0.5 * self.J / k**3
        b = self.Km / k**2
        c = -self.rho * self.g * h
        return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)

    def steady_level(self, q: float) -> float:
        """Level [m] at which the plant passes q [m3/s] in steady state (inverse of steady_flow)."""
        k = self.k_runner
        return ((self.hydraulic_loss + 0.5 * self.J / k**3) * q * q + self.Km / k**2 * q) / (self.rho * self.g)

    def steady_torque(self, q: float) -> float:
        """Runner torque M_in [N.m] at steady flow q: the load 1/2*J*w^2 plus friction Km*w (eqs 3.24-3.27)."""
        w = q / self.k_runner
        return 0.5 * self.J * w * w + self.Km * w
