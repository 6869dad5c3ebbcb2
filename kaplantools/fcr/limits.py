"""The linearity requirement and the per-entity capacity limits of the FCR products.

Linearity (docs/fcr.md section 6): the stationary activation a_i measured at the test levels df_i is compared
with the linear characteristic of the unit's droop, a_lin(df) = C clip((|df| - db)/df_full, 0, 1) (C the
capacity, db the deadband, df_full the full-activation deviation beyond it); the requirement holds when every
|a_i - a_lin(df_i)| <= tolerance C. The tolerance is a parameter; its default 0.1 (10 % of the capacity) is our
choice, because the requirement text could not be read (docs/fcr.md section 9).

Per-entity limits (2023 edition, as summarised in docs/fcr.md section 6): at most 70 MW of each product per
entity and direction, and at most 100 MW of FCR-N and FCR-D together per direction (upwards: FCR-N + FCR-D
upwards; downwards: FCR-N + FCR-D downwards).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from kaplantools.fcr.errors import FcrInputError, require_positive

LINEARITY_TOLERANCE = 0.1
"""Largest deviation of a stationary activation from the linear characteristic, share of the capacity."""
ENTITY_PRODUCT_LIMIT_MW = 70.0
"""Largest capacity of one product per entity and direction [MW]."""
ENTITY_COMBINED_LIMIT_MW = 100.0
"""Largest FCR-N plus FCR-D capacity per entity and direction [MW]."""


@dataclass(frozen=True)
class LinearityResult:
    deviations: tuple[float, ...]
    """(a_i - a_lin(df_i))/C at each level."""
    tolerance: float
    worst: float
    """Largest |deviation|."""

    @property
    def passed(self) -> bool:
        return self.worst <= self.tolerance


def linear_activation(df: float, capacity: float, df_full: float, deadband: float = 0.0) -> float:
    """a_lin(df): the activation of an ideal droop (sign of -df: a frequency below nominal activates upwards)."""
    x = min(max((abs(df) - deadband) / df_full, 0.0), 1.0)
    return float(-np.sign(df) * capacity * x)


def linearity_check(deviations_hz: Sequence[float], activations: Sequence[float], capacity: float, df_full: float,
                    deadband: float = 0.0, tolerance: float = LINEARITY_TOLERANCE) -> LinearityResult:
    """The linearity requirement on stationary activations ``activations`` at the frequency deviations
    ``deviations_hz`` (f - f_n) [Hz]; activations in the capacity's unit, positive upwards."""
    capacity = require_positive("linearity: capacity", capacity)
    df_full = require_positive("linearity: df_full (full-activation deviation)", df_full)
    tolerance = require_positive("linearity: tolerance", tolerance)
    if deadband < 0:
        raise FcrInputError(f"linearity: deadband = {deadband!r} Hz must not be negative")
    if len(deviations_hz) != len(activations) or len(activations) == 0:
        raise FcrInputError(f"linearity: {len(deviations_hz)} levels and {len(activations)} activations must be "
                            "non-empty and of one length")
    dev = tuple(float((a - linear_activation(df, capacity, df_full, deadband)) / capacity)
                for df, a in zip(deviations_hz, activations))
    return LinearityResult(deviations=dev, tolerance=tolerance, worst=float(max(abs(d) for d in dev)))


@dataclass(frozen=True)
class EntityLimitResult:
    upward_MW: float
    """FCR-N + FCR-D upwards [MW]."""
    downward_MW: float
    """FCR-N + FCR-D downwards [MW]."""
    products_passed: bool
    combined_passed: bool

    @property
    def passed(self) -> bool:
        return self.products_passed and self.combined_passed


def entity_limits(fcrn_MW: float, fcrd_up_MW: float, fcrd_down_MW: float,
                  product_limit_MW: float = ENTITY_PRODUCT_LIMIT_MW,
                  combined_limit_MW: float = ENTITY_COMBINED_LIMIT_MW) -> EntityLimitResult:
    """The per-entity limits on the prequalified capacities of one entity [MW] (see the module)."""
    for name, v in (("fcrn_MW", fcrn_MW), ("fcrd_up_MW", fcrd_up_MW), ("fcrd_down_MW", fcrd_down_MW)):
        if not (v >= 0 and v < float("inf")):
            raise FcrInputError(f"entity limits: {name} = {v!r} must be a finite number >= 0")
    require_positive("entity limits: product_limit_MW", product_limit_MW)
    require_positive("entity limits: combined_limit_MW", combined_limit_MW)
    up, down = fcrn_MW + fcrd_up_MW, fcrn_MW + fcrd_down_MW
    return EntityLimitResult(upward_MW=float(up), downward_MW=float(down),
                             products_passed=max(fcrn_MW, fcrd_up_MW, fcrd_down_MW) <= product_limit_MW,
                             combined_passed=max(up, down) <= combined_limit_MW)
