"""Parameter sweeps: run one model over many cases, serially or over the cores, one row per case.

The cases are sent to the worker processes of a :class:`~kaplantools.sweep.pool.WorkerPool`,
each of which builds its simulation back end once (for an FMU: unzip it and read its model
description). A case that fails, for whatever reason, becomes a row with ``status = "failed"``
and the reason, also a case that kills its worker (it is run once more on a fresh one first);
the sweep itself only raises for errors of the set-up (no FMU, bad spec).
Rows come back in case order, so a parallel sweep's table equals a serial one's.
Sweeps written to a file as they run, with a lock, interrupts and resume: :mod:`.stream`.
"""
from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from kaplantools.library import short_name
from kaplantools.paths import DEFAULT_FMU_DIR
from kaplantools.sweep.runners import (
    CaseFailure,
    CaseRunner,
    FmuRunnerFactory,
    NativeRunnerFactory,
    RunnerFactory,
    resolve_driver,
    summarise,
)
from kaplantools.sweep.spec import Case, SweepSpec

OK = "ok"
FAILED = "failed"


@dataclass(frozen=True)
class CaseRow:
    """Outcome of one case."""

    index: int
    parameters: Case
    status: str
    error: str = ""
    results: dict[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == OK


ProgressCallback = Callable[[int, int, int], None]
"""Called as ``progress(done, total, failed)`` after every finished chunk."""


def run_case(runner: CaseRunner, index: int, case: Case, outputs: Sequence[str], stop_time: float) -> CaseRow:
    """One case as a row; every exception of the back end becomes a failed row."""
    try:
        traj = runner.run(case)
        results = summarise(traj, outputs, stop_time)
        # Runners of plant studies add indicators (energy, hours below a level) to the statistics.
        indicators = getattr(runner, "indicators", None)
        if indicators is not None:
            results.update(indicators(traj))
    except CaseFailure as failure:
        return CaseRow(index, dict(case), FAILED, str(failure) or "unknown failure")
    except Exception as error:  # a back-end bug must cost one row, not the sweep
        return CaseRow(index, dict(case), FAILED, f"{type(error).__name__}: {error}")
    return CaseRow(index, dict(case), OK, "", results)


def run_chunk_rows(runner: CaseRunner, chunk: Sequence[tuple[int, Case]], outputs: Sequence[str],
                   stop_time: float) -> list[CaseRow]:
    """Rows of ``(index, case)`` pairs: case by case, or in one call where the runner takes a whole chunk.

    A runner with ``summarise_cases(cases)`` (the compiled loop) returns per case either the
    summary row or the failure reason; its outputs and horizon are those it was built with.
    """
    batch = getattr(runner, "summarise_cases", None)
    if batch is None:
        return [run_case(runner, i, case, outputs, stop_time) for i, case in chunk]
    try:
        outcomes = batch([case for _, case in chunk])
    except Exception as error:  # as in run_case: a back-end bug costs rows, not the sweep
        return [CaseRow(i, dict(case), FAILED, f"{type(error).__name__}: {error}") for i, case in chunk]
    return [CaseRow(i, dict(case), OK, "", outcome) if isinstance(outcome, dict)
            else CaseRow(i, dict(case), FAILED, outcome) for (i, case), outcome in zip(chunk, outcomes)]


#: Cases per call of a chunk-taking runner in a serial sweep; progress is reported in between.
SERIAL_BLOCK = 64


class SweepSetupError(RuntimeError):
    """The back end could not be set up (e.g. the FMU is missing or lacks an output)."""


def _chunks(cases: Sequence[Case], size: int) -> Iterator[list[tuple[int, Case]]]:
    indexed = list(enumerate(cases))
    for start in range(0, len(indexed), size):
        yield indexed[start:start + size]


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def run_cases(
    factory: RunnerFactory,
    cases: Sequence[Case],
    outputs: Sequence[str],
    stop_time: float,
    workers: int = 1,
    progress: ProgressCallback | None = None,
    chunk_size: int | None = None,
) -> list[CaseRow]:
    """Rows of all ``cases`` in case order; ``workers = 1`` runs in this process."""
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    total = len(cases)
    with tempfile.TemporaryDirectory(prefix="kaplan-sweep-") as tmp:
        workdir = Path(tmp)
        if workers == 1:
            return _run_serial(factory, cases, outputs, stop_time, workdir, progress)
        # Small chunks keep the cores busy to the end; many chunks per worker keep the
        # per-task pickling overhead small against the runs themselves.
        size = chunk_size or max(1, min(16, total // (4 * workers)))
        return _run_parallel(factory, cases, outputs, stop_time, workdir, workers, size, progress)


def _run_serial(factory: RunnerFactory, cases: Sequence[Case], outputs: Sequence[str], stop_time: float,
                workdir: Path, progress: ProgressCallback | None) -> list[CaseRow]:
    try:
        runner = factory.create(workdir)
    except Exception as error:
        raise SweepSetupError(f"{type(error).__name__}: {error}") from error
    rows: list[CaseRow] = []
    failed = 0
    block = SERIAL_BLOCK if hasattr(runner, "summarise_cases") else 1
    try:
        for chunk in _chunks(cases, block):
            chunk_rows = run_chunk_rows(runner, chunk, outputs, stop_time)
            rows.extend(chunk_rows)
            failed += sum(not row.ok for row in chunk_rows)
            if progress:
                progress(len(rows), len(cases), failed)
    finally:
        close = getattr(runner, "close", None)
        if close is not None:
            close()
    return rows


def _run_parallel(factory: RunnerFactory, cases: Sequence[Case], outputs: Sequence[str], stop_time: float,
                  workdir: Path, workers: int, size: int, progress: ProgressCallback | None) -> list[CaseRow]:
    from kaplantools.sweep.pool import WorkerPool  # the pool's children import this module

    rows: dict[int, CaseRow] = {}
    failed = 0

    def collect(row: CaseRow) -> None:
        nonlocal failed
        rows[row.index] = row
        failed += not row.ok
        if progress:
            progress(len(rows), len(cases), failed)

    WorkerPool(factory, outputs, stop_time, workers, workdir, chunk_size=size).run(enumerate(cases), collect)
    return [rows[i] for i in range(len(cases))]


def factory_for(spec: SweepSpec, backend: str = "fmu", fmu_dir: Path = DEFAULT_FMU_DIR,
                driver: str = "auto") -> RunnerFactory:
    """The runner factory of a spec: ``"fmu"`` (``<fmu_dir>/<Model>.fmu``, run by ``driver``; "auto": the
    compiled loop where it can run, else the lean loop, see :func:`.runners.resolve_driver`) or ``"native"``."""
    if backend == "fmu":
        path = fmu_dir / f"{short_name(spec.qualified_model)}.fmu"
        if not path.is_file():
            raise FileNotFoundError(f"no FMU for {spec.qualified_model} at {path}; build it first")
        _check_variables(spec, path)
        if spec.inflow is not None or spec.indicators is not None:
            from kaplantools.sweep.inflow import InflowRunnerFactory

            return InflowRunnerFactory(path, spec.stop_time, spec.output_interval, spec.outputs,
                                       spec.relative_tolerance, spec.inflow, spec.indicators)
        return FmuRunnerFactory(path, spec.stop_time, spec.output_interval, spec.outputs, spec.relative_tolerance,
                                resolve_driver(driver, path)[0])
    if backend == "native":
        if spec.inflow is not None or spec.indicators is not None:
            raise ValueError("inflow scenarios and indicators run on the FMU back end only")
        return NativeRunnerFactory(spec.qualified_model, spec.stop_time, spec.output_interval, spec.outputs,
                                   spec.relative_tolerance)
    raise ValueError(f"unknown backend {backend!r}; use 'fmu' or 'native'")


def _check_variables(spec: SweepSpec, fmu: Path) -> None:
    """SweepSetupError naming the spec's parameters and outputs that the FMU lacks or cannot take.

    Checked once here, before any worker starts: a misspelt name, or a parameter the FMU fixes
    at build time (a structural parameter, a constant) or computes (a calculated parameter),
    would otherwise fail every case with the same message and leave a table of nothing but failures.
    Settable before initialisation, as the drivers set case values: an input, or a variable that
    is not constant and has ``initial`` exact or approx (fmpy's rule; parameters with variability
    fixed or tunable, and start values of states).
    """
    from fmpy import read_model_description

    try:
        variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    except Exception as error:  # a damaged zip, bad XML, or fmpy's plain Exception for an invalid one
        raise SweepSetupError(f"{fmu}: cannot read the model description: {error}") from error
    # inflow.* case values set the inflow series, not model variables.
    parameters = [n for n in spec.parameter_names if not n.startswith("inflow.")]
    names = parameters + list(spec.outputs)
    if spec.inflow is not None:
        names.append(spec.inflow.input)
    if spec.indicators is not None:
        names += spec.indicators.variables
    unknown = [n for n in dict.fromkeys(names) if n not in variables]
    if unknown:
        raise SweepSetupError(f"{spec.qualified_model} ({fmu.name}) has no variable(s) {unknown}")
    refused = [f"{n} ({_why_not_settable(variables[n])})" for n in parameters if _why_not_settable(variables[n])]
    if refused:
        raise SweepSetupError(f"{spec.qualified_model} ({fmu.name}): cannot vary {', '.join(refused)}; a sweep "
                              f"sets parameters (causality parameter, variability fixed or tunable), inputs and "
                              f"start values only")


def _why_not_settable(variable) -> str:
    """Why a case cannot set ``variable`` (empty when it can)."""
    if variable.causality == "input":
        return ""
    if variable.variability == "constant":
        return "a structural parameter or constant, fixed when the FMU was built"
    if variable.causality == "calculatedParameter":
        return "a calculated parameter, computed from other parameters"
    if variable.initial not in ("exact", "approx"):
        return f"computed by the model (causality {variable.causality}, initial {variable.initial})"
    return ""


def run_sweep(spec: SweepSpec, workers: int = 1, backend: str = "fmu", fmu_dir: Path = DEFAULT_FMU_DIR,
              progress: ProgressCallback | None = None, driver: str = "auto") -> list[CaseRow]:
    """All cases of ``spec`` as rows, in case order."""
    factory = factory_for(spec, backend, fmu_dir, driver)
    return run_cases(factory, spec.cases, spec.outputs, spec.stop_time, workers, progress)
