"""scripts/design_pi.py end to end with its default FMU back end: JSON numbers and figures."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "design_pi.py"


@pytest.fixture(scope="module")
def output(tmp_path_factory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("design_pi")
    proc = subprocess.run([sys.executable, str(SCRIPT), "--json", "--out", str(out)],
                          capture_output=True, text=True, check=True)
    return json.loads(proc.stdout), out


def test_json_reports_the_design_steps(output) -> None:
    numbers, _ = output
    ident, design = numbers["identification"], numbers["design"]
    # Thesis section 4.2.3 numbers are reported next to the library's.
    assert ident["thesis"] == {"k_m_per_rad": 1.5, "tau_s": 13400.0}
    assert design["thesis"] == {"K": 7.4, "Ti_s": 1467.7}
    assert design["thesis_model_design"]["K"] == pytest.approx(7.4, rel=0.01)
    # The designed loop meets the default specification (wc = 0.001 rad/s, 60 deg).
    assert design["achieved_crossover_rad_per_s"] == pytest.approx(0.001, rel=0.01)
    assert design["achieved_phase_margin_deg"] == pytest.approx(60.0, rel=0.01)
    labels = [run["label"] for run in numbers["closed_loop"]]
    assert any("no anti-windup" in label for label in labels)
    assert any("thesis tuned K=0.00003" in label for label in labels)


def test_figures_are_written(output) -> None:
    numbers, out = output
    names = sorted(Path(p).name for p in numbers["figures"])
    assert names == sorted(["step_identification.png", "loop_bode.png", "sensitivities.png",
                            "closed_loop_designed.png", "closed_loop_thesis_tunings.png"])
    for name in names:
        assert (out / name).stat().st_size > 10000


def test_bad_specification_is_a_usage_error() -> None:
    proc = subprocess.run([sys.executable, str(SCRIPT), "--phase-margin", "95"], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "phase margin must lie in (0, 90)" in proc.stderr


def test_failed_simulation_is_a_one_line_error(monkeypatch, capsys) -> None:
    import importlib.util

    from kaplantools.control.simulation import ControlSimulationError

    spec = importlib.util.spec_from_file_location("design_pi_script", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)

    def fail(*args, **kwargs):
        raise ControlSimulationError("DamLevelControl variant: simulation failed at t = 12 s:\n  solver error")

    monkeypatch.setattr(script, "run_design_study", fail)
    assert script.main([]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == "design_pi: DamLevelControl variant: simulation failed at t = 12 s: solver error\n"
