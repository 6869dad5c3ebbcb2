"""Every example exported by OpenModelica, once per test run (tests/conftest.py: omc_fmus)."""
from __future__ import annotations

import fcntl
import os
import pickle
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, TypeVar

import pytest

from kaplantools.library import example_models, short_name
from kaplantools.paths import REPO_ROOT

T = TypeVar("T")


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


def build_omc_fmus(directory: Path, omc: Path, models: list[str] | None = None) -> OmcFmus:
    """Through the user's command, scripts/build_fmus.py --tool omc [MODEL ...], with ``omc`` first on the PATH;
    every example when ``models`` is None."""
    env = {**os.environ, "PATH": f"{omc.parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"), "--tool", "omc",
                           "--out", str(directory), *(models or [])], cwd=REPO_ROOT, env=env, capture_output=True,
                          text=True)
    seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"build_fmus.py --tool omc failed:\n{proc.stdout}\n{proc.stderr}")
    missing = [m for m in models or example_models() if not (directory / f"{short_name(m)}.fmu").is_file()]
    if missing:
        raise RuntimeError(f"build_fmus.py --tool omc built no FMU of {missing}:\n{proc.stdout}")
    return OmcFmus(directory, seconds)


#: Under pytest-xdist the examples are exported in batches of this many, one build_fmus.py (one omc process,
#: 0.6 s of CPU to start and load the library) per batch, so that every worker that needs omc's FMUs while
#: they are being built exports batches of its own instead of waiting for one worker to export them all.
OMC_BATCH = 3


def omc_batches(models: list[str], size: int = OMC_BATCH) -> list[list[str]]:
    """``models`` in consecutive batches of ``size`` (the last one shorter)."""
    return [models[i:i + size] for i in range(0, len(models), size)]


def shared_omc_fmus(tmp_path_factory: pytest.TempPathFactory, omc: Path) -> OmcFmus:
    """:func:`build_omc_fmus` once per test run. Under pytest-xdist the batches (:data:`OMC_BATCH`) are exported
    into the folder the workers share (the parent of their base temp dirs): a worker first exports every
    batch no worker has started, each under its own lock, then waits on the locks of the batches the others
    are exporting; a batch whose worker failed is exported again by the next one. ``seconds`` is the sum of
    the batches' times."""
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return build_omc_fmus(tmp_path_factory.mktemp("omc_fmus"), omc)
    shared = tmp_path_factory.getbasetemp().parent
    directory = shared / "omc_fmus"
    directory.mkdir(exist_ok=True)
    batches = omc_batches(example_models())
    seconds = {}
    for blocking in (False, True):
        for i, models in enumerate(batches):
            if i in seconds:
                continue
            done = shared / f"omc_fmus.{i}.seconds"
            with open(shared / f"omc_fmus.{i}.lock", "a") as lock:
                try:
                    fcntl.flock(lock, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
                except BlockingIOError:
                    continue  # another worker is exporting this batch: first the ones nobody has started
                if not done.is_file():
                    done.write_text(repr(build_omc_fmus(directory, omc, models).seconds))
                seconds[i] = float(done.read_text())
    return OmcFmus(directory, sum(seconds.values()))


def shared_once(tmp_path_factory: pytest.TempPathFactory, name: str, compute: Callable[[Path], T]) -> T:
    """``compute(work folder)`` once per test run: under pytest-xdist the first worker that asks computes it
    under a lock in the folder the workers share and stores it (pickled, written whole and renamed into
    place); the others wait on the lock and load it."""
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return compute(tmp_path_factory.mktemp(name))
    shared = tmp_path_factory.getbasetemp().parent
    stored = shared / f"{name}.pickle"
    with open(shared / f"{name}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not stored.is_file():
            work = shared / name
            work.mkdir(exist_ok=True)
            partial = shared / f"{name}.pickle.partial"
            partial.write_bytes(pickle.dumps(compute(work)))
            partial.replace(stored)
        return pickle.loads(stored.read_bytes())
