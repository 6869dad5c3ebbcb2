"""The report's governor section (kaplantools.study.governor), on a stand-in library and simulator.

The stand-in trajectories are closed-form shapes whose extremes are known: x*exp(1 - x) has its
largest value 1 at x = 1, so a frequency 50 - 0.5*x*exp(1 - x) Hz has its nadir at 49.5 Hz, a speed
(1 + 0.3*x*exp(1 - x)) pu its maximum at 1.3 pu and a pressure rise 0.2*x*exp(1 - x) its maximum at 20 %.
The real examples run in tests/test_study.py's reproduce test.
"""
from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pytest

from kaplantools.simulation.trajectories import Trajectories
from kaplantools.study.governor import (HYGOV_MODEL, ISLAND_MODEL, OUTPUTS, REJECTION_MODEL, W_RATED,
                                        available_examples, governor_markdown, governor_numbers, run_governor_study,
                                        write_governor_figures)


def _library(root: Path, examples: Sequence[str]) -> Path:
    """A library folder with empty example models carrying an experiment annotation."""
    lib = root / "KaplanHydro"
    (lib / "Examples").mkdir(parents=True)
    (lib / "package.mo").write_text("package KaplanHydro\nend KaplanHydro;\n")
    (lib / "package.order").write_text("Examples\n")
    (lib / "Examples" / "package.mo").write_text("within KaplanHydro;\npackage Examples\nend Examples;\n")
    names = [m.rsplit(".", 1)[-1] for m in examples]
    (lib / "Examples" / "package.order").write_text("".join(n + "\n" for n in names))
    for name in names:
        (lib / "Examples" / f"{name}.mo").write_text(
            f"within KaplanHydro.Examples;\nmodel {name}\n  annotation(experiment(StopTime=100, Interval=0.05));\nend {name};\n")
    return lib


def _bump(t: np.ndarray, start: float, tau: float = 4.0) -> np.ndarray:
    x = np.clip((t - start) / tau, 0.0, None)
    return x * np.exp(1.0 - x)


def fake_run(model: str, stop: float, interval: float, start_values: Mapping[str, float],
             outputs: Sequence[str]) -> Trajectories:
    assert (stop, interval) == (100.0, 0.05)  # the example's experiment annotation
    assert list(outputs) == list(OUTPUTS[model])
    t = np.arange(0.0, stop + interval / 2, interval)
    b = _bump(t, 10.0)
    one = np.ones_like(t)
    if model == ISLAND_MODEL:
        gate = 0.6 + 0.05 * (t > 10.0) * (1 - np.exp(-(t - 10.0) / 5.0))
        values = {"generator.f": 50.0 - 0.5 * b, "generator.dw": -0.04 * (gate - 0.6), "governor.gate": gate,
                  "turbine.P_shaft": 24e6 * gate / 0.6, "generator.P_el": 24e6 * one, "load.t_step": 10.0 * one,
                  "load.dP_step": 3e6 * one, "governor.Rp": 0.04 * one, "governor.g_start": 0.6 * one}
    elif model == REJECTION_MODEL:
        values = {"generator.w": W_RATED * (1 + 0.3 * b), "n_pu": 1 + 0.3 * b, "dh_pu": 0.2 * b,
                  "governor.gate": np.clip(0.9 - 0.1 * (t - 10.0), 0.0, 0.9), "bladeServo.x": 0.8 - 0.5 * (t > 10.0),
                  "breaker.t_open": 10.0 * one}
    else:
        values = {"hygov.PMECH": 0.4 + 0.1 * b, "generator.w": W_RATED * (1 + 0.001 * b), "grid.delta": 0.3 + 0.1 * b,
                  "hygov.At": 1.2 * one, "hygov.R": 0.05 * one, "dnref": 0.01 * one, "t_step": 10.0 * one}
    return Trajectories(t, values, model)


@pytest.fixture
def full(tmp_path: Path):
    return run_governor_study(fake_run, _library(tmp_path, list(OUTPUTS)))


def test_section_reports_each_example_number(full, tmp_path: Path) -> None:
    numbers = governor_numbers(full)
    island = numbers["examples"]["IslandLoadStep"]
    assert island["nadir_Hz"] == pytest.approx(49.5, abs=1e-6) and island["dip_Hz"] == pytest.approx(0.5, abs=1e-6)
    assert island["final_dw_pu"] == pytest.approx(island["droop_dw_pu"], rel=1e-12)  # built to satisfy the droop
    rejection = numbers["examples"]["LoadRejectionGoverned"]
    assert rejection["w_max_pu"] == pytest.approx(1.3, abs=1e-6)
    assert rejection["pressure_rise_max_pc"] == pytest.approx(20.0, abs=1e-4)
    # 0.9 - 0.1*(t - 10) falls below 0.001 after t = 18.99 s: the first sample on the 0.05 s grid is 19.0 s.
    assert rejection["t_gate_below_0.001_s"] == pytest.approx(19.0, abs=1e-9)
    hygov = numbers["examples"]["GridConnectedHYGOV"]
    assert hygov["PMECH_max_pu"] == pytest.approx(0.5, abs=1e-6)
    assert hygov["dPMECH_closed_form_pu"] == pytest.approx(1.2 * 0.01 / 0.05)
    assert numbers["not_in_library"] == []
    json.dumps(numbers)  # serialisable for results.json (no inf or arrays)

    out = tmp_path / "figures"
    out.mkdir()
    figures = write_governor_figures(full, out)
    assert [p.name for p in figures] == ["fig_governor_bode.png", "fig_governor_linear_step.png",
                                         "fig_governor_island.png", "fig_governor_load_rejection.png",
                                         "fig_governor_hygov.png"]
    assert all(p.stat().st_size > 10_000 for p in figures)
    text = governor_markdown(full, figures)
    assert text.startswith("## Speed governors")
    assert "nadir 49.500 Hz (dip 0.500 Hz)" in text and "largest speed 1.300 pu" in text and "pressure rise 20.0 %" in text
    # The tuning table: Kundur's Tw = 2 s, H = 5 s row (Rt = 0.43, Tr = 9 s by hand) and the reference unit's.
    assert "| 2 | 5 | 10 | 0.43 | 9 |" in text and "| 1.498 | 3 | 6 |" in text
    assert "Not simulated" not in text
    for p in figures:
        assert f"({p.name})" in text


def test_missing_examples_are_named_not_skipped(tmp_path: Path) -> None:
    lib = _library(tmp_path, [ISLAND_MODEL])
    assert available_examples(lib) == [ISLAND_MODEL]
    study = run_governor_study(fake_run, lib)
    assert list(study.runs) == [ISLAND_MODEL]
    out = tmp_path / "figures"
    out.mkdir()
    text = governor_markdown(study, write_governor_figures(study, out))
    assert "Not simulated, the library has no example `LoadRejectionGoverned`, `GridConnectedHYGOV`" in text
    assert "fig_governor_island.png" in text and "fig_governor_hygov.png" not in text
    assert HYGOV_MODEL not in study.runs and REJECTION_MODEL not in study.runs
