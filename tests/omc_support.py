"""Every example exported by OpenModelica, once per test run (tests/conftest.py: omc_fmus)."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from kaplantools.library import example_models, short_name
from kaplantools.paths import REPO_ROOT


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
