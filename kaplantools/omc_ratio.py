"""One run in the compiled sweep loop against omc's executable, example by example, in the same run.

A user of omc builds a model once and reruns its executable (``buildModel``, then the executable with
its default dassl, writing its result file); a user of the FMU route runs the FMU in the compiled
loop (Model Exchange, CVODE), sampling the example's key variables on the experiment's output grid.
Both at the experiment annotation's stop time, interval and tolerance. Each figure is the median of
``repeats`` runs taken in turn (omc, compiled, omc, ...), so that a drift of the shared machine's
speed acts on both alike.
"""
from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from kaplantools.library import experiment_annotation, short_name
from kaplantools.omc.compare import example_key_variables

EXAMPLES: tuple[str, ...] = (
    "KaplanHydro.Examples.OpenLoopPlant",
    "KaplanHydro.Examples.GateStepElastic",
    "KaplanHydro.Examples.WaterHammer",
    "KaplanHydro.Examples.LoadRejectionGoverned",
)


def bench_omc_ratio(fmu_dir: Path, repeats: int, models: Sequence[str] = EXAMPLES, omc: Path | None = None,
                    log: Callable[[str], None] = lambda _msg: None) -> dict[str, Any]:
    """Per model: the compiled loop's and omc's seconds (median) and their ratio; omc's build time."""
    from fmpy import read_model_description

    from kaplantools.omc.executable import build_executables
    from kaplantools.sweep.band import dense
    from kaplantools.sweep.compiled import CompiledRunner

    out: dict[str, Any] = {"fmi_type": "ModelExchange", "driver": "compiled loop (CVODE)",
                           "omc": "buildModel executable (dassl, result file)", "repeats": repeats, "models": {}}
    with tempfile.TemporaryDirectory(prefix="omc_ratio_") as tmp:
        log(f"omc buildModel of {len(models)} examples")
        executables = build_executables(models, Path(tmp) / "omc", omc=omc)
        for model in models:
            fmu = Path(fmu_dir) / f"{short_name(model)}.fmu"
            experiment = experiment_annotation(model)
            stop = experiment["StopTime"]
            interval = experiment.get("Interval", stop / 500)
            recorded = {v.name for v in read_model_description(str(fmu)).modelVariables}
            outputs = [n for n in example_key_variables(model, recorded) if n in recorded]
            runner = CompiledRunner(fmu, Path(tmp) / "compiled" / short_name(model), stop, interval, outputs,
                                    experiment.get("Tolerance"))
            # The dense linear solver as well, in turn: the figure of the loop before its band solver.
            dense_runner = CompiledRunner(fmu, Path(tmp) / "dense" / short_name(model), stop, interval, outputs,
                                          experiment.get("Tolerance"),
                                          linear_solver=dense(len(runner.linear_solver.order), "for the comparison"))
            compiled, dense_s, omc_s = [], [], []
            log(f"{short_name(model)}: {repeats} runs each")
            for _ in range(repeats):
                omc_s.append(executables[model].run())
                t0 = time.perf_counter()
                runner.run_chunk([{}])
                compiled.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                dense_runner.run_chunk([{}])
                dense_s.append(time.perf_counter() - t0)
            counts = runner.counts // repeats
            runner.close()
            dense_runner.close()
            c_med, d_med, o_med = statistics.median(compiled), statistics.median(dense_s), statistics.median(omc_s)
            out["models"][model] = {
                "compiled_s": c_med, "compiled_all_s": compiled, "omc_s": o_med, "omc_all_s": omc_s,
                "ratio": c_med / o_med, "omc_build_s": executables[model].build_seconds,
                "steps": int(counts[0]), "rhs": int(counts[1]), "rhs_jacobian": int(counts[2]),
                "linear_solver": runner.linear_solver.describe(),
                "compiled_dense_s": d_med, "compiled_dense_all_s": dense_s, "ratio_dense": d_med / o_med,
            }
    return out


def format_ratio(section: dict[str, Any]) -> list[tuple[str, str]]:
    rows = []
    for model, r in section["models"].items():
        rows.append((f"{short_name(model)}: compiled loop (ME, CVODE, {r['linear_solver']}) / omc executable",
                     f"{r['compiled_s'] * 1e3:.1f} ms / {r['omc_s'] * 1e3:.1f} ms = {r['ratio']:.2f}x "
                     f"(dense linear solver: {r['compiled_dense_s'] * 1e3:.1f} ms = {r['ratio_dense']:.2f}x)"))
    return rows
