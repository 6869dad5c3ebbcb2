"""The default Kaplan hill chart: an analytic construction evaluated on a grid of unit quantities.

Axes: unit speed n11 = n*D/sqrt(H) [rpm, m, m], gate opening y and blade opening b (both per
unit of the servo stroke, 0 = closed / flattest blades, 1 = fully open / steepest).  The chart is
stored in the factorised layout of KaplanHydro.Data.HillChart:

* unit discharge Q11(y, b) = Q/(D**2*sqrt(H)) [m**0.5/s], independent of n11;
* efficiency eta_ref(y, b) at the reference unit speed n11_ref;
* unit-torque speed ratio kT(n11, b) = cT(n11, y, b)/cT(n11_ref, y, b), cT = T/(rho*g*D**3*H),
  so that cT = eta_ref*Q11/w11_ref*kT and eta = cT*w11/Q11 = eta_ref*kT*n11/n11_ref
  (w11 = 2*pi*n11/60), finite at n11 = 0.  Each blade setting then has one speed characteristic
  for all gate openings, as a propeller test of that blade setting gives it.

Construction (the chart's own, not model-test data):

* Flow: gate and runner act as two restrictions in series, 1/Q11**2 = 1/(Qg*y)**2 + 1/Qr(b)**2,
  with the runner capacity Qr(b) = Qr_max*(c0 + (1 - c0)*b).
* Efficiency eta = eta_peak * f_speed(u) * f_match(r) * f_blade(b):
  - f_match(r) = 1/cosh(p*ln r), r = Qg*y/Qr(b): the velocity triangles of guide vanes and runner
    match at r = 1 (the cam) and the loss grows symmetrically in ln r off it (a fixed-blade
    propeller at part gate sits at r << 1);
  - f_speed(u) = u*(R - u)*exp(beta*(u - 1))/(R - 1), u = n11/n11_opt(b), beta = -(R - 2)/(R - 1):
    zero at standstill and at runaway u = R, peak 1 at u = 1, linear at u = 0 so that the stall
    torque is finite, negative (braking) beyond runaway;
  - f_blade(b) = 1 - k_b*(b - b_best)**2: the runner's own best blade setting;
  - n11_opt(b) = n11_d*(0.93 + 0.14*b): steeper blades run best at higher unit speed, which makes
    the cam depend on the head.
Validity: a smooth single-peak chart for studies of regulation and overspeed, not of cavitation,
draft-tube surges or the four quadrants (reverse flow is a mirror image, see the turbine model).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import RegularGridInterpolator


@dataclass(frozen=True)
class ChartConstruction:
    eta_peak: float = 0.93
    Qr_max: float = 2.65  # m**0.5/s: on-cam Q11 at full gate is Qr_max/sqrt(2) = 1.87
    c0: float = 0.2
    p_match: float = 0.8
    k_blade: float = 0.06
    b_best: float = 0.6
    n11_design: float = 150.0  # rpm: n11_opt(b_best) = 152
    runaway_ratio: float = 2.75  # R = n11_runaway / n11_opt

    def n11_opt(self, b):
        return self.n11_design * (0.93 + 0.14 * np.asarray(b, dtype=float))

    def runner_capacity(self, b):
        return self.Qr_max * (self.c0 + (1.0 - self.c0) * np.asarray(b, dtype=float))

    def q11(self, y, b):
        qg, qr = self.Qr_max * np.asarray(y, dtype=float), self.runner_capacity(b)
        with np.errstate(divide="ignore"):
            return np.where(qg > 0, qg * qr / np.sqrt(qg**2 + qr**2), 0.0)

    def _match(self, y, b):
        r = self.Qr_max * np.asarray(y, dtype=float) / self.runner_capacity(b)
        with np.errstate(divide="ignore"):
            return np.where(r > 0, 2.0 * r**self.p_match / (1.0 + r ** (2 * self.p_match)), 0.0)

    def _speed_over_u(self, u):
        """f_speed(u)/u, finite at u = 0."""
        R = self.runaway_ratio
        beta = -(R - 2.0) / (R - 1.0)
        return (R - u) * np.exp(beta * (u - 1.0)) / (R - 1.0)

    def eta(self, n11, y, b):
        u = np.asarray(n11, dtype=float) / self.n11_opt(b)
        blade = 1.0 - self.k_blade * (np.asarray(b, dtype=float) - self.b_best) ** 2
        return self.eta_peak * u * self._speed_over_u(u) * self._match(y, b) * blade

    def unit_torque(self, n11, y, b):
        """cT = eta*Q11/w11, written with f_speed/u so that it is finite at n11 = 0."""
        u = np.asarray(n11, dtype=float) / self.n11_opt(b)
        blade = 1.0 - self.k_blade * (np.asarray(b, dtype=float) - self.b_best) ** 2
        w11_opt = 2.0 * math.pi * self.n11_opt(b) / 60.0
        return self.eta_peak * self._speed_over_u(u) * self._match(y, b) * blade * self.q11(y, b) / w11_opt


@dataclass(frozen=True)
class HillChart:
    n11: np.ndarray  # rpm*m/sqrt(m), axis of kT
    y: np.ndarray
    b: np.ndarray
    n11_ref: float
    q11: np.ndarray  # [len(y), len(b)]
    eta_ref: np.ndarray  # [len(y), len(b)] at n11_ref
    kT: np.ndarray  # [len(n11), len(b)]
    _interp: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        validate_chart(self)

    def _table(self, name: str, x1, x2):
        if name not in self._interp:
            axes = (self.n11, self.b) if name == "kT" else (self.y, self.b)
            self._interp[name] = RegularGridInterpolator(axes, getattr(self, name), method="linear")
        ax1 = self.n11 if name == "kT" else self.y
        x1, x2 = np.broadcast_arrays(np.clip(x1, ax1[0], ax1[-1]), np.clip(x2, self.b[0], self.b[-1]))
        out = self._interp[name](np.stack([x1, x2], axis=-1))
        return out.reshape(x1.shape)

    def Q11(self, y, b):
        """Bilinear in the table, clamped at the edges (as KaplanHydro.Functions.Interpolate2D)."""
        return self._table("q11", y, b)

    def speed_ratio(self, n11, b):
        return self._table("kT", n11, b)

    def unit_torque(self, n11, y, b):
        w11_ref = 2.0 * math.pi * self.n11_ref / 60.0
        return self._table("eta_ref", y, b) * self.Q11(y, b) / w11_ref * self.speed_ratio(n11, b)

    def efficiency(self, n11, y, b):
        """eta = cT*w11/Q11 = eta_ref*kT*n11/n11_ref: the efficiency the turbine model computes."""
        n11 = np.clip(n11, self.n11[0], None)
        return self._table("eta_ref", y, b) * self.speed_ratio(n11, b) * n11 / self.n11_ref


class ChartError(ValueError):
    pass


def validate_chart(chart: HillChart, component: str = "HillChart") -> None:
    """Strictly increasing axes, table shapes matching them, eta <= 1 at every node, Q11 >= 0."""
    for name in ("n11", "y", "b"):
        axis = np.asarray(getattr(chart, name))
        if axis.ndim != 1 or axis.size < 2 or not np.all(np.diff(axis) > 0):
            raise ChartError(f"{component}: axis {name} = {axis.tolist()} must be strictly increasing (at least 2 nodes)")
    ny, nb, nn = chart.y.size, chart.b.size, chart.n11.size
    if chart.q11.shape != (ny, nb) or chart.eta_ref.shape != (ny, nb) or chart.kT.shape != (nn, nb):
        raise ChartError(f"{component}: table shapes q11 {chart.q11.shape}, eta_ref {chart.eta_ref.shape}, "
                         f"kT {chart.kT.shape} do not match the axes (y {ny}, b {nb}, n11 {nn})")
    if not chart.n11[0] <= chart.n11_ref <= chart.n11[-1]:
        raise ChartError(f"{component}: reference unit speed n11_ref = {chart.n11_ref} lies outside the n11 axis")
    # Efficiency at every node combination: eta_ref[y, b]*kT[n11, b]*n11/n11_ref.
    eta = chart.eta_ref[None, :, :] * (chart.kT * (chart.n11 / chart.n11_ref)[:, None])[:, None, :]
    if np.max(eta) > 1.0:
        i = np.unravel_index(np.argmax(eta), eta.shape)
        raise ChartError(f"{component}: efficiency eta = {eta[i]:.4g} > 1 at n11 = {chart.n11[i[0]]}, "
                         f"y = {chart.y[i[1]]}, b = {chart.b[i[2]]}")
    if np.min(chart.q11) < 0.0:
        raise ChartError(f"{component}: unit discharge Q11 = {np.min(chart.q11):.4g} < 0")


N11_NODES = (0.0, 60.0, 110.0, 143.3, 180.0, 240.0, 300.0, 380.0, 480.0)
GATE_NODES = tuple(0.125 * i for i in range(9))
BLADE_NODES = tuple(0.125 * i for i in range(9))
N11_REF = 143.3  # the reference unit's rated unit speed, a node of the n11 axis


def default_hill_chart(construction: ChartConstruction | None = None) -> HillChart:
    c = construction or ChartConstruction()
    n11, y, b = (np.array(v) for v in (N11_NODES, GATE_NODES, BLADE_NODES))
    Y, B = np.meshgrid(y, b, indexing="ij")
    N, BN = np.meshgrid(n11, b, indexing="ij")
    ct = c.unit_torque(N, 0.5, BN)
    ct_ref = c.unit_torque(N11_REF, 0.5, b)[None, :]
    return HillChart(n11=n11, y=y, b=b, n11_ref=N11_REF, q11=c.q11(Y, B), eta_ref=c.eta(N11_REF, Y, B), kT=ct / ct_ref)
