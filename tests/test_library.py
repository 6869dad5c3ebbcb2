"""The KaplanHydro library compiled and simulated natively with rumoca.

Expected values come from the thesis (Quilisch 2008, tables 3.1-3.2, section 3.2.3)
or from the closed-form steady state of the model's own equations, computed
here independently of the compiler.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from kaplantools.library import experiment_annotation, library_classes
from kaplantools.simulation.native import NativeSimulationError, compile_model, simulate_native

PLANT = "KaplanHydro.Examples.OpenLoopPlant"

SIMULATABLE = [c.name for c in library_classes() if c.simulatable_kind]
EXAMPLES = [n for n in SIMULATABLE if n.startswith("KaplanHydro.Examples.")]


def test_library_has_the_thesis_components() -> None:
    expected = {
        "KaplanHydro.Components." + name
        for name in ("Dam", "Penstock", "WicketGate", "KaplanTurbine", "TurbineInertia",
                     "GeneratorLoad", "WaterSource", "Tailwater")
    }
    assert expected <= set(SIMULATABLE)


@pytest.mark.parametrize("name", SIMULATABLE)
def test_every_model_and_block_compiles_balanced(name: str) -> None:
    structure = compile_model(name).structure()
    assert structure.is_balanced, f"{name}: {structure.n_equations} equations for {structure.n_unknowns} unknowns"


def _has_top_level_inputs(name: str) -> bool:
    return len(compile_model(name).inputs.names) > 0


CLOSED_EXAMPLES = [n for n in EXAMPLES if not _has_top_level_inputs(n)]
DRIVEN_EXAMPLES = [n for n in EXAMPLES if n not in CLOSED_EXAMPLES]


@pytest.mark.parametrize("name", CLOSED_EXAMPLES)
def test_every_closed_example_simulates_to_its_stop_time(name: str) -> None:
    experiment = experiment_annotation(name)
    assert "StopTime" in experiment and "Tolerance" in experiment
    stop = experiment["StopTime"]
    result = simulate_native(name, stop, experiment.get("Interval", stop / 500))
    assert result.time[-1] == pytest.approx(stop)
    for values in result.values.values():
        assert np.all(np.isfinite(values))


def test_examples_with_top_level_inputs_declare_exactly_the_plant_set_points() -> None:
    # rumoca 0.10.2 cannot drive top-level inputs natively: these examples are simulated
    # through their FMUs (tests/test_fmu_*.py), here only their interface is checked.
    # OpenLoopPlantIO.mo: gate angle, blade angle, inflow; DamLevelControlIO.mo and ThreePlantCascadeYear.mo
    # (ThreePlantCascade with use_Q_in = true): the inflow only.
    expected = {"KaplanHydro.Examples.OpenLoopPlantIO": ["Q_in", "delta", "theta"],
                "KaplanHydro.Examples.DamLevelControlIO": ["Q_in"],
                "KaplanHydro.Examples.ThreePlantCascadeYear": ["Q_in"]}
    assert sorted(DRIVEN_EXAMPLES) == sorted(expected)
    for name, inputs in expected.items():
        assert sorted(compile_model(name).inputs.names) == inputs, name


TWO_PENSTOCKS = """
model TwoPenstocks
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.WaterSource source;
  KaplanHydro.Components.Dam dam;
  KaplanHydro.Components.Penstock upper(L=400, Cf=0.4);
  KaplanHydro.Components.Penstock lower(L=600, Cf=0.6, fix_Q_start=false);
  KaplanHydro.Components.WicketGate gate;
  KaplanHydro.Components.KaplanTurbine turbine;
  KaplanHydro.Components.TurbineInertia inertia;
  KaplanHydro.Components.GeneratorLoad generator;
  KaplanHydro.Components.Tailwater tailwater;
equation
  connect(source.port, dam.port_a);
  connect(dam.port_b, upper.port_a);
  connect(upper.port_b, lower.port_a);
  connect(lower.port_b, gate.port_a);
  connect(gate.port_b, turbine.port_a);
  connect(turbine.port_b, tailwater.port);
  connect(turbine.flange, inertia.flange_a);
  connect(inertia.flange_b, generator.flange);
end TwoPenstocks;
"""


def test_two_penstocks_in_series_equal_one_of_their_total_length() -> None:
    """Closed form: rigid pipes in series of equal area add their inertances rho*L/A and loss coefficients.

    400 m + 600 m with Cf 0.4 + 0.6 is the OpenLoopPlant penstock (1000 m, Cf 1.0); only the
    upper pipe fixes the start flow, the lower one carries the same flow.
    """
    import rumoca

    from kaplantools.simulation.native import simulate_compiled
    from kaplantools.paths import LIBRARY_DIR

    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(TWO_PENSTOCKS, model="TwoPenstocks")
    assert compiled.structure().is_balanced
    names = ["dam.h", "turbine.M_in"]
    split = simulate_compiled(compiled, "TwoPenstocks", 20000.0, 10.0, outputs=["dam.h", "turbine.M_in", "lower.Q"],
                              rtol=1e-9)
    single = simulate_native(PLANT, 20000.0, 10.0, outputs=names, rtol=1e-9)
    for name in names:
        np.testing.assert_allclose(split[name], single[name], rtol=1e-6)
    assert split["lower.Q"][0] == pytest.approx(200.0)


def closed_form_steady_state(q_in: float = 200.0) -> dict[str, float]:
    """Steady state of the thesis equations with the OpenLoopPlant parameters.

    dh/dt = 0 gives Q = Q_in; eq 3.24 gives w; dw/dt = 0 with eqs 3.25-3.27 gives
    M_in = 1/2*J*w^2 + Km*w; eq 3.22 gives p_m; the pressure balance from dam to
    tailwater (eqs 3.1, 3.3, 3.4-3.7, 3.13, 3.15-3.18) gives h.
    """
    rho, g = 1000.0, 9.8
    cf_pen, cf_gate, cf_tur = 1.0, 0.5, 0.05
    r, a_runner, theta = 2.0, 12.6, math.radians(45)
    j, km = 12385.0, 1.0
    k = 0.5 * r * math.sin(2 * theta) * a_runner
    q = q_in
    w = q / k
    m_in = 0.5 * j * w**2 + km * w
    p_m = m_in / k
    gate_factor = 2 - math.cos(0.0)  # delta = delta0 = 25 deg
    h = ((cf_pen + cf_gate * gate_factor + cf_tur) * q**2 + p_m) / (rho * g)
    p_shaft = m_in * w
    eta = p_m / (p_m + cf_tur * q**2)
    return {"dam.h": h, "penstock.Q": q, "turbine.w": w, "turbine.M_in": m_in,
            "turbine.p_m": p_m, "turbine.P_shaft": p_shaft, "turbine.eta": eta}


@pytest.fixture(scope="module")
def settled_plant() -> dict[str, float]:
    # 2e6 s is about 55 level time constants (A_dam/(dQ/dh) ~ 36 000 s): settled far below 1e-3.
    names = list(closed_form_steady_state())
    result = simulate_native(PLANT, 2.0e6, 1000.0, outputs=names)
    return {n: float(result[n][-1]) for n in names}


def test_steady_state_equals_closed_form(settled_plant: dict[str, float]) -> None:
    for name, exact in closed_form_steady_state().items():
        assert settled_plant[name] == pytest.approx(exact, rel=1e-3), name


@pytest.mark.parametrize(
    ("name", "thesis_value"),
    [  # thesis table 3.2 and section 3.2.3
        ("penstock.Q", 200.0),
        ("dam.h", 18.0),
        ("turbine.w", 15.7),
        ("turbine.P_shaft", 24e6),
        ("turbine.M_in", 1.529715e6),
        ("turbine.p_m", 120143.0),
    ],
)
def test_steady_state_near_thesis_design_point(settled_plant: dict[str, float], name: str, thesis_value: float) -> None:
    assert settled_plant[name] == pytest.approx(thesis_value, rel=0.06)


def test_water_volume_balance() -> None:
    """A_dam*(h(t) - h(0)) equals the integral of Q_in - Q (closed-form mass balance, eq 3.2)."""
    result = simulate_native(PLANT, 20000.0, 0.5, outputs=["dam.h", "penstock.Q", "source.Q"], rtol=1e-8)
    net_inflow = result["source.Q"] - result["penstock.Q"]
    moved = np.concatenate([[0.0], np.cumsum(0.5 * (net_inflow[1:] + net_inflow[:-1]) * np.diff(result.time))])
    stored = 190000.0 * (result["dam.h"] - result["dam.h"][0])
    assert abs(moved[-1]) > 1e4  # the test is meaningful only if water was moved
    assert np.max(np.abs(stored - moved)) <= 1e-6 * abs(moved[-1])


@pytest.mark.parametrize(
    ("params", "message"),
    [
        # Values without trailing zeros: rumoca 0.10.2's String() drops the trailing
        # zeros of integers (String(-1000) gives "-1"), which would test the compiler.
        ({"dam.A": -190001.5}, "Dam: surface area A = -190002 m2 must be positive"),
        ({"penstock.L": -1234.0}, "Penstock: length L = -1234 m must be positive"),
        ({"penstock.A": -28.0}, "Penstock: cross-sectional area A = -28 m2 must be positive"),
        ({"turbine.A": -12.6}, "KaplanTurbine: runner area A = -12.6 m2 must be positive"),
        ({"turbine.r": -2.0}, "KaplanTurbine: mean runner radius r = -2 m must be positive"),
        ({"inertia.J": -12385.0}, "TurbineInertia: moment of inertia J = -12385 kg.m2 must be positive"),
        ({"inertia.J": 0.0}, "TurbineInertia: moment of inertia J = 0 kg.m2 must be positive"),
        ({"gate.delta_fixed": math.radians(85)}, "WicketGate: vane angle delta_fixed = 1.48353 rad lies outside [0, 1.39626] rad"),
        ({"gate.delta_fixed": -0.1}, "WicketGate: vane angle delta_fixed = -0.1 rad lies outside [0, 1.39626] rad"),
        ({"turbine.theta_fixed": math.radians(100)}, "KaplanTurbine: blade angle theta_fixed = 1.74533 rad lies outside (0, 90 deg)"),
        ({"turbine.theta_fixed": -0.2}, "KaplanTurbine: blade angle theta_fixed = -0.2 rad lies outside (0, 90 deg)"),
        ({"source.Q_fixed": 0.0}, "Dam: the reservoir has run dry"),
    ],
)
def test_bad_input_stops_with_a_named_message(params: dict[str, float], message: str) -> None:
    with pytest.raises(NativeSimulationError) as error:
        simulate_native(PLANT, 200000.0, 1000.0, params=params)
    assert message in str(error.value)


def test_larger_inflow_gives_higher_final_level() -> None:
    low = simulate_native(PLANT, 200000.0, 1000.0, params={"source.Q_fixed": 200.0}, outputs=["dam.h"])
    high = simulate_native(PLANT, 200000.0, 1000.0, params={"source.Q_fixed": 250.0}, outputs=["dam.h"])
    assert high["dam.h"][-1] > low["dam.h"][-1]


def test_larger_dam_changes_level_more_slowly() -> None:
    small = simulate_native(PLANT, 20000.0, 100.0, params={"dam.A": 190000.0}, outputs=["dam.h"])
    large = simulate_native(PLANT, 20000.0, 100.0, params={"dam.A": 500000.0}, outputs=["dam.h"])
    change_small = abs(small["dam.h"][-1] - small["dam.h"][0])
    change_large = abs(large["dam.h"][-1] - large["dam.h"][0])
    assert change_small > 1e-3
    assert change_large < change_small
