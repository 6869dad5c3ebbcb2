"""Simulate examples in omc (``simulate``, its default DASSL, the class's experiment annotation)."""
from __future__ import annotations

import csv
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
                    ) -> dict[tuple[str, float | None], OmcSimulation]:
    """Simulate every model at every tolerance in one omc process, keyed (model, tolerance).

    Tolerance None keeps the experiment annotation's; any other value overrides only the tolerance.
    Raises OmcSimulationError naming the model that failed.
    """
    statements = []
    for model in models:
        for i, tol in enumerate(tolerances):
            extra = "" if tol is None else f", tolerance={tol!r}"
            statements.append((f"simulate{i}:{model}",
                               f'simulate({model}, outputFormat="csv", fileNamePrefix="{model}_{i}"{extra})'))
    replies = run_script(statements, Path(workdir), library, omc=omc)
    out = {}
    for model, (i, tol) in ((m, it) for m in models for it in enumerate(tolerances)):
        reply = replies[f"simulate{i}:{model}"]
        record = parse_value(reply.value)
        messages = tuple(parse_messages(reply.messages))
        if not isinstance(record, Record) or not record.named.get("resultFile"):
            log = record.named.get("messages", "") if isinstance(record, Record) else reply.value
            raise OmcSimulationError(f"omc could not simulate {model}: {log}\n" + "\n".join(map(str, problems(list(messages)))))
        timings = {k: float(v) for k, v in record.named.items() if k.startswith("time")}
        out[(model, tol)] = OmcSimulation(read_csv(Path(record["resultFile"]), model), timings, messages,
                                   record.named.get("messages", ""))
    return out


def read_csv(path: Path, model: str = "") -> Trajectories:
    """omc's CSV result: a header of quoted names, one row per output point."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    values = {name: data[:, i] for i, name in enumerate(header) if name != "time"}
    return Trajectories(data[:, header.index("time")], values, model)
