"""The qualitative claims of thesis section 3.3, evaluated on simulation results.

Each claim is a statement of the thesis and the model's number for it. The
numbers come from the trajectories; where a claim has a physical reason
(inflow against outflow capacity) the closed-form plant equations give it too.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from kaplantools.study.experiments import ExperimentResults, experiment
from kaplantools.study.plant_equations import DELTA_OPTIMAL, PlantParameters, steady_flow
from kaplantools.simulation.trajectories import Trajectories, time_to_extremum_fraction, time_to_fraction


@dataclass(frozen=True)
class Claim:
    """A thesis statement next to what the model gives."""

    experiment: str
    thesis: str
    model: str
    agrees: bool

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def _pair(results: ExperimentResults, key: str) -> tuple[Trajectories, Trajectories]:
    cases = experiment(key).cases
    return results[key][cases[0].label], results[key][cases[1].label]


def level_direction(run: Trajectories) -> str:
    """'rises' or 'falls': the sign of the level change over the run."""
    h = run["dam.h"]
    return "rises" if h[-1] > h[0] else "falls"


def level_response_time(run: Trajectories) -> float:
    """Time [s] to 63 % of the level change over the run."""
    return time_to_fraction(run.time, run["dam.h"])


def torque_response_time(run: Trajectories) -> float:
    """Time [s] to 63 % of the torque's initial transient (its excursion to the farthest point)."""
    return time_to_extremum_fraction(run.time, run["turbine.M_in"])


def evaluate_claims(results: ExperimentResults, plant: PlantParameters | None = None) -> list[Claim]:
    """Every claim of section 3.3 on the results of :func:`kaplantools.study.experiments.run_experiments`."""
    plant = plant or PlantParameters()
    claims: list[Claim] = []

    run = results["open_loop"][experiment("open_loop").cases[0].label]
    h = run["dam.h"]
    capacity = steady_flow(float(h[0]), DELTA_OPTIMAL, plant)
    direction = level_direction(run)
    claims.append(Claim(
        "open_loop", "The dam level decreases with Q_in = 200 m3/s (Fig. 3.12).",
        f"The level {direction}: {h[0]:.2f} m -> {h[-1]:.3f} m. At the start level the plant passes "
        f"{capacity:.1f} m3/s in steady flow, {'less' if capacity < 200 else 'more'} than the 200 m3/s inflow.",
        direction == "falls"))

    low, high = _pair(results, "inflow")
    min_low, min_high = float(np.min(low["dam.h"])), float(np.min(high["dam.h"]))
    h_start = float(low["dam.h"][0])
    capacity_start = steady_flow(h_start, DELTA_OPTIMAL, plant)
    reason = ""
    if max(abs(min_low - h_start), abs(min_high - h_start)) < 1e-6 and capacity_start < 300:
        reason = (f": in both cases the inflow exceeds the outflow capacity at the start level "
                  f"({capacity_start:.1f} m3/s), so the level never falls below its start value")
    claims.append(Claim(
        "inflow", "The lowest dam level is higher with the larger inflow (Fig. 3.13).",
        f"Lowest level {min_low:.3f} m (300 m3/s) and {min_high:.3f} m (500 m3/s){reason}.",
        min_high > min_low + 1e-3))
    capacity_high = steady_flow(float(high["dam.h"][0]), DELTA_OPTIMAL, plant)
    claims.append(Claim(
        "inflow", "With 500 m3/s the level rises, because the inflow exceeds the outflow (Fig. 3.13).",
        f"The level {level_direction(high)}: {high['dam.h'][0]:.2f} m -> {high['dam.h'][-1]:.2f} m; outflow "
        f"capacity at the start level {capacity_high:.1f} m3/s < 500 m3/s.",
        level_direction(high) == "rises" and capacity_high < 500))
    m_low, m_high = float(low["turbine.M_in"][-1]), float(high["turbine.M_in"][-1])
    claims.append(Claim(
        "inflow", "The turbine torque increases with the inflow (Fig. 3.14).",
        f"Final torque {m_low / 1e6:.3f} MN.m (300 m3/s) and {m_high / 1e6:.3f} MN.m (500 m3/s).",
        m_high > m_low))

    small, large = _pair(results, "dam_area")
    t_small, t_large = level_response_time(small), level_response_time(large)
    claims.append(Claim(
        "dam_area", "The larger dam approaches its stable level more slowly (Fig. 3.15).",
        f"Time to 63 % of the level change: {t_small / 3600:.1f} h (100 000 m2) and {t_large / 3600:.1f} h (500 000 m2).",
        t_large > t_small))
    ms, ml = float(small["turbine.M_in"][-1]), float(large["turbine.M_in"][-1])
    spread = abs(ml - ms) / ms
    claims.append(Claim(
        "dam_area", "The turbine torque is not influenced by the dam area (Fig. 3.16).",
        f"Final torque {ms / 1e6:.4f} MN.m and {ml / 1e6:.4f} MN.m ({100 * spread:.2f} % apart).",
        spread <= 0.01))

    short, long_ = _pair(results, "penstock_length")
    ts, tl = torque_response_time(short), torque_response_time(long_)
    claims.append(Claim(
        "penstock_length", "The longer penstock delays the torque response (Fig. 3.18).",
        f"Time to 63 % of the initial torque transient: {ts:.0f} s (10 km) and {tl:.0f} s (100 km).",
        tl > ts))
    ls, ll = level_response_time(short), level_response_time(long_)
    claims.append(Claim(
        "penstock_length", "The longer penstock slows the dam level's approach to stability (Fig. 3.17).",
        f"Time to 63 % of the level change: {ls / 3600:.2f} h (10 km) and {ll / 3600:.2f} h (100 km), "
        f"{100 * (ll / ls - 1):+.2f} %: the level time constant A_dam/(dQ/dh) hardly depends on the penstock "
        f"(counted as agreeing only for a slow-down above 1 %, beyond the read-off resolution of t63).",
        ll > ls * 1.01))

    r2, r5 = _pair(results, "runner_radius")
    drop = float(r2["turbine.M_in"][-1] - r5["turbine.M_in"][-1])
    claims.append(Claim(
        "runner_radius", "The turbine torque decreases by over 90 000 N.m from r = 2 m to r = 5 m (Fig. 3.20).",
        f"The final torque decreases by {drop:,.0f} N.m ({r2['turbine.M_in'][-1] / 1e6:.3f} -> "
        f"{r5['turbine.M_in'][-1] / 1e6:.3f} MN.m): w = Q/k falls with k ~ r, and the load 1/2*J*w^2 with it.",
        drop > 90000))
    level_gap = float(np.min(r2["dam.h"]) - np.min(r5["dam.h"]))
    claims.append(Claim(
        "runner_radius", "The lowest dam level with r = 5 m is about 0.5 m lower than with r = 2 m (Fig. 3.19).",
        f"The lowest level is {level_gap:.2f} m lower with r = 5 m ({np.min(r2['dam.h']):.2f} m and "
        f"{np.min(r5['dam.h']):.2f} m): the lighter load lets the plant pass 200 m3/s at a much lower head.",
        0.25 <= level_gap <= 1.0))
    return claims
