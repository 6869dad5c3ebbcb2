"""The characteristic-based Kaplan unit: reference data, hill chart, cam, turbine, IEEE turbine with GovHydro4 tables.

Where each expected value comes from is stated in the test: the analytic construction of the
default chart (kaplantools/turbine/hillchart.py, evaluated independently of the tables), the
affinity laws, the IEEE 1992 equations solved in closed form here, or the GovHydro4 typical
tables interpolated by hand.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import rumoca
from scipy.optimize import brentq, minimize_scalar

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import NativeSimulationError, simulate_compiled, simulate_native
from kaplantools.turbine.cam import derive_cam
from kaplantools.turbine.hillchart import ChartConstruction, ChartError, HillChart, default_hill_chart, validate_chart
from kaplantools.turbine.modelica import cam_record, hill_chart_record
from kaplantools.turbine.performance import efficiency_curves
from kaplantools.turbine.reference import reference_unit

UNIT = reference_unit()
CHART = default_hill_chart()
CAM = derive_cam(CHART, UNIT.n_r, UNIT.D, UNIT.H_r)
G = 9.8  # KaplanHydro.Environment default


def _compile(text: str, name: str) -> rumoca.Model:
    return rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(text, model=name)


def _at_start(compiled: rumoca.Model, name: str, outputs: list[str], params: dict | None = None) -> dict[str, float]:
    result = simulate_compiled(compiled, name, 1e-3, 1e-3, params=params, outputs=outputs, rtol=1e-10)
    return {o: float(np.asarray(result[o])[0]) for o in outputs}


# --- reference unit and generated records ------------------------------------------------------------------

def test_reference_unit_has_realistic_water_starting_time_and_inertia() -> None:
    # Bounds of real units: Tw 1-3 s, H 2-5 s (Kundur table 3.2 for H); values from Tw = L*Q/(g*A*H), H = J*w^2/(2*P).
    assert 1.0 <= UNIT.Tw <= 3.0
    assert 2.0 <= UNIT.H_inertia <= 5.0
    assert UNIT.J * UNIT.w_r**2 / (2 * UNIT.P_r) == pytest.approx(UNIT.H_inertia, rel=1e-12)
    # The synchronous speed of 22 pole pairs at 50 Hz is within 0.2 % of the statistical speed.
    assert UNIT.n_r == pytest.approx(3000 / 22)
    record = (LIBRARY_DIR / "Data" / "ReferenceKaplanUnit.mo").read_text()
    for name, value in (("Q_r", UNIT.Q_r), ("Tw", UNIT.Tw)):
        literal = float(re.search(rf"parameter [\w.]+ {name} = ([0-9.e+-]+)", record).group(1))
        assert literal == pytest.approx(value, rel=5e-4), name


def test_committed_chart_and_cam_records_are_those_the_generator_writes() -> None:
    assert (LIBRARY_DIR / "Data" / "HillChart.mo").read_text() == hill_chart_record(CHART)
    assert (LIBRARY_DIR / "Data" / "CamTable.mo").read_text() == cam_record(CAM)


# --- hill chart -------------------------------------------------------------------------------------------

def test_default_chart_peak_and_runaway() -> None:
    # Construction: peak 0.93 at u = 1, r = 1, b = b_best; runaway at 2.75 times n11_opt(b).
    c = ChartConstruction()
    assert 0.92 <= CHART.eta_ref.max() <= 0.93
    for b in CHART.b:
        n_run = c.runaway_ratio * float(c.n11_opt(b))
        assert 2.5 <= n_run / UNIT.n11_r <= 3.1
        assert n_run < CHART.n11[-1]  # the chart reaches beyond runaway
        # The interpolated chart's runaway (kT = 0) lies within 3 % of the construction's.
        n_chart = brentq(lambda n: float(CHART.speed_ratio(n, b)), CHART.n11[1], CHART.n11[-1])
        assert n_chart == pytest.approx(n_run, rel=0.03)
        assert float(CHART.speed_ratio(CHART.n11[-1], b)) < 0  # braking beyond runaway


def test_chart_interpolation_is_continuous_across_cell_boundaries() -> None:
    # Bilinear interpolation: the values on both sides of a grid line differ by O(eps).
    eps = 1e-9
    for y in CHART.y[1:-1]:
        for b in CHART.b[1:-1]:
            for n11 in (60.0, 143.3, 250.0):
                lo = CHART.efficiency(n11, y - eps, b - eps)
                hi = CHART.efficiency(n11, y + eps, b + eps)
                assert abs(float(hi - lo)) < 1e-7


def _node_model() -> str:
    return """
model ChartNodes
  inner KaplanHydro.Environment environment;
  parameter Real y = 0.5;
  parameter Real b = 0.5;
  parameter Real H = 20;
  parameter Real w = 14.28;
  KaplanHydro.Components.Waterway.WaterSource source(Q_fixed=0);
  KaplanHydro.Components.Waterway.Dam dam(A=1e9, h_start=H);
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine turbine(D=4.7);
  KaplanHydro.Components.Waterway.Tailwater tailwater;
  KaplanHydro.Components.Mechanics.TurbineInertia inertia(J=1e12, Km=0, fix_w_start=true, w_start=w);
equation
  connect(source.port, dam.port_a);
  connect(dam.port_b, turbine.port_a);
  connect(turbine.port_b, tailwater.port);
  connect(turbine.flange, inertia.flange_a);
  turbine.y_in = y;
  turbine.b_in = b;
end ChartNodes;
"""


@pytest.mark.parametrize("iy, ib, in11", [(3, 2, 3), (6, 4, 3), (7, 7, 2), (5, 6, 6), (7, 5, 0)])
def test_turbine_reproduces_the_chart_exactly_at_its_nodes(iy: int, ib: int, in11: int) -> None:
    """Expected: the analytic construction at the node (the tables are sampled from it)."""
    y, b, n11 = CHART.y[iy], CHART.b[ib], CHART.n11[in11]
    H, D = 20.0, 4.7
    w = n11 * math.sqrt(H) / D * 2 * math.pi / 60
    c = ChartConstruction()
    got = _at_start(_compile(_node_model(), "ChartNodes"), "ChartNodes",
                    ["turbine.Q11", "turbine.Q", "turbine.n11", "turbine.eta", "turbine.M_in", "turbine.cT"],
                    params={"y": y, "b": b, "H": H, "w": w})
    assert got["turbine.n11"] == pytest.approx(n11, rel=1e-12, abs=1e-12)
    assert got["turbine.Q11"] == pytest.approx(float(c.q11(y, b)), rel=1e-10)
    assert got["turbine.Q"] == pytest.approx(float(c.q11(y, b)) * D**2 * math.sqrt(H), rel=1e-9)
    assert got["turbine.cT"] == pytest.approx(float(c.unit_torque(n11, y, b)), rel=1e-9)
    if n11 > 0:
        assert got["turbine.eta"] == pytest.approx(float(c.eta(n11, y, b)), rel=1e-9)
    else:  # standstill: finite stall torque, zero power
        assert got["turbine.M_in"] > 0 and got["turbine.eta"] == 0


def test_turbine_stays_finite_at_zero_head_standstill_and_closed_gate() -> None:
    compiled = _compile(_node_model(), "ChartNodes")
    outs = ["turbine.Q", "turbine.M_in", "turbine.n11", "turbine.eta", "turbine.H_net"]
    for params in ({"H": 1e-9, "w": 14.28}, {"H": 20.0, "w": 0.0}, {"y": 0.0, "H": 20.0}, {"H": 1e-9, "w": 0.0}):
        got = _at_start(compiled, "ChartNodes", outs, params=params)
        assert all(math.isfinite(v) for v in got.values()), (params, got)
    # At H -> 0 torque and flow vanish with H (T ~ H, Q ~ sqrt(H)).
    got = _at_start(compiled, "ChartNodes", outs, params={"H": 1e-9, "w": 14.28})
    assert abs(got["turbine.M_in"]) < 1e-3 and abs(got["turbine.Q"]) < 1e-2


# --- affinity laws ------------------------------------------------------------------------------------------

AFFINITY = """
model Affinity
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.Waterway.WaterSource source1(Q_fixed=0);
  KaplanHydro.Components.Waterway.Dam dam1(A=1e9, h_start=12.5);
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine unit1(D=4.7);
  KaplanHydro.Components.Waterway.Tailwater tail1;
  KaplanHydro.Components.Mechanics.TurbineInertia rotor1(J=8.8e5, Km=0, fix_w_start=true, w_start=11.1);
  KaplanHydro.Components.Mechanics.GridGenerator grid1(w_sync=11.0);
  KaplanHydro.Components.Waterway.WaterSource source2(Q_fixed=0);
  KaplanHydro.Components.Waterway.Dam dam2(A=1e9, h_start=50);
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine unit2(D=4.7);
  KaplanHydro.Components.Waterway.Tailwater tail2;
  KaplanHydro.Components.Mechanics.TurbineInertia rotor2(J=8.8e5, Km=0, fix_w_start=true, w_start=22.2);
  KaplanHydro.Components.Mechanics.GridGenerator grid2(w_sync=22.0);
equation
  connect(source1.port, dam1.port_a); connect(dam1.port_b, unit1.port_a); connect(unit1.port_b, tail1.port);
  connect(unit1.flange, rotor1.flange_a); connect(rotor1.flange_b, grid1.flange);
  connect(source2.port, dam2.port_a); connect(dam2.port_b, unit2.port_a); connect(unit2.port_b, tail2.port);
  connect(unit2.flange, rotor2.flange_a); connect(rotor2.flange_b, grid2.flange);
  unit1.y_in = 0.63; unit1.b_in = 0.41; unit2.y_in = 0.63; unit2.b_in = 0.41;
end Affinity;
"""


def test_affinity_laws_four_times_the_head_twice_the_speed() -> None:
    """Affinity laws (same n11): Q ~ n*D^3... at fixed D: Q x2, torque x4, power x8, same efficiency."""
    got = _at_start(_compile(AFFINITY, "Affinity"), "Affinity",
                    [f"unit{i}.{v}" for i in (1, 2) for v in ("Q", "P_shaft", "eta", "M_in", "n11")])
    assert got["unit2.n11"] == pytest.approx(got["unit1.n11"], rel=1e-9)
    assert got["unit2.Q"] / got["unit1.Q"] == pytest.approx(2.0, rel=1e-9)
    assert got["unit2.M_in"] / got["unit1.M_in"] == pytest.approx(4.0, rel=1e-9)
    assert got["unit2.P_shaft"] / got["unit1.P_shaft"] == pytest.approx(8.0, rel=1e-9)
    assert got["unit2.eta"] == pytest.approx(got["unit1.eta"], rel=1e-9)


# --- cam ----------------------------------------------------------------------------------------------------

def test_derived_cam_picks_the_blade_of_maximum_efficiency_at_every_node() -> None:
    """Expected: the maximiser over b of the analytic construction (independent of the chart tables)."""
    c = ChartConstruction()
    worst = 0.0
    for i, y in enumerate(CAM.gate):
        for j, H in enumerate(CAM.head):
            n11 = UNIT.n_r * UNIT.D / math.sqrt(H)
            etas = CHART.efficiency(n11, y, CHART.b)
            if np.ptp(etas) == 0:
                continue
            res = minimize_scalar(lambda b: -float(c.eta(n11, y, b)), bounds=(0.0, 1.0), method="bounded",
                                  options={"xatol": 1e-10})
            b_cam = CAM.blade[i, j]
            # Within one blade interval of the best node, and close to the true optimum.
            k = int(np.argmax(etas))
            assert CHART.b[max(k - 1, 0)] <= b_cam <= CHART.b[min(k + 1, CHART.b.size - 1)]
            assert abs(b_cam - res.x) < 0.02, (y, H, b_cam, res.x)
            # The efficiency it gives is within 1e-3 of the construction's maximum.
            assert float(c.eta(n11, y, b_cam)) >= -res.fun - 1e-3
            worst = max(worst, abs(b_cam - res.x))
    assert worst > 0  # the cam is not a copy of the construction's optimum, it is derived from the tables


def test_cam_is_smooth_not_a_staircase() -> None:
    # Between gate nodes 0.3 and 1.0 the cam rises strictly, with no two equal neighbours (a node
    # staircase would repeat values of the 0.125 blade grid).
    col = CAM.blade[3:, 2]
    assert np.all(np.diff(col) > 0)
    assert not np.any(np.isin(np.round(col, 9), np.round(CHART.b, 9)))


def test_combinator_block_is_exact_at_the_cam_nodes() -> None:
    text = """
model CamNodes
  parameter Real y = 0.5;
  parameter Real H = 20;
  KaplanHydro.Components.Turbines.Combinator combinator;
  Real x(start=0, fixed=true);
equation
  combinator.gate = y;
  combinator.head = H;
  der(x) = -x;
end CamNodes;
"""
    compiled = _compile(text, "CamNodes")
    for i, j in ((3, 0), (5, 2), (8, 4), (10, 1)):
        got = _at_start(compiled, "CamNodes", ["combinator.blade"], params={"y": CAM.gate[i], "H": CAM.head[j]})
        assert got["combinator.blade"] == pytest.approx(CAM.blade[i, j], abs=1e-11)


# --- efficiency curves ------------------------------------------------------------------------------------

def test_on_cam_is_flat_and_the_propeller_peaked() -> None:
    """Design criteria of the default chart: on-cam within 0.03 of its peak from 40 to 100 % flow,
    propeller at least 0.10 below its own peak at 40 % flow."""
    fr = np.linspace(0.4, 1.0, 25)
    r = efficiency_curves(CHART, CAM, UNIT.n_r, UNIT.D, UNIT.H_r, UNIT.Q_r, fr)
    assert np.max(r["kaplan_peak"] - r["kaplan"]) <= 0.03
    assert r["propeller_peak"] - r["propeller"][0] >= 0.10


def test_efficiency_curve_example_agrees_with_the_chart() -> None:
    """The example's quasi-static sweeps: the same criteria on the simulated unit (grid speed 0.1 % above n_r)."""
    res = simulate_native("KaplanHydro.Examples.KaplanEfficiencyCurve", 300.0, 0.5,
                          outputs=["turbine.eta", "Q_relative", "sweep"])
    eta, q, sweep = (np.asarray(res[n]) for n in ("turbine.eta", "Q_relative", "sweep"))
    on, prop = sweep == 1, sweep == 2
    band = on & (q >= 0.4) & (q <= 1.0)
    assert band.sum() > 20
    assert np.max(eta[on]) - np.min(eta[band]) <= 0.03
    i40 = np.argmin(np.abs(np.where(prop, q, np.inf) - 0.4))
    assert np.max(eta[prop]) - eta[i40] >= 0.10


# --- IEEE 1992 turbine ------------------------------------------------------------------------------------

IEEE = "KaplanHydro.Examples.IEEETurbineGateStep"


def test_ieee_small_step_matches_the_linearisation() -> None:
    """dPm/dG = At(1 - (q0 - q_nl)Tw s)/(1 + q0 Tw s/2): step response At*dG*(1 - (1 + 2(q0 - q_nl)/q0)e^{-t/T}),
    T = q0*Tw/2. Step 0.001 pu at q0 = 0.6, rtol 1e-10; the non-linear remainder is O(dG^2)."""
    dG, t0, Tw, At, q_nl, q0 = 1e-3, 10.0, 1.5, 1.1, 0.08, 0.6
    res = simulate_native(IEEE, 20.0, 0.01, params={"G_step": dG}, outputs=["turbine.Pm"], rtol=1e-10)
    t, pm = np.asarray(res.time), np.asarray(res["turbine.Pm"])
    pm0 = At * (q0 - q_nl)
    after = t > t0 + 1e-6
    tau = t[after] - t0
    lin = At * dG * (1 - (1 + 2 * (q0 - q_nl) / q0) * np.exp(-tau / (0.5 * q0 * Tw)))
    err = np.max(np.abs(pm[after] - pm0 - lin)) / (At * dG)
    assert err < 5e-3  # measured 4.0e-3 relative to At*dG (the O(dG/q0) non-linear remainder)
    assert np.max(np.abs(pm[t < t0] - pm0)) < 1e-12
    # Initial jump -2*At*(1 - q_nl/q0) per unit of gate step.
    first = pm[after][0] - pm0
    assert first / dG == pytest.approx(-2 * At * (1 - q_nl / q0) * math.exp(-tau[0] / (0.5 * q0 * Tw))
                                       + At * (1 - math.exp(-tau[0] / (0.5 * q0 * Tw))), rel=1e-2)


@pytest.mark.parametrize("G0, G1", [(0.6, 0.9), (0.9, 0.5)])
def test_ieee_large_step_matches_the_closed_form_of_the_lossless_column(G0: float, G1: float) -> None:
    """Tw dq/dt = 1 - (q/G)^2 with G constant: dq/(G^2 - q^2) = dt/(Tw G^2), so
    atanh(q/G) (opening, q < G) or acoth(q/G) (closing, q > G) grows by t/(Tw G):
    q = G tanh(t/(Tw G) + atanh(q0/G)) or q = G coth(t/(Tw G) + acoth(q0/G))."""
    Tw, At, q_nl, t0 = 1.5, 1.1, 0.08, 10.0
    res = simulate_native(IEEE, 25.0, 0.01, params={"G_op": G0, "G_step": G1 - G0}, outputs=["turbine.q", "turbine.Pm"],
                          rtol=1e-10)
    t, q, pm = (np.asarray(v) for v in (res.time, res["turbine.q"], res["turbine.Pm"]))
    after = t > t0 + 1e-6
    s = (t[after] - t0) / (Tw * G1)
    if G0 < G1:
        exact = G1 * np.tanh(s + np.arctanh(G0 / G1))
    else:
        exact = G1 / np.tanh(s + 0.5 * np.log((G0 / G1 + 1) / (G0 / G1 - 1)))
    assert np.max(np.abs(q[after] - exact)) < 1e-6
    assert np.max(np.abs(pm[after] - At * (exact / G1) ** 2 * (exact - q_nl))) < 1e-5
    assert q[-1] == pytest.approx(G1, abs=1e-4)


@pytest.mark.parametrize("G_op, G_eff, B_cam", [
    (0.6, 0.632, 0.3835),  # midway between the nodes 0.5 and 0.7: (0.468 + 0.796)/2, (0.1 + 0.667)/2
    (0.1, 1e-3, 0.0),  # first node: Pgv = 0, the effective opening is G_min
    (0.05, 1e-3, 0.0),  # below the table: held at the first node's values
    (0.9, 0.99, 1.0),  # last node
    (1.0, 0.99, 1.0),  # full gate, beyond the table: held at the last node's values
])
def test_govhydro4_kaplan_tables(G_op: float, G_eff: float, B_cam: float) -> None:
    res = simulate_native(IEEE, 1.0, 0.5, params={"G_op": G_op}, outputs=["kaplan.G_eff", "kaplan.B_cam", "kaplan.B"])
    assert float(np.asarray(res["kaplan.G_eff"])[0]) == pytest.approx(G_eff, abs=1e-12)
    assert float(np.asarray(res["kaplan.B_cam"])[0]) == pytest.approx(B_cam, abs=1e-12)
    assert float(np.asarray(res["kaplan.B"])[0]) == pytest.approx(B_cam, abs=1e-12)  # starts on the cam


# --- bad input ----------------------------------------------------------------------------------------------

BAD = """
model Bad
  extends ChartNodes(turbine({modifier}));
end Bad;
"""


@pytest.mark.parametrize("modifier, message", [
    ("D=-1", r"HillChartKaplanTurbine: runner diameter D = -1"),
    ("D=0", r"HillChartKaplanTurbine: runner diameter D = 0"),
    ("chart(b={0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.6, 0.875, 1.0})", r"HillChartKaplanTurbine: chart axis b is not strictly increasing"),
    ("chart(n11={0, 60, 110, 143.3, 180, 170, 300, 380, 480})", r"HillChartKaplanTurbine: chart axis n11 is not strictly increasing"),
    ("chart(n11_ref=100)", r"HillChartKaplanTurbine: chart efficiency eta = 1\.\d+ exceeds 1"),
])
def test_bad_turbine_input_is_refused_naming_the_component(modifier: str, message: str) -> None:
    compiled = _compile(_node_model() + BAD.replace("{modifier}", modifier), "Bad")
    with pytest.raises(NativeSimulationError, match=message):
        simulate_compiled(compiled, "Bad", 1e-3, 1e-3)


def test_bad_ieee_and_cam_tables_are_refused_naming_the_component() -> None:
    text = """
model BadTables
  KaplanHydro.Components.Turbines.IEEEHydroTurbine kaplan(use_kaplan=true, Gv={0.1, 0.5, 0.4, 0.7, 0.8, 0.9});
equation
  kaplan.G = 0.6;
  kaplan.dw = 0;
end BadTables;
"""
    with pytest.raises(NativeSimulationError, match="IEEEHydroTurbine: gate nodes Gv are not strictly increasing"):
        simulate_compiled(_compile(text, "BadTables"), "BadTables", 1e-3, 1e-3)
    text = """
model BadCam
  KaplanHydro.Components.Turbines.Combinator combinator(cam(head={12, 16, 20, 18, 28}));
  Real x(start=0, fixed=true);
equation
  combinator.gate = 0.5;
  combinator.head = 20;
  der(x) = -x;
end BadCam;
"""
    with pytest.raises(NativeSimulationError, match="Combinator: cam axis head is not strictly increasing"):
        simulate_compiled(_compile(text, "BadCam"), "BadCam", 1e-3, 1e-3)


def test_python_chart_check_names_the_component_and_the_value() -> None:
    c = CHART
    with pytest.raises(ChartError, match=r"HillChart: axis b = .* must be strictly increasing"):
        HillChart(c.n11, c.y, c.b[::-1].copy(), c.n11_ref, c.q11, c.eta_ref, c.kT)
    validate_chart(c, "MyChart")  # the default chart passes
    with pytest.raises(ChartError, match=r"HillChart: efficiency eta = 1\.0[0-9]* > 1"):
        HillChart(c.n11, c.y, c.b, c.n11_ref, c.q11, c.eta_ref * 1.1, c.kT)


def test_load_rejection_overspeeds_towards_the_charts_runaway_speed() -> None:
    """Breaker opens at 40 s with the gate held at 0.7: the free rotor accelerates towards the unit speed
    where the chart's unit torque vanishes (kT = 0 at the final blade opening, found here by root search)."""
    res = simulate_native("KaplanHydro.Examples.DoubleRegulationStep", 150.0, 0.5,
                          params={"generator.t_disconnect": 40.0},
                          outputs=["turbine.n11", "turbine.M_in", "bladeServo.x"])
    n11, torque, blade = (np.asarray(res[n]) for n in ("turbine.n11", "turbine.M_in", "bladeServo.x"))
    t = np.asarray(res.time)
    n_run = brentq(lambda n: float(CHART.speed_ratio(n, blade[-1])), CHART.n11[1], CHART.n11[-1])
    after = t > 41.0
    assert np.all(np.diff(n11[after]) > 0) and np.all(torque[after] > 0)
    assert 0.95 * n_run < n11[-1] < n_run  # measured 0.984 of the runaway 426 at 150 s
    assert n11[-1] / UNIT.n11_r > 2.5
