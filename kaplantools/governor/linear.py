"""The linearised speed-governing loop of a hydro unit on an isolated load, with python-control.

Blocks, all in per unit on the unit's rating (speed deviation dw [pu], power [pu], gate [pu]):

* rotor and load   1/(2H s + D)                      (Kundur section 3.9 swing equation; D is the load's
  frequency dependence plus the turbine's self-regulation Dturb*g0 of HYGOV)
* turbine          At (1 - (q0 - qNL) Tw s)/(1 + q0 Tw s/2)     linearised IEEE/HYGOV turbine at the gate
  g0 = q0 and head h0 = 1 (IEEE 1992 working-group report; Kundur section 9.1 gives the classical
  (1 - Tw s)/(1 + Tw s/2) for At = 1, q0 = 1, qNL = 0, the default here)
* gate servo       1/(1 + Tg s)
* filter           1/(1 + Tf s)
* compensator      (1 + Tr s)/(r Tr s)  with the permanent droop R fed back from its output (the gate
  setpoint c) to its input, as in PSS/E HYGOV: c = F C (-dw - R c), so the governor is
  Gg = F C/(1 + R F C). With ``droop_on_gate`` the droop is fed back from the gate position instead,
  as in the library's DroopPIDGovernor: gate = F C Gservo/(1 + R F C Gservo) per -dw (same DC gain 1/R).

The open loop is L = Gg * Gservo * Gturbine * Grotor (negative feedback of dw); a load step dP gives
dw = -Grotor/(1 + L) * dP. At s = 0 the compensator's integrator makes Gg = 1/R, so the steady speed
deviation is dw = -dP/(At/R + D): the droop, not zero (:func:`steady_speed_deviation`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np


@dataclass(frozen=True)
class LoopParameters:
    """Parameters of the linearised loop (HYGOV names where HYGOV has them)."""

    H: float
    """Inertia constant of turbine and generator [s]."""
    Tw: float
    """Water starting time at rated flow [s]."""
    r: float
    """Temporary droop [pu]."""
    Tr: float
    """Reset time of the temporary droop [s]."""
    R: float = 0.05
    """Permanent droop [pu speed / pu gate]; 0 is isochronous."""
    Tg: float = 0.5
    """Gate servo time constant [s]."""
    Tf: float = 0.05
    """Filter time constant of the speed signal [s]."""
    At: float = 1.0
    """Turbine gain [pu power / pu flow]."""
    q0: float = 1.0
    """Flow (= gate, at head 1) at the operating point [pu]."""
    qNL: float = 0.0
    """No-load flow [pu]."""
    D: float = 0.0
    """Damping of rotor and load, load frequency dependence plus Dturb*g0 [pu power / pu speed]."""
    droop_on_gate: bool = False
    """Feed the permanent droop back from the gate position (after the servo, as the library's
    DroopPIDGovernor and the MATLAB governor do) instead of from the gate setpoint (HYGOV)."""

    def __post_init__(self) -> None:
        for name in ("H", "Tw", "r", "Tr"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"LoopParameters: {name} = {value!r} must be positive")
        for name in ("R", "Tg", "Tf", "D", "qNL"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"LoopParameters: {name} = {value!r} must not be negative")
        if not self.At > 0.0:
            raise ValueError(f"LoopParameters: At = {self.At!r} must be positive")
        if not self.q0 > self.qNL:
            raise ValueError(f"LoopParameters: q0 = {self.q0!r} pu must exceed qNL = {self.qNL!r} pu")


s = control.tf("s")


def rotor(p: LoopParameters) -> control.TransferFunction:
    """1/(2H s + D): speed deviation [pu] per accelerating power [pu]."""
    return 1 / (2.0 * p.H * s + p.D)


def turbine(p: LoopParameters) -> control.TransferFunction:
    """At (1 - (q0 - qNL) Tw s)/(1 + q0 Tw s/2): mechanical power [pu] per gate [pu]."""
    return p.At * (1 - (p.q0 - p.qNL) * p.Tw * s) / (1 + p.q0 * p.Tw * s / 2)


def gate_servo(p: LoopParameters) -> control.TransferFunction:
    return 1 / (1 + p.Tg * s)


def speed_filter(p: LoopParameters) -> control.TransferFunction:
    return 1 / (1 + p.Tf * s)


def compensator(p: LoopParameters) -> control.TransferFunction:
    """(1 + Tr s)/(r Tr s) = Kp + Ki/s with Kp = 1/r, Ki = 1/(r Tr)."""
    return (1 + p.Tr * s) / (p.r * p.Tr * s)


def governor(p: LoopParameters) -> control.TransferFunction:
    """Gate setpoint per negative speed deviation: F C/(1 + R F C), the permanent droop R around F C."""
    forward = speed_filter(p) * compensator(p)
    return control.minreal(control.feedback(forward, p.R), verbose=False) if p.R > 0 else forward


def governor_and_servo(p: LoopParameters) -> control.TransferFunction:
    """Gate position per negative speed deviation: Gg Gservo, or F C Gservo/(1 + R F C Gservo) with the
    droop taken from the gate position."""
    if p.droop_on_gate and p.R > 0:
        forward = speed_filter(p) * compensator(p) * gate_servo(p)
        return control.minreal(control.feedback(forward, p.R), verbose=False)
    return governor(p) * gate_servo(p)


def open_loop(p: LoopParameters) -> control.TransferFunction:
    """L = Gg Gservo Gturbine Grotor, the loop broken at the speed deviation."""
    return governor_and_servo(p) * turbine(p) * rotor(p)


def load_disturbance(p: LoopParameters) -> control.TransferFunction:
    """dw/dP_load = -Grotor/(1 + L) [pu speed per pu load]."""
    return -control.minreal(control.feedback(rotor(p), governor_and_servo(p) * turbine(p)), verbose=False)


def steady_speed_deviation(p: LoopParameters, dP: float) -> float:
    """Closed form: dw(inf) = -dP/(At/R + D) [pu] (the governor's DC gain is 1/R, the turbine's At).

    With R = 0 and D = 0 the isochronous governor returns the speed to zero.
    """
    if p.R == 0.0:
        return 0.0
    return -dP / (p.At / p.R + p.D)


@dataclass(frozen=True)
class Margins:
    """Stability margins of the open loop (python-control ``stability_margins``)."""

    phase_margin_deg: float
    """Phase margin [deg] at the gain crossover."""
    gain_margin: float
    """Gain margin [1] (inf when the phase never crosses -180 deg)."""
    crossover_rad_per_s: float
    """Gain crossover frequency |L| = 1 [rad/s]."""
    phase_crossover_rad_per_s: float
    """Phase crossover frequency arg L = -180 deg [rad/s] (nan when there is none)."""
    stability_margin: float
    """Smallest distance of L to -1 [1] (1/max|S|)."""

    @property
    def gain_margin_db(self) -> float:
        return 20.0 * math.log10(self.gain_margin) if math.isfinite(self.gain_margin) else math.inf


def margins(L: control.TransferFunction) -> Margins:
    gm, pm, sm, wpc, wgc, _wms = control.stability_margins(L)
    return Margins(phase_margin_deg=float(pm), gain_margin=float(gm), crossover_rad_per_s=float(wgc),
                   phase_crossover_rad_per_s=float(wpc), stability_margin=float(sm))


@dataclass(frozen=True)
class BodeData:
    omega: np.ndarray
    """Frequencies [rad/s]."""
    magnitude: np.ndarray
    """|L(i omega)| [1]."""
    phase_deg: np.ndarray
    """arg L(i omega) [deg], unwrapped."""


def bode_data(L: control.TransferFunction, omega: np.ndarray | None = None) -> BodeData:
    w = np.logspace(-3, 2, 600) if omega is None else np.asarray(omega, dtype=float)
    response = control.frequency_response(L, w)
    mag = np.abs(np.squeeze(response.complex))
    phase = np.degrees(np.unwrap(np.angle(np.squeeze(response.complex))))
    return BodeData(omega=w, magnitude=mag, phase_deg=phase)


@dataclass(frozen=True)
class StepResponse:
    time: np.ndarray
    """Time after the load step [s]."""
    dw: np.ndarray
    """Speed (frequency) deviation [pu]."""


def load_step_response(p: LoopParameters, dP: float, stop_time: float, points: int = 2001) -> StepResponse:
    """dw(t) [pu] after a load step dP [pu] at t = 0, from the closed loop."""
    t = np.linspace(0.0, stop_time, points)
    response = control.step_response(dP * load_disturbance(p), T=t)
    return StepResponse(time=np.asarray(response.time), dw=np.squeeze(np.asarray(response.outputs)))
