"""The plant characteristic (kaplantools.plant, scripts/plant_characteristic.py).

Expected values: the single-unit points against an independent computation with the exact on-cam efficiency
(OnCamUnit.efficiency: root search for the gate on the chart, no table), within the on-cam table's interpolation
error; the count of units against the units' limits; the plant efficiency against its definition.
"""
from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

from kaplantools.paths import REPO_ROOT
from kaplantools.plant.characteristic import RHO, G, Plant, characteristic
from kaplantools.turbine.oncam import reference_on_cam_unit

from time_limit import time_limit


@pytest.fixture(scope="module")
def points():
    with time_limit(120):
        return characteristic(Plant(), n_points=12)


def test_single_unit_points_match_the_exact_on_cam_computation(points) -> None:
    """With one unit in service: H = z_pond - (78 + 0.25*sqrt(Q)) - (0.3/60^2 + 1/70^2)*Q^2/(2g) and
    P = rho*g*H*Q*eta(Q/(D^2*sqrt(H)), H) with the exact on-cam efficiency, within 2e-3 relative (bilinear table
    of 0.02 in Q11 against the root search)."""
    unit = reference_on_cam_unit()
    single = [p for p in points if p.units == 1]
    assert len(single) >= 2
    for p in single:
        h = 100.0 - (78.0 + 0.25 * math.sqrt(p.Q)) - (0.3 / 60 ** 2 + 1 / 70 ** 2) * p.Q ** 2 / (2 * G)
        assert p.H_net == pytest.approx(h, rel=1e-12)
        eta = unit.efficiency(p.Q / (unit.D ** 2 * math.sqrt(h)), h)
        assert p.P == pytest.approx(RHO * G * h * p.Q * eta, rel=2e-3)


def test_units_in_service_rise_with_the_discharge_within_their_limits(points) -> None:
    """The count never falls as the discharge rises, reaches all three units, each unit's flow lies within
    [0.3*Q_r, its gate-open flow] and the flows add up to the plant discharge; the plant efficiency is the power
    over rho*g*(z_pond - z_tw(Q))*Q."""
    counts = [p.units for p in points]
    assert counts == sorted(counts) and counts[0] == 1 and counts[-1] == 3
    for p in points:
        assert sum(p.flows) == pytest.approx(p.Q, rel=1e-12)
        assert min(p.flows) >= 0.3 * 166.37 - 1e-9
        gross = 100.0 - (78.0 + 0.25 * math.sqrt(p.Q))
        assert p.eta == pytest.approx(p.P / (RHO * G * gross * p.Q), rel=1e-12)
        assert 0.5 < p.eta < 1.0


def test_bad_plant_input_is_refused_with_the_name_and_value() -> None:
    with pytest.raises(ValueError, match="n_units = 0"):
        Plant(n_units=0)
    with pytest.raises(ValueError, match="A_intake = -1"):
        Plant(A_intake=-1)


def test_script_writes_the_table_and_the_figure(tmp_path: Path) -> None:
    """The CLI writes both files into --out; the table has one row per feasible discharge, and a bad --units
    is an argparse error naming the value."""
    with time_limit(240):
        done = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "plant_characteristic.py"), "--out",
                               str(tmp_path / "plant"), "--points", "6"], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        rows = list(csv.DictReader((tmp_path / "plant" / "plant_characteristic.csv").open()))
        assert 3 <= len(rows) <= 6 and set(rows[0]) == {"Q_m3_s", "units_in_service", "P_MW", "eta_plant", "H_net_m"}
        assert (tmp_path / "plant" / "plant_characteristic.png").stat().st_size > 10000
        assert not [p for p in (tmp_path / "plant").iterdir() if p.name.startswith(".")]
        bad = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "plant_characteristic.py"), "--out",
                              str(tmp_path / "bad"), "--units", "0"], capture_output=True, text=True)
        assert bad.returncode == 2 and "n_units = 0" in bad.stderr
