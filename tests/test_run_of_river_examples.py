"""Examples.TailwaterEffect on the FMU route: one built FMU (through the shared FMU cache), parameters set on it.

The expected operating point is computed here, independently of the Modelica code, from the hill chart and cam of
kaplantools.turbine (the source of the Modelica records) with scipy's bilinear interpolation and a root search
for the gate opening: net head = pond level - tailwater level(Q) - intake loss - draft-tube exit loss, then the
efficiency and the power at synchronous speed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.fmu.build import build_fmu
from kaplantools.fmu.simulate import simulate_fmu

from time_limit import time_limit
from unit_operating_point import A_INTAKE, A_OUT, ZETA, operating_point as unit_operating_point

MODEL = "KaplanHydro.Examples.TailwaterEffect"
RHO, G = 1000.0, 9.8  # KaplanHydro.Environment defaults (thesis table 3.1), which TailwaterEffect uses
Z0, C, B, Q_REF = 78.0, 0.25, 0.5, 166.37  # TailwaterEffect's rating curve and reference flow
Z_FIXED = Z0 + C * Q_REF ** B
OUTPUTS = ["Q_fixed", "Q_rated", "H_fixed", "H_rated", "P_fixed", "P_rated", "eta_fixed", "eta_rated",
           "sigma_fixed", "sigma_rated", "pond.z", "riverRated.z", "riverFixed.z"]


@pytest.fixture(scope="module")
def fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    with time_limit(900):
        return build_fmu(MODEL, tmp_path_factory.mktemp("tailwater_effect"))


def operating_point(q: float, z_pond: float, z_tailwater: float) -> dict[str, float]:
    """Net head, efficiency and power of the on-cam reference unit passing q at synchronous speed."""
    return unit_operating_point(q, z_pond, z_tailwater, G, RHO)


@pytest.mark.parametrize("q", [80.0, 150.0])
def test_one_unit_at_a_given_discharge_matches_the_hill_chart(fmu: Path, q: float) -> None:
    """Both units held at Q_set = q (Q_start = Q_end = q) reach q; their net head, efficiency and power equal the
    independent computation within 1e-6 relative, with the fixed tailwater and with the rating curve
    (z = 78 + 0.25*sqrt(q))."""
    with time_limit(120):
        run = simulate_fmu(fmu, 1200.0, output_interval=30.0, outputs=OUTPUTS, rtol=1e-10,
                           start_values={"Q_start": q, "Q_end": q})
    z_pond = float(run["pond.z"][-1])
    for tag, z_tw in (("fixed", Z_FIXED), ("rated", Z0 + C * q ** B)):
        expected = operating_point(q, z_pond, z_tw)
        assert run[f"Q_{tag}"][-1] == pytest.approx(q, rel=1e-8)
        assert run[f"H_{tag}"][-1] == pytest.approx(expected["H"], rel=1e-6), tag
        assert run[f"eta_{tag}"][-1] == pytest.approx(expected["eta"], rel=1e-6), tag
        assert run[f"P_{tag}"][-1] == pytest.approx(expected["P"], rel=1e-6), tag
    assert run["riverRated.z"][-1] == pytest.approx(Z0 + C * run["Q_rated"][-1] ** B, rel=1e-12)


def test_sweep_shows_the_tailwater_taking_head_at_high_flow(fmu: Path) -> None:
    """The default sweep: below the reference flow the rated river lies below the fixed level (more head), above it
    higher (less head); at every output point the difference of the net heads is the difference of the tailwater
    levels less the difference of the intake and exit losses (closed form, the units' flows differ slightly on
    the ramp)."""
    with time_limit(120):
        run = simulate_fmu(fmu, 3600.0, output_interval=30.0, outputs=OUTPUTS)
    q_f, q_r = np.asarray(run["Q_fixed"]), np.asarray(run["Q_rated"])
    # Both units reach their limit near 170 m3/s (gate fully open), the rated one slightly lower (less head).
    same = np.abs(q_f - q_r) < 2e-3 * q_f
    low, high = same & (q_r < 0.9 * Q_REF), same & (q_r > 1.01 * Q_REF)
    assert low.sum() > 10 and high.sum() > 5
    dh = np.asarray(run["H_rated"]) - np.asarray(run["H_fixed"])
    assert np.all(dh[low] > 0) and np.all(dh[high] < 0)
    loss = (ZETA / A_INTAKE ** 2 + 1 / A_OUT ** 2) / (2 * G)
    expected = (Z_FIXED - np.asarray(run["riverRated.z"])) - loss * (q_r ** 2 - q_f ** 2)
    np.testing.assert_allclose(dh, expected, atol=1e-9 * 20.0)
