"""Performance measurements of the FMU route against rumoca's native simulator, on this machine.

Every figure is the median of ``repeats`` wall-clock measurements
(:func:`time.perf_counter`). The sections:

1. one OpenLoopPlant run (200 000 s, 100 s output interval): FMU in fmpy vs
   rumoca native, and their ratio;
2. the same for DamLevelControl over one day (86 400 s);
3. sweep throughput (runs/s) for 200 random cases on 1 core and on all cores,
   and the wall time of a 1000-case sweep on all cores;
4. the time to build every example FMU;
5. the FMU run time against the simulated horizon and the number of output points;
6. the waterway: WaterHammer (N = 20, 10 s) and GateStepElastic, FMU vs native.
7. Co-Simulation with the explicit and the implicit integrator on a stiff test
   model and on OpenLoopPlant (:mod:`kaplantools.cosim_benchmark`).
8. the 1000-case sweep with the lean Python loop and the compiled loop on 1 and 2 workers,
   the speed-up, and the floor (RHS evaluations x cost per evaluation, measured from C).
9. the 1000-case sweep on a dask LocalCluster of 2 workers (runs/s), and the peak memory
   (RSS) of client and workers for sweeps of 10^3, 10^4, 10^5 cheap cases
   (:mod:`kaplantools.sweep.dask_benchmark`).
10. river (asked for by name): a 50-cell reach and the two-plant cascade over two days at 60 s output in
   the compiled loop next to omc's executable (:mod:`kaplantools.river.benchmark`), and the year study
   of the three-plant cascade for the given scenario counts on 2 workers, its wall clock and CPU time per
   scenario (:func:`kaplantools.river.benchmark.bench_cascade_year`).

A section whose prerequisite is missing (an FMU that does not build, a model
that does not exist) is recorded with the reason instead of numbers.
"""
from __future__ import annotations

import os
import platform
import statistics
import tempfile
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from kaplantools.library import short_name
from kaplantools.sweep.engine import default_workers, run_cases
from kaplantools.sweep.runners import FmuRunner, FmuRunnerFactory
from kaplantools.sweep.spec import random_cases

OPEN_LOOP = "KaplanHydro.Examples.OpenLoopPlant"
DAM_LEVEL_CONTROL = "KaplanHydro.Examples.DamLevelControl"
WATER_HAMMER = "KaplanHydro.Examples.WaterHammer"
GATE_STEP_ELASTIC = "KaplanHydro.Examples.GateStepElastic"

#: Parameter ranges of the throughput sweep: those of the CI robustness sweep (tests/test_sweep.py).
SWEEP_RANGES: dict[str, list[float]] = {
    "source.Q_fixed": [50.0, 600.0],
    "dam.A": [1e4, 1e6],
    "penstock.L": [100.0, 1e5],
    "turbine.r": [1.0, 6.0],
    "gate.delta_fixed": [0.0, 1.3962634015954636],  # 0 to 80 deg
}

#: Project targets of the FMU route, checked in the report, not enforced.
TARGETS = {
    "fmu_speedup_open_loop": 5.0,  # FMU run at least 5x faster than native
    "dam_level_control_day_s": 0.050,  # one simulated day under 50 ms
    "sweep_1000_two_cores_s": 60.0,
    "build_all_s": 60.0,
    "build_one_max_s": 10.0,  # the slowest single example FMU build
    "water_hammer_10s_fmu_s": 0.100,  # 10 s of the N = 20 water hammer under 100 ms
    "compiled_speedup_1000": 10.0,  # compiled loop at least 10x the lean loop's runs/s
    "fcr_one_condition_s": 120.0,  # whole FCR-N + FCR-D (both directions) prequalification, one operating condition
    "fcr_all_conditions_s": 480.0,  # the same in all four operating conditions
}


NOTES = {
    "fmu": "per run, FMU unzipped once beforehand: reset, start values, initialization, simulation, outputs",
    "native": "per run: rumoca compile (a fresh session per run, as kaplantools.simulation.native requires) and simulation",
    "sweep": "whole sweep: worker start-up (spawn), unzipping per worker, all runs, rows back in order",
    "build_all": "kaplantools.fmu.build.build_fmu of every example that builds, one after the other; "
                 "examples that do not build are listed with the error and left out of the time",
    "loops": "1000-case OpenLoopPlant sweep (200 000 s, 200 output points), lean vs compiled loop, pool included",
    "dask_sweep": "cluster already started (start-up timed apart): FMU scatter, case processes, all runs, "
                  "rows streamed in case order into a CSV",
    "fcr": "kaplantools.fcr.prequalification.run_prequalification on the two FCR bench FMUs (built beforehand, "
           "their build time is build_all's), all sine, step and ramp tests on the usable cores, evaluation included",
    "dask_memory": "each case count in a fresh process and cluster; 100 s horizon, 2 output points; "
                   "peak RSS (ru_maxrss) of the client and of the largest worker",
    "river": "benches built from one file on both routes (build times once); runs alternate omc, compiled; "
             "year study: whole streamed sweep on the workers (pool start-up included), one run per scenario "
             "count; CPU of the process and its reaped workers (getrusage)",
}

#: Sections of run_benchmarks, in the order they run.
SECTIONS: tuple[str, ...] = ("build_all", "open_loop", "dam_level_control", "sweep", "pool_startup",
                             "sweep_large", "scaling", "loops", "waterway", "cosim_integrators", "dask", "omc_ratio",
                             "scale", "fcr", "river", "ror")
#: What a run without --section measures: the sections that need omc or build models of up to 1282 states
#: (minutes to hours) are asked for by name; so is river (reach builds of minutes, year studies of many minutes).
DEFAULT_SECTIONS: tuple[str, ...] = tuple(s for s in SECTIONS if s not in ("omc_ratio", "scale", "river", "ror"))


@dataclass(frozen=True)
class BenchmarkConfig:
    fmu_dir: Path
    repeats: int = 5
    sweep_cases: int = 200
    large_sweep_cases: int = 1000
    dask_workers: int = 2
    #: Case counts of the memory measurement; () skips it.
    dask_memory_cases: tuple[int, ...] = (1000, 10000, 100000)
    build: bool = True
    """Build all example FMUs into ``fmu_dir`` (and time it); False reuses what is there."""
    workers: int = field(default_factory=default_workers)
    sections: tuple[str, ...] = DEFAULT_SECTIONS
    """The sections to run (all but omc_ratio and scale by default)."""
    #: Cells N of the WaterHammer models of the scale section.
    scale_ns: tuple[int, ...] = (20, 40, 80, 160, 320, 640)
    #: Largest N of the scale section's Co-Simulation run (None: every N).
    scale_cs_max_n: int | None = None
    #: Scenario counts of the river section's year study (run on 2 workers); () skips it.
    river_scenarios: tuple[int, ...] = (100,)
    #: Benches of the river section (kaplantools.river.benchmark.OUTPUTS' keys); () runs the year study alone.
    river_benches: tuple[str, ...] = ("RiverReach50", "RiverCascade")


def median_time(fn: Callable[[], object], repeats: int) -> dict[str, Any]:
    """Median and spread of ``repeats`` timed calls; no warm-up call, a slow first call shows in max_s."""
    if repeats < 1:
        raise ValueError(f"repeats must be at least 1, got {repeats}")
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return {"median_s": statistics.median(samples), "min_s": min(samples), "max_s": max(samples),
            "repeats": repeats}


def machine_info() -> dict[str, Any]:
    cpu = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "logical_cores": os.cpu_count(), "usable_cores": default_workers(),
            "python": platform.python_version(), "platform": platform.platform()}


def _fmu_path(fmu_dir: Path, model: str) -> Path:
    return fmu_dir / f"{short_name(model)}.fmu"


def bench_build_all(fmu_dir: Path, repeats: int) -> dict[str, Any]:
    """Time building every example FMU into ``fmu_dir``; the last build is left there.

    A first pass finds the examples that do not build (their error is recorded under ``failed``);
    the timed passes build the others, so one unbuildable example does not hide the rest.
    """
    try:
        from kaplantools.fmu.build import build_fmu
    except ImportError as error:
        return {"unavailable": f"FMU build route not importable: {error}"}
    from kaplantools.library import example_models

    models = example_models()
    failed: dict[str, str] = {}
    seconds: dict[str, float] = {}
    for model in models:
        try:
            started = time.perf_counter()
            # Without the FMU cache: the build itself is timed, not a copy of an earlier one.
            build_fmu(model, fmu_dir, cache=False)
            seconds[model] = time.perf_counter() - started
        except Exception as error:  # a build failure is a result to report, not a crash
            failed[model] = f"{type(error).__name__}: {' '.join(str(error).split())}"
    buildable = [m for m in models if m not in failed]
    if not buildable:
        return {"unavailable": "no example builds", "failed": failed}
    timing = median_time(lambda: [build_fmu(m, fmu_dir, cache=False) for m in buildable], repeats)
    timing["fmus"] = sorted(p.name for p in fmu_dir.glob("*.fmu"))
    timing["first_build_s"] = seconds  # one build each, the first pass
    if failed:
        timing["failed"] = failed
    return timing


def bench_single_run(model: str, stop_time: float, interval: float, fmu_dir: Path, repeats: int,
                     outputs: Sequence[str], fmu_unavailable: str | None = None) -> dict[str, Any]:
    """FMU (unzipped once, then ``simulate_fmu`` per run) vs native (compile + simulate per run).

    ``fmu_unavailable`` (e.g. the build error) is reported instead of FMU figures.
    """
    from kaplantools.simulation.native import compile_model, simulate_native

    result: dict[str, Any] = {"model": model, "stop_time": stop_time, "output_interval": interval}
    try:
        result["native"] = median_time(lambda: simulate_native(model, stop_time, interval, outputs=outputs), repeats)
        result["native_compile_only"] = median_time(lambda: compile_model(model), repeats)
    except Exception as error:
        result["native"] = {"unavailable": f"{type(error).__name__}: {error}"}
    path = _fmu_path(fmu_dir, model)
    if fmu_unavailable is not None or not path.is_file():
        result["fmu"] = {"unavailable": fmu_unavailable or f"no FMU at {path}"}
        return result
    with tempfile.TemporaryDirectory(prefix="kaplan-bench-") as tmp:
        # "fmu" is the sweep's default loop; "fmu_simulate_fmu" the same FMU through fmpy.simulate_fmu.
        for key, driver in (("fmu", "lean"), ("fmu_simulate_fmu", "fmpy")):
            runner = FmuRunner(path, Path(tmp) / driver, stop_time, interval, outputs, None, driver)
            result[key] = median_time(lambda: runner.run({}), repeats)
            runner.close()
    if "median_s" in result["native"]:
        result["speedup"] = result["native"]["median_s"] / result["fmu"]["median_s"]
        result["speedup_simulate_fmu"] = result["native"]["median_s"] / result["fmu_simulate_fmu"]["median_s"]
    return result


def bench_sweep(fmu_dir: Path, n_cases: int, workers: Sequence[int], repeats: int,
                stop_time: float = 200000.0, interval: float = 1000.0) -> dict[str, Any]:
    """Runs per second of an ``n_cases`` OpenLoopPlant sweep, pool start-up and unzipping included."""
    path = _fmu_path(fmu_dir, OPEN_LOOP)
    if not path.is_file():
        return {"unavailable": f"no FMU at {path}"}
    outputs = ("dam.h", "penstock.Q", "turbine.M_in")
    factory = FmuRunnerFactory(path, stop_time, interval, outputs)
    cases = random_cases(n_cases, SWEEP_RANGES, seed=1)
    result: dict[str, Any] = {"cases": n_cases, "stop_time": stop_time, "output_interval": interval}
    for count in workers:
        result[f"workers_{count}"] = time_sweep(factory, cases, outputs, stop_time, count, repeats)
    return result


def time_sweep(factory: FmuRunnerFactory, cases: Sequence[Mapping[str, float]], outputs: Sequence[str],
               stop_time: float, workers: int, repeats: int) -> dict[str, Any]:
    """:func:`median_time` of a whole sweep on ``workers``, with its runs/s and failed rows (of the last repeat)."""
    outcome: dict[str, int] = {}

    def sweep() -> None:
        rows = run_cases(factory, cases, outputs, stop_time, workers=workers)
        outcome["failed"] = sum(not r.ok for r in rows)

    timing = median_time(sweep, repeats)
    timing["runs_per_s"] = len(cases) / timing["median_s"]
    timing["failed_rows"] = outcome["failed"]
    return timing


def bench_pool_startup(fmu_dir: Path, workers: int, repeats: int) -> dict[str, Any]:
    """Wall time of a sweep of one short case per worker: process start-up, imports and unzipping."""
    path = _fmu_path(fmu_dir, OPEN_LOOP)
    if not path.is_file():
        return {"unavailable": f"no FMU at {path}"}
    factory = FmuRunnerFactory(path, 100.0, 100.0, ("dam.h",))
    timing = median_time(lambda: run_cases(factory, [{}] * workers, ("dam.h",), 100.0, workers=workers), repeats)
    timing["workers"] = workers
    return timing


def bench_scaling(fmu_dir: Path, repeats: int, base_horizon: float = 200000.0,
                  points: int = 2000) -> dict[str, Any]:
    """FMU run time vs horizon (fixed number of output points) and vs output points (fixed horizon)."""
    path = _fmu_path(fmu_dir, OPEN_LOOP)
    if not path.is_file():
        return {"unavailable": f"no FMU at {path}"}
    outputs = ("dam.h", "penstock.Q", "turbine.M_in")
    horizon_rows, point_rows = [], []
    with tempfile.TemporaryDirectory(prefix="kaplan-bench-") as tmp:
        for factor in (1, 10, 100):
            stop = base_horizon * factor
            runner = FmuRunner(path, Path(tmp) / f"h{factor}", stop, stop / points, outputs, None)
            horizon_rows.append({"horizon_factor": factor, "stop_time": stop, "output_points": points,
                                 **median_time(lambda: runner.run({}), repeats)})
            runner.close()
        for n in (200, 2000, 20000, 200000):
            runner = FmuRunner(path, Path(tmp) / f"p{n}", base_horizon, base_horizon / n, outputs, None)
            point_rows.append({"stop_time": base_horizon, "output_points": n,
                               **median_time(lambda: runner.run({}), repeats)})
            runner.close()
    return {"vs_horizon": horizon_rows, "vs_output_points": point_rows}


def run_benchmarks(config: BenchmarkConfig, log: Callable[[str], None] = lambda _msg: None) -> dict[str, Any]:
    """All sections; ``log`` hears which one is running."""
    results: dict[str, Any] = {"machine": machine_info(), "repeats": config.repeats, "targets": TARGETS,
                               "notes": NOTES}
    config.fmu_dir.mkdir(parents=True, exist_ok=True)
    unknown = set(config.sections) - set(SECTIONS)
    if unknown:
        raise ValueError(f"unknown benchmark section(s) {sorted(unknown)}; known are {list(SECTIONS)}")
    wanted = set(config.sections)
    if config.build and "build_all" in wanted:
        log("building all example FMUs")
        results["build_all"] = bench_build_all(config.fmu_dir, config.repeats)
    if "open_loop" in wanted:
        log("OpenLoopPlant single run")
        results["open_loop"] = bench_single_run(OPEN_LOOP, 200000.0, 100.0, config.fmu_dir, config.repeats,
                                                ("dam.h", "penstock.Q", "turbine.M_in"))
    if "dam_level_control" in wanted:
        log("DamLevelControl single run")
        results["dam_level_control"] = _bench_dam_level_control(config)
    worker_counts = sorted({1, config.workers})
    if "sweep" in wanted:
        log(f"sweep throughput, {config.sweep_cases} cases")
        results["sweep"] = bench_sweep(config.fmu_dir, config.sweep_cases, worker_counts, config.repeats)
    if "pool_startup" in wanted:
        log("worker pool start-up")
        results["pool_startup"] = bench_pool_startup(config.fmu_dir, config.workers, config.repeats)
    if "sweep_large" in wanted:
        log(f"sweep of {config.large_sweep_cases} cases on {config.workers} workers")
        results["sweep_large"] = bench_sweep(config.fmu_dir, config.large_sweep_cases, [config.workers],
                                             config.repeats)
    if "scaling" in wanted:
        log("horizon and output-point scaling")
        results["scaling"] = bench_scaling(config.fmu_dir, config.repeats)
    if "loops" in wanted:
        from kaplantools.sweep.throughput import bench_loops

        log(f"lean vs compiled loop, {config.large_sweep_cases} cases on {worker_counts} workers")
        results["loops"] = bench_loops(_fmu_path(config.fmu_dir, OPEN_LOOP), config.large_sweep_cases,
                                       sorted({1, 2, config.workers}), config.repeats, SWEEP_RANGES)
    if "waterway" in wanted:
        failed = results.get("build_all", {}).get("failed", {})
        for key, model, stop, interval, outputs in (
                ("water_hammer", WATER_HAMMER, 10.0, 0.005, ("penstock.p[20]", "valve.Q")),
                ("gate_step_elastic", GATE_STEP_ELASTIC, 60.0, 0.02, ("penstock.Q", "penstockElastic.Q", "turbineElastic.w"))):
            log(f"{short_name(model)} single run")
            reason = f"FMU build failed: {failed[model]}" if model in failed else None
            results[key] = bench_single_run(model, stop, interval, config.fmu_dir, config.repeats, outputs, reason)
    if "cosim_integrators" in wanted:
        from kaplantools.cosim_benchmark import bench_cosim_integrators

        results["cosim_integrators"] = bench_cosim_integrators(config.fmu_dir, config.repeats, log)
    if "dask" in wanted:
        from kaplantools.sweep.dask_benchmark import bench_dask_memory, bench_dask_sweep

        log(f"sweep of {config.large_sweep_cases} cases on a dask LocalCluster of {config.dask_workers} workers")
        # 1 worker and dask_workers workers: the scaling of the cluster sweep.
        results["dask_sweep"] = {"runs": [
            bench_dask_sweep(_fmu_path(config.fmu_dir, OPEN_LOOP),
                             random_cases(config.large_sweep_cases, SWEEP_RANGES, seed=1),
                             ("dam.h", "penstock.Q", "turbine.M_in"), 200000.0, 1000.0, count, config.repeats)
            for count in sorted({1, config.dask_workers})]}
        if config.dask_memory_cases:
            log(f"peak memory of dask sweeps of {list(config.dask_memory_cases)} cases")
            results["dask_memory"] = bench_dask_memory(_fmu_path(config.fmu_dir, OPEN_LOOP), config.dask_memory_cases,
                                                       config.dask_workers)
    if "omc_ratio" in wanted:
        results["omc_ratio"] = _bench_omc_ratio(config, log)
    if "scale" in wanted:
        from kaplantools.omc.runner import find_omc
        from kaplantools.scale_benchmark import bench_scale

        try:
            omc = find_omc()
        except FileNotFoundError:
            omc = None  # the project's figures alone
        results["scale"] = bench_scale(config.scale_ns, omc, log=log, cs_max_n=config.scale_cs_max_n)
    if "fcr" in wanted:
        log("FCR prequalification, one and all operating conditions")
        results["fcr"] = bench_fcr(config.fmu_dir, config.workers)
    if "river" in wanted:
        results["river"] = _bench_river(config, log)
    if "ror" in wanted:
        results["ror"] = _bench_ror(config, log)
    results["targets_met"] = targets_met(results)
    return results


def _bench_river(config: BenchmarkConfig, log: Callable[[str], None]) -> dict[str, Any]:
    from kaplantools.river.benchmark import bench_cascade_year, bench_river
    from kaplantools.river.cascade_year import MODEL as YEAR_MODEL

    out: dict[str, Any] = {}
    if config.river_benches:
        try:
            from kaplantools.omc.runner import find_omc

            omc = find_omc()
        except FileNotFoundError:
            omc = None  # the compiled loop's figures alone
        out = bench_river(config.fmu_dir, config.repeats, omc, log, models=config.river_benches)
    if config.river_scenarios:
        from kaplantools.fmu.build import build_fmu

        if not _fmu_path(config.fmu_dir, YEAR_MODEL).is_file():
            build_fmu(YEAR_MODEL, config.fmu_dir)
    out["year_study"] = bench_cascade_year(config.fmu_dir, config.river_scenarios, workers=2, log=log)
    return out


def _bench_ror(config: BenchmarkConfig, log: Callable[[str], None]) -> dict[str, Any]:
    from kaplantools.plant.benchmark import bench_ror

    try:
        from kaplantools.omc.runner import find_omc

        omc = find_omc()
    except FileNotFoundError:
        omc = None  # the compiled loop's figures alone
    return bench_ror(config.fmu_dir, config.repeats, omc, log)


def _bench_omc_ratio(config: BenchmarkConfig, log: Callable[[str], None]) -> dict[str, Any]:
    """Needs omc (kaplantools.omc.runner.find_omc) and the example FMUs in fmu_dir."""
    from kaplantools.omc.runner import find_omc
    from kaplantools.omc_ratio import EXAMPLES, bench_omc_ratio

    try:
        omc = find_omc()
    except FileNotFoundError as error:
        return {"unavailable": f"omc is not installed: {error}"}
    missing = [m for m in EXAMPLES if not _fmu_path(config.fmu_dir, m).is_file()]
    if missing:
        return {"unavailable": f"no FMU of {missing} in {config.fmu_dir} (run the build_all section)"}
    return bench_omc_ratio(config.fmu_dir, config.repeats, EXAMPLES, omc, log)
def bench_fcr(fmu_dir: Path, workers: int) -> dict[str, Any]:
    """Wall time of the whole prequalification in one operating condition and in all four (one run each:
    a run is minutes long, and its cases already repeat the same kind of work many times)."""
    from kaplantools.fcr.prequalification import PRODUCTS, FcrTestPlan, default_conditions, run_prequalification

    missing = [m["model"] for m in PRODUCTS.values() if not _fmu_path(fmu_dir, f"KaplanHydro.Examples.FCR.{m['model']}").is_file()]
    if missing:
        return {"unavailable": f"no FMU of {missing} in {fmu_dir}"}
    out: dict[str, Any] = {"workers": workers}
    for key, conditions in (("one_condition", default_conditions()[:1]), ("all_conditions", default_conditions())):
        t0 = time.perf_counter()
        results = run_prequalification(fmu_dir, conditions, FcrTestPlan(), workers=workers)
        out[key] = {"median_s": time.perf_counter() - t0, "conditions": len(conditions),
                    "failed_runs": sum("error" in r for r in results)}
    return out


def _bench_dam_level_control(config: BenchmarkConfig) -> dict[str, Any]:
    from kaplantools.library import example_models

    if DAM_LEVEL_CONTROL not in example_models():
        return {"unavailable": f"{DAM_LEVEL_CONTROL} is not in the library"}
    return bench_single_run(DAM_LEVEL_CONTROL, 86400.0, 100.0, config.fmu_dir, config.repeats,
                            ("dam.h", "penstock.Q", "gate.delta"))


def _median(section: Mapping[str, Any], *keys: str) -> float | None:
    node: Any = section
    for key in keys:
        if not isinstance(node, Mapping) or key not in node:
            return None
        node = node[key]
    return float(node) if isinstance(node, (int, float)) else None


def targets_met(results: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Each target with its measured value and whether it is met (None: not measured)."""
    workers = results["machine"]["usable_cores"]
    large = results.get("sweep_large", {})
    large_s = _median(large, f"workers_{workers}", "median_s")
    measured = {
        "fmu_speedup_open_loop": _median(results, "open_loop", "speedup"),
        "dam_level_control_day_s": _median(results, "dam_level_control", "fmu", "median_s"),
        # Scaled to 1000 cases; measured on all usable cores, i.e. the 2-core goal only on a 2-core machine.
        "sweep_1000_two_cores_s": None if large_s is None else large_s * 1000 / large["cases"],
        "build_all_s": _median(results, "build_all", "median_s"),
        "build_one_max_s": max(results.get("build_all", {}).get("first_build_s", {}).values(), default=None),
        "water_hammer_10s_fmu_s": _median(results, "water_hammer", "fmu", "median_s"),
        "compiled_speedup_1000": _median(results, "loops", "speedup", f"workers_{workers}"),
        "fcr_one_condition_s": _median(results, "fcr", "one_condition", "median_s"),
        "fcr_all_conditions_s": _median(results, "fcr", "all_conditions", "median_s"),
    }
    out: dict[str, dict[str, Any]] = {}
    for key, goal in TARGETS.items():
        value = measured[key]
        higher_is_better = key in ("fmu_speedup_open_loop", "compiled_speedup_1000")
        met = None if value is None else (value >= goal if higher_is_better else value <= goal)
        out[key] = {"goal": goal, "measured": value, "met": met}
    return out


def _fmt_time(section: Mapping[str, Any]) -> str:
    if "unavailable" in section:
        return f"unavailable: {section['unavailable']}"
    return f"{section['median_s'] * 1000:.1f} ms"


def format_table(results: Mapping[str, Any]) -> str:
    """A plain-text table of the headline figures."""
    m = results["machine"]
    lines = [f"machine: {m['cpu']}, {m['usable_cores']} usable cores ({m['logical_cores']} logical), "
             f"Python {m['python']}; median of {results['repeats']} repeats", ""]
    rows: list[tuple[str, str]] = []
    for key, label in (("open_loop", "OpenLoopPlant 200000 s / 100 s"), ("dam_level_control", "DamLevelControl 86400 s / 100 s"),
                       ("water_hammer", "WaterHammer N=20 10 s / 5 ms"), ("gate_step_elastic", "GateStepElastic 60 s / 20 ms")):
        if key not in results:  # a section not run
            continue
        sec = results[key]
        if "unavailable" in sec:
            rows.append((label, f"n/a ({sec['unavailable']})"))
            continue
        rows.append((f"{label}: native (compile + run)", _fmt_time(sec.get("native", {"unavailable": "-"}))))
        if "native_compile_only" in sec:
            rows.append((f"{label}: native compile only", _fmt_time(sec["native_compile_only"])))
        rows.append((f"{label}: FMU, lean loop", _fmt_time(sec.get("fmu", {"unavailable": "-"}))))
        if "fmu_simulate_fmu" in sec:
            rows.append((f"{label}: FMU, fmpy.simulate_fmu", _fmt_time(sec["fmu_simulate_fmu"])))
        if "speedup" in sec:
            rows.append((f"{label}: native / FMU (lean; simulate_fmu)",
                         f"{sec['speedup']:.1f}x; {sec['speedup_simulate_fmu']:.1f}x"))
    for key in ("sweep", "sweep_large"):
        if key not in results:
            continue
        sec = results[key]
        if "unavailable" in sec:
            rows.append((key, f"n/a ({sec['unavailable']})"))
            continue
        for name, value in sec.items():
            if name.startswith("workers_"):
                rows.append((f"sweep {sec['cases']} cases, {name.split('_')[1]} worker(s)",
                             f"{value['median_s']:.2f} s = {value['runs_per_s']:.1f} runs/s "
                             f"({value['failed_rows']} failed rows)"))
    for dask in results.get("dask_sweep", {}).get("runs", []):
        if "median_s" in dask:
            rows.append((f"dask LocalCluster sweep {dask['cases']} cases, {dask['workers']} worker(s)",
                         f"{dask['median_s']:.2f} s = {dask['runs_per_s']:.1f} runs/s ({dask['failed_rows']} failed"
                         f" rows; cluster start-up {dask['cluster_startup_s']:.1f} s)"))
        else:
            rows.append(("dask LocalCluster sweep", f"n/a ({dask['unavailable']})"))
    for run in results.get("dask_memory", {}).get("runs", []):
        if "client_peak_rss_mb" in run:
            rows.append((f"dask sweep of {run['cases']} cheap cases: peak RSS client / worker",
                         f"{run['client_peak_rss_mb']:.0f} MB / {run['worker_peak_rss_mb']:.0f} MB "
                         f"({run['runs_per_s']:.0f} runs/s)"))
    startup = results.get("pool_startup", {})
    if "median_s" in startup:
        rows.append((f"worker pool start-up ({startup['workers']} workers)", f"{startup['median_s']:.2f} s"))
    build = results.get("build_all")
    if build is not None:
        rows.append(("build all example FMUs", "n/a (" + build["unavailable"] + ")" if "unavailable" in build
                     else f"{build['median_s']:.1f} s ({len(build['fmus'])} FMUs)"))
        for model, error in build.get("failed", {}).items():
            rows.append((f"  {short_name(model)} FMU", f"unavailable: {error[:120]}"))
    scaling = results.get("scaling", {})
    if "unavailable" in scaling:
        rows.append(("FMU run-time scaling", f"n/a ({scaling['unavailable']})"))
    for row in scaling.get("vs_horizon", []):
        rows.append((f"FMU run, horizon {row['horizon_factor']}x ({row['stop_time']:.0f} s, {row['output_points']} points)",
                     f"{row['median_s'] * 1000:.1f} ms"))
    for row in scaling.get("vs_output_points", []):
        rows.append((f"FMU run, {row['output_points']} output points ({row['stop_time']:.0f} s)",
                     f"{row['median_s'] * 1000:.1f} ms"))
    fcr = results.get("fcr", {})
    if "unavailable" in fcr:
        rows.append(("FCR prequalification", f"n/a ({fcr['unavailable']})"))
    for key, label in (("one_condition", "one operating condition"), ("all_conditions", "all four conditions")):
        if key in fcr:
            rows.append((f"FCR prequalification, {label}, {fcr['workers']} worker(s)",
                         f"{fcr[key]['median_s']:.1f} s ({fcr[key]['failed_runs']} failed)"))
    if "cosim_integrators" in results:
        from kaplantools.cosim_benchmark import format_cosim_rows

        rows += format_cosim_rows(results["cosim_integrators"])
    if "loops" in results:
        from kaplantools.sweep.throughput import format_rows

        rows += format_rows(results["loops"])
    for row in results.get("scale", {}).get("rows", []):
        label = f"WaterHammer N = {row['n']} ({row['states']} states)"
        if "unavailable" in row:
            rows.append((label, f"n/a ({row['unavailable'][:100]})"))
            continue
        omc = (f"; omc build {row['omc_build_s']:.1f} s, run {row['omc_run_s']:.3f} s" if "omc_build_s" in row else "")
        rows.append((label, f"build {row['build_s']:.1f} s, peak {row['build_peak_bytes'] / 1e9:.2f} GB; run "
                            f"compiled loop (ME) {row['compiled_me_s']:.3f} s, "
                            + (f"CS {row['cs_s']:.3f} s" if "cs_s" in row else "CS not run") + f"{omc}"))
    if "ror" in results:
        from kaplantools.plant.benchmark import format_ror_rows

        rows += format_ror_rows(results["ror"])
    if "river" in results:
        from kaplantools.river.benchmark import format_river_rows, format_year_rows

        rows += format_river_rows(results["river"]) + format_year_rows(results["river"].get("year_study", []))
    if "omc_ratio" in results:
        from kaplantools.omc_ratio import format_ratio

        ratio = results["omc_ratio"]
        rows += ([("compiled loop / omc", f"n/a ({ratio['unavailable']})")] if "unavailable" in ratio
                 else format_ratio(ratio))
    width = max(len(r[0]) for r in rows)
    lines += [f"{name:<{width}}  {value}" for name, value in rows]
    lines.append("")
    for key, t in results.get("targets_met", {}).items():
        state = "not measured" if t["met"] is None else ("met" if t["met"] else "MISSED")
        value = "-" if t["measured"] is None else f"{t['measured']:.4g}"
        lines.append(f"target {key}: goal {t['goal']:g}, measured {value}: {state}")
    return "\n".join(lines)
