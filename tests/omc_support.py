"""Every example exported by OpenModelica, once per test session (tests/conftest.py: omc_fmus)."""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from kaplantools.fmu.omc import build_with_omc
from kaplantools.library import example_models, short_name


@dataclass(frozen=True)
class OmcFmus:
    """Every example exported by OpenModelica (buildModelFMU, me_cs) once per session."""

    directory: Path
    seconds: float

    def path(self, model: str) -> Path:
        return self.directory / f"{short_name(model)}.fmu"


def build_omc_fmus(directory: Path, omc: Path) -> OmcFmus:
    t0 = time.perf_counter()
    build_with_omc(example_models(), directory, omc=omc)
    return OmcFmus(directory, time.perf_counter() - t0)
