"""The elastic waterway (ElasticPenstock, SurgeTank, Valve) against closed-form hydraulics.

Every expected value is a closed form of frictionless linear acoustics or of the rigid water column,
computed in the test from the example's parameters; rumoca's native simulator runs the models.
Runs are shared through module-scoped fixtures to keep the suite cheap.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import rumoca

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import NativeSimulationError, simulate_compiled, simulate_native
from kaplantools.simulation.trajectories import Trajectories
from kaplantools.study.hydraulics import crossing_time, upward_crossings

RHO, G, P_ATM = 1000.0, 9.8, 1e5  # KaplanHydro.Environment defaults (thesis table 3.1)
# KaplanHydro.Examples.WaterHammer: H0 = 300 m, L = 600 m, a = 1000 m/s, v0 = 2 m/s, A = 1 m2,
# linear closure in T_c = 0.3 s = 0.25*2L/a starting at t = 0.1 s.
H0, L, A_WAVE, V0, T_CLOSE = 300.0, 600.0, 1000.0, 2.0, 0.1
JOUKOWSKY = RHO * A_WAVE * V0  # 2.0 MPa
GRID = (10, 20, 40, 80)
DEFAULT_N = 40  # ElasticPenstock.N, chosen from the grid study below


def _run(source: str, name: str, stop: float, interval: float, outputs: list[str],
         params: dict[str, float] | None = None, rtol: float | None = None) -> Trajectories:
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(source, model=name)
    return simulate_compiled(compiled, name, stop, interval, params=params, outputs=outputs, rtol=rtol)


def _water_hammer(n: int, valve: str = "", stop: float = 4.0, interval: float = 0.001) -> Trajectories:
    modifiers = f"penstock(N={n})" + (f", valve({valve})" if valve else "")
    name = f"WaterHammerN{n}"
    source = f"model {name}\n  extends KaplanHydro.Examples.WaterHammer({modifiers});\nend {name};\n"
    return _run(source, name, stop, interval, [f"penstock.p[{n}]", f"penstock.p[{n // 2}]"])


@pytest.fixture(scope="module")
def grid() -> dict[int, Trajectories]:
    return {n: _water_hammer(n) for n in GRID}


def _rise(run: Trajectories, cell: int) -> np.ndarray:
    p = run[f"penstock.p[{cell}]"]
    return p - p[0]


def joukowsky_measures(run: Trajectories, n: int) -> dict[str, float]:
    """Peak rise at the valve and the wave's timings, from half- and quarter-amplitude crossings."""
    t = run.time
    valve, mid = _rise(run, n), _rise(run, n // 2)
    before_return = t < T_CLOSE + 2 * L / A_WAVE
    t_valve_half = crossing_time(t, valve, JOUKOWSKY / 2, T_CLOSE)
    t_valve_quarter = crossing_time(t, valve, JOUKOWSKY / 4, T_CLOSE)
    t_valve_fall = crossing_time(t, valve, JOUKOWSKY / 2, t_valve_half + 0.05, rising=False)
    t_mid = crossing_time(t, mid, JOUKOWSKY / 2, T_CLOSE)
    mid_ups = upward_crossings(t, mid, JOUKOWSKY / 2, T_CLOSE)
    return {
        "peak": float(np.max(valve[before_return])),
        "arrival": t_mid - t_valve_half,
        "return": t_valve_fall - t_valve_quarter,
        "period": mid_ups[1] - mid_ups[0],
    }


def test_joukowsky_peak_rise(grid: dict[int, Trajectories]) -> None:
    """Closure in T_c <= 2L/a: the valve pressure rises by rho*a*v0 = 2.0 MPa (within 3 %)."""
    peak = joukowsky_measures(grid[DEFAULT_N], DEFAULT_N)["peak"]
    assert peak == pytest.approx(JOUKOWSKY, rel=0.03)


def test_front_arrival_and_period(grid: dict[int, Trajectories]) -> None:
    """Closed forms of linear acoustics (within 2 %).

    - arrival: the front's half-amplitude point travels from the valve to mid-pipe in L/(2a) = 0.3 s;
    - return: the relief wave reflected at the reservoir is back at the valve 2L/a = 1.2 s after the
      front left. With the valve closed the characteristics give p_valve(t) = J - 2*p_front(t - 2L/a),
      so the valve's fall through half amplitude comes 2L/a after its rise through a quarter;
    - period: mid-pipe sees the same rise again after 4L/a = 2.4 s.
    """
    measured = joukowsky_measures(grid[DEFAULT_N], DEFAULT_N)
    assert measured["arrival"] == pytest.approx(L / (2 * A_WAVE), rel=0.02)
    assert measured["return"] == pytest.approx(2 * L / A_WAVE, rel=0.02)
    assert measured["period"] == pytest.approx(4 * L / A_WAVE, rel=0.02)


def test_grid_study_errors_decrease_with_n(grid: dict[int, Trajectories]) -> None:
    """Against rho*a*v0 and L/(2a): the error of the peak and of the arrival falls as N grows (README table)."""
    peak_errors, arrival_errors = [], []
    for n in GRID:
        measured = joukowsky_measures(grid[n], n)
        peak_errors.append(abs(measured["peak"] / JOUKOWSKY - 1))
        arrival_errors.append(abs(measured["arrival"] / (L / (2 * A_WAVE)) - 1))
    assert all(b < a for a, b in zip(peak_errors, peak_errors[1:])), peak_errors
    assert all(b < a for a, b in zip(arrival_errors, arrival_errors[1:])), arrival_errors
    # The default N is the coarsest grid that meets the 3 % / 2 % tolerances with margin.
    index = GRID.index(DEFAULT_N)
    assert peak_errors[index] < 0.02 and arrival_errors[index] < 0.01
    assert peak_errors[index - 1] > 0.02


def test_pressure_ripple_stays_bounded(grid: dict[int, Trajectories]) -> None:
    """Over 4 s (three reflections) the valve pressure never exceeds the Joukowsky level by more than the first peak's error."""
    valve = _rise(grid[DEFAULT_N], DEFAULT_N)
    assert np.max(valve) <= 1.03 * JOUKOWSKY
    assert np.min(valve) >= -1.03 * JOUKOWSKY


@pytest.fixture(scope="module")
def michaud() -> dict[int, Trajectories]:
    # Flow prescribed, ramped linearly to zero in T_c = 4.8 s = 2*(2*(2L/a)) >= 2*(2L/a).
    return {n: _water_hammer(n, "prescribe_flow=true, T_c=4.8", stop=6.0, interval=0.002) for n in (40, 80)}


def test_michaud_peak_and_rigid_mean(michaud: dict[int, Trajectories]) -> None:
    """Michaud: peak rise 2*rho*L*v0/T_c = 0.5 MPa; the pressure oscillates about the rigid column's rho*L*v0/T_c.

    The peak is the corner of a sawtooth, which the grid rounds: within 3 % at N = 80, closer than at N = 40.
    """
    t_c = 4.8
    errors = {}
    for n, run in michaud.items():
        rise = _rise(run, n)
        errors[n] = abs(np.max(rise) / (2 * RHO * L * V0 / t_c) - 1)
        during = (run.time > T_CLOSE + 2 * L / A_WAVE) & (run.time < T_CLOSE + t_c)
        assert np.mean(rise[during]) == pytest.approx(RHO * L * V0 / t_c, rel=0.005)
    assert errors[80] < 0.03 and errors[80] < errors[40]


def test_elastic_pressure_approaches_the_rigid_column_for_slow_closures() -> None:
    """Cosine flow closure Q = Q0*(1 + cos(pi*s))/2: the rigid penstock (eq 3.9, frictionless) gives
    dp = rho*L/A*(-dQ/dt) = rho*L*v0*pi/(2*T_c)*sin(pi*s). The gap max|dp_elastic - dp_rigid|/max(dp_rigid)
    at T_c/(2L/a) = 10 and 50 is reported in README: 15.4 % and 3.4 %."""
    gaps = {}
    for ratio in (10, 50):
        t_c = ratio * 2 * L / A_WAVE
        run = _water_hammer(DEFAULT_N, f"prescribe_flow=true, law=KaplanHydro.Types.ValveClosure.Cosine, T_c={t_c}",
                            stop=t_c + 1.0, interval=0.01)
        s = np.clip((run.time - T_CLOSE) / t_c, 0.0, 1.0)
        rigid = RHO * L * V0 * math.pi / (2 * t_c) * np.sin(math.pi * s)
        gaps[ratio] = float(np.max(np.abs(_rise(run, DEFAULT_N) - rigid)) / np.max(rigid))
    assert gaps[50] < gaps[10] / 3
    assert gaps[10] < 0.2 and gaps[50] < 0.05


SURGE = "KaplanHydro.Examples.SurgeTankOscillation"
SURGE_OUTPUTS = ["surgeTank.h", "surgeTank.V", "dam.m", "penstock.m", "valve.V_passed", "tunnel.Q"]


@pytest.fixture(scope="module")
def surge() -> Trajectories:
    return simulate_native(SURGE, 600.0, 0.1, outputs=SURGE_OUTPUTS, rtol=1e-8)


def test_surge_tank_period_and_amplitude(surge: Trajectories) -> None:
    """Frictionless mass oscillation (SurgeTankOscillation: L = 2000 m, A_t = 20 m2, A_s = 200 m2, v0 = 2 m/s):
    period 2*pi*sqrt(L*A_s/(g*A_t)) = 283.8 s and amplitude v0*sqrt(L*A_t/(g*A_s)) = 9.04 m, within 2 %."""
    length, a_t, a_s, v0, h0 = 2000.0, 20.0, 200.0, 2.0, 50.0
    period = 2 * math.pi * math.sqrt(length * a_s / (G * a_t))
    amplitude = v0 * math.sqrt(length * a_t / (G * a_s))
    ups = upward_crossings(surge.time, surge["surgeTank.h"], h0, 20.0)
    assert len(ups) >= 2
    assert ups[1] - ups[0] == pytest.approx(period, rel=0.02)
    assert np.max(surge["surgeTank.h"]) - h0 == pytest.approx(amplitude, rel=0.02)
    assert h0 - np.min(surge["surgeTank.h"]) == pytest.approx(amplitude, rel=0.02)


def test_mass_balance_of_reservoir_tunnel_tank_pipe_and_valve() -> None:
    """Conservation: dam mass + shaft water + pipe water (with its compressible storage) + water passed
    through the valve is constant; it closes to 1e-8 of the volume moved through the valve.

    The reservoir is made 10 000 m2 here (its level now moves too): with the example's 1e6 m2 the
    round-off of its 5e10 kg alone is 1e-8 of the volume moved after a few thousand steps.
    """
    surge = simulate_native(SURGE, 200.0, 0.1, params={"dam.A": 1e4}, outputs=SURGE_OUTPUTS, rtol=1e-8)
    total = surge["dam.m"] + RHO * surge["surgeTank.V"] + surge["penstock.m"] + RHO * surge["valve.V_passed"]
    moved = RHO * surge["valve.V_passed"][-1]
    assert moved > 1e5  # about 100 m3 passed the valve while it closed
    assert np.max(np.abs(total - total[0])) <= 1e-8 * moved


STEADY = """
model SteadyPipes "Rigid and elastic penstock side by side, the same reservoir and valve, friction on"
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.Waterway.Dam damR(A=1e9, h_start=300);
  KaplanHydro.Components.Waterway.Penstock rigid(L=600, A=1, Cf=5e5, Q_start=1.8);
  KaplanHydro.Components.Waterway.Valve valveR(Q_nominal=2, dp_nominal=0.94e6, t_start=1e6);
  KaplanHydro.Components.Waterway.Tailwater tailR;
  KaplanHydro.Components.Waterway.Dam damE(A=1e9, h_start=300);
  KaplanHydro.Components.Waterway.ElasticPenstock elastic(L=600, A=1, Cf=5e5, a=1000, H_a_start=300, Q_start=1.8);
  KaplanHydro.Components.Waterway.Valve valveE(Q_nominal=2, dp_nominal=0.94e6, t_start=1e6);
  KaplanHydro.Components.Waterway.Tailwater tailE;
equation
  connect(damR.port_b, rigid.port_a); connect(rigid.port_b, valveR.port_a); connect(valveR.port_b, tailR.port);
  connect(damE.port_b, elastic.port_a); connect(elastic.port_b, valveE.port_a); connect(valveE.port_b, tailE.port);
end SteadyPipes;
"""


def test_steady_state_equals_the_rigid_penstock() -> None:
    """Both start at 1.8 m3/s and settle (friction) to the flow where rho*g*H0 = (Cf + dp0/Q0^2)*Q^2:
    2.94e6 Pa = (5e5 + 0.94e6/4)*Q^2 gives Q = 2 m3/s. Mass flow and pressure drop agree to 1e-6."""
    run = _run(STEADY, "SteadyPipes", 30.0, 0.5,
               ["rigid.m_flow", "elastic.m_flow", "rigid.dp", "elastic.dp", "elastic.Q_b"], rtol=1e-10)
    q = math.sqrt(RHO * G * 300 / (5e5 + 0.94e6 / 4))
    assert q == pytest.approx(2.0, rel=1e-3)  # the settling target is the flow the pipes started away from
    assert run["elastic.m_flow"][-1] == pytest.approx(run["rigid.m_flow"][-1], rel=1e-6)
    assert run["elastic.dp"][-1] == pytest.approx(run["rigid.dp"][-1], rel=1e-6)
    assert run["elastic.m_flow"][-1] == pytest.approx(RHO * q, rel=1e-6)
    assert run["elastic.Q_b"][-1] == pytest.approx(q, rel=1e-6)
    assert abs(run["elastic.m_flow"][0] - RHO * q) > 100.0  # it did move: 1.8 -> 2.0 m3/s


def test_korteweg_wave_speed_sets_the_front_speed_and_the_joukowsky_rise() -> None:
    """Korteweg: a = sqrt((K/rho)/(1 + K*D/(E*e))), K = 2.2 GPa, E = 210 GPa, D = sqrt(4A/pi), e = 0.03 m
    (1256 m/s for A = 1 m2). The front reaches mid-pipe L/(2a) after the valve and the rise is rho*a*v0."""
    n = DEFAULT_N
    source = f"""
model Korteweg
  extends KaplanHydro.Examples.WaterHammer(penstock(N={n}, wave_speed_from_walls=true));
end Korteweg;
"""
    run = _run(source, "Korteweg", 1.5, 0.0005, [f"penstock.p[{n}]", f"penstock.p[{n // 2}]"])
    diameter = math.sqrt(4 * 1.0 / math.pi)
    a = math.sqrt((2.2e9 / RHO) / (1 + 2.2e9 * diameter / (2.1e11 * 0.03)))
    rise = RHO * a * V0
    valve, mid = _rise(run, n), _rise(run, n // 2)
    lag = crossing_time(run.time, mid, rise / 2, T_CLOSE) - crossing_time(run.time, valve, rise / 2, T_CLOSE)
    assert lag == pytest.approx(L / (2 * a), rel=0.02)
    assert np.max(valve[run.time < T_CLOSE + 2 * L / a]) == pytest.approx(rise, rel=0.03)


def test_valve_flow_is_finite_and_odd_through_zero_pressure_drop() -> None:
    """Regularised orifice: Q(dp) = tau*Q0*dp/sqrt(dp0*sqrt(dp^2 + dp_s^2)) is odd and, far from 0, the square-root law.
    A reservoir at 10 m of head discharges through the valve into a tailwater 10 m deep (dp = 0), then 20 m deep (reverse)."""
    source = """
model ValveThroughZero
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.Waterway.Dam dam(A=1e12, h_start=10);
  KaplanHydro.Components.Waterway.Valve valve(Q_nominal=1, dp_nominal=98000, t_start=1e6);
  KaplanHydro.Components.Waterway.Tailwater tail(h_tail=h_tail);
  parameter Real h_tail = 0;
equation
  connect(dam.port_b, valve.port_a); connect(valve.port_b, tail.port);
end ValveThroughZero;
"""
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(source, model="ValveThroughZero")
    flows = {h: simulate_compiled(compiled, "ValveThroughZero", 1.0, 0.5, params={"h_tail": h},
                                  outputs=["valve.Q"])["valve.Q"][-1] for h in (0.0, 10.0, 20.0)}
    assert flows[0.0] == pytest.approx(1.0, rel=1e-6)  # dp = dp_nominal: Q = Q_nominal
    assert flows[10.0] == 0.0
    assert flows[20.0] == pytest.approx(-1.0, rel=1e-6)


@pytest.mark.parametrize(
    ("model", "params", "message"),
    [
        # Values without trailing zeros: rumoca 0.10.2's String() drops the trailing zeros of integers.
        ("KaplanHydro.Examples.WaterHammer", {"a": -999.5},
         "ElasticPenstock WaterHammer.penstock: wave speed a = -999.5 m/s must be positive"),
        ("KaplanHydro.Examples.WaterHammer", {"a": 0.0},
         "ElasticPenstock WaterHammer.penstock: wave speed a = 0 m/s must be positive"),
        ("KaplanHydro.Examples.WaterHammer", {"penstock.A": -1.5},
         "ElasticPenstock WaterHammer.penstock: cross-sectional area A = -1.5 m2 must be positive"),
        ("KaplanHydro.Examples.SurgeTankOscillation", {"surgeTank.A_s": -2.5},
         "SurgeTank: shaft area A_s = -2.5 m2 must be positive"),
        ("KaplanHydro.Examples.SurgeTankOscillation", {"surgeTank.h_max": 55.5},
         "SurgeTank: the shaft overflows"),
        # Reservoir at 8 m: the down-surge of 9.04 m empties the shaft (slower closure keeps the penstock's
        # own water hammer, about 0.11 MPa, above the vapour pressure).
        ("KaplanHydro.Examples.SurgeTankOscillation", {"H0": 8.0, "T_c": 14.0},
         "SurgeTank: the shaft has emptied"),
        # Column separation: rho*a*v0 = 204 m of head exceeds H0 + p_atm/(rho*g) = 160 m.
        ("KaplanHydro.Examples.WaterHammer", {"H0": 150.0},
         "ElasticPenstock WaterHammer.penstock: pressure"),
    ],
)
def test_bad_input_stops_with_a_message_naming_the_component(model: str, params: dict[str, float], message: str) -> None:
    with pytest.raises(NativeSimulationError) as error:
        simulate_native(model, 600.0 if "Surge" in model else 10.0, 0.5, params=params, outputs=[])
    assert message in str(error.value)
    if "pressure" in message:
        assert "fell below the vapour pressure" in str(error.value) and " in volume " in str(error.value)


def test_too_few_volumes_is_refused_naming_the_pipe() -> None:
    source = "model NoVolumes\n  extends KaplanHydro.Examples.WaterHammer(penstock(N=0));\nend NoVolumes;\n"
    with pytest.raises(NativeSimulationError, match="ElasticPenstock NoVolumes.penstock: number of volumes N = 0"):
        _run(source, "NoVolumes", 1.0, 0.1, [])


CLOSURE_LAWS = """
model ClosureLaws "Three valves on one reservoir, each with its own opening law"
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.Waterway.Dam dam(A=1e12, h_start=10);
  KaplanHydro.Components.Waterway.Valve cosine(Q_nominal=1, dp_nominal=98000,
    law=KaplanHydro.Types.ValveClosure.Cosine, t_start=1, T_c=4);
  KaplanHydro.Components.Waterway.Valve twoStage(Q_nominal=1, dp_nominal=98000,
    law=KaplanHydro.Types.ValveClosure.TwoStage, t_start=1, T_c=4, T_break=1, tau_break=0.2);
  KaplanHydro.Components.Waterway.Valve driven(Q_nominal=1, dp_nominal=98000,
    law=KaplanHydro.Types.ValveClosure.Input);
  KaplanHydro.Control.Ramp opening(height=-0.5, duration=2, offset=1, startTime=1);
  KaplanHydro.Components.Waterway.Tailwater tail;
equation
  connect(dam.port_b, cosine.port_a); connect(cosine.port_b, tail.port);
  connect(dam.port_b, twoStage.port_a); connect(twoStage.port_b, tail.port);
  connect(dam.port_b, driven.port_a); connect(driven.port_b, tail.port);
  connect(opening.y, driven.opening_in);
end ClosureLaws;
"""


def test_closure_laws_follow_their_definitions() -> None:
    """At dp = dp_nominal the flow equals tau*Q_nominal, so Q(t) is the opening law itself:
    cosine tau = (1 + cos(pi*s))/2; two-stage 1 -> 0.2 linearly in 1 s, then -> 0 at 4 s; input: a ramp 1 -> 0.5 in 2 s."""
    run = _run(CLOSURE_LAWS, "ClosureLaws", 6.0, 0.25, ["cosine.Q", "twoStage.Q", "driven.Q"], rtol=1e-9)
    s = np.clip((run.time - 1.0) / 4.0, 0.0, 1.0)
    np.testing.assert_allclose(run["cosine.Q"], 0.5 * (1 + np.cos(np.pi * s)), atol=1e-6)
    since = np.clip(run.time - 1.0, 0.0, 4.0)
    two_stage = np.where(since < 1.0, 1.0 - 0.8 * since, 0.2 - 0.2 * (since - 1.0) / 3.0)
    np.testing.assert_allclose(run["twoStage.Q"], two_stage, atol=1e-6)
    np.testing.assert_allclose(run["driven.Q"], 1.0 - 0.5 * np.clip((run.time - 1.0) / 2.0, 0.0, 1.0), atol=1e-6)


DARCY_AND_ELEVATION = """
model DarcyAndElevation "A Darcy pipe in steady flow and a closed pipe falling by dz"
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.Waterway.Dam damD(A=1e12, h_start=100);
  KaplanHydro.Components.Waterway.ElasticPenstock darcy(N=10, L=600, A=1, a=1000, H_a_start=100, Q_start=1.9,
    friction=KaplanHydro.Types.PipeFriction.Darcy, f_darcy=0.02);
  KaplanHydro.Components.Waterway.Valve valveD(Q_nominal=2, dp_nominal=0.5e6, t_start=1e6);
  KaplanHydro.Components.Waterway.Tailwater tailD;
  KaplanHydro.Components.Waterway.Dam damZ(A=1e12, h_start=20);
  KaplanHydro.Components.Waterway.ElasticPenstock falling(N=10, L=600, A=1, a=1000, dz=150, H_a_start=20, Q_start=0);
  KaplanHydro.Components.Waterway.Valve shut(Q_nominal=2, dp_nominal=0.5e6, tau_start=0, tau_end=0);
  KaplanHydro.Components.Waterway.Tailwater tailZ;
equation
  connect(damD.port_b, darcy.port_a); connect(darcy.port_b, valveD.port_a); connect(valveD.port_b, tailD.port);
  connect(damZ.port_b, falling.port_a); connect(falling.port_b, shut.port_a); connect(shut.port_b, tailZ.port);
end DarcyAndElevation;
"""


def test_darcy_friction_and_elevation_drop() -> None:
    """Darcy-Weisbach: rho*g*H = (f*L/D*rho/(2*A^2) + dp0/Q0^2)*Q^2 with D = sqrt(4A/pi) in steady flow;
    hydrostatics: a closed pipe falling by dz = 150 m has p_b - p_a = rho*g*dz."""
    run = _run(DARCY_AND_ELEVATION, "DarcyAndElevation", 30.0, 1.0,
               ["darcy.Q_b", "falling.dp"], rtol=1e-10)
    diameter = math.sqrt(4 / math.pi)
    k_pipe = 0.02 * 600 / diameter * RHO / 2
    q = math.sqrt(RHO * G * 100 / (k_pipe + 0.5e6 / 4))
    assert run["darcy.Q_b"][-1] == pytest.approx(q, rel=1e-6)
    assert -run["falling.dp"][-1] == pytest.approx(RHO * G * 150, rel=1e-9)
