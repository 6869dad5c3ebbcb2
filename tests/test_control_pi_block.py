"""KaplanHydro.Control.LimitedPI on its own: open-loop step response and limits.

The test model tests/models/PIStepTest.mo applies a setpoint step of height e_step
at t = 10 s against a zero measurement to LimitedPI(K = 2, Ti = 5 s, limits
[-1, 3], x_start = 0.1). Every test runs twice: as an FMU (kaplantools.fmu, fmpy CVode)
and with the native rumoca simulator.
Expected values are the analytic response of F = K(1 + 1/(s Ti)) (thesis eq 4.2)
and the equilibria of the anti-windup laws documented in LimitedPI.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.control.simulation import Backend, simulate

MODELS = Path(__file__).resolve().parent / "models"
K, TI, Y_MIN, Y_MAX, X_START, T_STEP = 2.0, 5.0, -1.0, 3.0, 0.1, 10.0
DV_STOP = 1e-3 * (Y_MAX - Y_MIN)  # LimitedPI default


def run(backend: Backend, anti_windup: str, e_step: float, stop_time: float = 60.0, m_step: float = 0.0) -> dict[str, np.ndarray]:
    result = simulate(
        "PIStepTest", stop_time, 0.25,
        params={"e_step": e_step, "m_step": m_step},
        outputs=("pi.y", "pi.I", "pi.v"),
        modifiers={"pi": f"antiWindup=KaplanHydro.Types.AntiWindup.{anti_windup}"},
        backend=backend, rtol=1e-9, roots=[MODELS],
    )
    return {"time": result.time, **result.values}


def analytic_unlimited(t: np.ndarray, e_step: float) -> np.ndarray:
    """x_start before the step, x_start + K e (1 + (t - t_step)/Ti) after it (eq 4.2 step response)."""
    return np.where(t < T_STEP, X_START, X_START + K * e_step * (1.0 + (t - T_STEP) / TI))


BACKENDS = pytest.mark.parametrize("backend", list(Backend), ids=lambda b: b.value)


@BACKENDS
@pytest.mark.parametrize("anti_windup", ["None", "BackCalculation", "ConditionalIntegration"])
@pytest.mark.parametrize("e_step", [0.5, -0.4])
def test_step_response_is_K_times_one_plus_t_over_Ti_then_clamps(backend: Backend, anti_windup: str, e_step: float) -> None:
    r = run(backend, anti_windup, e_step)
    t, y = r["time"], r["pi.y"]
    expected = analytic_unlimited(t, e_step)
    inside = (expected > Y_MIN) & (expected < Y_MAX)
    # The sample at t_step itself may show either side of the jump, depending on how the step is sampled.
    compare = inside & (np.abs(t - T_STEP) > 1e-9)
    assert compare.sum() > 20
    np.testing.assert_allclose(y[compare], expected[compare], rtol=0, atol=1e-6)
    beyond = ~inside
    assert beyond.sum() > 20
    np.testing.assert_allclose(y[beyond], np.clip(expected[beyond], Y_MIN, Y_MAX), rtol=0, atol=1e-6)
    assert np.all(y <= Y_MAX) and np.all(y >= Y_MIN)


@BACKENDS
def test_without_anti_windup_the_integral_part_winds_up(backend: Backend) -> None:
    """None: I = x_start + K/Ti e (t - t_step) keeps growing past the limit."""
    r = run(backend, "None", 0.5)
    expected_I = X_START + K / TI * 0.5 * (r["time"][-1] - T_STEP)
    assert r["pi.I"][-1] == pytest.approx(expected_I, abs=1e-6)
    assert r["pi.I"][-1] > Y_MAX + 5.0


@BACKENDS
def test_back_calculation_with_Tt_equal_Ti_holds_the_integral_part_at_the_limit(backend: Backend) -> None:
    """BackCalculation, Tt = Ti: equilibrium I = y_lim + K e (Tt/Ti - 1) = y_lim (LimitedPI documentation)."""
    for e_step, limit in ((0.5, Y_MAX), (-0.4, Y_MIN)):
        r = run(backend, "BackCalculation", e_step, stop_time=200.0)
        assert r["pi.I"][-1] == pytest.approx(limit, abs=1e-4)


@BACKENDS
def test_conditional_integration_stops_the_integral_part_just_beyond_the_limit(backend: Backend) -> None:
    """ConditionalIntegration: integration fades out until v = y_max + dv_stop, so I = y_max + dv_stop - K e."""
    e_step = 0.5
    r = run(backend, "ConditionalIntegration", e_step, stop_time=200.0)
    assert r["pi.v"][-1] == pytest.approx(Y_MAX + DV_STOP, abs=1e-4)
    assert r["pi.I"][-1] == pytest.approx(Y_MAX + DV_STOP - K * e_step, abs=1e-4)


@BACKENDS
@pytest.mark.parametrize("scheme", ["BackCalculation", "ConditionalIntegration"])
def test_anti_windup_releases_the_limit_when_the_error_reverses(backend: Backend, scheme: str) -> None:
    """e = +0.5 from 10 s (saturating at y_max from 19.5 s), e = -0.5 from t_reverse = 40 s.

    With anti-windup I sits at (or just beyond) y_max, so v = K e + I drops below y_max at once.
    Without it I = 0.1 + 0.2*30 = 6.1 at 40 s must first integrate down to y_max - K e = 4,
    which takes (6.1 - 4)/0.2 = 10.5 s (analytic, rate K/Ti*e = -0.2 /s).
    """
    release: dict[str, float] = {}
    for name in ("None", scheme):
        r = run(backend, name, 0.5, stop_time=80.0, m_step=1.0)
        t, y = r["time"], r["pi.y"]
        off_limit = np.nonzero((t > 40.0) & (y < Y_MAX - 1e-6))[0]
        release[name] = float(t[off_limit[0]]) - 40.0
    assert release[scheme] <= 0.25  # first sample after the reversal
    assert release["None"] == pytest.approx(10.5, abs=0.25)
