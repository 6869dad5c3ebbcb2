"""Steady efficiency against flow at fixed head and speed: on-cam Kaplan, fixed-blade propeller, fixed gate."""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from kaplantools.turbine.cam import CamTable
from kaplantools.turbine.hillchart import HillChart


def on_cam_point(chart: HillChart, cam: CamTable, n11: float, H: float, q11: float) -> tuple[float, float, float]:
    """(gate, blade, eta) of the on-cam point that passes the unit discharge q11."""
    f = lambda y: float(np.squeeze(chart.Q11(y, np.squeeze(cam(y, H))))) - q11  # noqa: E731
    y = brentq(f, 1e-6, chart.y[-1], xtol=1e-12)
    b = float(np.squeeze(cam(y, H)))
    return y, b, float(np.squeeze(chart.efficiency(n11, y, b)))


def propeller_point(chart: HillChart, blade: float, n11: float, q11: float) -> tuple[float, float]:
    """(gate, eta) with the blades fixed at ``blade``."""
    y = brentq(lambda y: float(np.squeeze(chart.Q11(y, blade))) - q11, 1e-6, chart.y[-1], xtol=1e-12)
    return y, float(np.squeeze(chart.efficiency(n11, y, blade)))


def efficiency_curves(chart: HillChart, cam: CamTable, n: float, D: float, H: float, Q_rated: float,
                      fractions) -> dict[str, np.ndarray]:
    """On-cam and propeller efficiency at the flows fractions*Q_rated.

    The propeller is the same runner with its blades fixed at the on-cam setting of the rated
    flow, a fixed-blade unit designed for the rated point; its own peak is searched over its gate."""
    n11 = n * D / math.sqrt(H)
    scale = D**2 * math.sqrt(H)
    fine = np.linspace(0.2, 1.0, 161)
    peak = max((on_cam_point(chart, cam, n11, H, f * Q_rated / scale) for f in fine), key=lambda p: p[2])
    blade_p = on_cam_point(chart, cam, n11, H, Q_rated / scale)[1]
    gates = np.linspace(0.05, chart.y[-1], 400)
    prop_peak = float(np.max(chart.efficiency(n11, gates, blade_p)))
    kaplan = np.array([on_cam_point(chart, cam, n11, H, f * Q_rated / scale)[2] for f in fractions])
    propeller = np.array([propeller_point(chart, blade_p, n11, f * Q_rated / scale)[1] for f in fractions])
    return {"fraction": np.asarray(fractions, dtype=float), "kaplan": kaplan, "propeller": propeller,
            "kaplan_peak": np.array(peak[2]), "propeller_peak": np.array(prop_peak), "propeller_blade": np.array(blade_p)}
