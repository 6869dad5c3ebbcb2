"""omc against the project's route on every example: simulation and FMU deviations, times, compliance.

The numbers the README's OpenModelica section reports; the tests assert the same comparisons.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Sequence

from ..fmu.build import build_fmu
from ..fmu.compliance import check_fmu, euler_step_limit
from ..fmu.omc import build_with_omc
from ..fmu.simulate import simulate_fmu
from ..library import example_models, experiment_annotation
from ..simulation.native import simulate_native
from .compare import NATIVE_TWIN, comparison_grid, deviations, example_key_variables
from .simulation import simulate_models

TIGHT = 1e-9
ME_STEPS = 1000


def crosscheck(models: Sequence[str] | None = None, omc: Path | None = None,
               progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    models = list(models or example_models())
    say = progress or (lambda line: None)
    out: dict[str, Any] = {"examples": {}}
    with tempfile.TemporaryDirectory(prefix="omc_crosscheck_") as tmp:
        work = Path(tmp)
        say("omc: simulate every example (experiment tolerance and 1e-9)")
        runs = simulate_models(models, work / "simulate", omc=omc, tolerances=(None, TIGHT))
        say("omc: export every example as FMU")
        t0 = time.perf_counter()
        omc_fmus = dict(zip(models, build_with_omc(models, work / "omc_fmus", omc=omc)))
        out["omc_fmu_build_s"] = time.perf_counter() - t0
        for model in models:
            say(f"{model}: native, project FMU, fmuCheck")
            exp = experiment_annotation(model)
            stop, interval = exp["StopTime"], exp["Interval"]
            t0 = time.perf_counter()
            ours = build_fmu(model, work / "project_fmus", tool="rumoca")
            project_build = time.perf_counter() - t0
            row: dict[str, Any] = {"omc_simulate_s": runs[(model, None)].total_seconds,
                                   "omc_simulate_tight_s": runs[(model, TIGHT)].total_seconds,
                                   "omc_compile_s": runs[(model, None)].timings.get("timeCompile"),
                                   "project_fmu_build_s": project_build}
            for label, tol in (("experiment", None), ("tight", TIGHT)):
                omc_run = runs[(model, tol)].trajectories
                names = example_key_variables(model, omc_run.names)
                native = simulate_native(NATIVE_TWIN.get(model, model), stop, interval, outputs=names, rtol=tol)
                fmu = simulate_fmu(ours, stop, output_interval=interval, outputs=names,
                                   rtol=tol or exp.get("Tolerance", 1e-6))
                for ref_label, ref in (("native", native), ("project_fmu", fmu)):
                    grid = comparison_grid([omc_run, ref], 0.0, stop, interval)
                    row[f"omc_vs_{ref_label}_{label}"] = deviations(ref, omc_run, names, grid)
            names = example_key_variables(model, runs[(model, None)].trajectories.names)
            a = simulate_fmu(ours, stop, output_interval=interval, outputs=names, rtol=TIGHT)
            b = simulate_fmu(omc_fmus[model], stop, output_interval=interval, outputs=names, rtol=TIGHT)
            row["omc_fmu_vs_project_fmu_me_tight"] = deviations(a, b, names, comparison_grid([a, b], 0.0, stop, interval))
            for who, fmu_path in (("omc_fmu", omc_fmus[model]), ("project_fmu", ours)):
                step = min(0.5 * euler_step_limit(fmu_path), stop / ME_STEPS)
                me = check_fmu(fmu_path, "me", ME_STEPS * step, step)
                cs = check_fmu(fmu_path, "cs", stop, interval)
                row[f"{who}_fmucheck"] = {"me": {"ok": me.ok, "warnings": me.warnings, "errors": me.errors, "step_s": step},
                                          "cs": {"ok": cs.ok, "warnings": cs.warnings, "errors": cs.errors,
                                                 "step_s": interval}}
                if who == "omc_fmu" and cs.trajectories is not None:
                    grid = comparison_grid([a, cs.trajectories], 0.0, stop, interval)
                    row["omc_fmu_cs_vs_project_fmu"] = deviations(a, cs.trajectories, names, grid)
            out["examples"][model] = row
    return out


def markdown(data: dict[str, Any]) -> str:
    """The per-example table of the README: the largest deviation over the key variables."""
    def worst(d: dict[str, float]) -> str:
        return f"{max(d.values()):.1e}"

    lines = ["| example | omc simulate | omc vs native (1e-6 / 1e-9) | omc vs project FMU (1e-6 / 1e-9) "
             "| omc FMU vs project FMU (ME, 1e-9) | omc FMU CS (CVODE) vs project FMU | fmuCheck ME/CS omc, project |",
             "|---|---|---|---|---|---|---|"]
    for model, r in data["examples"].items():
        checks = ", ".join(
            "/".join("ok" if r[f"{who}_fmucheck"][m]["ok"] else "FAIL" for m in ("me", "cs"))
            for who in ("omc_fmu", "project_fmu"))
        lines.append(
            f"| {model.rsplit('.', 1)[1]} | {r['omc_simulate_s']:.1f} s | {worst(r['omc_vs_native_experiment'])} / "
            f"{worst(r['omc_vs_native_tight'])} | {worst(r['omc_vs_project_fmu_experiment'])} / "
            f"{worst(r['omc_vs_project_fmu_tight'])} | {worst(r['omc_fmu_vs_project_fmu_me_tight'])} | "
            f"{worst(r.get('omc_fmu_cs_vs_project_fmu', {'-': float('nan')}))} | {checks} |")
    return "\n".join(lines) + "\n"
