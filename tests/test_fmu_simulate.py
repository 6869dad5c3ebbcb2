"""simulate_fmu on the example FMUs: inputs, start values, Modelica asserts, unknown names."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

from fmu_support import BuiltFmus, built_fmus, delta_step_inputs
from kaplantools.fmu.errors import FmuSimulationError, ModelAssertionError, UnknownVariableError
from kaplantools.fmu.simulate import simulate_fmu

OPEN_LOOP = "KaplanHydro.Examples.OpenLoopPlant"
OPEN_LOOP_IO = "KaplanHydro.Examples.OpenLoopPlantIO"
DEG = math.pi / 180.0


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


def test_gate_step_away_from_the_optimum_raises_the_level(fmus: BuiltFmus) -> None:
    # WicketGate: loss Cf*(2 - cos(delta - 25 deg))*Q*|Q| is smallest at 25 deg, so
    # opening the gate to 35 deg throttles the outflow and the reservoir fills higher.
    stop_time, t_step = 200000.0, 20000.0
    path = fmus.path(OPEN_LOOP_IO)
    const = simulate_fmu(path, stop_time, output_interval=1000.0,
                         inputs=delta_step_inputs(stop_time, t_step, 25 * DEG, 25 * DEG), outputs=["dam.h", "delta"])
    step = simulate_fmu(path, stop_time, output_interval=1000.0,
                        inputs=delta_step_inputs(stop_time, t_step, 25 * DEG, 35 * DEG), outputs=["dam.h", "delta"])
    assert step["delta"][-1] == pytest.approx(35 * DEG)
    assert step["delta"][0] == pytest.approx(25 * DEG)
    before = step.time < t_step
    # Same inputs before the step: equal to the integration tolerance (the step
    # changes where the integrator stops, hence not bit-identical).
    np.testing.assert_allclose(step["dam.h"][before], np.interp(step.time[before], const.time, const["dam.h"]), rtol=1e-6)
    assert step["dam.h"][-1] > const["dam.h"][-1] + 0.01


def test_input_mapping_and_structured_array_agree(fmus: BuiltFmus) -> None:
    stop_time, t_step = 100000.0, 20000.0
    path = fmus.path(OPEN_LOOP_IO)
    arr = simulate_fmu(path, stop_time, output_interval=1000.0,
                       inputs=delta_step_inputs(stop_time, t_step, 25 * DEG, 35 * DEG), outputs=["dam.h"])
    mapping = simulate_fmu(
        path, stop_time, output_interval=1000.0,
        inputs={"delta": ([0.0, t_step, t_step, stop_time], [25 * DEG, 25 * DEG, 35 * DEG, 35 * DEG]), "Q_in": 200.0},
        outputs=["dam.h"],
    )
    np.testing.assert_allclose(mapping["dam.h"], arr["dam.h"], rtol=1e-9)


def test_parameter_start_values_reach_the_initial_state(fmus: BuiltFmus) -> None:
    # Dam.h has start=h_start, fixed=true although the state is the mass; Penstock.Q
    # has start=Q_start, fixed=true.  Changing the parameters must move the start.
    res = simulate_fmu(fmus.path(OPEN_LOOP), 100.0, output_interval=10.0,
                       start_values={"dam.h_start": 10.0, "penstock.Q_start": 150.0}, outputs=["dam.h", "penstock.Q", "dam.m"])
    assert res["dam.h"][0] == pytest.approx(10.0, abs=1e-9)
    assert res["penstock.Q"][0] == pytest.approx(150.0, abs=1e-9)
    # m = rho*A*h with rho = 1000 (Environment) and A = 190000 m2 (OpenLoopPlant.mo).
    assert res["dam.m"][0] == pytest.approx(1000.0 * 190000.0 * 10.0, rel=1e-12)


def test_parameter_assert_surfaces_the_modelica_message(fmus: BuiltFmus) -> None:
    # Penstock.mo: assert(L > 0, "Penstock: length L = " + String(L) + " m must be positive")
    with pytest.raises(ModelAssertionError) as info:
        simulate_fmu(fmus.path(OPEN_LOOP), 10.0, start_values={"penstock.L": -5.0}, outputs=["dam.h"])
    assert str(info.value) == "Penstock: length L = -5 m must be positive"


def test_run_time_assert_surfaces_the_modelica_message(fmus: BuiltFmus) -> None:
    # Without inflow the reservoir drains; Dam.mo asserts h > 0 with the level in the message.
    with pytest.raises(ModelAssertionError) as info:
        simulate_fmu(fmus.path(OPEN_LOOP), 200000.0, start_values={"source.Q_fixed": 0.0}, outputs=["dam.h"])
    match = re.fullmatch(r"Dam: the reservoir has run dry \(level h = (\S+) m\)", str(info.value))
    assert match, str(info.value)
    level = float(match.group(1))
    assert -0.1 < level <= 0.0


def test_unknown_names_are_reported_with_the_model(fmus: BuiltFmus) -> None:
    path = fmus.path(OPEN_LOOP)
    with pytest.raises(UnknownVariableError, match=r"'penstock\.LL'.*KaplanHydro\.Examples\.OpenLoopPlant"):
        simulate_fmu(path, 10.0, start_values={"penstock.LL": 1.0})
    with pytest.raises(UnknownVariableError, match=r"'nope'.*OpenLoopPlant"):
        simulate_fmu(path, 10.0, outputs=["nope"])
    with pytest.raises(UnknownVariableError, match=r"'delta' is not an input"):
        simulate_fmu(path, 10.0, inputs={"delta": 0.5})
    with pytest.raises(FmuSimulationError, match="calculated"):
        simulate_fmu(path, 10.0, start_values={"turbine.w": 3.0})


def test_result_contains_requested_outputs_on_the_grid(fmus: BuiltFmus) -> None:
    res = simulate_fmu(fmus.path(OPEN_LOOP), 1000.0, output_interval=10.0, outputs=["dam.h", "turbine.M_in"])
    assert res.names == ["dam.h", "turbine.M_in"]
    assert len(res.time) == 101 and res.time[-1] == pytest.approx(1000.0)
    with pytest.raises(UnknownVariableError):
        res["penstock.Q"]


# OpenLoopPlant with the blade angle ramped inside the model: the reference for
# driving OpenLoopPlantIO's theta input from outside.
THETA_RAMP = """
model ThetaRamp
  extends KaplanHydro.Examples.OpenLoopPlant(turbine(use_theta_in=true, theta_fixed=0.7));
  KaplanHydro.Control.Ramp ramp(offset=0.7, height=-0.2, duration=200, startTime=1000);
equation
  connect(ramp.y, turbine.theta_in);
end ThetaRamp;
"""


def test_blade_angle_ramp_through_inputs_matches_the_ramp_inside_the_model(fmus: BuiltFmus, tmp_path) -> None:
    # Q = k(theta)*w ties the flow to the speed through theta; the blade servomotor makes theta
    # a state, so the index reduction needs no derivative of the input and the FMU's inputs are
    # exactly the three top-level inputs. Driving theta from outside must reproduce the model
    # whose Ramp block sits inside.
    import rumoca
    from fmpy import read_model_description

    from kaplantools.fmu.build import build_fmu_from_dae
    from kaplantools.fmu.dae import FlatDae
    from kaplantools.paths import LIBRARY_DIR

    inputs = sorted(v.name for v in read_model_description(str(fmus.path(OPEN_LOOP_IO))).modelVariables
                    if v.causality == "input")
    assert inputs == ["Q_in", "delta", "theta"]
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(THETA_RAMP, model="ThetaRamp")
    inside = build_fmu_from_dae(FlatDae.from_dict(compiled.to_dict("dae"), "ThetaRamp"), tmp_path)
    stop_time, names = 3000.0, ["dam.h", "penstock.Q", "turbine.w", "turbine.theta"]
    ref = simulate_fmu(inside, stop_time, output_interval=10.0, outputs=names, rtol=1e-9)
    theta = ([0.0, 1000.0, 1200.0, stop_time], [0.7, 0.7, 0.5, 0.5])
    driven = simulate_fmu(fmus.path(OPEN_LOOP_IO), stop_time, output_interval=10.0, outputs=names, rtol=1e-9,
                          start_values={"turbine.theta_fixed": 0.7}, inputs={"theta": theta})
    for name in names:
        np.testing.assert_allclose(np.interp(ref.time, driven.time, driven[name]), ref[name], rtol=1e-6)
    # The ramp must have moved the plant, or the comparison above would prove nothing.
    assert ref["turbine.theta"][-1] == pytest.approx(0.5, abs=1e-6)
    assert abs(ref["penstock.Q"][-1] - ref["penstock.Q"][0]) > 1.0
