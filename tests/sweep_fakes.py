"""A cheap sweep back end for the tests of the sweep machinery, importable by worker and case processes.

y(t) = a t on [0, 10] at 11 points. Case keys: ``a`` < 0 raises a CaseFailure; ``sleep`` = s
waits s seconds inside C (libc ``sleep``, which no Python signal handler interrupts);
``crash`` ends the process as a segfault in an FMU would; ``kill`` makes the process SIGKILL
itself (as the kernel's OOM killer would); ``kill_once`` does so only the first time the case runs
(a marker file in ``$KAPLAN_FAKE_MARKERS`` remembers it), so that its retry succeeds; the case
whose ``a`` equals ``slow_once_a`` sleeps 60 s the first time it runs only; ``break_setup_a``: the
case with that ``a`` makes every later runner fail to start, then kills its process (unless the
marker ``setup-broken-once`` says it did so already); ``log``
appends ``a`` to ``$KAPLAN_FAKE_MARKERS/runs.log`` when a case has finished.
"""
from __future__ import annotations

import ctypes
import os
import signal
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kaplantools.simulation.trajectories import Trajectories
from kaplantools.sweep.runners import CaseFailure


SETUP_BROKEN = "setup-broken"


@dataclass(frozen=True)
class FakeFactory:
    def create(self, workdir: Path) -> "FakeRunner":
        markers = os.environ.get("KAPLAN_FAKE_MARKERS")
        if markers and (Path(markers) / SETUP_BROKEN).exists():
            raise RuntimeError("the fake back end cannot start any more")
        return FakeRunner()


class FakeRunner:
    def __init__(self) -> None:
        self._libc = ctypes.CDLL(None)

    def run(self, parameters: Mapping[str, float]) -> Trajectories:
        a = parameters["a"]
        if parameters.get("crash"):
            os._exit(3)
        if parameters.get("kill"):
            os.kill(os.getpid(), signal.SIGKILL)
        if parameters.get("kill_once"):
            marker = Path(os.environ["KAPLAN_FAKE_MARKERS"]) / f"killed-{a!r}"
            if not marker.exists():
                marker.touch()
                os.kill(os.getpid(), signal.SIGKILL)
        if parameters.get("break_setup_a") == a:
            markers = Path(os.environ["KAPLAN_FAKE_MARKERS"])
            if not (markers / f"{SETUP_BROKEN}-once").exists():
                (markers / SETUP_BROKEN).touch()
                os.kill(os.getpid(), signal.SIGKILL)
        if parameters.get("slow_once_a") == a:
            marker = Path(os.environ["KAPLAN_FAKE_MARKERS"]) / f"slow-{a!r}"
            if not marker.exists():
                marker.touch()
                self._libc.usleep(60_000_000)
        if parameters.get("sleep"):
            self._libc.usleep(int(parameters["sleep"] * 1e6))
        if a < 0:
            raise CaseFailure(f"negative a = {a}")
        if parameters.get("log"):
            fd = os.open(Path(os.environ["KAPLAN_FAKE_MARKERS"]) / "runs.log", os.O_WRONLY | os.O_APPEND | os.O_CREAT)
            try:
                os.write(fd, f"{a!r}\n".encode())
            finally:
                os.close(fd)
        t = np.linspace(0.0, 10.0, 11)
        return Trajectories(t, {"y": a * t})


@dataclass(frozen=True)
class FakeFmuFactory:
    """The fake back end with an ``fmu_path``: the Dask route ships that file to its workers as it ships an FMU."""

    fmu_path: Path

    def create(self, workdir: Path) -> FakeRunner:
        if not Path(self.fmu_path).read_bytes():  # the worker's copy of the shipped file
            raise RuntimeError(f"{self.fmu_path} is empty")
        return FakeRunner()


def kaplan_folders_of_this_worker(dask_worker) -> list[str]:
    """The sweep's folders in this Dask worker's own folder (``client.run`` passes ``dask_worker``)."""
    return sorted(p.name for p in Path(dask_worker.local_directory).glob("kaplan-*"))
