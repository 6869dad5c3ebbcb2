"""The electrical part: generator (swing equation), island load, infinite bus, breaker and the shaft-power prime mover.

Every expected value is a closed form of the equations the classes document, solved here independently:
the rotor's momentum balance with a constant torque (linear ramp, or the exponential approach with
friction), the island's power balance at a constant shaft power, the free rotor's energy equation after
the breaker opens, the linearised swing equation on an infinite bus (Kundur, Power System Stability and
Control, section 12.3), and the rotor's energy balance.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import rumoca

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import NativeSimulationError, simulate_compiled

P_R = 30e6
F_N = 50.0
W_R = 2 * math.pi * F_N / 22  # 22 pole pairs: 136.4 rpm
H = 3.0
J = 2 * H * P_R / W_R**2

TORQUE_SOURCE = """
model TorqueSource "Test only: constant driving torque tau0"
  parameter Real tau0 = 1e6;
  KaplanHydro.Interfaces.Flange_b flange;
equation
  flange.tau = -tau0;
end TorqueSource;
"""


def _compile(text: str, name: str) -> rumoca.Model:
    return rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(text, model=name)


def _run(text: str, name: str, stop: float, interval: float, outputs: list[str], params: dict | None = None,
         rtol: float = 1e-10):
    result = simulate_compiled(_compile(text, name), name, stop, interval, params=params, outputs=outputs, rtol=rtol)
    return np.asarray(result.time), {o: np.asarray(result[o], dtype=float) for o in outputs}


# --- generator ----------------------------------------------------------------------------------------------

RAMP = TORQUE_SOURCE + """
model Ramp
  parameter Real Km = 0;
  TorqueSource source(tau0=2e6);
  KaplanHydro.Components.Electrical.SynchronousGenerator generator(Km=Km);
equation
  connect(source.flange, generator.flange_a);
end Ramp;
"""


def test_default_generator_runs_at_rated_frequency_with_an_open_port() -> None:
    # w_start = w_r = 2*pi*f_r/p: f = 50 Hz, dw = 0; the open port takes no power.
    _, got = _run(RAMP, "Ramp", 0.01, 0.01, ["generator.w", "generator.f", "generator.dw", "generator.P_el"])
    assert got["generator.w"][0] == pytest.approx(W_R, rel=1e-14)
    assert got["generator.f"][0] == pytest.approx(F_N, rel=1e-12)
    assert got["generator.dw"][0] == pytest.approx(0, abs=1e-14)
    assert np.all(got["generator.P_el"] == 0)


def test_constant_torque_gives_a_linear_speed_ramp() -> None:
    """J dw/dt = tau with no load and no friction: w = w_r + tau/J*t, dw = tau/(J w_r)*t, f = p w/(2 pi),
    with the default J = 2*H*P_r/w_r^2 (H = 3 s, P_r = 30 MW, w_r = 2*pi*50/22)."""
    t, got = _run(RAMP, "Ramp", 5.0, 0.1, ["generator.w", "generator.dw", "generator.f"])
    w = W_R + 2e6 / J * t
    np.testing.assert_allclose(got["generator.w"], w, rtol=1e-9)
    np.testing.assert_allclose(got["generator.dw"], (w - W_R) / W_R, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose(got["generator.f"], 22 * w / (2 * math.pi), rtol=1e-9)


def test_constant_torque_with_friction_approaches_tau_over_km() -> None:
    """J dw/dt = tau - Km w: w = tau/Km + (w_r - tau/Km) exp(-Km t/J)."""
    km = 1e5
    t, got = _run(RAMP, "Ramp", 20.0, 0.5, ["generator.w", "generator.P_friction"], params={"Km": km})
    w = 2e6 / km + (W_R - 2e6 / km) * np.exp(-km * t / J)
    np.testing.assert_allclose(got["generator.w"], w, rtol=1e-9)
    np.testing.assert_allclose(got["generator.P_friction"], km * w**2, rtol=1e-8)


# --- island load ---------------------------------------------------------------------------------------------

ISLAND = """
model Island
  parameter Real P_m = 0.8 "shaft power [pu]";
  parameter Real D_load = 1.5;
  KaplanHydro.Components.Mechanics.ShaftPower prime;
  KaplanHydro.Components.Electrical.SynchronousGenerator generator;
  KaplanHydro.Components.Electrical.IslandLoad load(P_load=0.75*30e6, D_load=D_load, dP_step=0.03*30e6, t_step=5);
equation
  prime.P_pu = P_m;
  connect(prime.flange_b, generator.flange_a);
  connect(generator.port, load.port);
end Island;
"""


def test_island_frequency_settles_where_shaft_power_equals_load() -> None:
    """Balance P_m*P_base = P_set + D*P_base*(f - f_n)/f_n  =>  (f - f_n)/f_n = (P_m - P_set/P_base)/D.
    Before the step P_set = 0.75 pu, after it 0.78 pu; the time constant 2H/D = 4 s, so 95 s settle to 1e-10."""
    t, got = _run(ISLAND, "Island", 100.0, 0.5, ["generator.f", "generator.dw", "load.P", "generator.P_el"])
    dw_end = (0.8 - 0.78) / 1.5
    assert got["generator.f"][-1] == pytest.approx(F_N * (1 + dw_end), rel=1e-8)
    assert got["generator.dw"][-1] == pytest.approx(dw_end, rel=1e-6)
    # The load takes the shaft power and the generator delivers what the load takes.
    assert got["load.P"][-1] == pytest.approx(0.8 * P_R, rel=1e-7)
    np.testing.assert_allclose(got["generator.P_el"], got["load.P"], rtol=1e-12)
    # Before the step the frequency heads for (0.8 - 0.75)/1.5 from the rated 50 Hz:
    # the first-order solution dw = dw_inf*(1 - exp(-D t/(2H))) of the linear pu swing equation
    # (2H d(dw)/dt = P_m - P_set - D dw holds here with (w/w_r) ~ 1 + 3 %; checked to 5 %).
    i = np.searchsorted(t, 4.0)
    dw_lin = (0.05 / 1.5) * (1 - math.exp(-1.5 * 4.0 / 6.0))
    assert got["generator.dw"][i] == pytest.approx(dw_lin, rel=0.05)


# --- breaker ------------------------------------------------------------------------------------------------

BREAKER = """
model Rejection
  KaplanHydro.Components.Mechanics.ShaftPower prime;
  KaplanHydro.Components.Electrical.SynchronousGenerator generator;
  KaplanHydro.Components.Electrical.Breaker breaker(t_open=2);
  KaplanHydro.Components.Electrical.IslandLoad load(P_load=0.9*30e6);
equation
  prime.P_pu = 0.9;
  connect(prime.flange_b, generator.flange_a);
  connect(generator.port, breaker.port_a);
  connect(breaker.port_b, load.port);
end Rejection;
"""


def test_open_breaker_passes_no_power_and_the_rotor_accelerates_at_p_over_j_w() -> None:
    """Before t_open shaft power = load: rest at w_r. After it P_el = 0 and J w dw/dt = P_m:
    w(t) = sqrt(w_r^2 + 2 P_m (t - t_open)/J)."""
    t, got = _run(BREAKER, "Rejection", 6.0, 0.05,
                  ["generator.w", "breaker.P", "breaker.closed", "generator.P_el", "load.P", "load.f"])
    before, after = t < 2 - 1e-9, t > 2 + 1e-9
    np.testing.assert_allclose(got["generator.w"][before], W_R, rtol=1e-10)
    np.testing.assert_allclose(got["breaker.P"][before], 0.9 * P_R, rtol=1e-10)
    assert np.all(got["breaker.closed"][before] == 1) and np.all(got["breaker.closed"][after] == 0)
    assert np.all(got["breaker.P"][after] == 0) and np.all(got["generator.P_el"][after] == 0)
    w = np.sqrt(W_R**2 + 2 * 0.9 * P_R * (t[after] - 2) / J)
    np.testing.assert_allclose(got["generator.w"][after], w, rtol=1e-8)
    # The dead bus is reported at the generator's frequency (documented in Breaker).
    np.testing.assert_allclose(got["load.f"][after], 22 * w / (2 * math.pi), rtol=1e-8)


# --- infinite bus -------------------------------------------------------------------------------------------

SMIB = """
model Smib
  parameter Real P_m = 0.8;
  KaplanHydro.Components.Mechanics.ShaftPower prime;
  KaplanHydro.Components.Electrical.SynchronousGenerator generator;
  KaplanHydro.Components.Electrical.InfiniteBus grid(P_start=P_m, E=1.1, V=1.0, X=0.6, D=2, delta_step=0.005, t_step=0.5);
equation
  prime.P_pu = P_m;
  connect(prime.flange_b, generator.flange_a);
  connect(generator.port, grid.port);
end Smib;
"""


def _swing_closed_form(P_m: float, E: float = 1.1, V: float = 1.0, X: float = 0.6, D: float = 2.0) -> tuple[float, float]:
    """Damped frequency and decay rate of 2H/w_s x'' + D/w_s x' + K_s x = 0 (Kundur section 12.3):
    s^2 + D/(2H) s + w_s K_s/(2H) = 0, so sigma = D/(4H), w_d = sqrt(w_n^2 - sigma^2), w_n^2 = w_s K_s/(2H)."""
    w_s = 2 * math.pi * F_N
    k_s = E * V / X * math.cos(math.asin(P_m * X / (E * V)))
    w_n = math.sqrt(w_s * k_s / (2 * H))
    sigma = D / (4 * H)
    return math.sqrt(w_n**2 - sigma**2), sigma


def _oscillation(t: np.ndarray, x: np.ndarray) -> tuple[float, float]:
    """Damped angular frequency from the zero crossings and decay rate from the peaks of |x| (log-linear fit)."""
    s = np.sign(x)
    idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
    zeros = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    w_d = math.pi / float(np.mean(np.diff(zeros)))
    peaks_t, peaks_a = [], []
    for a, b in zip(idx[:-1], idx[1:]):
        k = a + 1 + int(np.argmax(np.abs(x[a + 1:b + 1])))
        # Parabola through the sample at the extremum and its neighbours.
        y0, y1, y2 = np.abs(x[k - 1:k + 2])
        d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
        peaks_t.append(t[k] + d * (t[1] - t[0]))
        peaks_a.append(y1 - 0.25 * (y0 - y2) * d)
    slope = np.polyfit(peaks_t, np.log(peaks_a), 1)[0]
    return w_d, -float(slope)


def test_infinite_bus_starts_at_rest_at_the_start_angle() -> None:
    # delta_start = asin(P_start X/(E V)) and P = E V/X sin(delta) = P_start: no acceleration before the step.
    t, got = _run(SMIB, "Smib", 0.4, 0.1, ["grid.delta", "grid.P_pu", "generator.dw"])
    delta0 = math.asin(0.8 * 0.6 / 1.1)
    np.testing.assert_allclose(got["grid.delta"], delta0, rtol=1e-12)
    np.testing.assert_allclose(got["grid.P_pu"], 0.8, rtol=1e-12)
    assert np.abs(got["generator.dw"]).max() < 1e-13


@pytest.mark.parametrize("P_m", [0.8, 0.3])
def test_bus_angle_step_rings_at_the_natural_frequency_of_the_linearised_swing_equation(P_m: float) -> None:
    """A 0.005 rad bus-angle step: the rotor swings at w_d and decays at sigma of the closed form (1 % asked, 0.1 % held).
    The mechanical power is constant, so the SI swing equation linearises exactly to the pu one."""
    t, got = _run(SMIB, "Smib", 12.0, 1e-3, ["generator.dw"], params={"P_m": P_m})
    after = t > 0.5 + 1e-9
    w_d, sigma = _oscillation(t[after], got["generator.dw"][after])
    w_d_ref, sigma_ref = _swing_closed_form(P_m)
    assert w_d == pytest.approx(w_d_ref, rel=1e-3)  # measured 1e-6
    assert sigma == pytest.approx(sigma_ref, rel=1e-3)  # measured 6e-5


# --- energy --------------------------------------------------------------------------------------------------

ENERGY = """
model Energy
  KaplanHydro.Components.Mechanics.ShaftPower prime;
  KaplanHydro.Components.Electrical.SynchronousGenerator generator(Km=2e4);
  KaplanHydro.Components.Electrical.IslandLoad load(P_load=0.6*30e6, D_load=1, dP_step=0, t_step=1e9);
equation
  prime.P_pu = 0.8 + 0.3*sin(0.7*time);
  connect(prime.flange_b, generator.flange_a);
  connect(generator.port, load.port);
end Energy;
"""


def test_kinetic_energy_gain_equals_the_integral_of_the_power_balance() -> None:
    """dE_kin/dt = P_mech - P_el - P_friction (the generator's documented balance); trapezoid on a 2 ms grid."""
    t, got = _run(ENERGY, "Energy", 10.0, 2e-3,
                  ["generator.E_kin", "generator.P_mech", "generator.P_el", "generator.P_friction", "prime.P"])
    np.testing.assert_allclose(got["generator.P_mech"], got["prime.P"], rtol=1e-12)
    net = got["generator.P_mech"] - got["generator.P_el"] - got["generator.P_friction"]
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (net[1:] + net[:-1]) * np.diff(t))])
    gain = got["generator.E_kin"] - got["generator.E_kin"][0]
    assert np.abs(gain).max() > 1e7  # a real transient, not a rotor at rest
    assert np.abs(gain - integral).max() <= 1e-6 * np.abs(gain).max()


# --- bad input -----------------------------------------------------------------------------------------------

BAD = RAMP + """
model Bad
  KaplanHydro.Components.Mechanics.ShaftPower prime({prime});
  KaplanHydro.Components.Electrical.SynchronousGenerator generator({generator});
  KaplanHydro.Components.Electrical.Breaker breaker;
  KaplanHydro.Components.Electrical.InfiniteBus grid({grid});
  KaplanHydro.Components.Electrical.IslandLoad load({load});
equation
  prime.P_pu = 0.5;
  connect(prime.flange_b, generator.flange_a);
  connect(generator.port, breaker.port_a);
  connect(breaker.port_b, grid.port);
  connect(breaker.port_b, load.port);
end Bad;
"""


@pytest.mark.parametrize("part, modifier, message", [
    ("generator", "H=0", r"SynchronousGenerator: inertia constant H = 0 s must be positive"),
    ("generator", "H=-2", r"SynchronousGenerator: inertia constant H = -2 s must be positive"),
    ("generator", "P_r=-1e6, J=1e5", r"SynchronousGenerator: rated power P_r = -1e\+?0?6 W must be positive"),
    ("generator", "p=0", r"SynchronousGenerator: number of pole pairs p = 0 must be at least 1"),
    ("generator", "f_r=0", r"SynchronousGenerator: rated frequency f_r = 0 Hz must be positive"),
    ("generator", "J=-5", r"SynchronousGenerator: moment of inertia J = -5 kg.m2 must be positive"),
    ("generator", "Km=-1", r"SynchronousGenerator: friction coefficient Km = -1 N.m.s/rad must not be negative"),
    ("grid", "X=0", r"InfiniteBus: reactance X = 0 pu must be positive"),
    ("grid", "X=-0.3", r"InfiniteBus: reactance X = -0.3 pu must be positive"),
    ("grid", "P_start=2", r"InfiniteBus: start power P_start = 2 pu exceeds the steady-state limit E\*V/X = 1.83+\d* pu "
                          r"\(E = 1.1, V = 1, X = 0.6\): \|P_start\*X/\(E\*V\)\| = 1.09\d* must be below 1"),
    ("grid", "E=0", r"InfiniteBus: voltages E = 0 and V = 1 pu must be positive"),
    ("grid", "D=-1", r"InfiniteBus: damping D = -1 pu must not be negative"),
    ("load", "D_load=-0.5", r"IslandLoad: load damping D_load = -0.5 pu must not be negative"),
    ("load", "P_base=0", r"IslandLoad: power base P_base = 0 W must be positive"),
    ("prime", "P_base=-3", r"ShaftPower: power base P_base = -3 W must be positive"),
    ("prime", "w_min=0", r"ShaftPower: speed floor w_min = 0 rad/s must be positive"),
])
def test_bad_input_is_refused_naming_the_class_and_the_value(part: str, modifier: str, message: str) -> None:
    mods = {"prime": "", "generator": "", "grid": "P_start=0.5", "load": "P_load=0"}
    mods[part] = ", ".join(m for m in (mods[part] if part == "grid" and "P_start" not in modifier else "", modifier) if m)
    text = BAD
    for key, value in mods.items():
        text = text.replace("{" + key + "}", value)
    with pytest.raises(NativeSimulationError, match=message):
        simulate_compiled(_compile(text, "Bad"), "Bad", 1e-3, 1e-3)
