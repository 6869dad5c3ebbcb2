"""FMUs of models outside the library, built with ``scripts/build_fmus.py --file [--path DIR]``.

Reference: rumoca 0.10.2's native simulation of the same file; deviations are
max |error| / (max - min) of each signal ("of range"), both simulators at a
relative tolerance of 1e-10.  The Modelica Standard Library subset lies beside
the repository (``../shared/msl``, as in CI's clean clone); ``KAPLANHYDRO_MSL``
points elsewhere, e.g. from a git worktree.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rumoca
from fmpy import read_model_description

from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.paths import REPO_ROOT

MODELS = Path(__file__).resolve().parent / "models"
MSL = Path(os.environ.get("KAPLANHYDRO_MSL", REPO_ROOT.parent / "shared" / "msl"))
RTOL = 1e-10
needs_msl = pytest.mark.skipif(not (MSL / "Modelica" / "package.mo").is_file(),
                               reason=f"no Modelica Standard Library at {MSL}")


def _build_script(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"), *args],
                          capture_output=True, text=True, cwd=REPO_ROOT)


def _deviation(file: Path, model: str, fmu: Path, roots: list[Path], stop: float, dt: float,
               signals: list[str]) -> dict[str, float]:
    compiled = rumoca.Session(roots=[str(r) for r in roots]).load(str(file), model=model)
    native = compiled.simulate(t=(0.0, stop), config=rumoca.SimConfig(rtol=RTOL, atol=RTOL, dt=dt))
    res = simulate_fmu(fmu, stop, output_interval=dt, outputs=signals, rtol=RTOL)
    t = np.asarray(native.time)
    # At an event both record the left and the right limit: compare the regular points only.
    keep = np.concatenate([[True], np.diff(t) > 0]) & np.concatenate([np.diff(t) > 0, [True]])
    out = {}
    for name in signals:
        ref = np.asarray(native[name])[keep]
        assert np.ptp(ref) > 0, f"{name} is constant: no range to compare against"
        out[name] = float(np.max(np.abs(np.interp(t[keep], res.time, res[name]) - ref)) / np.ptp(ref))
    return out


def test_a_user_model_in_its_own_file_matches_the_native_simulation(tmp_path: Path) -> None:
    file = MODELS / "UserPlant.mo"
    proc = _build_script("--file", str(file), "--out", str(tmp_path), "UserPlant.Plant")
    assert proc.returncode == 0, proc.stderr
    fmu = tmp_path / "Plant.fmu"
    assert proc.stdout.strip() == str(fmu)
    md = read_model_description(str(fmu))
    assert md.modelName == "UserPlant.Plant"
    assert float(md.defaultExperiment.stopTime) == 1000.0  # the file's experiment annotation
    deviation = _deviation(file, "UserPlant.Plant", fmu, [REPO_ROOT], 1000.0, 5.0,
                           ["dam.h", "penstock.Q", "turbine.w", "turbine.M_in", "load.w", "gate.delta"])
    assert max(deviation.values()) <= 1e-6, deviation


@needs_msl
def test_a_user_model_with_msl_parts_builds_with_path_and_matches_the_native_simulation(tmp_path: Path) -> None:
    file = MODELS / "MslPlant.mo"
    proc = _build_script("--file", str(file), "--path", str(MSL), "--out", str(tmp_path), "MslPlant")
    assert proc.returncode == 0, proc.stderr
    # The damper's relative angle is a state that nothing fixes: it starts at its start value.
    assert "UnderdeterminedStartWarning" in proc.stderr and "friction.phi_rel" in proc.stderr
    fmu = tmp_path / "MslPlant.fmu"
    md = read_model_description(str(fmu))
    by_name = {v.name: v for v in md.modelVariables}
    # The blade servo's angle keeps its own ODE as a state although the MSL damper prefers w_rel:
    # recovering theta from Q = k(theta)*w instead would be singular at theta = 45 deg.
    states = {d.variable.derivative.name for d in md.derivatives}
    assert {"turbine.theta", "penstock.Q", "dam.m", "friction.phi_rel"} == states
    assert by_name["shaft.J"].causality == "parameter" and float(by_name["shaft.J"].start) == 12385.0
    deviation = _deviation(file, "MslPlant", fmu, [MSL, REPO_ROOT], 1000.0, 5.0,
                           ["dam.h", "penstock.Q", "turbine.w", "turbine.M_in", "shaft.w", "friction.tau",
                            "gate.delta"])
    assert max(deviation.values()) <= 1e-6, deviation
    # Thesis eq 3.24 at the start: w = Q/k with k = r/2*sin(2*theta)*A = 12.6 m2 and Q = 200 m3/s.
    res = simulate_fmu(fmu, 10.0, output_interval=5.0, outputs=["shaft.w", "friction.tau"], rtol=RTOL)
    assert res["shaft.w"][0] == pytest.approx(200.0 / 12.6, rel=1e-12)
    # MSL Damper: tau = d*w_rel with w_rel = der(flange_b.phi - flange_a.phi) = 0 - w (d = 1 N.m.s/rad).
    assert res["friction.tau"][0] == pytest.approx(-200.0 / 12.6, rel=1e-12)


@needs_msl
def test_msl_parts_without_their_library_path_are_a_clear_error(tmp_path: Path) -> None:
    proc = _build_script("--file", str(MODELS / "MslPlant.mo"), "--out", str(tmp_path), "MslPlant")
    assert proc.returncode == 1
    assert "Modelica.Mechanics.Rotational.Components.Inertia" in proc.stderr
    assert list(tmp_path.iterdir()) == []


def test_bad_file_arguments_are_refused_with_their_names(tmp_path: Path) -> None:
    proc = _build_script("--file", str(MODELS / "UserPlant.mo"), "--path", str(tmp_path / "nowhere"),
                         "--out", str(tmp_path), "UserPlant.Plant")
    assert proc.returncode == 1 and "nowhere is not a folder" in proc.stderr
    proc = _build_script("--file", str(tmp_path / "Missing.mo"), "--out", str(tmp_path), "Missing")
    assert proc.returncode == 1 and "Missing.mo does not exist" in proc.stderr
    proc = _build_script("--file", str(MODELS / "UserPlant.mo"), "--out", str(tmp_path), "UserPlant.NoSuchPlant")
    assert proc.returncode == 1 and "UserPlant.NoSuchPlant" in proc.stderr
    proc = _build_script("--path", str(MSL), "UserPlant.Plant")
    assert proc.returncode == 2 and "--path needs --file" in proc.stderr
    assert not any(p.suffix == ".fmu" for p in tmp_path.iterdir())
