"""The default FMU loop of a sweep: the compiled loop where it can run, else the lean loop, named in the output."""
from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from kaplantools.fmu.build import build_fmu
from kaplantools.paths import REPO_ROOT
from kaplantools.sweep.engine import factory_for
from kaplantools.sweep.runners import resolve_driver
from kaplantools.sweep.spec import SweepSpec

OPEN_LOOP = "KaplanHydro.Examples.OpenLoopPlant"


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("driver_fmus")
    build_fmu(OPEN_LOOP, folder)
    return folder


def _without_binaries(fmu: Path, out: Path) -> Path:
    """A copy of ``fmu`` without its binaries (a source-only FMU: the compiled loop has nothing to load)."""
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(out, "w") as target:
        for item in source.infolist():
            if not item.filename.startswith("binaries/"):
                target.writestr(item, source.read(item.filename))
    return out


def test_auto_is_the_compiled_loop_where_it_can_run(fmu_dir):
    fmu = fmu_dir / "OpenLoopPlant.fmu"
    assert resolve_driver("auto", fmu) == ("compiled", "the default")
    assert resolve_driver("lean", fmu) == ("lean", "as requested")
    spec = SweepSpec(OPEN_LOOP, 1000.0, 100.0, ({},), ("dam.h",), None)
    assert factory_for(spec, fmu_dir=fmu_dir).driver == "compiled"
    with pytest.raises(ValueError, match="unknown driver 'fast'"):
        resolve_driver("fast", fmu)


def test_auto_falls_back_to_the_lean_loop_without_a_compiler(fmu_dir, tmp_path, monkeypatch):
    # A cache folder of its own, so that the library must be compiled, and no cc/gcc on PATH.
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    driver, why = resolve_driver("auto", fmu_dir / "OpenLoopPlant.fmu")
    assert driver == "lean"
    assert why == "the compiled loop cannot run: the compiled sweep loop needs a C compiler (cc) on PATH"


def test_auto_falls_back_to_the_lean_loop_for_an_fmu_without_a_binary(fmu_dir, tmp_path):
    fmu = _without_binaries(fmu_dir / "OpenLoopPlant.fmu", tmp_path / "OpenLoopPlant.fmu")
    driver, why = resolve_driver("auto", fmu)
    assert driver == "lean"
    assert why.startswith("the compiled loop cannot run: OpenLoopPlant.fmu has no binary for linux64")


def _sweep(fmu_dir: Path, out: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "sweep.py"), "--model", "OpenLoopPlant",
                           "--stop-time", "2000", "--interval", "100", "--grid", "dam.A=1e5,2e5",
                           "--fmu-dir", str(fmu_dir), "--workers", "1", "--quiet", "--out", str(out)],
                          capture_output=True, text=True, timeout=300, env=env)


def test_the_sweep_cli_names_the_loop_it_used(fmu_dir, tmp_path):
    done = _sweep(fmu_dir, tmp_path / "default.csv")
    assert done.returncode == 0, done.stderr
    assert "sweep: driver compiled (the default)" in done.stderr
    # Without a compiler (only the interpreter's own folder on PATH) the same rows come from the lean loop.
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache"), "PATH": str(Path(sys.executable).parent)}
    fallback = _sweep(fmu_dir, tmp_path / "fallback.csv", env)
    assert fallback.returncode == 0, fallback.stderr
    assert ("sweep: driver lean (the compiled loop cannot run: the compiled sweep loop needs a C compiler (cc) "
            "on PATH)") in fallback.stderr
    assert (tmp_path / "fallback.csv").read_text() == (tmp_path / "default.csv").read_text()
