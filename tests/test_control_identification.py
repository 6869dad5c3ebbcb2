"""First-order identification and analytic linearisation (kaplantools.control.identification).

The model-based tests simulate KaplanHydro.Examples.GateStepResponse twice: as an FMU
(kaplantools.fmu, fmpy CVode) and with the native rumoca simulator.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from kaplantools.control.experiments import identify_gate_step
from kaplantools.control.simulation import Backend
from kaplantools.control.identification import (
    PlantParameters,
    identify_first_order,
    linearise_level_response,
    operating_point,
    steady_flow,
)

H_OP = 6.0  # thesis section 4.2.3: operating point 6 m
DELTA_OP = 1.247  # thesis Fig. 4.3: gate angle before the step


def steady_level(q: float, delta: float, plant: PlantParameters) -> float:
    """Level at which flow q is steady, written out from the penstock equation with dQ/dt = 0."""
    k = 0.5 * plant.r * math.sin(2 * plant.theta) * plant.A_runner
    w = q / k
    p_m = (0.5 * plant.J * w**2 + plant.Km * w) / k  # eqs 3.22, 3.25, 3.27 in steady state
    friction = (plant.Cf_pen + plant.Cf_gate * (2 - math.cos(delta - plant.delta0)) + plant.Cf_tur) * q**2
    return (friction + p_m) / (plant.rho * plant.g)


def test_identification_of_an_exact_first_order_response() -> None:
    """For y = y0 + k du (1 - exp(-(t - t0)/tau)) the definitions k = dy/du, tau = t(63 %) - t0 are exact."""
    k, tau, t0, du = -0.8, 3000.0, 1000.0, 0.25
    t = np.linspace(0.0, t0 + 20 * tau, 61001)  # 1 s grid: t0 is a sample
    u = np.where(t < t0, 1.0, 1.0 + du)
    y = 2.0 + np.where(t < t0, 0.0, k * du * (1.0 - np.exp(-(t - t0) / tau)))
    model = identify_first_order(t, u, y, t0)
    assert model.k == pytest.approx(k, rel=1e-6)
    assert model.tau == pytest.approx(tau, rel=1e-4)


def test_identification_rejects_bad_records() -> None:
    t = np.linspace(0.0, 10.0, 11)
    with pytest.raises(ValueError, match="no step in u"):
        identify_first_order(t, np.ones_like(t), t, 5.0)
    with pytest.raises(ValueError, match="does not change"):
        identify_first_order(t, np.where(t < 5, 0.0, 1.0), np.ones_like(t), 5.0)
    with pytest.raises(ValueError, match="outside the record"):
        identify_first_order(t, np.where(t < 5, 0.0, 1.0), t, 20.0)
    with pytest.raises(ValueError, match="equal length"):
        identify_first_order(t, t[:-1], t, 5.0)


def test_steady_flow_solves_the_steady_penstock_equation() -> None:
    """steady_flow inverts the steady pressure balance written out independently in steady_level."""
    plant = PlantParameters()
    for h, delta in ((6.0, 1.247), (18.0, math.radians(25)), (3.0, 0.5)):
        assert steady_level(steady_flow(h, delta, plant), delta, plant) == pytest.approx(h, rel=1e-12)


def test_analytic_linearisation_matches_finite_differences() -> None:
    """tau = A_dam/(dQ/dh) and k = -(dQ/ddelta)/(dQ/dh) against central differences of Q(h, delta)."""
    plant = PlantParameters()
    lin = linearise_level_response(H_OP, DELTA_OP, plant)
    eps_h, eps_d = 1e-4, 1e-6
    dq_dh = (steady_flow(H_OP + eps_h, DELTA_OP) - steady_flow(H_OP - eps_h, DELTA_OP)) / (2 * eps_h)
    dq_dd = (steady_flow(H_OP, DELTA_OP + eps_d) - steady_flow(H_OP, DELTA_OP - eps_d)) / (2 * eps_d)
    assert lin.dQ_dh == pytest.approx(dq_dh, rel=1e-6)
    assert lin.dQ_ddelta == pytest.approx(dq_dd, rel=1e-6)
    assert lin.model.tau == pytest.approx(plant.A_dam / dq_dh, rel=1e-6)
    assert lin.model.k == pytest.approx(-dq_dd / dq_dh, rel=1e-6)
    # The quasi-static assumption behind the closed form: penstock much faster than the dam.
    assert lin.penstock_time_constant < 1e-2 * lin.model.tau


def test_operating_point_inflow() -> None:
    """The inflow that makes 6 m steady at 1.247 rad, from the independent steady_level (Examples.GateStepResponse)."""
    point = operating_point(H_OP, DELTA_OP)
    assert steady_level(point.Q, DELTA_OP, PlantParameters()) == pytest.approx(H_OP, rel=1e-12)
    assert point.Q == pytest.approx(110.67, abs=0.005)


@pytest.fixture(scope="module", params=list(Backend), ids=lambda b: b.value)
def backend(request) -> Backend:
    return request.param


@pytest.fixture(scope="module")
def small_step(backend: Backend):
    return identify_gate_step(delta_step=0.01, backend=backend)


@pytest.fixture(scope="module")
def thesis_step(backend: Backend):
    return identify_gate_step(delta_step=0.1, backend=backend)


def test_model_starts_settled_at_the_operating_point(thesis_step) -> None:
    """GateStepResponse starts in steady state: the level stays at 6 m until the step (thesis Fig. 4.4 before 50 000 s)."""
    before = thesis_step.time < thesis_step.t_step
    assert np.max(np.abs(thesis_step.level[before] - H_OP)) < 1e-9


def test_small_step_identification_agrees_with_linearisation(small_step) -> None:
    """k and tau read off the simulated 0.01 rad step agree with the closed-form linearisation within 2 %."""
    assert small_step.identified.k == pytest.approx(small_step.analytic.model.k, rel=0.02)
    assert small_step.identified.tau == pytest.approx(small_step.analytic.model.tau, rel=0.02)


def test_thesis_step_gain_is_the_exact_steady_level_change(thesis_step) -> None:
    """The 0.1 rad step (thesis Fig. 4.3) is large enough to be nonlinear: its gain is the exact steady
    level change, computed with steady_level at the unchanged inflow, not the tangent gain."""
    plant = PlantParameters()
    q = operating_point(H_OP, DELTA_OP).Q
    secant = (steady_level(q, DELTA_OP + 0.1, plant) - H_OP) / 0.1
    assert thesis_step.identified.k == pytest.approx(secant, rel=0.002)
    assert thesis_step.identified.tau == pytest.approx(thesis_step.analytic.model.tau, rel=0.02)
    # The secant exceeds the tangent gain by several per cent, which is why the small step is used above.
    assert thesis_step.gain_error > 0.02
