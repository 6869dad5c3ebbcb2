"""The bounds of the FCR benches' tight OpenModelica comparisons (tests/omc_support.py tight_excess).

Expected values are built in closed form: a reference speed w(t) = w0 + s sin(t) and a compared speed off by a
chosen multiple of rtol |w|; a power off by a chosen share of its range. Each bound must pass just inside and fail
just outside, so that the comparison can fail.
"""
from __future__ import annotations

import numpy as np
import pytest

from omc_support import BUS_HELD_SPEED, BUS_REFERENCE_RTOL, BUS_SPEED_RTOL_MULTIPLE, reference_rtol, tight_excess
from kaplantools.simulation.trajectories import Trajectories

BENCH = "KaplanHydro.Examples.FCR.FCRNTest"
RTOL = 1e-9
W0 = 14.28  # rad/s, the reference unit's rated speed
SWING = 2.4e-6 * W0  # the bench's measured swing of w on the 50 Hz bus


def _pair(speed_error: float, power_share: float) -> tuple[Trajectories, Trajectories, np.ndarray]:
    t = np.linspace(0.0, 600.0, 6001)
    w = W0 + 0.5 * SWING * np.sin(2 * np.pi * t / 60)
    p = 20e6 + 1.5e6 * np.sin(2 * np.pi * t / 60)
    p_range = float(p.max() - p.min())
    ref = Trajectories(t, {"generator.w": w, "generator.P_el": p})
    other = Trajectories(t, {"generator.w": w + speed_error, "generator.P_el": p + power_share * p_range})
    return ref, other, t


@pytest.mark.parametrize("factor, passes", [(0.98, True), (1.02, False)])
def test_the_bus_held_speed_is_bounded_by_a_multiple_of_rtol_times_its_value(factor: float, passes: bool) -> None:
    w_max = W0 + 0.5 * SWING
    ref, other, grid = _pair(factor * BUS_SPEED_RTOL_MULTIPLE * RTOL * w_max, 0.0)
    excess = tight_excess(BENCH, ref, other, ["generator.w", "generator.P_el"], grid, RTOL)
    assert excess["generator.w"] == pytest.approx(factor, rel=1e-6)
    assert (max(excess.values()) <= 1) is passes
    # The same speed error on an example whose speed is not held by a bus is measured against 1e-4 of its range.
    plain = tight_excess("KaplanHydro.Examples.IslandLoadStep", ref, other, ["generator.w"], grid, RTOL)
    assert plain["generator.w"] == pytest.approx(factor * BUS_SPEED_RTOL_MULTIPLE * RTOL * w_max / SWING / 1e-4,
                                                 rel=1e-3)
    assert plain["generator.w"] > 10


@pytest.mark.parametrize("share, passes", [(0.98e-4, True), (1.02e-4, False)])
def test_the_other_signals_of_the_benches_keep_1e_4_of_their_range(share: float, passes: bool) -> None:
    ref, other, grid = _pair(0.0, share)
    excess = tight_excess(BENCH, ref, other, ["generator.w", "generator.P_el"], grid, RTOL)
    assert excess["generator.P_el"] == pytest.approx(share / 1e-4, rel=1e-3)
    assert (max(excess.values()) <= 1) is passes


def test_only_the_bus_held_benches_get_the_tighter_reference() -> None:
    assert set(BUS_HELD_SPEED) == {"KaplanHydro.Examples.FCR.FCRNTest", "KaplanHydro.Examples.FCR.FCRDTest"}
    assert reference_rtol(BENCH, RTOL) == BUS_REFERENCE_RTOL == 1e-11
    assert reference_rtol("KaplanHydro.Examples.IslandLoadStep", RTOL) == RTOL
