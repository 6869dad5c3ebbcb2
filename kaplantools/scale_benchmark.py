"""How build and run cost grow with the model: the WaterHammer example with N cells (2N + 2 states).

For each N the model ``WaterHammerN`` (the example with ``penstock(N=N)``, 10 s at 0.01 s output,
rtol 1e-6) is written to a file and built with ``scripts/build_fmus.py --file`` in a process of its
own, whose wall-clock time and peak memory (the largest single process of the build, gcc included:
``ru_maxrss`` of ``wait4``) are the build's figures. The FMU then runs once in the compiled sweep loop
(Model Exchange, CVODE) and once in ``fmpy.simulate_fmu`` as Co-Simulation (the FMU's own integrator).
Where omc is installed, the same model is built with ``buildModel`` and its executable run, in the
same call. A log-log slope of the build time and memory between two N says how they grow (1: linearly).
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from kaplantools.paths import REPO_ROOT

STOP_TIME, INTERVAL, TOLERANCE = 10.0, 0.01, 1e-6
DEFAULT_NS: tuple[int, ...] = (20, 40, 80, 160, 320, 640)


def model_name(n: int) -> str:
    return f"WaterHammer{n}"


def model_source(n: int) -> str:
    if n < 1:
        raise ValueError(f"the number of cells N must be at least 1, got {n}")
    return (f"model {model_name(n)} \"WaterHammer with N = {n} cells\"\n"
            f"  extends KaplanHydro.Examples.WaterHammer(penstock(N={n}));\n"
            f"  annotation(experiment(StopTime={STOP_TIME:g}, Interval={INTERVAL:g}, Tolerance={TOLERANCE:g}));\n"
            f"end {model_name(n)};\n")


def timed_process(cmd: Sequence[str], cwd: Path, timeout: float,
                  env: dict[str, str] | None = None) -> tuple[float, float, int, str]:
    """(wall seconds, peak memory [bytes] of the largest process, exit status, last output) of ``cmd``."""
    return timed_process_cpu(cmd, cwd, timeout, env)[:4]


def timed_process_cpu(cmd: Sequence[str], cwd: Path, timeout: float,
                      env: dict[str, str] | None = None) -> tuple[float, float, int, str, float]:
    """As :func:`timed_process`, and the CPU seconds (user + system) of ``cmd`` and every process it waited
    for (gcc included): on a loaded machine the CPU time is the figure that compares."""
    t0 = time.perf_counter()
    children0 = os.times()
    with tempfile.TemporaryFile() as out:
        proc = subprocess.Popen(list(cmd), cwd=cwd, stdout=out, stderr=subprocess.STDOUT, env=env)
        deadline = t0 + timeout
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                proc.kill()
                pid, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.05)
        proc.returncode = os.waitstatus_to_exitcode(status)
        seconds = time.perf_counter() - t0
        out.seek(0)
        text = out.read().decode("utf-8", "replace")[-4000:]
    children = os.times()
    cpu = (children.children_user - children0.children_user) + (children.children_system - children0.children_system)
    return seconds, float(usage.ru_maxrss) * 1024.0, proc.returncode, text, cpu


def build_figures(n: int, source: Path, out: Path, timeout: float) -> dict[str, Any]:
    """Build ``source`` (WaterHammerN) with ``scripts/build_fmus.py --file`` in a process of its own, the FMU
    cache switched off so that every call builds: wall and CPU seconds, peak memory, and the FMU's path."""
    env = dict(os.environ, KAPLANHYDRO_FMU_CACHE="off")
    seconds, peak, status, text, cpu = timed_process_cpu(
        [sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"), "--file", str(source),
         "--out", str(out), model_name(n)], REPO_ROOT, timeout, env)
    row: dict[str, Any] = {"build_s": seconds, "build_cpu_s": cpu, "build_peak_bytes": peak}
    fmu = out / f"{model_name(n)}.fmu"
    if status != 0 or not fmu.is_file():
        row["unavailable"] = f"the build failed (exit {status}): {text[-600:]}"
    else:
        row["fmu"] = fmu
    return row


def bench_scale(ns: Sequence[int] = DEFAULT_NS, omc: Path | None = None, build_timeout: float = 3600.0,
                log: Callable[[str], None] = lambda _msg: None, cs_max_n: int | None = None) -> dict[str, Any]:
    """Build time, peak build memory and run times per N, with omc's where ``omc`` is given; the Co-Simulation
    run only up to ``cs_max_n`` cells (None: every N), since its dense implicit method grows with N cubed."""
    from kaplantools.sweep.compiled import CompiledRunner

    bad = [n for n in ns if n < 1]
    if bad:
        raise ValueError(f"the number of cells N must be at least 1, got {bad}")
    rows = []
    with tempfile.TemporaryDirectory(prefix="scale_") as tmp:
        work = Path(tmp)
        for n in ns:
            source = work / f"{model_name(n)}.mo"
            source.write_text(model_source(n))
            log(f"N = {n}: build")
            row: dict[str, Any] = {"n": n, "states": 2 * n + 2, **build_figures(n, source, work / "fmus", build_timeout)}
            fmu = row.pop("fmu", None)
            row["load_average"] = os.getloadavg()[0]
            if fmu is None:
                rows.append(row)
                continue
            log(f"N = {n}: compiled loop and Co-Simulation runs")
            runner = CompiledRunner(fmu, work / "run" / str(n), STOP_TIME, INTERVAL, ["valve.Q"], TOLERANCE)
            t0 = time.perf_counter()
            outcome = runner.run_chunk([{}])[0]
            row["compiled_me_s"] = time.perf_counter() - t0
            row["compiled_steps"], row["compiled_rhs"], row["compiled_rhs_jacobian"] = (
                int(v) for v in outcome.counts[0][:3])
            row["compiled_linear_solver"] = runner.linear_solver.describe()
            runner.close()
            if cs_max_n is None or n <= cs_max_n:
                row["cs_s"], row["cs_log"] = _cs_seconds(fmu)
            if omc is not None:
                row.update(_omc_figures(n, source, work / "omc", omc, build_timeout, log))
            rows.append(row)
    return {"fmi_types": {"compiled_me_s": "Model Exchange, compiled loop (CVODE, its linear solver in "
                                           "compiled_linear_solver)",
                          "cs_s": "Co-Simulation, fmpy.simulate_fmu (the FMU's integrator)"},
            "stop_time": STOP_TIME, "interval": INTERVAL, "tolerance": TOLERANCE, "rows": rows,
            "slopes": growth_slopes(rows)}


def _cs_seconds(fmu: Path) -> tuple[float, list[str]]:
    """Wall time of the Co-Simulation run and the FMU's statistics messages (its linear algebra, its counts)."""
    import fmpy

    from kaplantools.fmu.unzipped import unzipped_fmu

    folder = unzipped_fmu(fmu)
    messages: list[str] = []

    def keep(_env, _instance, _status, category, message) -> None:  # noqa: ANN001
        if category == b"logStatistics":
            messages.append(message.decode("utf-8", "replace"))

    t0 = time.perf_counter()
    fmpy.simulate_fmu(str(folder), stop_time=STOP_TIME, output_interval=INTERVAL, relative_tolerance=TOLERANCE,
                      fmi_type="CoSimulation", output=["valve.Q"], debug_logging=True, logger=keep)
    return time.perf_counter() - t0, messages


def _omc_figures(n: int, source: Path, work: Path, omc: Path, timeout: float,
                 log: Callable[[str], None]) -> dict[str, Any]:
    from kaplantools.omc.executable import OmcBuildError, build_executables

    log(f"N = {n}: omc buildModel and executable")
    try:
        exe = build_executables([model_name(n)], work, omc=omc, files=[source])[model_name(n)]
        return {"omc_build_s": exe.build_seconds, "omc_run_s": exe.run(timeout)}
    except (OmcBuildError, subprocess.SubprocessError, RuntimeError) as error:
        return {"omc_unavailable": " ".join(str(error).split())[:600]}


def growth_slopes(rows: Sequence[dict[str, Any]], low: int = 80, high: int = 640) -> dict[str, float]:
    """d log(cost) / d log(N) between N = low and N = high (the smallest and largest N measured
    within that range), for the build time and memory and the run times."""
    ok = [r for r in rows if "unavailable" not in r and low <= r["n"] <= high]
    if len(ok) < 2:
        return {}
    a, b = min(ok, key=lambda r: r["n"]), max(ok, key=lambda r: r["n"])
    out = {"from_n": a["n"], "to_n": b["n"]}
    for key in ("build_s", "build_cpu_s", "build_peak_bytes", "compiled_me_s", "cs_s", "omc_build_s", "omc_run_s"):
        if key in a and key in b and a[key] > 0 and b[key] > 0:
            out[key] = math.log(b[key] / a[key]) / math.log(b["n"] / a["n"])
    return out


def merge_scale_results(results: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """One ``--section scale`` result from several (e.g. one run per N, each short enough to measure alone):
    the rows by N (a later result's row replaces an earlier one of the same N), the slopes recomputed."""
    if not results:
        raise ValueError("no scale results to merge")
    settings = [(r.get("stop_time"), r.get("interval"), r.get("tolerance")) for r in results]
    if len(set(settings)) > 1:
        raise ValueError(f"the scale results were measured with different settings (stop time, interval, "
                         f"tolerance): {sorted(set(settings), key=str)}")
    by_n: dict[int, dict[str, Any]] = {}
    for result in results:
        for row in result.get("rows", []):
            by_n[int(row["n"])] = row
    rows = [by_n[n] for n in sorted(by_n)]
    merged = {k: v for k, v in results[-1].items() if k not in ("rows", "slopes")}
    return {**merged, "rows": rows, "slopes": growth_slopes(rows)}


def plot_scale(result: dict[str, Any], out: Path) -> Path:
    """Log-log plot of the build time, peak build memory and run times against N."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in result["rows"] if "unavailable" not in r]
    n = [r["n"] for r in rows]
    slopes = result.get("slopes") or growth_slopes(rows)

    def labelled(key: str, label: str) -> str:
        if key in slopes:
            return f"{label} (slope {slopes[key]:.2f}, N = {slopes['from_n']}-{slopes['to_n']})"
        return label

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.5))
    for key, label in (("build_s", "project build, wall"), ("build_cpu_s", "project build, CPU"),
                       ("omc_build_s", "omc build"),
                       ("compiled_me_s", "run: compiled loop (ME)"), ("cs_s", "run: Co-Simulation"),
                       ("omc_run_s", "run: omc executable")):
        points = [(r["n"], r[key]) for r in rows if key in r]
        if points:
            left.loglog(*zip(*points), marker="o", label=labelled(key, label))
    left.set_xlabel("cells N of the elastic pipe (2N + 2 states)")
    left.set_ylabel("time [s]")
    left.legend(fontsize="small")
    right.loglog(n, [r["build_peak_bytes"] / 1e9 for r in rows], marker="o",
                 label=labelled("build_peak_bytes", "project build"))
    right.set_xlabel("cells N of the elastic pipe (2N + 2 states)")
    right.set_ylabel("peak build memory [GB]")
    right.legend()
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.part.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(out)
    return out
