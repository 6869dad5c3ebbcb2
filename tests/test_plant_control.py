"""Plant control of a run-of-river plant (Control.RunOfRiver): dispatch against a brute-force search, the pond-level
controller's set-point rule, ramp limit and regulation, the spill allocation and the gate flow loop.

Expected values: the dispatch optimum by exhaustive search over unit counts and (unequal) splits in Python, with the
efficiency computed from the hill chart and cam directly (kaplantools.turbine.oncam, root search for the gate, not
the Modelica table); the controller's rate limits and set-point from their definitions; the gate's steady flow from
its target. rumoca's native simulator runs the benches.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import rumoca

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import simulate_compiled
from kaplantools.turbine.oncam import on_cam_record, reference_on_cam_unit

Q_MIN = 0.3 * 166.37  # Dispatcher default: 0.3*Q_r of ReferenceKaplanUnit
D = 4.7

DISPATCH = """
model DispatchBench "NextUnitCount for three available units and no unit in service (no hysteresis)"
  parameter Real Q = 300;
  parameter Real H = 20;
  parameter Real Qmax = 180;
  parameter Integer n_split = 40 annotation (Evaluate=true);
  parameter Integer n_refine = 0 annotation (Evaluate=true);
  parameter KaplanHydro.Data.OnCamEfficiency eff;
  Real k;
  Real f;
equation
  k = KaplanHydro.Control.RunOfRiver.NextUnitCount(Q*(1 + 0*time), H, {1, 1, 1}, 0, 0.3*166.37, Qmax, 0.005, 4.7,
    eff.Q11, eff.head, eff.eta, n_split, n_refine);
  f = KaplanHydro.Control.RunOfRiver.BestSplit(Q*(1 + 0*time), H, integer(k + 0.5), 0.3*166.37, Qmax, 4.7,
    eff.Q11, eff.head, eff.eta, n_split, true, n_refine);
end DispatchBench;
"""


def test_on_cam_record_is_the_generator_output() -> None:
    """KaplanHydro/Data/OnCamEfficiency.mo is what kaplantools.turbine.oncam writes (no edited numbers)."""
    text = (LIBRARY_DIR / "Data" / "OnCamEfficiency.mo").read_text(encoding="utf-8")
    assert text == on_cam_record(reference_on_cam_unit())


class ExactEfficiency:
    """The on-cam efficiency eta(q, H) of one unit computed from the chart (root search for the gate) at 201 flows
    from Q_MIN to q_max, read linearly between them (0.6 m3/s apart: below the search's resolution)."""

    def __init__(self, unit, head: float, q_max: float) -> None:
        self.head = head
        self.q = np.linspace(Q_MIN, q_max, 201)
        self.eta = np.array([unit.efficiency(x / (D ** 2 * math.sqrt(head)), head) for x in self.q])

    def __call__(self, q: float) -> float:
        return float(np.interp(q, self.q, self.eta))


def _plant_efficiency(eta: ExactEfficiency, flows: tuple[float, ...]) -> float:
    """Power-weighted efficiency of units sharing one head: sum(eta_i*q_i)/sum(q_i)."""
    return sum(eta(q) * q for q in flows) / sum(flows)


def _brute_force(eta: ExactEfficiency, q_total: float, q_max: float, n: int = 3, steps: int = 40) -> float:
    best = -1.0
    for k in range(1, n + 1):
        if not (k * Q_MIN <= q_total <= k * q_max):
            continue
        if k == 1:
            best = max(best, _plant_efficiency(eta, (q_total,)))
            continue
        grid = np.linspace(Q_MIN, q_max, steps)
        for free in itertools.product(grid, repeat=k - 1):
            last = q_total - sum(free)
            if Q_MIN <= last <= q_max:
                best = max(best, _plant_efficiency(eta, (*free, last)))
        # The equal split is also a candidate of the search (it may fall between the grid's nodes).
        best = max(best, _plant_efficiency(eta, (q_total / k,) * k))
    return best


@pytest.mark.parametrize("search", [(40, 0), (8, 3)], ids=["grid40", "grid8-refine3"])
@pytest.mark.parametrize("head", [16.0, 20.0, 24.0])
def test_dispatch_is_within_a_tenth_of_a_point_of_the_brute_force_optimum(head: float, search: tuple[int, int]) -> None:
    """Over a grid of plant flows the dispatcher's count and split, evaluated with the exact chart computation,
    is within 0.1 percentage points of the best count and split found by exhaustive search. Both searches: the full
    grid of 40 candidates per count, and the Dispatcher's default (a grid of 8 and three refinement steps, the one the
    FMU route builds in reasonable time)."""
    n_split, n_refine = search
    unit = reference_on_cam_unit()
    q_max = unit.q11_max(head) * D ** 2 * math.sqrt(head)
    eta = ExactEfficiency(unit, head, q_max)
    # The search's sizes are structural (loop ranges): set in the model's text, not as run-time parameters.
    bench = DISPATCH.replace("n_split = 40", f"n_split = {n_split}").replace("n_refine = 0", f"n_refine = {n_refine}")
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(bench, model="DispatchBench")
    worst = 0.0
    for q in np.linspace(1.2 * Q_MIN, 2.9 * q_max, 9):
        run = simulate_compiled(compiled, "DispatchBench", 1.0, 1.0, params={"Q": float(q), "H": head, "Qmax": q_max},
                                outputs=["k", "f"])
        k, f = int(round(run["k"][-1])), float(run["f"][-1])
        flows = (f * q,) + ((1 - f) * q / (k - 1),) * (k - 1) if k > 1 else (q,)
        assert 1 <= k <= 3 and all(Q_MIN - 1e-9 <= x <= q_max + 1e-9 for x in flows)
        assert sum(flows) == pytest.approx(q, rel=1e-12)
        chosen = _plant_efficiency(eta, flows)
        worst = max(worst, _brute_force(eta, float(q), q_max) - chosen)
    assert worst <= 1e-3, f"dispatch loses {100 * worst:.3f} percentage points"


LEVEL = """
model LevelBench "Pond level controller on a prismatic 2 km2 pond whose outflow follows the command exactly"
  inner KaplanHydro.Environment environment(g=9.81);
  KaplanHydro.Components.Waterway.Reservoir pond(nPorts=1, z_port={90},
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=90, A_bottom=2e6, z_start=100,
    z_overflow=110, use_Q_in=true);
  KaplanHydro.Components.Waterway.Valve outlet(prescribe_flow=true, law=KaplanHydro.Types.ValveClosure.Input,
    Q_nominal=1000);
  KaplanHydro.Components.Waterway.TailwaterRating river(z0=80, c=0, z_port={80});
  KaplanHydro.Control.RunOfRiver.PondLevelController level(z_normal=100, Q_flood=600, dz_flood=0.5,
    r_setpoint=0.25/3600, K=500, Ti=1800, r_ramp=0.1, Q_max=1000, Q_start=300, A_pond=2e6);
  KaplanHydro.Control.Ramp inflow(height=500, duration=20000, offset=300, startTime=3600);
  Real Q_in = inflow.y;
equation
  connect(inflow.y, pond.Q_in);
  connect(pond.ports[1], outlet.port_a); connect(outlet.port_b, river.ports[1]);
  level.z = pond.level; level.Q_in = Q_in;
  outlet.opening_in = level.Q_out/1000;
end LevelBench;
"""


@pytest.fixture(scope="module")
def level_run():
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(LEVEL, model="LevelBench")
    return simulate_compiled(compiled, "LevelBench", 70000.0, 30.0, rtol=1e-8,
                             outputs=["pond.z", "level.z_set", "level.Q_out", "Q_in", "outlet.Q"])


def test_level_controller_holds_the_band_and_the_flood_rule(level_run) -> None:
    """Inflow 300 -> 800 m3/s in 20000 s (0.025 m3/s per s, under the ramp limit): the level stays within 0.1 m of
    the set-point; above 600 m3/s the set-point falls by 0.5 m at 0.25 m/h (its steepest slope), and settles at 99.5 m."""
    run = level_run
    assert np.max(np.abs(run["pond.z"] - run["level.z_set"])) < 0.1
    assert run["level.z_set"][-1] == pytest.approx(99.5, abs=1e-3)
    slope = np.diff(run["level.z_set"]) / np.diff(run.time)
    assert np.min(slope) >= -0.25 / 3600 * (1 + 1e-6)
    assert np.min(slope) == pytest.approx(-0.25 / 3600, rel=0.02)
    assert np.all(run["level.z_set"][run["Q_in"] <= 600 - 1e-6] == pytest.approx(100.0, abs=1e-9))
    # Settled: outflow equals inflow again, level on its set-point.
    assert run["outlet.Q"][-1] == pytest.approx(800.0, rel=1e-3)
    assert run["pond.z"][-1] == pytest.approx(99.5, abs=5e-3)


def test_outflow_ramp_limit(level_run) -> None:
    """|dQ_out/dt| stays below r_ramp = 0.1 m3/s per second throughout (smooth saturation, never above)."""
    rate = np.abs(np.diff(level_run["outlet.Q"]) / np.diff(level_run.time))
    assert np.max(rate) <= 0.1
    assert np.max(rate) > 0.05  # the limit was approached during the drawdown


def test_level_controller_ramp_saturates_on_a_step() -> None:
    """A 400 m3/s inflow step: the outflow rises at the ramp limit (0.1 m3/s per s within 1 %) while the pond absorbs
    the difference, then the PI brings the level back into the band."""
    source = LEVEL.replace("LevelBench", "StepBench").replace(
        "KaplanHydro.Control.Ramp inflow(height=500, duration=20000, offset=300, startTime=3600);",
        "KaplanHydro.Control.Step inflow(height=200, offset=300, startTime=600);")
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(source, model="StepBench")
    run = simulate_compiled(compiled, "StepBench", 20000.0, 20.0, rtol=1e-8, outputs=["pond.z", "level.z_set", "outlet.Q"])
    rate = np.diff(run["outlet.Q"]) / np.diff(run.time)
    assert np.max(rate) <= 0.1 and np.max(rate) == pytest.approx(0.1, rel=0.01)
    assert abs(run["pond.z"][-1] - run["level.z_set"][-1]) < 0.01


GATE = """
model GateLoopBench "Spill allocation and the gate flow loop: two gates share what the units cannot pass"
  inner KaplanHydro.Environment environment(g=9.81);
  KaplanHydro.Components.Waterway.TailwaterRating up(c=0, z0=100, nPorts=2, z_port={92, 92});
  KaplanHydro.Components.Waterway.TailwaterRating down(z0=78, c=0.11, b=0.5, nPorts=2, z_port={80, 80});
  KaplanHydro.Components.Waterway.RadialGate gate1(z_sill=92, B=14, a_max=10);
  KaplanHydro.Components.Waterway.RadialGate gate2(z_sill=92, B=14, a_max=10);
  KaplanHydro.Control.RunOfRiver.SpillAllocator allocator(Q_residual=20, n_gates=2);
  KaplanHydro.Control.RunOfRiver.GateFlowController c1(a_max=10, k_q=80, T_q=120);
  KaplanHydro.Control.RunOfRiver.GateFlowController c2(a_max=10, k_q=80, T_q=120);
  KaplanHydro.Control.Step out(height=400, offset=400, startTime=3600);
equation
  connect(up.ports[1], gate1.port_a); connect(gate1.port_b, down.ports[1]);
  connect(up.ports[2], gate2.port_a); connect(gate2.port_b, down.ports[2]);
  connect(out.y, allocator.Q_out); allocator.capacity = 500;
  c1.Q_target = allocator.Q_gate[1]; c2.Q_target = allocator.Q_gate[2];
  c1.Q_gate = gate1.Q; c2.Q_gate = gate2.Q;
  connect(c1.a_ref, gate1.a_ref); connect(c2.a_ref, gate2.a_ref);
end GateLoopBench;
"""


def test_gates_stay_closed_within_capacity_and_pass_the_excess() -> None:
    """Outflow 400 m3/s with 500 m3/s of unit capacity: no spill, the gates stay closed (lip within 1e-8 m of the sill,
    the solver's round-off). Outflow
    800 m3/s: each gate is to pass (800 - 20 - 500)/2 = 140 m3/s and settles there (within 1e-4)."""
    compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(GATE, model="GateLoopBench")
    run = simulate_compiled(compiled, "GateLoopBench", 9000.0, 60.0, rtol=1e-8,
                            outputs=["gate1.a", "gate2.a", "gate1.Q", "gate2.Q", "allocator.Q_units"])
    before = run.time < 3600
    assert np.max(np.abs(run["gate1.a"][before])) < 1e-8 and np.max(np.abs(run["gate2.a"][before])) < 1e-8
    assert np.max(np.abs(run["gate1.Q"][before])) < 0.05  # the closed gate's leakage only
    assert run["allocator.Q_units"][0] == pytest.approx(380.0)
    assert run["gate1.Q"][-1] == pytest.approx(140.0, rel=1e-4)
    assert run["gate2.Q"][-1] == pytest.approx(140.0, rel=1e-4)
