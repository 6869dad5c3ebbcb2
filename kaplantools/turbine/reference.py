"""The reference Kaplan unit: main data of a medium-head unit from specific-speed statistics.

The statistical relations are those of de Siervo and de Leva (1976, "Modern trends in selecting
and designing Kaplan turbines", Water Power & Dam Construction), as summarised in hydropower
textbooks (e.g. Giesecke & Mosonyi, "Wasserkraftanlagen"): the specific speed of Kaplan
runners built at a head H is about n_s = 2419 / H**0.489 (n_s = n*sqrt(P[kW])/H**1.25) and the
peripheral speed coefficient of the runner ku = 0.79 + 1.61e-3*n_s gives the runner diameter
D = 84.5*ku*sqrt(H)/n.  The speed is then rounded to a synchronous speed of a 50 Hz generator.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

G = 9.8  # m/s2, the default of KaplanHydro.Environment (thesis table 3.1)
RHO = 1000.0  # kg/m3


@dataclass(frozen=True)
class ReferenceUnit:
    P_r: float  # rated shaft power [W]
    H_r: float  # rated net head [m]
    eta_r: float  # efficiency at the rated point [1]
    n_r: float  # rated (synchronous) speed [rpm]
    D: float  # runner diameter [m]
    H_inertia: float  # inertia constant of turbine and generator [s]
    L_water: float  # length of the water passage, intake to draft-tube exit [m]
    A_water: float  # equivalent cross-section of the water passage [m2]

    @property
    def Q_r(self) -> float:
        return self.P_r / (RHO * G * self.H_r * self.eta_r)

    @property
    def w_r(self) -> float:
        return self.n_r * 2.0 * math.pi / 60.0

    @property
    def J(self) -> float:
        """Rotor inertia from H = J*w**2/(2*P_r)."""
        return 2.0 * self.H_inertia * self.P_r / self.w_r**2

    @property
    def Tw(self) -> float:
        """Water starting time L*Q_r/(g*A*H_r)."""
        return self.L_water * self.Q_r / (G * self.A_water * self.H_r)

    @property
    def n11_r(self) -> float:
        return self.n_r * self.D / math.sqrt(self.H_r)

    @property
    def Q11_r(self) -> float:
        return self.Q_r / (self.D**2 * math.sqrt(self.H_r))


def statistical_speed_and_diameter(P_r: float, H_r: float) -> tuple[float, float]:
    """Speed [rpm] and runner diameter [m] from the de Siervo-de Leva relations (before rounding the speed)."""
    n_s = 2419.0 / H_r**0.489
    n = n_s * H_r**1.25 / math.sqrt(P_r / 1e3)
    ku = 0.79 + 1.61e-3 * n_s
    return n, 84.5 * ku * math.sqrt(H_r) / n


def synchronous_speed(n: float, f: float = 50.0) -> float:
    """The synchronous speed 60*f/p [rpm] nearest to n."""
    p = max(1, round(60.0 * f / n))
    return 60.0 * f / p


def reference_unit() -> ReferenceUnit:
    """30 MW at 20 m: n = 136.4 rpm (22 pole pairs), D = 4.7 m, H = 3 s, Tw = 1.5 s.

    H = 3 s lies in the 2-4 s range of hydro generators (Kundur, Power System Stability and
    Control, table 3.2); the water passage of 60 m at 34 m2 (4.9 m/s at rated flow) is a short
    low-head intake with spiral case and draft tube and gives Tw = 1.5 s.
    """
    P_r, H_r = 30e6, 20.0
    n_stat, _ = statistical_speed_and_diameter(P_r, H_r)
    n = synchronous_speed(n_stat)
    # The diameter follows the rounded speed (D = 84.5*ku*sqrt(H)/n with ku of n_s at n_stat).
    n_s = 2419.0 / H_r**0.489
    D = round(84.5 * (0.79 + 1.61e-3 * n_s) * math.sqrt(H_r) / n, 1)
    return ReferenceUnit(P_r=P_r, H_r=H_r, eta_r=0.92, n_r=n, D=D, H_inertia=3.0, L_water=60.0, A_water=34.0)
