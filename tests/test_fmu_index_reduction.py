"""Index reduction, causalisation and initialisation of the FMU route on small models.

Each expected value is derived in the test from the model's equations.
"""
from __future__ import annotations

import math
import re

import casadi as ca
import numpy as np
import pytest

from kaplantools.fmu.blt import causalize
from kaplantools.fmu.dae import load_dae_source
from kaplantools.fmu.errors import StructuralError, UnsupportedModelError
from kaplantools.fmu.index_reduction import reduce_index
from kaplantools.fmu.initialization import initial_state_function
from kaplantools.fmu.system import build_system, node_name

# Two rigidly coupled masses, written as a user would connect them: each mass
# has its own position state and the coupling is a position constraint
# (index 3).  Newton: (m1 + m2)*a = F(t).
TWO_MASSES = """
model TwoMasses
  parameter Real m1 = 2, m2 = 3;
  Real x1(start = 0.5, fixed = true);
  Real v1(start = 0, fixed = true);
  Real x2;
  Real v2;
  Real f "coupling force";
equation
  v1 = der(x1);
  m1*der(v1) = f + 10*sin(time);
  v2 = der(x2);
  m2*der(v2) = -f;
  x1 = x2;
end TwoMasses;
"""

# The plant's index-2 structure in miniature: a water column (flow Q) drives a
# runner rigidly tied to it (w = Q/k), the runner's inertia J and friction.
WATER_RUNNER = """
model WaterRunner
  parameter Real L = 2, J = 3, k = 0.5, c = 0.1, p0 = 4;
  Real Q(start = 1, fixed = true);
  Real w(start = 7);
  Real M;
  Real phi(start = 0, fixed = true);
equation
  L*der(Q) = p0 - c*Q*abs(Q) - M/k;
  w = Q/k;
  J*der(w) = M - c*w;
  der(phi) = w;
end WaterRunner;
"""

# y + y^3 = x is an algebraic loop that is not linear in y.
NONLINEAR_LOOP = """
model NonlinearLoop
  Real x(start = 2, fixed = true);
  Real y(start = 1);
equation
  y + y^3 = x;
  der(x) = -y;
end NonlinearLoop;
"""

# The level h is fixed but the state is the mass m = rho*A*h.
MASS_STATE = """
model MassState
  parameter Real rho = 1000, A = 4, h0 = 3, q = 2;
  Real m;
  Real h(start = h0, fixed = true);
equation
  m = rho*A*h;
  der(m) = rho*(q - 0.5*h);
end MassState;
"""


def _causal(source: str, model: str):
    system = build_system(load_dae_source(source, model))
    reduced = reduce_index(system)
    return system, reduced, causalize(reduced)


def _defaults(system) -> list[float]:
    return [p.default for p in system.parameters]


def _eval(causal, t: float, x: list[float], p: list[float]) -> dict[str, float]:
    dae = causal.reduced.system.dae
    nodes = list(causal.values)
    f = ca.Function("f", [causal.t, causal.x, causal.u, causal.p], [ca.vertcat(*[causal.values[n] for n in nodes])])
    vals = np.array(f(t, x, [], p)).ravel()
    return {node_name(dae, n): float(v) for n, v in zip(nodes, vals)}


def test_index3_two_masses_keeps_fixed_states_and_obeys_newton() -> None:
    system, reduced, causal = _causal(TWO_MASSES, "TwoMasses")
    dae = system.dae
    states = {node_name(dae, n) for n in reduced.states}
    # x1, v1 carry the fixed start values, so they are the states kept.
    assert states == {"x1", "v1"}
    t, x1, v1 = 0.7, 0.5, 0.3
    vals = _eval(causal, t, [x1, v1], _defaults(system))
    accel = 10 * math.sin(t) / (2 + 3)
    assert vals["der(v1)"] == pytest.approx(accel, rel=1e-12)
    assert vals["der(v2)"] == pytest.approx(accel, rel=1e-12)
    assert vals["x2"] == pytest.approx(x1, rel=1e-12)
    assert vals["v2"] == pytest.approx(v1, rel=1e-12)
    assert vals["f"] == pytest.approx(-3 * accel, rel=1e-12)


def test_index2_water_runner_reduces_to_flow_and_angle_states() -> None:
    system, reduced, causal = _causal(WATER_RUNNER, "WaterRunner")
    dae = system.dae
    assert {node_name(dae, n) for n in reduced.states} == {"Q", "phi"}
    assert {node_name(dae, n) for n in reduced.dummies} == {"der(w)"}
    L, J, k, c, p0 = 2, 3, 0.5, 0.1, 4
    Q = 1.3
    vals = _eval(causal, 0.0, [Q, 0.0], _defaults(system))
    # Eliminating M and der(w) = der(Q)/k: (L + J/k^2) der(Q) = p0 - c Q|Q| - c Q/k^2.
    dQ = (p0 - c * Q * abs(Q) - c * Q / k**2) / (L + J / k**2)
    assert vals["der(Q)"] == pytest.approx(dQ, rel=1e-12)
    assert vals["w"] == pytest.approx(Q / k, rel=1e-12)
    assert vals["der(phi)"] == pytest.approx(Q / k, rel=1e-12)


def test_nonlinear_loop_is_solved_by_newton() -> None:
    system, reduced, causal = _causal(NONLINEAR_LOOP, "NonlinearLoop")
    assert any(not b.linear for b in causal.blocks)
    vals = _eval(causal, 0.0, [2.0], [])
    # y + y^3 = 2 has the real root y = 1.
    assert vals["y"] == pytest.approx(1.0, abs=1e-10)
    vals = _eval(causal, 0.0, [10.0], [])
    assert vals["y"] == pytest.approx(2.0, abs=1e-10)  # 2 + 8 = 10


def test_fixed_algebraic_start_determines_the_state() -> None:
    system, reduced, causal = _causal(MASS_STATE, "MassState")
    assert [node_name(system.dae, n) for n in reduced.states] == ["m"]
    f = initial_state_function(causal, "x0")
    p = {p.variable.name: p.default for p in system.parameters}
    x0 = float(f(0.0, [], _defaults(system)))
    assert x0 == pytest.approx(p["rho"] * p["A"] * p["h0"], rel=1e-12)


def test_unbalanced_or_unsupported_models_are_refused() -> None:
    # Initial equations are translated (tests/test_fmu_initial.py), not refused.
    assert load_dae_source("model I Real x; initial equation x = 2; equation der(x) = -x; end I;", "I").initial_residuals
    # when/reinit is supported now (tests/test_fmu_discrete.py); a computed terminate() message is refused.
    with pytest.raises(UnsupportedModelError, match="terminate"):
        load_dae_source(
            "model W Real x(start=1, fixed=true); equation der(x) = -x; "
            "when x < 0.5 then terminate(\"x = \" + String(x)); end when; end W;",
            "W",
        )
    # Structurally singular: y appears in no equation that can determine it.
    src = "model S Real x(start=1, fixed=true); Real y; equation der(x) = -x; x = 2*x + 0*y; end S;"
    with pytest.raises(StructuralError):
        reduce_index(build_system(load_dae_source(src, "S")))


def test_generated_fmus_of_small_models_integrate_correctly(tmp_path) -> None:
    """The C code (including the code-generated Newton solver) reproduces known solutions."""
    from fmpy.validation import validate_fmu
    from scipy.integrate import solve_ivp

    from kaplantools.fmu.build import build_fmu_from_dae
    from kaplantools.fmu.simulate import simulate_fmu

    masses = build_fmu_from_dae(load_dae_source(TWO_MASSES, "TwoMasses"), tmp_path)
    assert validate_fmu(str(masses)) == []
    res = simulate_fmu(masses, 5.0, output_interval=0.05, outputs=["x1", "x2", "f"], rtol=1e-9)
    t = res.time
    # a = 10 sin(t)/(m1 + m2) = 2 sin t, v(0) = 0, x(0) = 0.5  =>  x = 0.5 + 2 (t - sin t)
    exact = 0.5 + 2.0 * (t - np.sin(t))
    np.testing.assert_allclose(res["x1"], exact, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(res["x2"], exact, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(res["f"], -3.0 * 2.0 * np.sin(t), rtol=1e-6, atol=1e-8)

    loop = build_fmu_from_dae(load_dae_source(NONLINEAR_LOOP, "NonlinearLoop"), tmp_path)
    assert validate_fmu(str(loop)) == []
    res = simulate_fmu(loop, 3.0, output_interval=0.03, outputs=["x", "y"], rtol=1e-9)

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        y = np.roots([1.0, 0.0, 1.0, -x[0]])
        return [-float(np.real(y[np.argmin(np.abs(np.imag(y)))]))]

    ref = solve_ivp(rhs, (0.0, 3.0), [2.0], t_eval=res.time, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(res["x"], ref.y[0], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(res["y"] + res["y"] ** 3, res["x"], rtol=1e-9, atol=1e-12)


ASSERTS = """
model Asserts
  parameter Integer n = 3;
  parameter Boolean b = true;
  Real x(start = 1, fixed = true);
equation
  assert(x > 0.5, "x below 0.5: " + String(x, significantDigits=3), AssertionLevel.warning);
  assert(x > 0.1, "x = " + String(x, significantDigits=3) + ", n = " + String(n) + ", b = " + String(b));
  der(x) = -x;
end Asserts;
"""


def test_assert_levels_and_string_formatting(tmp_path) -> None:
    from kaplantools.fmu.build import build_fmu_from_dae
    from kaplantools.fmu.errors import ModelAssertionError
    from kaplantools.fmu.simulate import simulate_fmu

    fmu = build_fmu_from_dae(load_dae_source(ASSERTS, "Asserts"), tmp_path)
    # x = exp(-t) passes 0.5 at t = ln 2: one warning, reported once, and the run goes on.
    res = simulate_fmu(fmu, 1.5, outputs=["x"])
    assert res["x"][-1] == pytest.approx(math.exp(-1.5), rel=1e-5)
    assert len(res.warnings) == 1 and res.warnings[0].startswith("x below 0.5: 0.")
    # x reaches 0.1 at t = ln 10 = 2.30: the error-level assert stops the run with
    # Modelica's String() formatting (3 significant digits; Integer and Boolean as such).
    with pytest.raises(ModelAssertionError) as info:
        simulate_fmu(fmu, 5.0, outputs=["x"])
    match = re.fullmatch(r"x = (0\.1|0\.0\d{1,3}), n = 3, b = true", str(info.value))
    assert match, str(info.value)
    assert 0.09 < float(match.group(1)) <= 0.1


def test_linear_block_without_outside_inputs_is_solved(tmp_path) -> None:
    # x1 = x2 couples two unit masses: the reduced system has a linear block (f and the dummy
    # derivatives) that reads no time, state, input or parameter. Closed form: both move with
    # der(v) = -1/2 from v = 1, so x1 = t - t^2/4 and f = -1/2.
    from kaplantools.fmu.build import build_fmu_from_dae
    from kaplantools.fmu.simulate import simulate_fmu

    src = ("model D Real x1(start=0, fixed=true); Real v1(start=1, fixed=true); Real x2; Real v2; Real f; "
           "equation der(x1) = v1; der(v1) = f; der(x2) = v2; der(v2) = -f - 1; x1 = x2; end D;")
    fmu = build_fmu_from_dae(load_dae_source(src, "D"), tmp_path)
    res = simulate_fmu(fmu, 2.0, output_interval=0.1, outputs=["x1", "x2", "f"], rtol=1e-9)
    np.testing.assert_allclose(res["x1"], res.time - res.time**2 / 4, atol=1e-8)
    np.testing.assert_allclose(res["x2"], res["x1"], atol=1e-12)
    np.testing.assert_allclose(res["f"], -0.5, atol=1e-12)
