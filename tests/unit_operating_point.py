"""The on-cam operating point of one reference Kaplan unit, computed independently of the Modelica code.

From the hill chart and cam of kaplantools.turbine (the source of the Modelica records) with scipy's bilinear
interpolation and a root search for the gate opening: net head (IEC 60041, as KaplanUnit defines it) = pond level -
tailwater level - intake loss zeta*v^2/(2g) - draft-tube exit loss v^2/(2g), then the efficiency at synchronous
speed and the power. Shared by the tests of KaplanUnit and of the run-of-river examples.
"""
from __future__ import annotations

import math

from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import brentq

from kaplantools.turbine.cam import derive_cam
from kaplantools.turbine.hillchart import default_hill_chart
from kaplantools.turbine.reference import reference_unit

ZETA, A_INTAKE, A_OUT = 0.3, 60.0, 70.0  # KaplanUnit's defaults


def operating_point(q: float, z_pond: float, z_tailwater: float, g: float, rho: float = 1000.0) -> dict[str, float]:
    """Net head H, gate opening y, efficiency eta and power P of the unit passing q [m3/s] between the two levels."""
    ref, chart = reference_unit(), default_hill_chart()
    cam = derive_cam(chart, ref.n_r, ref.D, ref.H_r)
    h = z_pond - z_tailwater - ZETA * (q / A_INTAKE) ** 2 / (2 * g) - (q / A_OUT) ** 2 / (2 * g)
    q11_of = RegularGridInterpolator((chart.y, chart.b), chart.q11)
    eta_of = RegularGridInterpolator((chart.y, chart.b), chart.eta_ref)
    kt_of = RegularGridInterpolator((chart.n11, chart.b), chart.kT)
    blade_of = RegularGridInterpolator((cam.gate, cam.head), cam.blade)

    def flow(y: float) -> float:
        blade = float(blade_of([[y, h]])[0])
        return float(q11_of([[y, blade]])[0]) * ref.D ** 2 * math.sqrt(h)

    y = brentq(lambda s: flow(s) - q, 0.05, 1.0, xtol=1e-14)
    blade = float(blade_of([[y, h]])[0])
    n11 = ref.n_r * ref.D / math.sqrt(h)
    eta = float(eta_of([[y, blade]])[0]) * float(kt_of([[n11, blade]])[0]) * n11 / chart.n11_ref
    return {"H": h, "y": y, "eta": eta, "P": eta * rho * g * h * q}
