"""First-order models of the dam level seen from the wicket-gate angle.

Two routes lead to the model Delta h / Delta delta = k / (1 + tau*s) of the
thesis's chapter 4 (section 4.2.3, "Linearize the dynamic system model"):

* :func:`identify_first_order` reads k and tau off a simulated or measured
  step response, exactly as the thesis does with its Figs 4.3-4.4
  (k = Delta y / Delta u, tau = time from the step to 63 % of the final change).
* :func:`linearise_level_response` derives them in closed form from the plant
  equations of chapter 3 at an operating point, using the fact that the
  penstock (time constant of tens of seconds) is much faster than the dam
  (hours), so the flow follows the level and the gate quasi-statically.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from kaplantools.study.plant_equations import PlantParameters, steady_flow
from kaplantools.simulation.trajectories import TAU_FRACTION

if TYPE_CHECKING:
    import control



@dataclass(frozen=True)
class FirstOrderModel:
    """Delta y / Delta u = k / (1 + tau s)."""

    k: float
    """Static gain [unit of y per unit of u]."""
    tau: float
    """Time constant [s]."""

    def transfer_function(self) -> control.TransferFunction:
        """The model as a python-control transfer function."""
        import control  # local: the identification itself needs only numpy

        return control.tf([self.k], [self.tau, 1.0])


@dataclass(frozen=True)
class OperatingPoint:
    """Steady state of the plant at a given level and gate angle."""

    h: float
    """Dam level [m]."""
    delta: float
    """Wicket-gate angle [rad]."""
    Q: float
    """Steady flow through the plant, equal to the inflow [m3/s]."""
    w: float
    """Rotor speed [rad/s]."""


@dataclass(frozen=True)
class Linearisation:
    """Analytic linearisation of the level dynamics at an operating point."""

    point: OperatingPoint
    dQ_dh: float
    """Sensitivity of the quasi-static flow to the level [m2/s]."""
    dQ_ddelta: float
    """Sensitivity of the quasi-static flow to the gate angle [m3/(s rad)]."""
    model: FirstOrderModel
    """Delta h / Delta delta."""
    penstock_time_constant: float
    """Time constant of the flow dynamics neglected by the quasi-static model [s]."""


def operating_point(h: float, delta: float, plant: PlantParameters = PlantParameters()) -> OperatingPoint:
    """Steady state with level h and gate angle delta; the inflow must equal the returned Q."""
    q = steady_flow(h, delta, plant)
    return OperatingPoint(h=h, delta=delta, Q=q, w=q / plant.k_runner)


def linearise_level_response(
    h: float, delta: float, plant: PlantParameters = PlantParameters()
) -> Linearisation:
    """Closed-form first-order model of Delta h / Delta delta at (h, delta), constant inflow.

    With the flow quasi-static, A_dam dh/dt = Q_in - Q(h, delta) linearises to
    A_dam dDh/dt = -dQ/dh Dh - dQ/ddelta Ddelta, so tau = A_dam / (dQ/dh) and
    k = -(dQ/ddelta) / (dQ/dh).
    """
    if not 0.0 <= delta <= math.pi / 2:
        raise ValueError(f"gate angle delta must lie in [0, pi/2] rad, got {delta}")
    point = operating_point(h, delta, plant)
    q = point.Q
    # Implicit differentiation of F = rho g h - C(delta) Q^2 - b Q = 0.
    dF_dQ = 2.0 * plant.quadratic_loss(delta) * q + plant.linear_loss()
    dC_ddelta = plant.Cf_gate * math.sin(delta - plant.delta0)
    dQ_dh = plant.rho * plant.g / dF_dQ
    dQ_ddelta = -dC_ddelta * q * q / dF_dQ
    model = FirstOrderModel(k=-dQ_ddelta / dQ_dh, tau=plant.A_dam / dQ_dh)
    return Linearisation(
        point=point,
        dQ_dh=dQ_dh,
        dQ_ddelta=dQ_ddelta,
        model=model,
        penstock_time_constant=plant.flow_inertance() / dF_dQ,
    )


def identify_first_order(
    time: ArrayLike, u: ArrayLike, y: ArrayLike, t_step: float
) -> FirstOrderModel:
    """k and tau of a step response, as in thesis section 4.2.3.

    The values before the step are taken at ``t_step`` (interpolated), the final
    values at the last sample, so the record must end settled. tau is the time from
    ``t_step`` until y first reaches 63.2 % of its final change, linearly
    interpolated between samples.
    """
    t = np.asarray(time, dtype=float)
    u_arr = np.asarray(u, dtype=float)
    y_arr = np.asarray(y, dtype=float)
    if t.ndim != 1 or t.shape != u_arr.shape or t.shape != y_arr.shape:
        raise ValueError("time, u and y must be 1-D arrays of equal length")
    if t.size < 3 or np.any(np.diff(t) < 0):
        raise ValueError("time must hold at least 3 non-decreasing samples")
    if not t[0] <= t_step < t[-1]:
        raise ValueError(f"t_step = {t_step} s lies outside the record [{t[0]}, {t[-1]}] s")
    # Strictly before: a source evaluated at t_step itself already shows the new value.
    before = t < t_step
    u0 = float(u_arr[before][-1]) if before.any() else float(u_arr[0])
    y0 = float(np.interp(t_step, t, y_arr))
    du = float(u_arr[-1]) - u0
    dy = float(y_arr[-1]) - y0
    if du == 0.0:
        raise ValueError("the input does not change: no step in u")
    if dy == 0.0:
        raise ValueError("the output does not change: gain and time constant are undefined")
    target = y0 + TAU_FRACTION * dy
    after = t >= t_step
    t_after = t[after]
    # Progress towards the final value, 0 at the step and 1 when settled, so rising and falling responses look alike.
    progress = (y_arr[after] - y0) / dy
    crossed = np.nonzero(progress >= TAU_FRACTION)[0]
    if crossed.size == 0 or crossed[0] == 0:
        raise ValueError(f"the response never crosses 63 % of its change (target {target})")
    i = int(crossed[0])
    t_cross = float(np.interp(TAU_FRACTION, progress[i - 1 : i + 1], t_after[i - 1 : i + 1]))
    return FirstOrderModel(k=dy / du, tau=t_cross - t_step)
