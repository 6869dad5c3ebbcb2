"""Closed-form hydraulics of the waterway and the measurements that compare simulations with them.

Closed forms (frictionless, linear acoustics): Joukowsky's rise rho*a*v0 for a closure faster than
2L/a, Michaud's 2*rho*L*v0/T_c for a linear flow ramp slower than 2L/a, the rigid column's
rho*L/A*dQ/dt, and the surge tank's mass oscillation (period 2*pi*sqrt(L*A_s/(g*A_t)), amplitude
v0*sqrt(L*A_t/(g*A_s))).
"""
from __future__ import annotations

import math

import numpy as np


def joukowsky_rise(rho: float, a: float, v0: float) -> float:
    """Pressure rise [Pa] when a flow of velocity v0 is stopped faster than 2L/a."""
    return rho * a * v0


def michaud_rise(rho: float, length: float, v0: float, closure_time: float) -> float:
    """Peak pressure rise [Pa] at a valve whose flow is ramped linearly to zero in closure_time >= 2L/a."""
    return 2.0 * rho * length * v0 / closure_time


def surge_period(length: float, tunnel_area: float, shaft_area: float, g: float,
                 reservoir_area: float = math.inf) -> float:
    """Period [s] of the frictionless mass oscillation tunnel <-> surge shaft.

    A finite reservoir area adds its free surface in series with the shaft's:
    omega^2 = g*A_t/L*(1/A_s + 1/A_r).
    """
    omega2 = g * tunnel_area / length * (1.0 / shaft_area + 1.0 / reservoir_area)
    return 2.0 * math.pi / math.sqrt(omega2)


def surge_amplitude(length: float, tunnel_area: float, shaft_area: float, g: float, v0: float) -> float:
    """Level amplitude [m] in the shaft after a sudden stop of the tunnel velocity v0."""
    return v0 * math.sqrt(length * tunnel_area / (g * shaft_area))


def crossing_time(time: np.ndarray, signal: np.ndarray, level: float, after: float, rising: bool = True) -> float:
    """First time after ``after`` at which ``signal`` crosses ``level`` (linear interpolation between samples)."""
    beyond = signal >= level if rising else signal <= level
    candidates = np.flatnonzero((time > after) & beyond)
    if candidates.size == 0 or candidates[0] == 0:
        raise ValueError(f"the signal does not cross {level:g} {'upwards' if rising else 'downwards'} after t = {after:g} s")
    i = int(candidates[0])
    t0, t1, y0, y1 = time[i - 1], time[i], signal[i - 1], signal[i]
    return float(t0 + (level - y0) * (t1 - t0) / (y1 - y0))


def upward_crossings(time: np.ndarray, signal: np.ndarray, level: float, after: float) -> list[float]:
    """Every upward crossing of ``level`` after ``after``, interpolated."""
    above = signal >= level
    idx = np.flatnonzero(~above[:-1] & above[1:] & (time[1:] > after)) + 1
    return [float(time[i - 1] + (level - signal[i - 1]) * (time[i] - time[i - 1]) / (signal[i] - signal[i - 1]))
            for i in idx]
