"""The river section of scripts/benchmark.py: reaches and the two-plant cascade in the compiled loop, next to omc.

Two benches over two days at a 60 s output interval (the issue's setting), each written into a Modelica
file of its own outside the library (a class extending a library example with that experiment) and built
on both routes from the same file:

- ``RiverReach50``: FloodWaveReach with its reach cut into 50 cells (the 30 km reach, 600 m cells);
- ``RiverCascade``: CascadeOfTwoPlants with feedforward (8 cells on 15 km).

A run is the compiled sweep loop (Model Exchange, CVODE) on the project's FMU, against omc's
``buildModel`` executable (dassl, result file) of the same class, taken in turn so that a drift of the
shared machine's speed acts on both alike; each figure is the median of ``repeats`` runs. Build times
are recorded once.
"""
from __future__ import annotations

import os
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

STOP_TIME = 2 * 86400.0
INTERVAL = 60.0
#: Targets of the issue, wall-clock seconds of one run in the compiled loop.
TARGETS = {"RiverReach50": 1.0, "RiverCascade": 3.0}
#: Stations of the 50-cell reach (faces and cells nearest to 10 and 20 km at 600 m cells).
SOURCE = """
package RiverBench
  model RiverReach50 "FloodWaveReach on 50 cells over two days"
    extends KaplanHydro.Examples.FloodWaveReach(N=50, face_10km=18, face_20km=34, cell_10km=17, cell_20km=34);
    annotation (experiment(StopTime={stop}, Interval={interval}, Tolerance=1e-06));
  end RiverReach50;
  model RiverCascade "CascadeOfTwoPlants over two days"
    extends KaplanHydro.Examples.CascadeOfTwoPlants;
    annotation (experiment(StopTime={stop}, Interval={interval}, Tolerance=1e-06));
  end RiverCascade;
end RiverBench;
"""
OUTPUTS = {"RiverReach50": ["Q_30km", "pond.z", "weir.Q"],
           "RiverCascade": ["dz_lower", "lowerPlant.Q", "upperPlant.Q"]}


def bench_river(fmu_dir: Path, repeats: int, omc: Path | None,
                log: Callable[[str], None] = lambda _msg: None,
                models: Sequence[str] = tuple(OUTPUTS)) -> dict[str, Any]:
    """Per bench (``models``, a subset of OUTPUTS' keys): build seconds of both routes, the compiled loop's and
    omc's run seconds (median), the ratio."""
    from kaplantools.fmu.user_model import build_user_fmu
    from kaplantools.sweep.compiled import CompiledRunner

    if repeats < 1:
        raise ValueError(f"river benchmark: repeats must be at least 1, got {repeats}")
    unknown = [m for m in models if m not in OUTPUTS]
    if unknown or not models:
        raise ValueError(f"river benchmark: unknown or no bench(es) {list(models)}; known are {list(OUTPUTS)}")
    out: dict[str, Any] = {"stop_time_s": STOP_TIME, "interval_s": INTERVAL, "repeats": repeats,
                           "driver": "compiled loop (ME, CVODE)", "targets_s": TARGETS,
                           "load_before": os.getloadavg()[0], "models": {}}
    with tempfile.TemporaryDirectory(prefix="river_bench_") as tmp:
        source = Path(tmp) / "RiverBench.mo"
        source.write_text(SOURCE.format(stop=STOP_TIME, interval=INTERVAL), encoding="utf-8")
        executables = {}
        if omc is not None:
            from kaplantools.omc.executable import build_executables

            log("omc buildModel of the river benches")
            executables = build_executables([f"RiverBench.{m}" for m in models], Path(tmp) / "omc", omc=omc,
                                            files=[source])
        for model in models:
            outputs = OUTPUTS[model]
            log(f"{model}: FMU build")
            t0 = time.perf_counter()
            fmu = build_user_fmu(source, f"RiverBench.{model}", Path(fmu_dir) / "river_bench")
            build_s = time.perf_counter() - t0
            runner = CompiledRunner(fmu, Path(tmp) / "compiled" / model, STOP_TIME, INTERVAL, outputs, 1e-6)
            compiled, omc_s = [], []
            log(f"{model}: {repeats} runs each")
            for _ in range(repeats):
                if executables:
                    omc_s.append(executables[f"RiverBench.{model}"].run())
                t0 = time.perf_counter()
                runner.run_chunk([{}])
                compiled.append(time.perf_counter() - t0)
            runner.close()
            row: dict[str, Any] = {"fmu_build_s": build_s, "compiled_s": statistics.median(compiled),
                                   "compiled_all_s": compiled, "target_s": TARGETS[model]}
            row["target_met"] = row["compiled_s"] <= TARGETS[model]
            if executables:
                row.update({"omc_s": statistics.median(omc_s), "omc_all_s": omc_s,
                            "omc_build_s": executables[f"RiverBench.{model}"].build_seconds,
                            "ratio": row["compiled_s"] / statistics.median(omc_s)})
            out["models"][model] = row
    out["load_after"] = os.getloadavg()[0]
    return out


def format_river_rows(section: dict[str, Any]) -> list[tuple[str, str]]:
    rows = []
    for model, r in section.get("models", {}).items():
        omc = (f"; omc executable {r['omc_s']:.3f} s (ratio {r['ratio']:.2f}), omc build {r['omc_build_s']:.0f} s"
               if "omc_s" in r else "; omc not available")
        rows.append((f"{model}, 2 days / 60 s: compiled loop",
                     f"{r['compiled_s']:.3f} s (target {r['target_s']:g} s: {'met' if r['target_met'] else 'MISSED'})"
                     f"{omc}; FMU build {r['fmu_build_s']:.0f} s"))
    if "models" in section:
        rows.append(("river benches: load average before / after",
                     f"{section['load_before']:.1f} / {section['load_after']:.1f}"))
    return rows


#: The issue's target for the year study: 1000 one-year scenarios on 2 workers in under 15 minutes.
YEAR_TARGET = {"scenarios": 1000, "workers": 2, "seconds": 900.0}


def bench_cascade_year(fmu_dir: Path, counts: Sequence[int], workers: int = 2,
                       log: Callable[[str], None] = lambda _msg: None) -> list[dict[str, Any]]:
    """Per scenario count: the whole year study of ThreePlantCascadeYear (kaplantools.river.cascade_year) on
    ``workers`` processes, one run each: wall clock (pool start-up and table included) and the CPU time of
    this process and its workers (getrusage, the workers reaped when the pool closes), per scenario."""
    import resource

    from kaplantools.river.cascade_year import CascadeYearSetup, run_cascade_year

    if any(n < 1 for n in counts):
        raise ValueError(f"river benchmark: a scenario count must be at least 1, got {list(counts)}")
    out = []
    for count in counts:
        log(f"year study of the three-plant cascade, {count} scenarios on {workers} workers")
        load = os.getloadavg()[0]
        with tempfile.TemporaryDirectory(prefix="river_year_") as tmp:
            before = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
            t0 = time.perf_counter()
            outcome = run_cascade_year(CascadeYearSetup(scenarios=count), Path(tmp) / "rows.csv", Path(fmu_dir),
                                       workers=workers)
            seconds = time.perf_counter() - t0
            after = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
        cpu = sum((a.ru_utime + a.ru_stime) - (b.ru_utime + b.ru_stime) for a, b in zip(after, before))
        row: dict[str, Any] = {"scenarios": count, "workers": workers, "seconds": seconds, "cpu_s": cpu,
                               "cpu_per_scenario_s": cpu / count, "rows": outcome.rows, "failed": outcome.failed,
                               "driver": "lean (inflow series on the input)", "load_before": load,
                               "load_after": os.getloadavg()[0]}
        if count == YEAR_TARGET["scenarios"] and workers == YEAR_TARGET["workers"]:
            row["target_s"] = YEAR_TARGET["seconds"]
            row["target_met"] = seconds < YEAR_TARGET["seconds"] and outcome.failed == 0
        out.append(row)
    return out


def format_year_rows(rows: Sequence[dict[str, Any]]) -> list[tuple[str, str]]:
    out = []
    for y in rows:
        target = (f"; target {y['target_s']:g} s: {'met' if y['target_met'] else 'MISSED'}" if "target_s" in y
                  else "")
        out.append((f"year study, three-plant cascade, {y['scenarios']} scenarios on {y['workers']} workers",
                    f"{y['seconds']:.1f} s wall, {y.get('cpu_per_scenario_s', float('nan')):.3f} s CPU per scenario, "
                    f"{y.get('failed', 0)} failed{target} (load {y['load_before']:.1f} / {y['load_after']:.1f})"))
    return out
