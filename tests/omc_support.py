"""Every example exported by OpenModelica, once per test run (tests/conftest.py: omc_fmus)."""
from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from kaplantools.library import example_models, short_name
from kaplantools.paths import REPO_ROOT


#: Examples whose omc result (simulation at tolerance 1e-9, and omc's FMU) lies outside 1e-4 of a variable's
#: range from rumoca's native run and the project FMU; each must still fail (strict), so a fix shows up as an
#: unexpected pass. The FCR benches: solver error, not a difference between the compilers' equations. The
#: generator speed is held by the 50 Hz bus and swings by 2.4e-6 (FCRNTest) and 5.4e-6 (FCRDTest) of its
#: 14.28 rad/s, so 1e-4 of the swing is a quarter of rtol = 1e-9 of |w|. Measured (docs/fcr.md section 8): the
#: project FMU at 1e-9 against itself at 1e-11 deviates 1.0e-2 and 4.3e-3 of the swing (24 rtol |w|); omc's
#: simulation at 1e-9 against the project FMU at 1e-11 1.8e-3 and 1.0e-3, omc's FMU 9.3e-3 and 3.3e-3. The
#: electrical power follows the speed's error through the bus angle (omc's FMU vs the project FMU, both at 1e-9:
#: 1.3e-4 of its range in FCRNTest). The comparison that fits is one against a reference solved at 1e-11, with the
#: speed bounded by a multiple of rtol |w|.
OMC_TIGHT_KNOWN_OPEN = {
    "KaplanHydro.Examples.FCR.FCRNTest": "solver error on a tiny swing: generator.w deviates 4.5e-3 (omc vs native) "
                                         "and 1.5e-2 (omc FMU vs project FMU) of its range, the project FMU at 1e-9 "
                                         "1.0e-2 from itself at 1e-11",
    "KaplanHydro.Examples.FCR.FCRDTest": "solver error on a tiny swing: generator.w deviates 2.4e-3 (omc vs native) "
                                         "and 5.5e-3 (omc FMU vs project FMU) of its range, the project FMU at 1e-9 "
                                         "4.3e-3 from itself at 1e-11",
}


def with_known_open(models: list[str], known: dict[str, str]) -> list:
    """``models`` for parametrize, those in ``known`` as strict expected failures with their reason."""
    return [pytest.param(m, marks=pytest.mark.xfail(strict=True, reason=known[m])) if m in known else m
            for m in models]


@dataclass(frozen=True)
class OmcFmus:
    """Every example exported by OpenModelica (buildModelFMU, me_cs), built once per test run."""

    directory: Path
    seconds: float

    def path(self, model: str) -> Path:
        return self.directory / f"{short_name(model)}.fmu"


def build_omc_fmus(directory: Path, omc: Path) -> OmcFmus:
    """Through the user's command, scripts/build_fmus.py --tool omc, with ``omc`` first on the PATH."""
    env = {**os.environ, "PATH": f"{omc.parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"), "--tool", "omc",
                           "--out", str(directory)], cwd=REPO_ROOT, env=env, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"build_fmus.py --tool omc failed:\n{proc.stdout}\n{proc.stderr}")
    missing = [m for m in example_models() if not (directory / f"{short_name(m)}.fmu").is_file()]
    if missing:
        raise RuntimeError(f"build_fmus.py --tool omc built no FMU of {missing}:\n{proc.stdout}")
    return OmcFmus(directory, seconds)


def shared_omc_fmus(tmp_path_factory: pytest.TempPathFactory, omc: Path) -> OmcFmus:
    """:func:`build_omc_fmus` once per test run: under pytest-xdist the first worker builds them into the
    folder the workers share (the parent of their base temp dirs) while the others wait on its lock."""
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return build_omc_fmus(tmp_path_factory.mktemp("omc_fmus"), omc)
    shared = tmp_path_factory.getbasetemp().parent
    directory, done = shared / "omc_fmus", shared / "omc_fmus.seconds"
    with open(shared / "omc_fmus.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.is_file():
            shutil.rmtree(directory, ignore_errors=True)  # a worker that failed halfway
            directory.mkdir()
            built = build_omc_fmus(directory, omc)
            done.write_text(repr(built.seconds))
        return OmcFmus(directory, float(done.read_text()))
