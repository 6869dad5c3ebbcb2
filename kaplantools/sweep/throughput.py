"""Throughput of the sweep loops side by side: the lean Python loop and the compiled loop, against the floor.

The floor of a run is what the model itself costs: its right-hand-side evaluations (CVODE's
own calls plus those of its difference-quotient Jacobian, counted by CVODE) times the cost of
one evaluation measured from C, plus the event-indicator evaluations times theirs. The output
points add one full evaluation each (every variable, for the outputs that are not states);
that figure is given next to it.
"""
from __future__ import annotations

import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from kaplantools.benchmark import time_sweep
from kaplantools.sweep.compiled import COUNTERS, CompiledRunner
from kaplantools.sweep.runners import FmuRunnerFactory
from kaplantools.sweep.spec import random_cases

OUTPUTS: tuple[str, ...] = ("dam.h", "penstock.Q", "turbine.M_in")


def floor(fmu: Path, cases: Sequence[dict[str, float]], stop_time: float, interval: float,
          outputs: Sequence[str] = OUTPUTS) -> dict[str, Any]:
    """Solver counters per run and the model's own cost per run (the floor), measured from C."""
    with tempfile.TemporaryDirectory(prefix="kaplan-floor-") as tmp:
        runner = CompiledRunner(fmu, Path(tmp), stop_time, interval, outputs, None)
        try:
            start = time.perf_counter()
            result, _ = runner.run_chunk(cases)
            serial_s = time.perf_counter() - start
            calls = runner.time_calls()
        finally:
            runner.close()
    n = len(cases)
    per_run = {name: float(result.counts[:, k].sum()) / n for k, name in enumerate(COUNTERS)}
    rhs_evaluations = per_run["rhs"] + per_run["rhs_jacobian"]
    floor_s = rhs_evaluations * calls["rhs_s"] + per_run["root_functions"] * calls["event_indicators_s"]
    points = int(round(stop_time / interval)) + 1
    return {
        "per_run": per_run,
        "cost_per_call": calls,
        "rhs_evaluations_per_run": rhs_evaluations,
        "floor_per_run_s": floor_s,
        "output_points": points,
        "floor_with_outputs_per_run_s": floor_s + points * calls["outputs_s"],
        "compiled_serial_per_run_s": serial_s / n,
        "failed_rows": sum(isinstance(o, str) for o in result.outcomes),
    }


def bench_loops(fmu: Path, n_cases: int, workers: Sequence[int], repeats: int, ranges: dict[str, list[float]],
                stop_time: float = 200000.0, interval: float = 1000.0,
                drivers: Sequence[str] = ("lean", "compiled")) -> dict[str, Any]:
    """Runs/s of an ``n_cases`` sweep per driver and worker count, the speed-ups and the floor."""
    if not fmu.is_file():
        return {"unavailable": f"no FMU at {fmu}"}
    cases = random_cases(n_cases, ranges, seed=1)
    result: dict[str, Any] = {"cases": n_cases, "stop_time": stop_time, "output_interval": interval,
                              "outputs": list(OUTPUTS)}
    for driver in drivers:
        factory = FmuRunnerFactory(fmu, stop_time, interval, OUTPUTS, None, driver)
        for count in workers:
            result[f"{driver}_workers_{count}"] = time_sweep(factory, cases, OUTPUTS, stop_time, count, repeats)
    if "lean" in drivers and "compiled" in drivers:
        result["speedup"] = {f"workers_{count}": result[f"lean_workers_{count}"]["median_s"]
                             / result[f"compiled_workers_{count}"]["median_s"] for count in workers}
    result["floor"] = floor(fmu, cases, stop_time, interval)
    return result


def format_rows(section: dict[str, Any]) -> list[tuple[str, str]]:
    """Table rows of :func:`bench_loops`."""
    if "unavailable" in section:
        return [("sweep loops", f"n/a ({section['unavailable']})")]
    n = section["cases"]
    rows: list[tuple[str, str]] = []
    for key, value in section.items():
        if "_workers_" in key:
            driver, _, count = key.partition("_workers_")
            rows.append((f"sweep {n} cases, {driver} loop, {count} worker(s)",
                         f"{value['median_s']:.2f} s = {value['runs_per_s']:.0f} runs/s "
                         f"({value['failed_rows']} failed rows)"))
    for key, value in section.get("speedup", {}).items():
        rows.append((f"compiled / lean loop, {key.split('_')[1]} worker(s)", f"{value:.1f}x"))
    fl = section["floor"]
    calls = fl["cost_per_call"]
    rows += [
        ("per run: compiled loop, 1 process", f"{fl['compiled_serial_per_run_s'] * 1e3:.3f} ms"),
        ("per run: floor (RHS evaluations x cost)",
         f"{fl['floor_per_run_s'] * 1e3:.3f} ms ({fl['rhs_evaluations_per_run']:.0f} RHS x "
         f"{calls['rhs_s'] * 1e6:.2f} us + {fl['per_run']['root_functions']:.0f} indicators x "
         f"{calls['event_indicators_s'] * 1e6:.3f} us)"),
        ("per run: floor with the output points",
         f"{fl['floor_with_outputs_per_run_s'] * 1e3:.3f} ms (+ {fl['output_points']} x "
         f"{calls['outputs_s'] * 1e6:.2f} us)"),
    ]
    return rows
