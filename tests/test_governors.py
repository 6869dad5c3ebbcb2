"""Speed governors (KaplanHydro.Control.Governors): DroopPIDGovernor, HYGOV, KaplanGovernor.

Each test states where its expected value comes from: the steady state of the governor's integrator
(closed form), the PSS/E HYGOV initialisation, the closed-form solution of the rigid water column,
the rate limit as a closed-form ramp, or the GovHydro4 typical tables evaluated here in Python.
"""
from __future__ import annotations

import numpy as np
import pytest
import rumoca

from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import NativeSimulationError, simulate_compiled


def _compile(text: str, name: str) -> rumoca.Model:
    return rumoca.Session(roots=[str(LIBRARY_DIR)]).loads(text, model=name)


def _run(text: str, name: str, stop: float, interval: float, outputs: list[str], params: dict | None = None,
         rtol: float = 1e-10) -> dict[str, np.ndarray]:
    res = simulate_compiled(_compile(text, name), name, stop, interval, params=params, outputs=outputs, rtol=rtol)
    out = {o: np.asarray(res[o], dtype=float) for o in outputs}
    out["time"] = np.asarray(res.time, dtype=float)
    return out


# --- DroopPIDGovernor -----------------------------------------------------------------------------------------

PID = """
model PIDTest
  parameter Real dw1 = 0 "speed deviation before t1";
  parameter Real dw2 = 0 "speed deviation from t1 on";
  parameter Real t1 = 1e6;
  KaplanHydro.Control.Governors.DroopPIDGovernor governor({modifier});
equation
  governor.dw = if time < t1 then dw1 else dw2;
end PIDTest;
"""


def _pid(modifier: str = "") -> str:
    return PID.replace("{modifier}", modifier)


def test_pid_governor_starts_at_rest_on_the_start_gate() -> None:
    """With dw = 0 the start state (I = g = g_start, filter 0) is an equilibrium: nothing may move."""
    states = ["governor.gate", "governor.I", "governor.x_d", "governor.g", "governor.c"]
    r = _run(_pid("g_start=0.63, Kd=0.5"), "PIDTest", 50.0, 0.5, states)
    for name in ("governor.gate", "governor.I", "governor.g", "governor.c"):
        assert np.max(np.abs(r[name] - 0.63)) < 1e-9, name
    assert np.max(np.abs(r["governor.x_d"])) < 1e-9


@pytest.mark.parametrize("dw", [-0.004, 0.006])
def test_pid_governor_steady_droop(dw: float) -> None:
    """Integrator at rest: e = -dw - Rp*(g - g_start) = 0, so g = g_start - dw/Rp (closed form).
    Slowest mode of the loop without servo: (1 + Kp*Rp)/(Ki*Rp) = 26 s for Kp = 1.163, Ki = 1, Rp = 0.04;
    400 s are 15 time constants."""
    Rp, g_start = 0.04, 0.5
    r = _run(_pid(f"Rp={Rp}, Ki=1, g_start={g_start}"), "PIDTest", 400.0, 1.0, ["governor.gate"],
             params={"dw1": dw, "dw2": dw})
    assert r["governor.gate"][-1] == pytest.approx(g_start - dw / Rp, abs=1e-6)


def test_pid_governor_closes_at_the_rate_limit_and_does_not_wind_up() -> None:
    """A 5 % overspeed asks for g_start - 0.05/Rp = -0.75, far below g_min = 0. With Kp = 3, Ki = 5 the
    setpoint jumps by Kp*e = -0.15 (servo speed 0.15/Ta = 0.5 pu/s > rate_close) and then falls at
    Ki*|e| >= 0.2 pu/s, faster than the servo may follow, so the servo runs at -rate_close from the first
    instant: g = g_start - rate_close*t (closed-form ramp) while (c - g)/Ta < -rate_close, i.e. down to
    g = rate_close*Ta = 0.03. The gate never goes below g_min, and when the speed error reverses at
    t = 30 s the gate opens at once (no wind-up: with Tt = Kp/Ki the integral part sits at the limit)."""
    g_start, rate, Ta = 0.5, 0.1, 0.3
    r = _run(_pid(f"Kp=3, Ki=5, g_start={g_start}, rate_close={rate}, Ta={Ta}"), "PIDTest", 40.0, 0.01,
             ["governor.gate", "governor.I"], params={"dw1": 0.05, "dw2": -0.05, "t1": 30.0})
    t, g = r["time"], r["governor.gate"]
    ramp = t < (g_start - 0.05) / rate
    assert np.max(np.abs(g[ramp] - (g_start - rate * t[ramp]))) < 1e-6
    assert np.min(g) >= -1e-9
    assert g[np.searchsorted(t, 29.9)] < 1e-4  # settled on the limit
    # Opening starts at once: 0.3 s after the reversal the gate has moved at least 0.01.
    assert g[np.searchsorted(t, 30.3)] > 0.01
    # The integral part stayed at the limit (back-calculation with Tt = Kp/Ki), not far below it.
    assert abs(r["governor.I"][np.searchsorted(t, 29.9)]) < 1e-3


def test_pid_governor_two_stage_closing_law_ramps_at_the_fast_then_the_slow_rate() -> None:
    """Two-stage closing law: the same 5 % overspeed as above drives the servo onto its closing limit from the first
    instant (the setpoint is at g_min = 0 from t = 1.4 s on, long before the gate is near it). Closed-form ramps:
    above g_break = 0.3 the gate falls at rate_close, g = g_start - rate_close*t, reaching g_break at
    t_1 = (g_start - g_break)/rate_close = 2 s. In the band [g_break - dg, g_break] the limit is linear in g,
    r = a + k*(g - g_break + dg) with a = rate_close_slow, k = (rate_close - rate_close_slow)/dg, so the gate crosses
    the band in t_b = ln((dg + a/k)/(a/k))/k; below it falls at rate_close_slow,
    g = g_break - dg - rate_close_slow*(t - t_1 - t_b), until (c - g)/Ta = -rate_close_slow at g = rate_close_slow*Ta."""
    g_start, fast, slow, g_break, dg, Ta = 0.5, 0.1, 0.04, 0.3, 0.01, 0.3
    r = _run(_pid(f"Kp=3, Ki=5, g_start={g_start}, rate_close={fast}, rate_close_slow={slow}, g_break={g_break}, "
                  f"dg_break={dg}, Ta={Ta}"), "PIDTest", 12.0, 0.01, ["governor.gate", "governor.vg"],
             params={"dw1": 0.05, "dw2": 0.05})
    t, g, vg = r["time"], r["governor.gate"], r["governor.vg"]
    t1 = (g_start - g_break) / fast
    k = (fast - slow) / dg
    tb = np.log((dg + slow / k) / (slow / k)) / k
    upper = t <= t1
    assert np.max(np.abs(g[upper] - (g_start - fast * t[upper]))) < 1e-6
    np.testing.assert_allclose(vg[upper & (t > 0.01)], -fast, rtol=1e-6)
    band = (t > t1) & (t < t1 + tb)
    g_band = g_break - dg + slow / k * (np.exp(k * (t1 + tb - t[band])) - 1)  # the same solution written back from its end
    assert np.max(np.abs(g[band] - g_band)) < 1e-6
    lower = (t >= t1 + tb) & (g > slow * Ta + 0.01)
    assert lower.sum() > 500  # about 6.7 s of slow ramp down to 0.022
    assert np.max(np.abs(g[lower] - (g_break - dg - slow * (t[lower] - t1 - tb)))) < 1e-6
    np.testing.assert_allclose(vg[lower], -slow, rtol=1e-6)


def test_pid_governor_single_stage_closing_law_by_default_is_unchanged() -> None:
    """Default g_break = g_min: the gate never goes below g_min, so the closing limit is rate_close exactly, also with a
    slow rate given (the ramp of the single-rate test, g = g_start - rate_close*t, down to rate_close*Ta)."""
    g_start, rate, Ta = 0.5, 0.1, 0.3
    r = _run(_pid(f"Kp=3, Ki=5, g_start={g_start}, rate_close={rate}, rate_close_slow=0.02, Ta={Ta}"), "PIDTest", 8.0,
             0.01, ["governor.gate"], params={"dw1": 0.05, "dw2": 0.05})
    t, g = r["time"], r["governor.gate"]
    ramp = t < (g_start - 0.05) / rate
    assert np.max(np.abs(g[ramp] - (g_start - rate * t[ramp]))) < 1e-6


@pytest.mark.parametrize("modifier, message", [
    ("Rp=-0.01", r"DroopPIDGovernor: permanent droop Rp = -0\.01"),
    ("rate_open=0", r"DroopPIDGovernor: opening rate rate_open = 0"),
    ("rate_close=-0.1", r"DroopPIDGovernor: closing rate rate_close = -0\.1"),
    ("g_min=0.5, g_max=0.5, g_start=0.5", r"DroopPIDGovernor: gate limits g_min = 0\.5 and g_max = 0\.5"),
    ("g_start=1.2", r"DroopPIDGovernor: start gate g_start = 1\.2 lies outside"),
    ("Ta=0", r"DroopPIDGovernor: servo time constant Ta = 0"),
    ("Td=0", r"DroopPIDGovernor: derivative filter time constant Td = 0"),
    ("Ki=-1", r"DroopPIDGovernor: gains Kp = 1\.163, Ki = -1"),
    ("rate_close_slow=0", r"DroopPIDGovernor: slow closing rate rate_close_slow = 0 pu/s must be positive"),
    ("rate_close_slow=0.2", r"DroopPIDGovernor: slow closing rate rate_close_slow = 0\.2 pu/s must not exceed the "
                            r"closing rate rate_close = 0\.1"),
    ("g_break=1.2", r"DroopPIDGovernor: break point of the closing law g_break = 1\.2 lies outside \[g_min, g_max\]"),
    ("g_min=0.1, g_break=0.05, g_start=0.5",
     r"DroopPIDGovernor: break point of the closing law g_break = 0\.05 lies outside \[g_min, g_max\]"),
    ("dg_break=0", r"DroopPIDGovernor: width of the closing law's break band dg_break = 0"),
])
def test_pid_governor_bad_input_is_refused_naming_the_block(modifier: str, message: str) -> None:
    with pytest.raises(NativeSimulationError, match=message):
        _run(_pid(modifier), "PIDTest", 1e-3, 1e-3, ["governor.gate"])


def test_pid_governor_isochronous_is_allowed() -> None:
    """Rp = 0 is isochronous control: accepted, and with dw = 0 at rest."""
    r = _run(_pid("Rp=0"), "PIDTest", 10.0, 1.0, ["governor.gate"])
    assert np.max(np.abs(r["governor.gate"] - 0.5)) < 1e-9


# --- HYGOV ----------------------------------------------------------------------------------------------------

HYGOV_AT_REST = """
model HygovAtRest
  KaplanHydro.Control.Governors.HYGOV hygov({modifier});
equation
  hygov.SPEED = 0;
end HygovAtRest;
"""


def _at_rest(**extra: str) -> str:
    """HYGOV with the issue's start (P0 = 0.4, At = 1.2, qNL = 0.08, R = 0.05), modified by ``extra``."""
    mods = {"P0": "0.4", "At": "1.2", "qNL": "0.08", "R": "0.05", **extra}
    return HYGOV_AT_REST.replace("{modifier}", ", ".join(f"{k}={v}" for k, v in mods.items()))

HYGOV_STATES = ["hygov.x", "hygov.c", "hygov.g", "hygov.turbine.q", "hygov.turbine.B"]


def test_hygov_starts_from_p0_in_the_pss_e_steady_state_and_stays_at_rest() -> None:
    """PSS/E initialisation with h0 = 1: q0 = P0/(At*h0) + qNL = 0.4/1.2 + 0.08 = 0.413333, gate = q0/sqrt(h0)
    = q0, nref = R*gate = 0.05*0.413333 = 0.0206667. With SPEED = 0 every state stays put (1e-9)."""
    q0 = 0.4 / 1.2 + 0.08
    r = _run(_at_rest(), "HygovAtRest", 50.0, 0.5, HYGOV_STATES + ["hygov.nref", "hygov.PMECH", "hygov.turbine.h"])
    assert q0 == pytest.approx(0.413333, abs=5e-7)
    assert r["hygov.nref"][0] == pytest.approx(0.05 * q0, abs=1e-12)
    assert 0.05 * q0 == pytest.approx(0.0206667, abs=5e-8)
    for name, value in (("hygov.c", q0), ("hygov.g", q0), ("hygov.turbine.q", q0), ("hygov.x", 0.0),
                        ("hygov.turbine.B", 0.0), ("hygov.PMECH", 0.4), ("hygov.turbine.h", 1.0)):
        assert np.max(np.abs(r[name] - value)) < 1e-9, name


ISLAND = """
model HygovIsland
  parameter Real H = 3 "inertia constant [s]";
  parameter Real dP = 0.05 "load step [pu]";
  parameter Real D_load = 0 "frequency dependence of the load [pu/pu]";
  parameter Real P_start = 0.6;
  KaplanHydro.Control.Governors.HYGOV hygov(P0=P_start, R=0.05{modifier});
  Real dw(start=0, fixed=true) "speed deviation [pu]";
  Real P_load "load [pu]";
equation
  P_load = P_start + (if time < 1 then 0 else dP) + D_load*dw;
  2*H*der(dw) = hygov.PMECH - P_load;
  hygov.SPEED = dw;
end HygovIsland;
"""


@pytest.mark.parametrize("Dturb, D_load", [(0.0, 0.0), (0.5, 0.0), (0.5, 1.0)])
def test_hygov_steady_state_droop_on_an_island(Dturb: float, D_load: float) -> None:
    """Per-unit island: 2H d(dw)/dt = PMECH - P_load - D_load*dw, load step dP at t = 1 s.

    Steady state: the filter and the compensator are at rest, so x = 0 and e = 0:
    nref0 - dw - R*c = 0 with nref0 = R*g0, hence dg = -dw/R. The head returns to h = 1 (q = g), so
    PMECH = At*(g - qNL) - Dturb*g*dw and dPm = At*dg - Dturb*g*dw. Power balance dPm = dP + D_load*dw:
        -At*dw/R - Dturb*g*dw - D_load*dw = dP  =>  dw = -dP/(At/R + Dturb*g + D_load),
    with g = g0 to first order (g0 - dw/R exactly, solved below as a quadratic); for Dturb = D_load = 0 it is
    -R*dP/At: the frequency does not recover (droop). Expected: the linearised formula within 1 %, and the exact
    root of the steady equations within 1e-4 relative."""
    P0, R, At, qNL, dP = 0.6, 0.05, 1.2, 0.08, 0.05
    g0 = P0 / At + qNL
    modifier = f", Dturb={Dturb}"
    r = _run(ISLAND.replace("{modifier}", modifier), "HygovIsland", 400.0, 0.5, ["dw", "hygov.c", "hygov.PMECH"],
             params={"D_load": D_load, "dP": dP}, rtol=1e-9)
    dw_end = r["dw"][-1]
    linear = -dP / (At / R + Dturb * g0 + D_load)
    # Exact: -At*dw/R - Dturb*(g0 - dw/R)*dw - D_load*dw = dP, i.e. (Dturb/R)*dw^2 - (At/R + Dturb*g0 + D_load)*dw - dP = 0.
    a, b, c = Dturb / R, -(At / R + Dturb * g0 + D_load), -dP
    exact = -c / b if a == 0 else (-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)
    exact = exact if abs(exact) < 0.1 else (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
    assert dw_end == pytest.approx(linear, rel=0.01)
    assert dw_end == pytest.approx(exact, rel=1e-4)
    assert np.ptp(r["dw"][-40:]) < 1e-6 * abs(exact)  # settled over the last 20 s
    if Dturb == 0 and D_load == 0:
        assert dw_end == pytest.approx(-R * dP / At, rel=1e-4)


TURBINE_PART = """
model HygovTurbinePart
  parameter Real G1 = 0.6 "gate after the step";
  KaplanHydro.Control.Governors.HYGOV hygov(P0=0.4, Tw=1.5, At=1.2, qNL=0.08);
  KaplanHydro.Components.Turbines.IEEEHydroTurbine turbine(Tw=hygov.turbine.Tw, f_p=hygov.turbine.f_p,
    At=hygov.turbine.At, q_nl=hygov.turbine.q_nl, Dt=hygov.turbine.Dt, use_kaplan=hygov.turbine.use_kaplan,
    G_start=hygov.turbine.G_start);
equation
  hygov.SPEED = 0;
  turbine.G = if time < 10 then hygov.gate0 else G1;
  turbine.dw = 0;
end HygovTurbinePart;
"""


@pytest.mark.parametrize("G1", [0.6, 0.3])
def test_hygov_turbine_part_gate_step_matches_the_rigid_column_closed_form(G1: float) -> None:
    """The turbine class with exactly the parameters of HYGOV's turbine part (f_p = 0, Tw = 1.5, At = 1.2,
    qNL = 0.08, start gate 0.413333), gate stepped directly (no Tg servo). Closed form of
    Tw dq/dt = 1 - (q/G)^2 with G constant: q = G tanh(t'/(Tw G) + atanh(q0/G)) when opening and
    q = G coth(t'/(Tw G) + acoth(q0/G)) when closing (t' = t - 10 s); PMECH = At (q/G)^2 (q - qNL)."""
    Tw, At, qNL = 1.5, 1.2, 0.08
    G0 = 0.4 / At + qNL
    r = _run(TURBINE_PART, "HygovTurbinePart", 25.0, 0.01, ["turbine.q", "turbine.Pm"],
             params={"G1": G1})
    t = r["time"]
    after = t > 10 + 1e-6
    s = (t[after] - 10) / (Tw * G1)
    if G0 < G1:
        exact = G1 * np.tanh(s + np.arctanh(G0 / G1))
    else:
        exact = G1 / np.tanh(s + 0.5 * np.log((G0 / G1 + 1) / (G0 / G1 - 1)))
    assert np.max(np.abs(r["turbine.q"][after] - exact)) < 1e-6
    assert np.max(np.abs(r["turbine.Pm"][after] - At * (exact / G1) ** 2 * (exact - qNL))) < 1e-5
    assert np.max(np.abs(r["turbine.q"][~after] - G0)) < 1e-9


RATE = """
model HygovRate
  KaplanHydro.Control.Governors.HYGOV hygov(P0=0.4, R=0.05, use_nref_in=true);
equation
  hygov.SPEED = 0;
  hygov.nref_in = if time < 1 then 0 elseif time < 10 then 0.5 else -0.5;
end HygovRate;
"""


def test_hygov_velocity_limit_ramps_and_position_limit_does_not_wind_up() -> None:
    """Reference step +0.5 pu at t = 1 s, reversed to -0.5 pu at t = 10 s, SPEED = 0.

    The compensator asks for dc/dt = x/(r Tr) + (e - x)/(r Tf) >= (0.5 - R)/(r Tr) = 0.3 pu/s > VELM, so the
    setpoint ramps at exactly VELM = 0.2 pu/s: c = gate0 + VELM (t - 1) up to the band next to GMAX (closed-form
    ramp), then rests on GMAX = 1. At the reversal the rate becomes negative at once: c = GMAX - VELM (t - 10)
    (no wind-up: the integrator state is the held setpoint), down to GMIN = 0. c never leaves [GMIN, GMAX]."""
    VELM, gate0, band = 0.2, 0.4 / 1.2 + 0.08, 1e-3
    r = _run(RATE, "HygovRate", 20.0, 0.01, ["hygov.c", "hygov.g"], rtol=1e-10)
    t, c = r["time"], r["hygov.c"]
    up = (t >= 1) & (gate0 + VELM * (t - 1) < 1 - 2 * band)
    down = (t >= 10) & (1 - VELM * (t - 10) > 2 * band)
    assert up.sum() > 250 and down.sum() > 450
    assert np.max(np.abs(c[up] - (gate0 + VELM * (t[up] - 1)))) < 1e-6
    assert np.max(np.abs(c[down] - (1 - VELM * (t[down] - 10)))) < 1e-6
    assert np.min(c) >= -1e-9 and np.max(c) <= 1 + 1e-9
    at_limit = (t > 5) & (t < 10)
    assert np.max(np.abs(c[at_limit] - 1)) < 1e-6  # rests on GMAX
    assert c[-1] == pytest.approx(0, abs=1e-6)  # and on GMIN at the end


@pytest.mark.parametrize("modifier, message", [
    ("R=-0.01", r"HYGOV: permanent droop R = -0\.01"),
    ("Tw=0", r"HYGOV: water starting time Tw = 0"),
    ("GMAX=0.5, GMIN=0.6", r"HYGOV: gate limits GMIN = 0\.6 and GMAX = 0\.5"),
    ("VELM=0", r"HYGOV: gate velocity limit VELM = 0"),
    ("Tg=0", r"HYGOV: gate servo time constant Tg = 0"),
    ("Tf=-1", r"HYGOV: filter time constant Tf = -1"),
    ("r=0", r"HYGOV: temporary droop r = 0"),
    ("Tr=0", r"HYGOV: governor time constant Tr = 0"),
    ("GMAX=0.4", r"HYGOV: start gate gate0 = 0\.41333\d* \(from P0 = 0\.4"),
    ("GMIN=0.5", r"HYGOV: start gate gate0 = 0\.41333\d* \(from P0 = 0\.4"),
])
def test_hygov_bad_input_is_refused_naming_the_block(modifier: str, message: str) -> None:
    with pytest.raises(NativeSimulationError, match=message):
        _run(_at_rest(**dict(m.split("=") for m in modifier.split(", "))), "HygovAtRest", 1e-3, 1e-3, ["hygov.PMECH"])


def test_hygov_isochronous_is_allowed() -> None:
    """R = 0 is isochronous control: accepted, nref0 = 0, and at rest with SPEED = 0."""
    r = _run(_at_rest(R="0"), "HygovAtRest", 10.0, 1.0, ["hygov.PMECH", "hygov.nref"])
    assert np.max(np.abs(r["hygov.PMECH"] - 0.4)) < 1e-9 and np.max(np.abs(r["hygov.nref"])) < 1e-15


# --- KaplanGovernor -------------------------------------------------------------------------------------------

# GovHydro4 typical Kaplan tables, typed here from the model's typical values (independent of the Modelica text).
GV = np.array([0.1, 0.4, 0.5, 0.7, 0.8, 0.9])
PGV = np.array([0.0, 0.35, 0.468, 0.796, 0.917, 0.99])
BGV = np.array([0.0, 0.0, 0.1, 0.667, 0.9, 1.0])

KAPLAN = """
model KaplanTest
  parameter Real dn = 0 "reference change from t = 1 s";
  parameter Real ds = 0 "speed deviation from t = 1 s";
  KaplanHydro.Control.Governors.KaplanGovernor governor(P0=0.6, use_nref_in=true{modifier});
equation
  governor.SPEED = if time < 1 then 0 else ds;
  governor.nref_in = if time < 1 then 0 else dn;
end KaplanTest;
"""

KAPLAN_STATES = ["governor.x", "governor.c", "governor.g", "governor.turbine.q", "governor.turbine.B"]


def _kaplan_start(P0: float = 0.6, At: float = 1.2, qNL: float = 0.08) -> tuple[float, float, float]:
    """q0 = P0/At + qNL, gate0 = Pgv^-1(q0) by inverse linear interpolation, B0 = Bgv(gate0)."""
    q0 = P0 / At + qNL
    gate0 = float(np.interp(q0, PGV, GV))
    return q0, gate0, float(np.interp(gate0, GV, BGV))


def test_kaplan_governor_starts_at_rest_with_the_blades_on_the_cam() -> None:
    """Start from P0 = 0.6: q0 = 0.58, gate0 = 0.5 + (0.58 - 0.468)/(0.796 - 0.468)*0.2 = 0.568293 (inverse of the
    table's segment [0.5, 0.7]), B0 = Bgv(gate0) = 0.1 + 0.567*(gate0 - 0.5)/0.2. Nothing moves (1e-9)."""
    q0, gate0, B0 = _kaplan_start()
    assert gate0 == pytest.approx(0.5 + 0.112 / 0.328 * 0.2, abs=1e-12)
    r = _run(KAPLAN.replace("{modifier}", ""), "KaplanTest", 50.0, 0.5, KAPLAN_STATES + ["governor.PMECH", "governor.nref"])
    for name, value in (("governor.c", gate0), ("governor.g", gate0), ("governor.turbine.q", q0), ("governor.x", 0.0),
                        ("governor.turbine.B", B0), ("governor.PMECH", 0.6), ("governor.nref", 0.05 * gate0)):
        assert np.max(np.abs(r[name] - value)) < 1e-9, name


@pytest.mark.parametrize("dn, ds", [(0.002, 0.0), (0.0, -0.002)])
def test_kaplan_governor_steady_droop_follows_the_local_slope_of_the_power_table(dn: float, ds: float) -> None:
    """Steady state: e = 0, so dg = (dn - ds)/R = 0.04 (R = 0.05). With the blades back on the cam and h = 1,
    PMECH = At*(Pgv(g) - qNL) - Dturb*g*SPEED; g0 = 0.568 and g1 = 0.608 lie in the segment [0.5, 0.7], whose
    slope dPgv/dG = (0.796 - 0.468)/0.2 = 1.64 (computed here from the typical table), so
    dPMECH = At*1.64*dg - Dturb*g1*ds. 1500 s are 15 blade time constants (Tblade = 100 s)."""
    R, At, Dturb = 0.05, 1.2, 0.5
    _, gate0, _ = _kaplan_start()
    slope = (PGV[3] - PGV[2]) / (GV[3] - GV[2])
    dg = (dn - ds) / R
    g1 = gate0 + dg
    assert GV[2] < gate0 < g1 < GV[3]
    r = _run(KAPLAN.replace("{modifier}", ""), "KaplanTest", 1500.0, 5.0, ["governor.g", "governor.PMECH",
             "governor.turbine.B"], params={"dn": dn, "ds": ds})
    assert r["governor.g"][-1] == pytest.approx(g1, abs=1e-6)
    expected = 0.6 + At * slope * dg - Dturb * g1 * ds
    assert r["governor.PMECH"][-1] == pytest.approx(expected, rel=1e-5)
    assert r["governor.turbine.B"][-1] == pytest.approx(float(np.interp(g1, GV, BGV)), abs=1e-6)


def test_kaplan_governor_blade_follows_the_cam_with_the_blade_time_constant() -> None:
    """A fast speed loop (Tr = 1 s: the gate settles with r*Tr/R = 6 s) moves the gate by 0.04 after a reference
    step; once the gate rests (t >= 150 s, checked), the blade obeys Tblade dB/dt = Bgv(g1) - B, so
    B(t) = Bgv(g1) + (B(150) - Bgv(g1)) exp(-(t - 150)/Tblade) (closed-form exponential, Tblade = 100 s)."""
    Tblade = 100.0
    r = _run(KAPLAN.replace("{modifier}", ", Tr=1"), "KaplanTest", 600.0, 1.0, ["governor.g", "governor.turbine.B"],
             params={"dn": 0.002})
    t, g, B = r["time"], r["governor.g"], r["governor.turbine.B"]
    settled = t >= 150
    assert np.ptp(g[settled]) < 1e-9
    B_cam = float(np.interp(g[-1], GV, BGV))
    B150 = B[settled][0]
    assert abs(B150 - B_cam) > 0.02  # far enough from the cam for the test to mean something
    exact = B_cam + (B150 - B_cam) * np.exp(-(t[settled] - 150) / Tblade)
    assert np.max(np.abs(B[settled] - exact)) < 1e-6


@pytest.mark.parametrize("modifier, message", [
    ("R=-0.05", r"KaplanGovernor: permanent droop R = -0\.05"),
    ("Uo=0", r"KaplanGovernor: opening rate Uo = 0"),
    ("Uc=0.2", r"KaplanGovernor: closing rate Uc = 0\.2 pu/s must be negative"),
    ("Tw=0", r"KaplanGovernor: water starting time Tw = 0"),
    ("Tblade=0", r"KaplanGovernor: blade servo time constant Tblade = 0"),
    ("GMAX=0.2, GMIN=0.3", r"KaplanGovernor: gate limits GMIN = 0\.3 and GMAX = 0\.2"),
    ("GMAX=0.55", r"KaplanGovernor: start gate gate0 = 0\.5682\d* \(from P0 = 0\.6\)"),
    ("Pgv={0, 0.35, 0.3, 0.796, 0.917, 0.99}", r"KaplanGovernor: power-vs-gate table Pgv is not strictly increasing at node 3"),
    ("P0=1.5", r"KaplanGovernor: start flow q0 = 1\.33\d* \(from P0 = 1\.5\) lies outside the power-vs-gate table"),
])
def test_kaplan_governor_bad_input_is_refused_naming_the_block(modifier: str, message: str) -> None:
    with pytest.raises(NativeSimulationError, match=message):
        _run(KAPLAN.replace("{modifier}", ", " + modifier).replace("P0=0.6, use_nref_in=true, P0=1.5",
             "use_nref_in=true, P0=1.5"), "KaplanTest", 1e-3, 1e-3, ["governor.PMECH"])


# --- GridConnectedHYGOV ---------------------------------------------------------------------------------------

def test_grid_connected_hygov_starts_at_rest_and_raises_the_power_by_at_dnref_over_r() -> None:
    """The example: HYGOV (P0 = 0.6, R = 0.05, At = 1.2) on an infinite bus, speed reference +0.01 pu at t = 5 s.
    Before the step every state rests (1e-9). On the stiff bus the speed returns to synchronous (the bus angle
    settles), so in steady state e = 0 gives dg = dnref/R and, with h = 1 and dw = 0,
    dPMECH = At*dnref/R = 1.2*0.01/0.05 = 0.24 pu (closed form). The slow mode r*Tr/R = 30 s has decayed to
    0.4 % at 200 s, the example's stop time; within 1 %."""
    from kaplantools.simulation.native import simulate_native
    names = ["hygov.PMECH", "hygov.c", "hygov.g", "hygov.x", "hygov.turbine.q", "generator.dw", "grid.delta"]
    res = simulate_native("KaplanHydro.Examples.GridConnectedHYGOV", 200.0, 0.1, outputs=names, rtol=1e-8)
    t = np.asarray(res.time)
    before = t < 5
    for name in names:
        v = np.asarray(res[name])
        assert np.max(np.abs(v[before] - v[0])) < 1e-9, name
    assert np.asarray(res["hygov.PMECH"])[0] == pytest.approx(0.6, abs=1e-12)
    assert np.asarray(res["generator.dw"])[0] == pytest.approx(0.0, abs=1e-12)
    dP = np.asarray(res["hygov.PMECH"])[-1] - 0.6
    assert dP == pytest.approx(1.2 * 0.01 / 0.05, rel=0.01)
    assert abs(np.asarray(res["generator.dw"])[-1]) < 1e-5
