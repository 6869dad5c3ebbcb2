"""Cascade control of run-of-river plants: release feedforward, hinge-point set-point, CascadeOfTwoPlants.

Expected values: the step response of n equal first-order lags in closed form (the Erlang distribution
function) and its exact mean delay T; the travel time L/c_k from Manning's normal depth solved with scipy
and the kinematic celerity dQ/dA of a rectangular Manning channel in closed form; the set-point line's
break points as stated in its parameters; the smooth rate limit's ODE integrated in closed form; the
volumes integrated in the models. rumoca's native simulator runs the benches.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import rumoca
from scipy.optimize import brentq

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import NativeSimulationError, compile_model, simulate_compiled
from kaplantools.simulation.trajectories import Trajectories
from time_limit import time_limit

CASCADE = "KaplanHydro.Examples.CascadeOfTwoPlants"


def _simulate(source: str, name: str, stop: float, interval: float, outputs: list[str],
              rtol: float | None = None) -> Trajectories:
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(source, model=name)
    return simulate_compiled(compiled, name, stop, interval, outputs=outputs, rtol=rtol)


STEP = """
model FeedforwardStep
  KaplanHydro.Control.RunOfRiver.ReleaseFeedforward ff(n_stages={n}, use_reach=false, T_delay={T}, Q_start=100);
  Real area(start=0, fixed=true) "Integral of 1 - the normalised response: the mean delay";
equation
  ff.Q_release = 150;
  der(area) = (150 - ff.Q_ff)/50;
end FeedforwardStep;
"""


def erlang_step(t: np.ndarray, n: int, delay: float) -> np.ndarray:
    """Step response of 1/(1 + s*T/n)^n: 1 - exp(-x)*sum_{k<n} x^k/k!, x = n*t/T."""
    x = n * t / delay
    return 1 - np.exp(-x) * sum(x ** k / math.factorial(k) for k in range(n))


@pytest.mark.parametrize("n", [1, 4])
def test_feedforward_step_is_the_lag_cascades_closed_form_with_the_exact_mean_delay(n: int) -> None:
    """A step of the release from 100 to 150 m3/s at t = 0, T = 3600 s: the output is 100 + 50*Erlang_n(t) within
    1e-5 of the step, and the area between step and response (the mean delay) is T within 1e-5 relative."""
    delay = 3600.0
    with time_limit(60):
        run = _simulate(STEP.format(n=n, T=delay), "FeedforwardStep", 20 * delay, 60.0, ["ff.Q_ff", "area"],
                        rtol=1e-9)
    expected = 100 + 50 * erlang_step(run.time, n, delay)
    assert np.max(np.abs(run["ff.Q_ff"] - expected)) < 50 * 1e-5
    # Beyond 20 T the remaining area is below 1e-5*T for n <= 4 (tail of the Erlang distribution).
    assert run["area"][-1] == pytest.approx(delay, rel=1e-5)


REACH_DELAY = """
model ReachDelay
  KaplanHydro.Control.RunOfRiver.ReleaseFeedforward ff(L=15000, B=80, S0=5e-4, n_manning=0.035, Q_ref=300,
    Q_start=300);
  Real T "Delay used";
equation
  ff.Q_release = 300;
  T = ff.T_travel;
end ReachDelay;
"""


def kinematic_travel_time(length: float, b: float, s0: float, n: float, q: float) -> float:
    """L/c_k with c_k = dQ/dA = v*(5/3 - 4/3*h/(B + 2h)) at Manning's normal depth (scipy brentq)."""
    h = brentq(lambda d: b * d * (b * d / (b + 2 * d)) ** (2 / 3) * math.sqrt(s0) / n - q, 1e-3, 50.0, xtol=1e-13)
    v = q / (b * h)
    return length / (v * (5 / 3 - 4 / 3 * h / (b + 2 * h)))


def test_travel_time_from_the_reach_is_length_over_kinematic_celerity() -> None:
    with time_limit(60):
        run = _simulate(REACH_DELAY, "ReachDelay", 1.0, 0.5, ["T"])
    assert run["T"][0] == pytest.approx(kinematic_travel_time(15000, 80, 5e-4, 0.035, 300), rel=1e-9)


HINGE = """
model Hinge
  KaplanHydro.Control.RunOfRiver.HingePointSetpoint hinge(z_normal=100, z_min=98, Q_hinge=600, Q_low=1200);
equation
  hinge.Q = time "the discharge rises by 1 m3/s per second";
end Hinge;
"""


def test_hinge_point_line_at_stated_flows() -> None:
    """z = 100 m up to 600 m3/s, falling linearly to 98 m at 1200 m3/s, 98 m beyond: values at the stated flows."""
    with time_limit(60):
        run = _simulate(HINGE, "Hinge", 1500.0, 100.0, ["hinge.z_target"])
    expected = {0: 100.0, 300: 100.0, 600: 100.0, 700: 100 - 2 * 100 / 600, 900: 99.0, 1200: 98.0, 1500: 98.0}
    for q, z in expected.items():
        k = int(np.argmin(np.abs(run.time - q)))
        assert run.time[k] == pytest.approx(q)
        assert run["hinge.z_target"][k] == pytest.approx(z, abs=1e-9), q


RATE = """
model HingeRate
  KaplanHydro.Control.RunOfRiver.HingePointSetpoint hinge(z_normal=100, z_min=98, Q_hinge=600, Q_low=1200);
  KaplanHydro.Control.RunOfRiver.PondLevelController control(z_normal=100, use_z_target_in=true,
    r_setpoint={r}, T_ramp={T}, Q_start=1300);
equation
  hinge.Q = 1300;
  connect(hinge.z_target, control.z_target_in);
  control.z = control.z_set;
  control.Q_in = 1300;
end HingeRate;
"""


def rate_limited_error(t: np.ndarray, e0: float, r: float, a: float) -> np.ndarray:
    """de/dt = -r*e/sqrt(e^2 + a^2) in closed form: F(e) = sqrt(e^2 + a^2) - a*ln((a + sqrt(e^2 + a^2))/e) falls by r*t."""
    def f(e: float) -> float:
        s = math.sqrt(e * e + a * a)
        return s - a * math.log((a + s) / e)
    return np.array([e0 if ti == 0 else brentq(lambda e: f(e) - (f(e0) - r * ti), 1e-300, e0, xtol=1e-15)
                     for ti in t])


def test_hinge_target_is_followed_at_the_set_point_rate() -> None:
    """A discharge above Q_low asks for 98 m from 100 m: the controller's set-point moves there by its smooth rate
    limit (closed form of de/dt = -r*e/sqrt(e^2 + (r*T)^2)), about r_setpoint = 0.5 m/h while far away."""
    r, t_ramp = 0.5 / 3600, 60.0
    with time_limit(60):
        run = _simulate(RATE.format(r=r, T=t_ramp), "HingeRate", 5 * 3600.0, 600.0, ["control.z_set"], rtol=1e-9)
    expected = 98 + rate_limited_error(run.time, 2.0, r, r * t_ramp)
    assert np.max(np.abs(run["control.z_set"] - expected)) < 1e-5
    assert run["control.z_set"][6] == pytest.approx(100 - 0.5, abs=0.01)  # one hour: about half a metre


BAD = """
model Bad
  inner KaplanHydro.Environment environment;
  {decl}
equation
  {eq}
end Bad;
"""


@pytest.mark.parametrize(("decl", "eq", "message"), [
    ("KaplanHydro.Control.RunOfRiver.ReleaseFeedforward ff(n_stages=0);", "ff.Q_release = 1;",
     "ReleaseFeedforward Bad.ff: number of stages n_stages = 0 must be at least 1"),
    ("KaplanHydro.Control.RunOfRiver.ReleaseFeedforward ff(S0=0);", "ff.Q_release = 1;",
     "ReleaseFeedforward Bad.ff: bed slope S0 = 0 must be positive"),
    ("KaplanHydro.Control.RunOfRiver.ReleaseFeedforward ff(L=-1);", "ff.Q_release = 1;",
     "ReleaseFeedforward Bad.ff: reach length L = -1 m must be positive"),
    ("KaplanHydro.Control.RunOfRiver.ReleaseFeedforward ff(use_reach=false, T_delay=0);", "ff.Q_release = 1;",
     "ReleaseFeedforward Bad.ff: travel time T_delay = 0 s must be positive"),
    ("KaplanHydro.Control.RunOfRiver.HingePointSetpoint hinge(Q_hinge=600, Q_low=500);", "hinge.Q = 1;",
     "HingePointSetpoint Bad.hinge: Q_low = 500 m3/s must exceed Q_hinge = 600 m3/s"),
    ("KaplanHydro.Control.RunOfRiver.HingePointSetpoint hinge(z_normal=100, z_min=101);", "hinge.Q = 1;",
     "HingePointSetpoint Bad.hinge: z_min = 101 m must not lie above z_normal = 100 m"),
    ("KaplanHydro.Components.Waterway.PlantDischarge plant(eta=1.5);"
     " KaplanHydro.Components.Waterway.TailwaterRating a(c=0); KaplanHydro.Components.Waterway.TailwaterRating b(c=0);",
     "plant.Q_set = 1; connect(a.ports[1], plant.port_a); connect(plant.port_b, b.ports[1]);",
     "PlantDischarge Bad.plant: efficiency eta = 1.5 must lie in (0, 1]"),
], ids=["n_stages", "S0", "L", "T_delay", "Q_low", "z_min", "eta"])
def test_bad_input_names_the_component_and_the_value(decl: str, eq: str, message: str) -> None:
    with time_limit(60), pytest.raises((NativeSimulationError, rumoca.CompileError)) as error:
        _simulate(BAD.format(decl=decl, eq=eq), "Bad", 1.0, 0.5, [])
    assert message in str(error.value)


@pytest.fixture(scope="module")
def compiled_cascade() -> rumoca.Model:
    with time_limit(120):
        return compile_model(CASCADE)


@pytest.fixture(scope="module")
def cascade(compiled_cascade: rumoca.Model) -> dict[bool, Trajectories]:
    """CascadeOfTwoPlants over its experiment (12 h, 300 s), once with and once without feedforward (one build)."""
    outputs = ["dz_lower", "V_in", "V_out", "V_stored", "upperPlant.Q", "lowerPlant.Q", "feedforward.Q_ff",
               "reach.Q[9]"]
    with time_limit(120):
        return {ff: simulate_compiled(compiled_cascade, CASCADE, 43200.0, 300.0, {"use_feedforward": float(ff)},
                                      outputs) for ff in (True, False)}


def test_feedforward_halves_the_lower_ponds_largest_deviation(cascade: dict[bool, Trajectories]) -> None:
    """The issue's criterion: with feedforward the largest deviation of the lower pond is at least 50 % smaller."""
    with_ff = float(np.max(np.abs(cascade[True]["dz_lower"])))
    without = float(np.max(np.abs(cascade[False]["dz_lower"])))
    assert without > 0.01  # the step does move the pond: the comparison is not between two zeros
    assert with_ff <= 0.5 * without, (with_ff, without)
    # The step reached the lower plant in both runs: 400 m3/s within 2 % at the end.
    for run in cascade.values():
        assert run["lowerPlant.Q"][-1] == pytest.approx(400.0, rel=0.02)


def test_cascade_mass_balance(cascade: dict[bool, Trajectories]) -> None:
    """Ponds and reach: the stored volume changes by what came in minus what left, within 1e-8 of the volume passed."""
    for run in cascade.values():
        imbalance = (run["V_stored"] - run["V_stored"][0]) - (run["V_in"] - run["V_out"])
        assert np.max(np.abs(imbalance)) <= 1e-8 * run["V_in"][-1]


def test_river_chapter_reports_the_cascade_with_and_without_feedforward(compiled_cascade: rumoca.Model,
                                                                        tmp_path) -> None:
    """The report's cascade section (kaplantools.study.river): both deviations, the delay used and the figure;
    the numbers are those of the cascade runs (the criterion itself is tested above)."""
    from kaplantools.study.river import RiverStudy, cascade_markdown, run_cascade_response, write_river_figures

    def simulate(model, stop, interval, start_values, outputs):  # the native simulator on the compiled example
        assert model == CASCADE
        return simulate_compiled(compiled_cascade, model, stop, interval, dict(start_values), outputs)

    with time_limit(120):
        response = run_cascade_response(simulate)
    expected_delay = kinematic_travel_time(15000, 80, 5e-4, 0.035, 300)  # CascadeOfTwoPlants' reach
    assert response.delay == pytest.approx(expected_delay, rel=1e-9)
    assert response.reduction >= 0.5
    text = "\n".join(cascade_markdown(response))
    assert f"| level feedback only | {100 * response.largest_without:.2f} |" in text
    assert f"| with feedforward | {100 * response.largest_with:.2f} |" in text
    assert f"L/c_k = {expected_delay:.0f} s" in text
    flood = Trajectories(np.array([0.0, 1.0]), {n: np.zeros(2) for n in
                                                ("Q_in", "Q_10km", "Q_20km", "Q_30km", "z_10km", "z_20km", "pond.z")})
    figures = write_river_figures(RiverStudy(flood, (), response), tmp_path)
    assert [f.name for f in figures] == ["river_flood_wave.png", "river_cascade_feedforward.png"]
    assert figures[1].stat().st_size > 10_000
