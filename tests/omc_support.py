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

import numpy as np
import pytest

from kaplantools.library import example_models, short_name
from kaplantools.omc.compare import deviations
from kaplantools.paths import REPO_ROOT
from kaplantools.simulation.trajectories import Trajectories

T = TypeVar("T")


#: Examples whose omc result (simulation at tolerance 1e-9, and omc's FMU) lies outside the bounds of
#: :func:`tight_excess` from rumoca's native run and the project FMU; each must still fail (strict), so a fix shows
#: up as an unexpected pass.
OMC_TIGHT_KNOWN_OPEN: dict[str, str] = {}

#: Examples whose generator speed is held by the 50 Hz bus: the speed swings by only 2.4e-6 (FCRNTest) and 5.4e-6
#: (FCRDTest) of its 14.28 rad/s, so 1e-4 of the swing is a quarter of rtol = 1e-9 of |w|, below what any solver
#: at that tolerance resolves. For these the reference is solved at BUS_REFERENCE_RTOL and the speed is bounded in
#: units of rtol |w| (BUS_SPEED_RTOL_MULTIPLE), every other key variable at 1e-4 of its range as for every example.
BUS_HELD_SPEED: dict[str, str] = {"KaplanHydro.Examples.FCR.FCRNTest": "generator.w",
                                  "KaplanHydro.Examples.FCR.FCRDTest": "generator.w"}
#: The reference's tolerance: at 1e-11 its own error on w is about 1/100 of the error of a run at 1e-9 (measured
#: docs/fcr.md section 8: the project FMU at 1e-9 against itself at 1e-11 24 rtol |w|), so what the comparison sees
#: is the compared run's error, not the reference's.
BUS_REFERENCE_RTOL = 1e-11
#: Why a multiple of rtol |w|: the integrators (CVODE, DASSL) keep each step's local error of w below about
#: rtol |w| (atol is far below it at |w| = 14 rad/s); the global error is that local error accumulated over the
#: steps and damped by the rotor's swing against the bus, so it scales with rtol |w|, not with w's swing.
#: Measured at rtol 1e-9 against the references at 1e-11 (FCRNTest, FCRDTest): omc's DASSL 4.2, 5.4 rtol |w|, omc's
#: FMU (CVODE) 22.5, 17.7, the project FMU 23.0, 19.4, rumoca's native run 12.0, 13.2; the two references at 1e-11
#: agree within 0.3 (docs/fcr.md section 8). 50 is twice the worst measured; it is 2 % of FCRNTest's swing of w, and
#: a difference in the equations shows in the power, flow, gate and blade, still held to 1e-4 of their range.
BUS_SPEED_RTOL_MULTIPLE = 50.0


def reference_rtol(model: str, rtol: float) -> float:
    """The tolerance the reference of ``model`` is solved at when the compared run uses ``rtol``."""
    return BUS_REFERENCE_RTOL if model in BUS_HELD_SPEED else rtol


def tight_excess(model: str, reference: Trajectories, other: Trajectories, names: list[str], grid: np.ndarray,
                 rtol: float) -> dict[str, float]:
    """Each key variable's deviation over its bound (<= 1 passes): 1e-4 of the variable's range, and for the
    bus-held speed of :data:`BUS_HELD_SPEED` BUS_SPEED_RTOL_MULTIPLE rtol max|w| (``rtol`` of the compared run)."""
    found = deviations(reference, other, names, grid)
    out = {name: d / 1e-4 for name, d in found.items()}
    speed = BUS_HELD_SPEED.get(model)
    if speed in found:
        ref = np.interp(grid, reference.time, reference[speed])
        err = np.abs(np.interp(grid, other.time, other[speed]) - ref).max()
        out[speed] = float(err / (BUS_SPEED_RTOL_MULTIPLE * rtol * np.abs(ref).max()))
    return out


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
