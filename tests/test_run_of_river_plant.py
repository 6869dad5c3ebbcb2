"""Examples.RunOfRiverPlant: the two-day flood passage on the FMU route (one FMU, through the shared FMU cache).

The expected values are the example's own rules and parameters (RunOfRiverPlant.mo): the level band of 0.1 m about
the set-point, the residual flow of 20 m3/s, the ramp limit of 0.1 m3/s per second on the commanded outflow, the
minimum time of 1800 s between changes of the number of units, the trip of unit 2 at 20 h (reset after 2 h).
rumoca's native simulator does not get through the two days (docs/run-of-river.md); the route's FMU runs them.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.fmu.build import build_fmu
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.study.ror import FloodPassage, ror_markdown, write_ror_figures
from kaplantools.plant.characteristic import characteristic
from kaplantools.study.ror import EXAMPLE_PLANT, OUTPUTS as CHAPTER_OUTPUTS

from time_limit import time_limit

MODEL = "KaplanHydro.Examples.RunOfRiverPlant"
STOP, INTERVAL = 172800.0, 60.0
BAND, Q_RESIDUAL, R_RAMP, T_MIN = 0.1, 20.0, 0.1, 1800.0  # RunOfRiverPlant.mo
T_TRIP, T_RESET = 72000.0, 7200.0
#: The hour after the trip, where the level's recovery is looked at.
T_RECOVER = 3600.0
UNIT_STATES = [f"powerhouse.units[{i}].state_out" for i in (1, 2, 3)]
OUTPUTS = sorted(set(CHAPTER_OUTPUTS) | {"gate1.opening", "gate2.opening", "residual.Q", "dispatcher.k", "trip2",
                                        "allocator.Q_units", *UNIT_STATES})


@pytest.fixture(scope="module")
def flood(tmp_path_factory: pytest.TempPathFactory):
    with time_limit(1800):
        fmu = build_fmu(MODEL, tmp_path_factory.mktemp("run_of_river_plant"))
    with time_limit(600):
        return simulate_fmu(fmu, STOP, output_interval=INTERVAL, outputs=OUTPUTS, rtol=1e-6)


def _col(run, name: str) -> np.ndarray:
    return np.asarray(run[name], dtype=float)


def test_level_stays_in_its_band_and_recovers_after_the_trip(flood) -> None:
    """|level - set-point| <= 0.1 m throughout (the inflow, at most 1000 m3/s, is always within the units' and
    gates' combined capacity), the hour after the trip included: the stated recovery time is zero (the gates take
    over the tripped unit's flow before the level leaves the band). The trip is a disturbance the level shows."""
    t = np.asarray(flood.time)
    dev = np.abs(_col(flood, "pond.level") - _col(flood, "level.z_set"))
    assert np.max(dev) <= BAND, f"largest deviation {np.max(dev):.4f} m at {t[np.argmax(dev)]:.0f} s"
    after = (t >= T_TRIP) & (t < T_TRIP + T_RECOVER)
    # The level moves after the trip more than in the steady minutes just before it.
    assert np.ptp(_col(flood, "pond.level")[after]) > np.ptp(_col(flood, "pond.level")[(t > T_TRIP - 600) & (t < T_TRIP)])


def test_gates_stay_closed_in_normal_operation(flood) -> None:
    """Normal operation: the flow for the units within the capacity of the units generating, no trip, the set-point
    at the normal level (no drawdown): both gates' lips at the sill (within 1 mm)."""
    t = np.asarray(flood.time)
    normal = ((_col(flood, "allocator.Q_units") < _col(flood, "capacity") - 1.0) & (_col(flood, "trip2") < 0.5)
              & (np.abs(_col(flood, "level.z_set") - 100.0) < 1e-6) & (t > 600))
    assert normal.sum() > 100
    assert np.max(_col(flood, "gate1.opening")[normal]) < 1e-3
    assert np.max(_col(flood, "gate2.opening")[normal]) < 1e-3
    # And the flood does pass through them.
    assert np.max(_col(flood, "Q_spill")) > 300.0


def test_residual_flow_and_ramp_limit_hold_throughout(flood) -> None:
    """The residual outlet passes 20 m3/s throughout; the commanded outflow changes by at most 0.1 m3/s per second."""
    assert np.min(_col(flood, "residual.Q")) >= Q_RESIDUAL * (1 - 1e-6)
    t = np.asarray(flood.time)
    step = np.diff(t) > 0  # an event instant is recorded twice (left and right limits)
    rate = np.diff(_col(flood, "level.Q_out"))[step] / np.diff(t)[step]
    assert np.max(np.abs(rate)) <= R_RAMP * (1 + 1e-6)


def test_no_unit_starts_or_stops_twice_within_the_minimum_time(flood) -> None:
    """Each unit's starts (entering state 1) and stops (entering state 3) are at least T_min = 1800 s apart, apart
    from the trip of unit 2 (entering state 4) and the unit started in its place at once."""
    t = np.asarray(flood.time)
    changes = 0
    for name in UNIT_STATES:
        s = np.rint(_col(flood, name)).astype(int)
        enter = np.flatnonzero(np.isin(s[1:], (1, 3)) & (s[1:] != s[:-1])) + 1
        changes += enter.size
        times = t[enter]
        assert np.all(np.diff(times) >= T_MIN - INTERVAL), f"{name}: {times}"
    assert changes >= 2  # the dispatcher does start and stop units over the flood
    k = np.rint(_col(flood, "dispatcher.k")).astype(int)
    k_times = t[np.flatnonzero(k[1:] != k[:-1]) + 1]
    assert np.all(np.diff(k_times) >= T_MIN - INTERVAL), k_times


def test_the_report_chapter_is_written_from_the_flood(flood, tmp_path: Path) -> None:
    """The run-of-river chapter's figure, characteristic table and markdown from this run (written atomically)."""
    study = FloodPassage(flood, tuple(characteristic(EXAMPLE_PLANT, 12)))
    figures = write_ror_figures(study, tmp_path)
    assert {p.name for p in figures} == {"ror_flood_passage.png", "plant_characteristic.png", "plant_characteristic.csv"}
    assert all(p.stat().st_size > (10_000 if p.suffix == ".png" else 100) for p in figures)
    assert not [p for p in tmp_path.iterdir() if p not in figures]  # no temporary file left
    text = ror_markdown(study, figures)
    assert "(ror_flood_passage.png)" in text and "(plant_characteristic.png)" in text
    assert f"{study.largest_deviation:.3f}" in text
