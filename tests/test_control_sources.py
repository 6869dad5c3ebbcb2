"""KaplanHydro.Control.Constant, Step and Ramp in tests/models/SourcesTest.mo (FMU and native back ends).

Expected values are the blocks' defining formulas, as documented in each class, and
their integrals.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.control.simulation import Backend, simulate
from kaplantools.simulation.trajectories import Trajectories

MODELS = Path(__file__).resolve().parent / "models"


@pytest.fixture(scope="module", params=list(Backend), ids=lambda b: b.value)
def result(request) -> Trajectories:
    return simulate("SourcesTest", 100.0, 0.5, outputs=["const.y", "step.y", "ramp.y", "x_step", "x_ramp"],
                    backend=request.param, rtol=1e-10, roots=[MODELS])


def test_constant(result: Trajectories) -> None:
    np.testing.assert_allclose(result["const.y"], 6.0, rtol=0, atol=0)


def test_step(result: Trajectories) -> None:
    t, y = result.time, result["step.y"]
    np.testing.assert_allclose(y[t < 50.0], 1.247, rtol=0, atol=1e-12)
    np.testing.assert_allclose(y[t > 50.0], 1.347, rtol=0, atol=1e-12)
    expected = 1.247 * t + 0.1 * np.maximum(t - 50.0, 0.0)
    np.testing.assert_allclose(result["x_step"], expected, rtol=0, atol=1e-6)


def test_ramp_is_continuous_and_clipped(result: Trajectories) -> None:
    t, y = result.time, result["ramp.y"]
    s = np.clip((t - 30.0) / 20.0, 0.0, 1.0)
    np.testing.assert_allclose(y, 1.0 - 2.0 * s, rtol=0, atol=1e-12)
    assert np.max(np.abs(np.diff(y))) <= 2.0 * 0.5 / 20.0 + 1e-12
    # Integral of 1 - 2 s(t): t - 2 * (area under the clipped ramp).
    area = np.where(t < 30.0, 0.0, np.where(t < 50.0, (t - 30.0) ** 2 / 40.0, 10.0 + (t - 50.0)))
    np.testing.assert_allclose(result["x_ramp"], t - 2.0 * area, rtol=0, atol=1e-6)
