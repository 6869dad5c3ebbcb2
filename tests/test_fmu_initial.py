"""Initial equations in the FMU route: steady starts, fixed=false parameters, and the start's diagnostics.

Expected values: closed-form equilibria of the test models (stated at each
test) and rumoca 0.10.2's native simulation of the same model.  Deviations are
max |error| / (max - min) of each signal ("of range").
"""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import rumoca
from fmpy import read_model_description

from kaplantools.fmu.build import build_fmu_from_dae
from kaplantools.fmu.dae import FlatDae, load_dae_source
from kaplantools.fmu.errors import FmuSimulationError
from kaplantools.fmu.initialization import InitializationError, UnderdeterminedStartWarning
from kaplantools.fmu.simulate import simulate_fmu

MODELS = Path(__file__).resolve().parent / "models"
RTOL = 1e-10  # both simulators, so that their own errors stay well below the 1e-6 compared


def _model(name: str) -> rumoca.Model:
    return rumoca.Session(roots=[str(MODELS)]).load(str(MODELS / f"{name}.mo"), model=name)


def _fmu(name: str, directory: Path) -> Path:
    return build_fmu_from_dae(FlatDae.from_dict(_model(name).to_dict("dae"), name), directory)


def _of_range(got: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(got - ref)) / (np.max(ref) - np.min(ref)))


def _native_deviation(name: str, fmu: Path, stop: float, dt: float, signals: list[str]) -> dict[str, float]:
    native = _model(name).simulate(t=(0.0, stop), config=rumoca.SimConfig(rtol=RTOL, atol=RTOL, dt=dt))
    res = simulate_fmu(fmu, stop, output_interval=dt, outputs=signals, rtol=RTOL)
    t = np.asarray(native.time)
    # At the inflow step both record a left and a right limit: compare regular points only.
    keep = np.concatenate([[True], np.diff(t) > 0]) & np.concatenate([np.diff(t) > 0, [True]])
    return {s: _of_range(np.interp(t[keep], res.time, res[s]), np.asarray(native[s])[keep]) for s in signals}


def test_steady_state_start_lands_on_the_closed_form_equilibrium(tmp_path: Path) -> None:
    # SteadyTank.mo: der(h) = der(y) = 0 at t = 0 with A*der(h) = Q1 - k*sqrt(h), T*der(y) = h - y
    # gives h = y = (Q1/k)^2 = (1/0.5)^2 = 4 m; the start values (h = 1, y = 0) are only guesses.
    fmu = _fmu("SteadyTank", tmp_path)
    res = simulate_fmu(fmu, 150.0, output_interval=0.5, outputs=["h", "y", "der(h)"], rtol=RTOL)
    h_eq = (1.0 / 0.5) ** 2
    h_range = np.ptp(res["h"])  # up to the new equilibrium (1.5/0.5)^2 = 9 m after the step at t = 50
    assert h_range > 4.0
    before = res.time < 50.0
    assert np.max(np.abs(res["h"][before] - h_eq)) / h_range <= 1e-6
    assert np.max(np.abs(res["y"][before] - h_eq)) / np.ptp(res["y"]) <= 1e-6
    assert abs(res["der(h)"][0]) <= 1e-9
    # After the step the level rises towards (Q2/k)^2 = 9 m.
    assert res["h"][-1] > 8.9
    deviation = _native_deviation("SteadyTank", fmu, 150.0, 0.5, ["h", "y"])
    assert max(deviation.values()) <= 1e-6, deviation


def test_fixed_false_parameter_is_determined_by_the_initial_equation(tmp_path: Path) -> None:
    # FreeParameterTank.mo: h(0) = h0 = 9 m (fixed) and der(h) = 0 give k = Q1/sqrt(h0) = 1.5/3 = 0.5;
    # k_double = 2*k is bound to it.  After the step to Q2 = 2 the level settles at (Q2/k)^2 = 16 m.
    fmu = _fmu("FreeParameterTank", tmp_path)
    by_name = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    assert by_name["k"].causality == "calculatedParameter" and by_name["k"].initial == "calculated"
    assert by_name["k_double"].causality == "calculatedParameter"
    res = simulate_fmu(fmu, 300.0, output_interval=0.5, outputs=["h", "k", "k_double", "Q_out"], rtol=RTOL)
    assert res["k"][0] == pytest.approx(0.5, rel=1e-12)
    assert res["k_double"][0] == pytest.approx(1.0, rel=1e-12)
    assert res["Q_out"][0] == pytest.approx(1.5, rel=1e-12)
    assert res["h"][-1] == pytest.approx(16.0, abs=0.01)
    assert max(_native_deviation("FreeParameterTank", fmu, 300.0, 0.5, ["h", "Q_out"]).values()) <= 1e-6
    # Another h0 at simulation time: the FMU solves the start again, k = 1.5/sqrt(2.25) = 1.
    res = simulate_fmu(fmu, 10.0, output_interval=1.0, outputs=["h", "k"], rtol=RTOL, start_values={"h0": 2.25})
    assert res["k"][0] == pytest.approx(1.0, rel=1e-12)
    assert np.allclose(res["h"], 2.25, rtol=0, atol=1e-9)


def _build(source: str, name: str, directory: Path) -> Path:
    return build_fmu_from_dae(load_dae_source(source, name), directory)


def test_over_determined_start_is_a_build_error_naming_variables_and_equations(tmp_path: Path) -> None:
    source = ("model Over Real x(start=1, fixed=true); Real y(start=0, fixed=true);"
              " initial equation x = 2; equation der(x) = -x; der(y) = x - y; end Over;")
    with pytest.raises(InitializationError, match="over-determined") as info:
        _build(source, "Over", tmp_path)
    message = str(info.value)
    assert "x = 1 (fixed start value)" in message and "initial equation x = 2" in message
    assert "variables x" in message
    assert list(tmp_path.iterdir()) == []  # nothing half-written


def test_inconsistent_start_is_a_build_error(tmp_path: Path) -> None:
    # der(x) = a is a constant: der(x) = 0 cannot hold, and nothing then determines x.
    source = "model Bad parameter Real a = 1; Real x; initial equation der(x) = 0; equation der(x) = a; end Bad;"
    with pytest.raises(InitializationError, match="over-determined") as info:
        _build(source, "Bad", tmp_path)
    assert "initial equation der(x) = 0" in str(info.value) and "der(x)" in str(info.value)


def test_start_without_a_solution_at_the_defaults_is_a_build_error(tmp_path: Path) -> None:
    # der(x) = 0 needs x^2 = c, which has no real root for c = -1.
    source = ("model NoRoot parameter Real c = -1; Real x(start=2); initial equation der(x) = 0;"
              " equation der(x) = c - x*x; end NoRoot;")
    with pytest.raises(InitializationError, match="does not converge.*largest scaled residual") as info:
        _build(source, "NoRoot", tmp_path)
    assert "der(x) = c - x*x" in str(info.value) or "initial equation der(x) = 0" in str(info.value)


def test_under_determined_start_fixes_the_free_states_with_a_warning(tmp_path: Path) -> None:
    source = ("model Under Real x(start=2); Real y(start=3, fixed=true); Real z(start=5);"
              " equation der(x) = -x; der(y) = -y; der(z) = x - z; end Under;")
    with pytest.warns(UnderdeterminedStartWarning, match="x, z") as record:
        fmu = _build(source, "Under", tmp_path)
    assert "y" not in str(record[0].message).split(": ")[-1].split(", ")
    res = simulate_fmu(fmu, 1.0, output_interval=0.5, outputs=["x", "y", "z"], rtol=RTOL)
    # Modelica 8.6: the free states start at their start values.
    assert (res["x"][0], res["y"][0], res["z"][0]) == (2.0, 3.0, 5.0)
    # A complete start gives no warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnderdeterminedStartWarning)
        _build("model Full Real x(start=2, fixed=true); equation der(x) = -x; end Full;", "Full", tmp_path)


def test_start_that_does_not_converge_fails_with_its_largest_residual(tmp_path: Path) -> None:
    source = ("model Root parameter Real c = 1; Real x(start=2); initial equation der(x) = 0;"
              " equation der(x) = c - x*x; end Root;")
    fmu = _build(source, "Root", tmp_path)
    # c = 1: x = 1 (the root that Newton from the start value 2 reaches).
    assert simulate_fmu(fmu, 1.0, output_interval=0.5, outputs=["x"], rtol=RTOL)["x"][0] == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(FmuSimulationError, match="did not converge: largest scaled residual") as info:
        simulate_fmu(fmu, 1.0, output_interval=0.5, outputs=["x"], start_values={"c": -1.0})
    assert "der(x) = c - x*x" in str(info.value) or "initial equation der(x) = 0" in str(info.value)


def test_free_parameter_that_nothing_determines_is_a_build_error(tmp_path: Path) -> None:
    source = "model P parameter Real k(fixed=false); Real x(start=1, fixed=true); equation der(x) = -k*x; end P;"
    with pytest.raises(InitializationError, match="under-determined.*nothing determines k"):
        _build(source, "P", tmp_path)


def test_steady_start_works_in_co_simulation_too(tmp_path: Path) -> None:
    from fmpy import simulate_fmu as fmpy_simulate

    fmu = _fmu("SteadyTank", tmp_path)
    res = fmpy_simulate(str(fmu), fmi_type="CoSimulation", stop_time=40.0, output_interval=1.0, output=["h", "y"])
    # Closed form as above: h = y = (Q1/k)^2 = 4 m until the inflow step at t = 50.
    assert np.max(np.abs(res["h"] - 4.0)) <= 1e-9 and np.max(np.abs(res["y"] - 4.0)) <= 1e-9


def test_steady_start_against_a_fixed_library_start_names_the_library_variable(tmp_path: Path) -> None:
    # In the thesis plant der(dam.h) = 0 means outflow = inflow (eq 3.1), which fixes the penstock
    # flow Q = Q_in; Penstock fixes Q = Q_start too, so asking for a steady level on top
    # over-determines the start (the kind of start OpenHPL's issue #73 reported) even though both
    # say 200 m3/s, and the error names the two conditions.
    from kaplantools.paths import LIBRARY_DIR

    source = ("model SteadyPlant extends KaplanHydro.Examples.OpenLoopPlant; "
              "initial equation der(dam.h) = 0; end SteadyPlant;")
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR.parent)]).loads(source, model="SteadyPlant")
    with pytest.raises(InitializationError, match="over-determined") as info:
        build_fmu_from_dae(FlatDae.from_dict(compiled.to_dict("dae"), "SteadyPlant"), tmp_path)
    assert "initial equation der(dam.h) = 0" in str(info.value)
    assert "penstock.Q = penstock.Q_start (fixed start value)" in str(info.value)
    assert "variables der(dam.h), penstock.Q" in str(info.value)


def test_numerically_inconsistent_start_is_a_build_error_naming_an_equation(tmp_path: Path) -> None:
    # Structurally square (two conditions for two states) but x + y = 1 and 2*x + 2*y = 3 contradict.
    source = ("model Clash Real x(start=1); Real y(start=1); initial equation x + y = 1; 2*x + 2*y = 3;"
              " equation der(x) = -x; der(y) = -y; end Clash;")
    with pytest.raises(InitializationError, match="does not converge.*singular") as info:
        _build(source, "Clash", tmp_path)
    assert "initial equation x + y = 1" in str(info.value) and "initial equation 2*x + 2*y = 3" in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_binding_of_a_fixed_false_parameter_acts_as_an_initial_equation(tmp_path: Path) -> None:
    # k(fixed=false) = 2*a: k = 6, and der(x) = -k*x from x(0) = 1 gives x(1) = exp(-6).
    source = ("model Bound parameter Real a = 3; parameter Real k(fixed=false) = 2*a;"
              " Real x(start=1, fixed=true); equation der(x) = -k*x; end Bound;")
    res = simulate_fmu(_build(source, "Bound", tmp_path), 1.0, output_interval=0.5, outputs=["x", "k"], rtol=RTOL)
    assert res["k"][0] == pytest.approx(6.0, rel=1e-12)
    assert res["x"][-1] == pytest.approx(np.exp(-6.0), rel=1e-6)


def test_steady_start_with_a_discrete_input_and_a_later_when_step(tmp_path: Path) -> None:
    # Initial equations and discrete behaviour together: der(x) = u - a*x with the steady
    # start der(x) = 0 gives x(0) = u0/a = 1/2 = 0.5; the when-clause sets u = 3 at t = 1,
    # after which x = 1.5 + (0.5 - 1.5)*exp(-a*(t - 1)) (closed form of the linear ODE).
    source = """
model InitDiscrete
  parameter Real a = 2;
  discrete Real u(start = 1, fixed = true);
  Real x(start = 0);
initial equation
  der(x) = 0;
equation
  der(x) = u - a*x;
  when time >= 1 then
    u = 3;
  end when;
end InitDiscrete;
"""
    fmu = build_fmu_from_dae(load_dae_source(source, "InitDiscrete"), tmp_path)
    res = simulate_fmu(fmu, 4.0, output_interval=0.01, outputs=["x", "u"], rtol=RTOL)
    exact = np.where(res.time < 1.0, 0.5, 1.5 - np.exp(-2.0 * np.clip(res.time - 1.0, 0.0, None)))
    # Output points at t = 1 itself may show either side of the event; compare away from it.
    away = np.abs(res.time - 1.0) > 1e-9
    assert _of_range(res["x"][away], exact[away]) <= 1e-6
    assert res["u"][0] == 1.0 and res["u"][-1] == 3.0
