"""Powerhouse units (KaplanUnit, Powerhouse): steady operating point against an independent hill-chart computation,
the start/stop/trip sequence, the flow limits, bad input.

The operating point is computed here from the hill chart and cam in Python (kaplantools.turbine, the source of the
Modelica records) with scipy's bilinear interpolation and a root search for the gate opening: net head = pond level
- tailwater(Q) - intake loss - exit loss, then efficiency and power. rumoca's native simulator runs the benches.
"""
from __future__ import annotations


import numpy as np
import pytest
import rumoca

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import NativeSimulationError, simulate_compiled
from unit_operating_point import operating_point as unit_operating_point

RHO, G = 1000.0, 9.81
Z_POND, Z0, C_RATING, B_RATING = 100.0, 78.0, 0.25, 0.5

UNIT = """
model UnitBench "One unit between a very large pond and a rated river"
  inner KaplanHydro.Environment environment(g=9.81);
  parameter Real Qs = 120;
  KaplanHydro.Components.Waterway.Reservoir pond(nPorts=1, z_port={90},
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=80, A_bottom=1e12, z_start=100, z_overflow=120);
  KaplanHydro.Components.Powerhouse.KaplanUnit unit1(z_intake=90, z_ref=77, z_out=74);
  KaplanHydro.Components.Waterway.TailwaterRating river(z0=78, c=0.25, b=0.5, z_port={74});
  KaplanHydro.Control.Step start(height=1, startTime=10);
  Real q = Qs;
  Real no_trip = 0;
equation
  connect(pond.ports[1], unit1.port_a); connect(unit1.port_b, river.ports[1]);
  connect(start.y, unit1.run); unit1.Q_set = q; unit1.trip = no_trip;
end UnitBench;
"""
UNIT_OUTPUTS = ["unit1.Q", "unit1.H_net", "unit1.P_out", "unit1.turbine.eta", "unit1.state", "unit1.y", "pond.z",
                "unit1.Q_max", "unit1.Q_min"]


@pytest.fixture(scope="module")
def unit_bench() -> rumoca.Model:
    return rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(UNIT, model="UnitBench")


def operating_point(q: float, z_pond: float = Z_POND) -> dict[str, float]:
    """Net head, gate, efficiency and power of the on-cam unit passing q at synchronous speed (independent)."""
    return unit_operating_point(q, z_pond, Z0 + C_RATING * q ** B_RATING, G, RHO)


@pytest.mark.parametrize("q", [70.0, 120.0, 160.0])
def test_unit_net_head_power_and_efficiency_match_the_hill_chart(unit_bench: rumoca.Model, q: float) -> None:
    """Steady state at Q_set = q: the unit's net head, efficiency and power equal the Python computation to 1e-6."""
    run = simulate_compiled(unit_bench, "UnitBench", 1200.0, 600.0, params={"Qs": q}, outputs=UNIT_OUTPUTS, rtol=1e-10)
    expected = operating_point(q, float(run["pond.z"][-1]))
    assert run["unit1.state"][-1] == 2
    assert run["unit1.Q"][-1] == pytest.approx(q, rel=1e-8)
    assert run["unit1.H_net"][-1] == pytest.approx(expected["H"], rel=1e-6)
    assert run["unit1.y"][-1] == pytest.approx(expected["y"], rel=1e-6)
    assert run["unit1.turbine.eta"][-1] == pytest.approx(expected["eta"], rel=1e-6)
    assert run["unit1.P_out"][-1] == pytest.approx(expected["P"], rel=1e-6)


def test_unit_flow_is_held_within_its_limits(unit_bench: rumoca.Model) -> None:
    """A set-point above the limit gives the smaller of the gate-open flow and the generator rating (the unit's
    power then equals P_r = 30 MW or the gate is fully open); below Q_min = 0.3*Q_r it gives Q_min."""
    high = simulate_compiled(unit_bench, "UnitBench", 1500.0, 750.0, params={"Qs": 400.0}, outputs=UNIT_OUTPUTS)
    assert high["unit1.Q"][-1] == pytest.approx(high["unit1.Q_max"][-1], rel=1e-5)
    at_rating = high["unit1.P_out"][-1] == pytest.approx(30e6, rel=1e-4)
    assert at_rating or high["unit1.y"][-1] == pytest.approx(1.0, abs=1e-4)
    low = simulate_compiled(unit_bench, "UnitBench", 1200.0, 600.0, params={"Qs": 5.0}, outputs=UNIT_OUTPUTS)
    assert low["unit1.Q"][-1] == pytest.approx(0.3 * 166.37, rel=1e-6)  # ReferenceKaplanUnit.Q_r = 166.37 m3/s


PLANT = """
model PowerhouseBench "Two units on a shared intake and tailwater: unit 1 starts and stops, unit 2 starts and trips"
  inner KaplanHydro.Environment environment(g=9.81);
  KaplanHydro.Components.Waterway.Reservoir pond(nPorts=1, z_port={90},
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=80, A_bottom=1e12, z_start=100, z_overflow=120);
  KaplanHydro.Components.Powerhouse.Powerhouse ph(n_units=2);
  KaplanHydro.Components.Waterway.TailwaterRating river(z0=78, c=0.25, b=0.5, z_port={74});
  KaplanHydro.Control.Step on1(height=1, startTime=10);
  KaplanHydro.Control.Step off1(height=-1, startTime=1510);
  KaplanHydro.Control.Step on2(height=1, startTime=20);
  KaplanHydro.Control.Step trip2(height=1, startTime=900);
  KaplanHydro.Control.Step reset2(height=-1, startTime=1200);
equation
  connect(pond.ports[1], ph.port_a); connect(ph.port_b, river.ports[1]);
  ph.run[1] = on1.y + off1.y; connect(on2.y, ph.run[2]); ph.Q_set = {120, 100};
  ph.trip[1] = 0; ph.trip[2] = trip2.y + reset2.y;
end PowerhouseBench;
"""


@pytest.fixture(scope="module")
def plant():
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(PLANT, model="PowerhouseBench")
    names = [f"ph.units[{i}].{v}" for i in (1, 2) for v in ("state", "y", "P_out", "Q")]
    return simulate_compiled(compiled, "PowerhouseBench", 1700.0, 2.0, outputs=names + ["river.z", "ph.Q_total",
                                                                                       "ph.P_total", "ph.n_generating"])


def _first(run, name: str, value: float, after: float = 0.0) -> float:
    i = np.flatnonzero((run[name] == value) & (run.time >= after))
    return float(run.time[i[0]])


def test_start_stop_sequence(plant) -> None:
    """Unit 1: start command at 10 s -> starting (gate to y_snl, no power) -> generating at 10 + T_start = 130 s;
    stop command at 1510 s -> stopping (power until the gate passes y_snl) -> stopped once the gate is closed."""
    s, p, y = plant["ph.units[1].state"], plant["ph.units[1].P_out"], plant["ph.units[1].y"]
    assert s[0] == 0 and _first(plant, "ph.units[1].state", 1) == pytest.approx(10.0, abs=2.0)
    assert _first(plant, "ph.units[1].state", 2) == pytest.approx(130.0, abs=2.0)
    starting = s == 1
    assert np.all(p[starting] == 0) and np.max(y[starting]) <= 0.08 + 1e-9
    assert _first(plant, "ph.units[1].state", 3) == pytest.approx(1510.0, abs=2.0)
    stopped_at = _first(plant, "ph.units[1].state", 0, after=1510.0)
    assert y[plant.time == stopped_at][0] <= 1e-3 and np.all(p[plant.time >= stopped_at] == 0)
    # Gate speed never above r_gate = 1/30 per second in normal operation.
    normal = (s[1:] != 4) & (s[:-1] != 4)
    assert np.max(np.abs(np.diff(y))[normal]) / 2.0 <= 1 / 30 + 1e-9


def test_trip_opens_the_breaker_and_closes_the_gate(plant) -> None:
    """Unit 2 trips at 900 s: power 0 at once, the gate closes at no more than r_trip = 1/8 per second, the unit
    stays tripped until the trip is reset (1200 s) and its gate is closed, then it is stopped; with its run command
    still on it starts again and returns to generating T_start later. Unit 1 keeps its 120 m3/s before the trip and
    once its flow loop has caught the tailwater's fall (within 2 % meanwhile)."""
    s, p, y = plant["ph.units[2].state"], plant["ph.units[2].P_out"], plant["ph.units[2].y"]
    t_trip = _first(plant, "ph.units[2].state", 4)
    assert t_trip == pytest.approx(900.0, abs=2.0)
    assert np.all(p[(plant.time >= t_trip) & (s == 4)] == 0)
    tripped = (s[1:] == 4) & (s[:-1] == 4)
    assert np.max(np.abs(np.diff(y))[tripped]) / 2.0 <= 1 / 8 + 1e-9
    assert np.max(np.abs(np.diff(y))[tripped]) / 2.0 > 1 / 30  # faster than the normal gate speed
    t_back = _first(plant, "ph.units[2].state", 1, after=t_trip)
    assert t_back == pytest.approx(1200.0, abs=2.0)
    assert _first(plant, "ph.units[2].state", 2, after=t_back) == pytest.approx(t_back + 120.0, abs=2.0)
    steady = ((plant.time > 600) & (plant.time < 890)) | ((plant.time > 1100) & (plant.time < 1190))
    np.testing.assert_allclose(plant["ph.units[1].Q"][steady], 120.0, rtol=1e-3)
    during = (plant.time > 600) & (plant.time < 1500)
    np.testing.assert_allclose(plant["ph.units[1].Q"][during], 120.0, rtol=0.02)


def test_units_share_the_tailwater(plant) -> None:
    """The river level follows the units' total flow through the rating z0 + c*Q^b; the plant sums power and flow."""
    q = plant["ph.Q_total"]
    np.testing.assert_allclose(q, plant["ph.units[1].Q"] + plant["ph.units[2].Q"], rtol=1e-12)
    high = q > 1.0
    np.testing.assert_allclose(plant["river.z"][high], Z0 + C_RATING * q[high] ** B_RATING, rtol=1e-10)
    np.testing.assert_allclose(plant["ph.P_total"], plant["ph.units[1].P_out"] + plant["ph.units[2].P_out"], rtol=1e-12)
    both = (plant.time > 600) & (plant.time < 890)
    assert np.all(plant["ph.n_generating"][both] == 2)


def test_fewer_than_one_unit_is_refused() -> None:
    source = UNIT.replace("UnitBench", "NoUnits").replace(
        "KaplanHydro.Components.Powerhouse.KaplanUnit unit1(z_intake=90, z_ref=77, z_out=74);",
        "KaplanHydro.Components.Powerhouse.Powerhouse unit1(n_units=0);").replace(
        "connect(start.y, unit1.run); unit1.Q_set = q; unit1.trip = no_trip;",
        "unit1.run = {start.y}; unit1.Q_set = {q}; unit1.trip = {no_trip};")
    with pytest.raises(NativeSimulationError, match="Powerhouse NoUnits.unit1: number of units n_units = 0"):
        compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(source, model="NoUnits")
        simulate_compiled(compiled, "NoUnits", 1.0, 0.5, outputs=[])
