"""Loop-shaping PI design (kaplantools.control.design) against thesis section 4.2.

Pure python-control computations, no simulation.
"""
from __future__ import annotations

import math

import control
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from kaplantools.control.design import (  # noqa: E402
    PIParameters,
    analyse_loop,
    design_pi_loop_shaping,
    pi_controller,
    plot_loop_bode,
    plot_sensitivities,
    save_figure,
)

# Thesis section 4.2.3: identified model, specification and resulting PI.
THESIS_G = control.tf([1.5], [13400.0, 1.0])
THESIS_OMEGA_C = 0.001
THESIS_PHASE_MARGIN = 60.0
THESIS_K = 7.4
THESIS_TI = 1467.7


def test_thesis_design_gives_thesis_K_and_Ti() -> None:
    """Thesis section 4.2.3: G = 1.5/(1 + 13400 s), wc = 0.001 rad/s, phi_m = 60 deg -> K = 7.4, Ti = 1467.7."""
    design = design_pi_loop_shaping(THESIS_G, THESIS_OMEGA_C, THESIS_PHASE_MARGIN)
    assert design.pi.K == pytest.approx(THESIS_K, rel=0.01)
    assert design.pi.Ti == pytest.approx(THESIS_TI, rel=0.01)


def test_thesis_design_achieves_the_specification_in_python_control() -> None:
    """Crossover and phase margin computed by python-control's stability_margins equal the specification (eqs 4.3-4.4)."""
    design = design_pi_loop_shaping(THESIS_G, THESIS_OMEGA_C, THESIS_PHASE_MARGIN)
    analysis = analyse_loop(THESIS_G, design.pi)
    assert analysis.crossover == pytest.approx(THESIS_OMEGA_C, rel=0.01)
    assert analysis.phase_margin_deg == pytest.approx(THESIS_PHASE_MARGIN, rel=0.01)
    _gm, pm, _wpc, wgc = control.margin(analysis.L)
    assert wgc == pytest.approx(THESIS_OMEGA_C, rel=0.01)
    assert pm == pytest.approx(THESIS_PHASE_MARGIN, rel=0.01)


def test_rounded_thesis_controller_has_the_specified_margins() -> None:
    """The thesis's rounded F = 7.4(1 + 1/(1467.7 s)) on its G keeps wc and phi_m within 1 % (section 4.2.3)."""
    analysis = analyse_loop(THESIS_G, PIParameters(K=THESIS_K, Ti=THESIS_TI))
    assert analysis.crossover == pytest.approx(THESIS_OMEGA_C, rel=0.01)
    assert analysis.phase_margin_deg == pytest.approx(THESIS_PHASE_MARGIN, rel=0.01)


@pytest.mark.parametrize("omega_c, phi_m", [(0.0005, 45.0), (0.002, 70.0), (0.01, 30.0)])
def test_design_meets_other_specifications(omega_c: float, phi_m: float) -> None:
    """Eqs 4.3-4.6 hold for any reachable specification: python-control returns the requested wc and phi_m."""
    design = design_pi_loop_shaping(THESIS_G, omega_c, phi_m)
    analysis = analyse_loop(THESIS_G, design.pi)
    assert analysis.crossover == pytest.approx(omega_c, rel=1e-6)
    assert analysis.phase_margin_deg == pytest.approx(phi_m, rel=1e-6)


def test_plant_phase_is_unwrapped() -> None:
    """(s + 1)^-6 lags 6*atan(1.86) = 370 deg at 1.86 rad/s; folded into (-180, 180] that would read -10 deg
    and make phi_m = 85 deg look reachable (arctan(wc Ti) = 5 deg). Unwrapped, no PI can stabilise it there."""
    G = control.tf([1.0], np.poly(-np.ones(6)))
    with pytest.raises(ValueError, match="cannot reach"):
        design_pi_loop_shaping(G, 1.86, 85.0)
    # Where the lag is moderate the same plant is designed to spec (python-control margins).
    design = design_pi_loop_shaping(G, 0.3, 45.0)  # arg G = -100 deg
    analysis = analyse_loop(G, design.pi)
    assert analysis.crossover == pytest.approx(0.3, rel=1e-6)
    assert analysis.phase_margin_deg == pytest.approx(45.0, rel=1e-6)


def test_negative_gain_plant_gets_negative_controller_gain() -> None:
    """A plant with negative static gain needs K < 0 for negative feedback; the loop is then the same as for -G."""
    design = design_pi_loop_shaping(-THESIS_G, THESIS_OMEGA_C, THESIS_PHASE_MARGIN)
    assert design.pi.K == pytest.approx(-design_pi_loop_shaping(THESIS_G, THESIS_OMEGA_C, THESIS_PHASE_MARGIN).pi.K)
    analysis = analyse_loop(-THESIS_G, design.pi)
    assert analysis.phase_margin_deg == pytest.approx(THESIS_PHASE_MARGIN, rel=1e-6)


@pytest.mark.parametrize(
    "omega_c, phi_m, message",
    [
        (0.0, 60.0, "omega_c must be positive"),
        (-1e-3, 60.0, "omega_c must be positive"),
        (1e-3, 0.0, r"phase margin must lie in \(0, 90\)"),
        (1e-3, 90.0, r"phase margin must lie in \(0, 90\)"),
        (1e-3, -10.0, r"phase margin must lie in \(0, 90\)"),
        (1e-3, 120.0, r"phase margin must lie in \(0, 90\)"),
    ],
)
def test_bad_specifications_raise(omega_c: float, phi_m: float, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        design_pi_loop_shaping(THESIS_G, omega_c, phi_m)


def test_unreachable_phase_margin_raises() -> None:
    """The PI's phase lies in (-90, 0) deg: with arg G(i wc) = -85.7 deg margins below 4.3 deg are out of reach."""
    with pytest.raises(ValueError, match="cannot reach"):
        design_pi_loop_shaping(THESIS_G, THESIS_OMEGA_C, 3.0)


def test_non_siso_or_discrete_plants_are_rejected() -> None:
    with pytest.raises(ValueError, match="SISO"):
        design_pi_loop_shaping(control.ss([[-1.0]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]]), 1.0, 45.0)
    with pytest.raises(ValueError, match="continuous-time"):
        design_pi_loop_shaping(control.tf([1.0], [1.0, -0.5], dt=1.0), 0.1, 45.0)


@pytest.mark.parametrize("K, Ti", [(0.0, 1.0), (1.0, 0.0), (1.0, -2.0), (math.inf, 1.0)])
def test_bad_controller_parameters_raise(K: float, Ti: float) -> None:
    with pytest.raises(ValueError):
        pi_controller(K, Ti)


def test_sensitivities_are_eqs_4_7_and_4_8() -> None:
    """S = 1/(1 + GF), T = GF/(1 + GF) evaluated directly from G and F; hence S + T = 1 (eqs 4.7, 4.8)."""
    analysis = analyse_loop(THESIS_G, PIParameters(K=THESIS_K, Ti=THESIS_TI))
    F = pi_controller(THESIS_K, THESIS_TI)
    for w in np.logspace(-6, 0, 13):
        gf = complex(THESIS_G(1j * w)) * complex(F(1j * w))
        assert complex(analysis.S(1j * w)) == pytest.approx(1.0 / (1.0 + gf), rel=1e-9)
        assert complex(analysis.T(1j * w)) == pytest.approx(gf / (1.0 + gf), rel=1e-9)
    # Thesis Fig. 4.5: S small at low frequency, T small at high frequency.
    assert abs(complex(analysis.S(1e-6j))) < 1e-3
    assert abs(complex(analysis.T(1j))) < 1e-2


def test_plots_have_labelled_axes_with_units(tmp_path) -> None:
    analysis = analyse_loop(THESIS_G, PIParameters(K=THESIS_K, Ti=THESIS_TI))
    bode = plot_loop_bode(analysis)
    sens = plot_sensitivities(analysis)
    for fig in (bode, sens):
        for ax in fig.axes:
            if ax.get_xlabel():
                assert "[rad/s]" in ax.get_xlabel()
            assert "[" in ax.get_ylabel()
    assert bode.axes[-1].get_xlabel() == "Frequency ω [rad/s]"
    for name, fig in (("bode.png", bode), ("sensitivity.png", sens)):
        path = save_figure(fig, tmp_path / "figs" / name)
        assert path.stat().st_size > 1000
