"""Temporary-droop governor settings from the water and mechanical starting times (Kundur section 9.2).

A hydro turbine's non-minimum-phase response (the power first moves against the gate, for about
the water starting time Tw) needs a governor with a large transient droop Rt that acts over a reset
time Tr and leaves the small permanent droop R for steady load sharing. The classical choice
(Kundur, *Power System Stability and Control*, section 9.2, after Hovey and the stability study
of the single unit on an isolated load) is, with Tm = 2H the mechanical starting time:

    Rt = [2.3 - (Tw - 1)*0.15] * Tw / Tm
    Tr = [5.0 - (Tw - 1)*0.5] * Tw

Both brackets fall with Tw: Tr reaches zero at Tw = 11 s, Rt at Tw = 1 + 2.3/0.15 = 16.33 s. Beyond
them the rule has no meaning (a long water column needs a surge tank or another governor design),
so :func:`temporary_droop_settings` refuses those settings instead of returning them.

PI equivalent: the transient-droop compensator (1 + Tr s)/(r Tr s) of PSS/E HYGOV is exactly the PI
controller Kp + Ki/s with Kp = 1/r and Ki = 1/(r Tr). HYGOV's r and Tr are Kundur's Rt and Tr:
Kundur's mechanical-hydraulic governor (temporary droop Rt*Tr s/(1 + Tr s) and permanent droop R
in the feedback of the gate) has, with the pilot-valve time constant Tp neglected, the speed-error
to gate transfer (1 + Tr s)/(R + (R + Rt) Tr s); HYGOV (permanent droop R fed back from the gate
setpoint around the compensator, filter Tf neglected) has the same transfer. A PID governor with
its permanent droop fed back from the gate setpoint (or from a gate servo much faster than Tr) and
no derivative action is therefore the same loop with Kp = 1/Rt, Ki = 1/(Rt Tr).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

#: Water starting time [s] at which Kundur's Tr bracket 5.0 - (Tw - 1)*0.5 reaches zero.
TW_LIMIT_TR: float = 11.0
#: Water starting time [s] at which Kundur's Rt bracket 2.3 - (Tw - 1)*0.15 reaches zero.
TW_LIMIT_RT: float = 1.0 + 2.3 / 0.15


class TuningRuleError(ValueError):
    """The classical rule gives no usable setting for these starting times (or they are not positive)."""


@dataclass(frozen=True)
class TemporaryDroopSettings:
    """Kundur's temporary-droop settings, their HYGOV names and the equivalent PI gains."""

    Tw: float
    """Water starting time [s]."""
    H: float
    """Inertia constant of turbine and generator [s]."""
    Rt: float
    """Temporary (transient) droop [pu speed / pu gate]; HYGOV's ``r``."""
    Tr: float
    """Reset (washout) time of the temporary droop [s]; HYGOV's ``Tr``."""

    @property
    def Tm(self) -> float:
        """Mechanical starting time 2H [s]."""
        return 2.0 * self.H

    @property
    def r(self) -> float:
        """HYGOV's temporary droop ``r`` [pu] (= Rt)."""
        return self.Rt

    @property
    def Kp(self) -> float:
        """Proportional gain 1/Rt [pu gate / pu speed] of the equivalent PI."""
        return 1.0 / self.Rt

    @property
    def Ki(self) -> float:
        """Integral gain 1/(Rt Tr) [pu gate / (pu speed * s)] of the equivalent PI."""
        return 1.0 / (self.Rt * self.Tr)

    def to_dict(self) -> dict[str, float]:
        return {**asdict(self), "Tm": self.Tm, "r": self.r, "Kp": self.Kp, "Ki": self.Ki}


def temporary_droop_settings(Tw: float, H: float) -> TemporaryDroopSettings:
    """Rt and Tr by Kundur's rule (section 9.2) for water starting time ``Tw`` [s] and inertia constant ``H`` [s].

    Raises :class:`TuningRuleError` naming Tw, H and the offending setting for Tw <= 0, H <= 0 and
    where the rule gives a non-positive Tr (Tw >= 11 s) or Rt (Tw >= 16.33 s).
    """
    where = f"Tw = {Tw:g} s, H = {H:g} s"
    if not (math.isfinite(Tw) and Tw > 0.0):
        raise TuningRuleError(f"temporary-droop rule: water starting time Tw must be positive ({where})")
    if not (math.isfinite(H) and H > 0.0):
        raise TuningRuleError(f"temporary-droop rule: inertia constant H must be positive ({where})")
    Tm = 2.0 * H
    Rt = (2.3 - (Tw - 1.0) * 0.15) * Tw / Tm
    Tr = (5.0 - (Tw - 1.0) * 0.5) * Tw
    offending = []
    if Rt <= 0.0:
        offending.append(f"temporary droop Rt = [2.3 - (Tw - 1)*0.15]*Tw/Tm = {Rt:.4g} (positive only for "
                         f"Tw < {TW_LIMIT_RT:.2f} s)")
    if Tr <= 0.0:
        offending.append(f"reset time Tr = [5.0 - (Tw - 1)*0.5]*Tw = {Tr:.4g} s (positive only for Tw < {TW_LIMIT_TR:g} s)")
    if offending:
        raise TuningRuleError(
            f"temporary-droop rule gives a non-positive {' and a non-positive '.join(offending)} for {where}: a water column "
            "this long is outside the rule; it needs a surge tank or another governor design")
    return TemporaryDroopSettings(Tw=float(Tw), H=float(H), Rt=Rt, Tr=Tr)
