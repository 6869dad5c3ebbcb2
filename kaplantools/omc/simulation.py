"""Simulate examples in omc (``simulate``, its default DASSL, the class's experiment annotation)."""
from __future__ import annotations

import csv
import re
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..paths import LIBRARY_PACKAGE
from ..simulation.trajectories import Trajectories
from .messages import OmcMessage, parse_messages, problems
from .runner import run_script
from .values import Record, parse_value


class OmcSimulationError(RuntimeError):
    """omc could not build or run a model."""


@dataclass(frozen=True)
class OmcSimulation:
    """One omc simulation: the result trajectories, omc's timings [s] and messages."""

    trajectories: Trajectories
    timings: dict[str, float]  # timeFrontend, ..., timeCompile, timeSimulation, timeTotal
    messages: tuple[OmcMessage, ...]
    log: str  # the simulation runtime's own messages

    @property
    def total_seconds(self) -> float:
        return self.timings["timeTotal"]


def simulate_models(models: Sequence[str], workdir: Path, library: Path = LIBRARY_PACKAGE,
                    omc: Path | None = None, tolerances: Sequence[float | None] = (None,),
                    reuse_build: bool = False) -> dict[tuple[str, float | None], OmcSimulation]:
    """Simulate every model at every tolerance in one omc process, keyed (model, tolerance).

    Tolerance None keeps the experiment annotation's; any other value overrides only the tolerance.
    ``reuse_build``: omc compiles each model once, at the first tolerance, and runs that executable again
    for the others with its setup file's tolerance changed (what ``simulate(..., tolerance=)`` writes
    there; the results are the same to the bit, tests/test_omc_simulate.py). The reruns' timings are then
    their own run times, and their messages are the runtime's only (no translation took place).
    Raises OmcSimulationError naming the model that failed.
    """
    if reuse_build and None in tolerances[1:]:
        raise ValueError("simulate_models(reuse_build=True): only the first tolerance may be None "
                         f"(the experiment's), got tolerances={list(tolerances)}")
    compiled = tolerances[:1] if reuse_build else tolerances
    statements = []
    for model in models:
        for i, tol in enumerate(compiled):
            extra = "" if tol is None else f", tolerance={tol!r}"
            statements.append((f"simulate{i}:{model}",
                               f'simulate({model}, outputFormat="csv", fileNamePrefix="{model}_{i}"{extra})'))
    workdir = Path(workdir)
    replies = run_script(statements, workdir, library, omc=omc)
    out = {}
    for model, (i, tol) in ((m, it) for m in models for it in enumerate(compiled)):
        reply = replies[f"simulate{i}:{model}"]
        record = parse_value(reply.value)
        messages = tuple(parse_messages(reply.messages))
        if not isinstance(record, Record) or not record.named.get("resultFile"):
            log = record.named.get("messages", "") if isinstance(record, Record) else reply.value
            raise OmcSimulationError(f"omc could not simulate {model}: {log}\n" + "\n".join(map(str, problems(list(messages)))))
        timings = {k: float(v) for k, v in record.named.items() if k.startswith("time")}
        out[(model, tol)] = OmcSimulation(read_csv(Path(record["resultFile"]), model), timings, messages,
                                   record.named.get("messages", ""))
    if reuse_build:
        for model in models:
            for j, tol in enumerate(tolerances[1:], start=1):
                out[(model, tol)] = rerun(workdir, f"{model}_0", f"{model}_{j}", float(tol), model)
    return out


_TOLERANCE = re.compile(r'(<DefaultExperiment\b[^>]*?\btolerance\s*=\s*")[^"]*(")', re.DOTALL)


def rerun(workdir: Path, prefix: str, new_prefix: str, tolerance: float, model: str = "",
          timeout: float = 1800.0) -> OmcSimulation:
    """Run omc's executable ``prefix`` (in ``workdir``) again at another ``tolerance``: a copy of its setup
    file ``<prefix>_init.xml`` with that tolerance, results in ``<new_prefix>_res.csv``."""
    workdir = Path(workdir)
    setup = workdir / f"{prefix}_init.xml"
    text, found = _TOLERANCE.subn(lambda m: f"{m.group(1)}{tolerance!r}{m.group(2)}", setup.read_text())
    if found != 1:
        raise OmcSimulationError(f"{setup}: no tolerance in its DefaultExperiment to change ({model})")
    new_setup = workdir / f"{new_prefix}_init.xml"
    new_setup.write_text(text)
    result = workdir / f"{new_prefix}_res.csv"
    t0 = time.perf_counter()
    done = subprocess.run([str(workdir / prefix), f"-f={new_setup.name}", f"-r={result.name}"], cwd=workdir,
                          capture_output=True, text=True, timeout=timeout)
    seconds = time.perf_counter() - t0
    log = done.stdout + done.stderr
    if done.returncode != 0 or "The simulation finished successfully" not in log or not result.is_file():
        raise OmcSimulationError(f"omc's executable of {model} failed at tolerance {tolerance!r} "
                                 f"(exit status {done.returncode}):\n{log[-3000:]}")
    return OmcSimulation(read_csv(result, model), {"timeSimulation": seconds, "timeTotal": seconds}, (), log)


def read_csv(path: Path, model: str = "") -> Trajectories:
    """omc's CSV result: a header of quoted names, one row per output point."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    values = {name: data[:, i] for i, name in enumerate(header) if name != "time"}
    return Trajectories(data[:, header.index("time")], values, model)
