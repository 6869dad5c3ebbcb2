"""The on-cam (combinator) table: the blade opening of maximum efficiency for each gate opening and head.

For a gate opening y and a head H (at the unit's speed n, hence n11 = n*D/sqrt(H)) the chart's
efficiency is evaluated at every blade node; around the best node the three node values are
fitted by a parabola and its vertex, kept within the two neighbouring intervals, is the
on-cam blade opening.  The vertex moves continuously with y and H, so the cam is smooth
where taking the best node would give a staircase of node values.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kaplantools.turbine.hillchart import HillChart

CAM_GATE_NODES = tuple(round(0.1 * i, 10) for i in range(11))
CAM_HEAD_RATIOS = (0.6, 0.8, 1.0, 1.2, 1.4)


@dataclass(frozen=True)
class CamTable:
    gate: np.ndarray  # gate opening nodes [1]
    head: np.ndarray  # net head nodes [m]
    blade: np.ndarray  # [len(gate), len(head)] on-cam blade opening [1]

    def __call__(self, y, H):
        from scipy.interpolate import RegularGridInterpolator

        f = RegularGridInterpolator((self.gate, self.head), self.blade)
        y, H = np.broadcast_arrays(np.clip(y, self.gate[0], self.gate[-1]), np.clip(H, self.head[0], self.head[-1]))
        return f(np.stack([y, H], axis=-1))


def best_blade(chart: HillChart, n11: float, y: float) -> float:
    """Vertex of the parabola through the efficiencies at the best blade node and its neighbours."""
    eta = chart.efficiency(n11, y, chart.b)
    k = int(np.argmax(eta))
    if np.ptp(eta) <= 0.0:  # closed gate: no flow, every blade setting is as good
        return float(chart.b[0])
    j = min(max(k, 1), chart.b.size - 2)
    xs, ys = chart.b[j - 1:j + 2], eta[j - 1:j + 2]
    a, bb, _ = np.polyfit(xs, ys, 2)
    if a >= 0.0:  # no interior maximum in the fit: the best node itself
        return float(chart.b[k])
    return float(np.clip(-bb / (2.0 * a), xs[0], xs[-1]))


def derive_cam(chart: HillChart, n_r: float, D: float, H_r: float,
               gates=CAM_GATE_NODES, head_ratios=CAM_HEAD_RATIOS) -> CamTable:
    gate = np.asarray(gates, dtype=float)
    head = H_r * np.asarray(head_ratios, dtype=float)
    blade = np.array([[best_blade(chart, n_r * D / math.sqrt(H), y) for H in head] for y in gate])
    return CamTable(gate=gate, head=head, blade=blade)
