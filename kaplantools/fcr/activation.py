"""FCR-D activation (power and energy 7.5 s after the start of the ramp) and deactivation.

Time zero of the evaluation is the moment the test frequency leaves the normal band (crosses 49.9 Hz for
FCR-D upwards, 50.1 Hz downwards): :func:`crossing_time`. With the activation a(t) = sign(dP_ss)(P(t) - P0):

* power:  a(t0 + 7.5 s) >= 0.86 |dP_ss|,
* energy: E = integral from t0 to t0 + 7.5 s of a dt >= 3.2 s |dP_ss| (an initial dip of a hydro unit's
  power, the water column's inverse response, counts negative).

The integral is the trapezoidal rule over the samples, with the end points interpolated linearly.

Capacity when the activation falls short (:func:`fcrd_capacity`): the capacity is reduced until the
activation and energy criteria hold for the measured response, C = min(|dP_ss|, a(7.5 s)/0.86,
E(7.5 s)/3.2 s) (docs/fcr.md section 6: the rule as the document's capacity reduction is described; its
formula could not be read line by line).

Deactivation (our reading, docs/fcr.md section "Deactivation"): after the frequency is back inside the
normal band at t1, the activation must have fallen to at most (1 - 0.86)|dP_ss| at t1 + 7.5 s, the mirror
of the activation requirement.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kaplantools.fcr.errors import FcrInputError, require_positive

ACTIVATION_TIME = 7.5
"""Time after t0 at which activation power and energy are evaluated [s]."""
POWER_FRACTION = 0.86
"""Share of |dP_ss| the activation must reach at 7.5 s."""
ENERGY_SECONDS = 3.2
"""Energy the activation must deliver by 7.5 s, in seconds of |dP_ss| [s]."""


def _series(t: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    p = np.asarray(p, dtype=float)
    if t.ndim != 1 or t.shape != p.shape or t.size < 2:
        raise FcrInputError(f"time and power must be 1-D of one length >= 2: t {t.shape}, p {p.shape}")
    if np.any(np.diff(t) <= 0):
        raise FcrInputError("time t must increase strictly")
    return t, p


def crossing_time(t: np.ndarray, f: np.ndarray, level: float, direction: int = -1) -> float:
    """First time the frequency ``f`` passes ``level`` [Hz] falling (direction -1, FCR-D upwards) or rising
    (+1, downwards), interpolated linearly between samples; a frequency that rests on the level and then
    leaves it passes it at the last sample on it."""
    t, f = _series(t, f)
    if direction not in (-1, 1):
        raise FcrInputError(f"crossing direction = {direction!r} must be -1 (falling) or +1 (rising)")
    d = direction * (f - level)
    idx = np.nonzero((d[:-1] <= 0) & (d[1:] > 0))[0]
    if idx.size == 0:
        raise FcrInputError(f"the frequency never passes level = {level!r} Hz in direction {direction:+d}")
    i = int(idx[0])
    return float(t[i] + (t[i + 1] - t[i]) * (-d[i]) / (d[i + 1] - d[i]))


def _integral(t: np.ndarray, a: np.ndarray, t0: float, t1: float) -> float:
    inner = (t > t0) & (t < t1)
    tt = np.concatenate([[t0], t[inner], [t1]])
    aa = np.concatenate([[np.interp(t0, t, a)], a[inner], [np.interp(t1, t, a)]])
    return float(np.sum(0.5 * (aa[1:] + aa[:-1]) * np.diff(tt)))


@dataclass(frozen=True)
class ActivationResult:
    t0: float
    power: float
    """Activation a(t0 + 7.5 s) [power unit]."""
    energy: float
    """Integral of a from t0 to t0 + 7.5 s [power unit * s]."""
    power_required: float
    energy_required: float

    @property
    def power_passed(self) -> bool:
        return self.power >= self.power_required

    @property
    def energy_passed(self) -> bool:
        return self.energy >= self.energy_required

    @property
    def passed(self) -> bool:
        return self.power_passed and self.energy_passed


def fcrd_activation(t: np.ndarray, p: np.ndarray, p0: float, t0: float, dp_ss: float,
                    t_eval: float = ACTIVATION_TIME, power_fraction: float = POWER_FRACTION,
                    energy_seconds: float = ENERGY_SECONDS) -> ActivationResult:
    """FCR-D activation of the power record (t, p) from the start value p0, time zero t0."""
    t, p = _series(t, p)
    t_eval = require_positive("t_eval (activation time)", t_eval)
    require_positive("power_fraction", power_fraction)
    require_positive("energy_seconds", energy_seconds)
    if not (abs(dp_ss) > 0):
        raise FcrInputError(f"dp_ss (steady-state FCR-D activation) = {dp_ss!r} must be non-zero")
    if t0 < t[0] or t0 + t_eval > t[-1]:
        raise FcrInputError(f"the record [{t[0]:.6g}, {t[-1]:.6g}] s does not cover t0 = {t0:.6g} s to "
                            f"t0 + {t_eval:.6g} s")
    a = np.sign(dp_ss) * (p - p0)
    return ActivationResult(t0=float(t0), power=float(np.interp(t0 + t_eval, t, a)),
                            energy=_integral(t, a, t0, t0 + t_eval),
                            power_required=power_fraction * abs(dp_ss),
                            energy_required=energy_seconds * abs(dp_ss))


@dataclass(frozen=True)
class DeactivationResult:
    t1: float
    remaining: float
    """Activation left at t1 + 7.5 s [power unit]."""
    allowed: float
    passed: bool


def fcrd_deactivation(t: np.ndarray, p: np.ndarray, p0: float, t1: float, dp_ss: float,
                      t_eval: float = ACTIVATION_TIME, power_fraction: float = POWER_FRACTION) -> DeactivationResult:
    """Deactivation: the activation left 7.5 s after the frequency re-entered the normal band at ``t1``."""
    t, p = _series(t, p)
    t_eval = require_positive("t_eval (deactivation time)", t_eval)
    if not (abs(dp_ss) > 0):
        raise FcrInputError(f"dp_ss (steady-state FCR-D activation) = {dp_ss!r} must be non-zero")
    if t1 < t[0] or t1 + t_eval > t[-1]:
        raise FcrInputError(f"the record [{t[0]:.6g}, {t[-1]:.6g}] s does not cover t1 = {t1:.6g} s to "
                            f"t1 + {t_eval:.6g} s")
    a = np.sign(dp_ss) * (p - p0)
    remaining = float(np.interp(t1 + t_eval, t, a))
    allowed = (1 - power_fraction) * abs(dp_ss)
    return DeactivationResult(t1=float(t1), remaining=remaining, allowed=allowed, passed=remaining <= allowed)


def fcrd_capacity(dp_ss: float, power: float, energy: float, power_fraction: float = POWER_FRACTION,
                  energy_seconds: float = ENERGY_SECONDS) -> float:
    """The FCR-D capacity the measured response qualifies for: the largest C <= |dP_ss| with
    a(7.5 s) >= power_fraction C and E(7.5 s) >= energy_seconds C, i.e. min(|dP_ss|, a/0.86, E/3.2 s);
    0 where the activation or the energy is not positive. ``power`` and ``energy`` are the activation
    (sign of dP_ss) of :func:`fcrd_activation`."""
    power_fraction = require_positive("power_fraction", power_fraction)
    energy_seconds = require_positive("energy_seconds", energy_seconds)
    if not (abs(dp_ss) > 0):
        raise FcrInputError(f"dp_ss (steady-state FCR-D activation) = {dp_ss!r} must be non-zero")
    return float(max(0.0, min(abs(dp_ss), power / power_fraction, energy / energy_seconds)))
