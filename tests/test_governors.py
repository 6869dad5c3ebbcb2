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


@pytest.mark.parametrize("modifier, message", [
    ("Rp=-0.01", r"DroopPIDGovernor: permanent droop Rp = -0\.01"),
    ("rate_open=0", r"DroopPIDGovernor: opening rate rate_open = 0"),
    ("rate_close=-0.1", r"DroopPIDGovernor: closing rate rate_close = -0\.1"),
    ("g_min=0.5, g_max=0.5, g_start=0.5", r"DroopPIDGovernor: gate limits g_min = 0\.5 and g_max = 0\.5"),
    ("g_start=1.2", r"DroopPIDGovernor: start gate g_start = 1\.2 lies outside"),
    ("Ta=0", r"DroopPIDGovernor: servo time constant Ta = 0"),
    ("Td=0", r"DroopPIDGovernor: derivative filter time constant Td = 0"),
    ("Ki=-1", r"DroopPIDGovernor: gains Kp = 1\.163, Ki = -1"),
])
def test_pid_governor_bad_input_is_refused_naming_the_block(modifier: str, message: str) -> None:
    with pytest.raises(NativeSimulationError, match=message):
        _run(_pid(modifier), "PIDTest", 1e-3, 1e-3, ["governor.gate"])


def test_pid_governor_isochronous_is_allowed() -> None:
    """Rp = 0 is isochronous control: accepted, and with dw = 0 at rest."""
    r = _run(_pid("Rp=0"), "PIDTest", 10.0, 1.0, ["governor.gate"])
    assert np.max(np.abs(r["governor.gate"] - 0.5)) < 1e-9
