"""The two Co-Simulation integrators of the FMUs (explicit Dormand-Prince 5(4), implicit RODAS3) side by side.

For each model and each setting of the FMU's ``_cs_integrator`` parameter
(automatic, explicit, implicit) one Co-Simulation run through
``fmpy.simulate_fmu`` on the unzipped FMU is timed (median of ``repeats``:
instantiation, initialisation, all communication steps, outputs) and the
integrator's own counts are read from its ``logStatistics`` message: accepted
and rejected steps, right-hand-side and Jacobian evaluations.  The largest
deviation of the implicit run from the explicit one, relative to each
signal's range, shows that both solve the same problem.
"""
from __future__ import annotations

import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .benchmark import median_time
from .paths import REPO_ROOT

#: A 0.1 s servo driving a 10 h reservoir lag over a day (tests/models/StiffServoReservoir.mo).
STIFF_MODEL_FILE = REPO_ROOT / "tests" / "models" / "StiffServoReservoir.mo"
INTEGRATORS = {"auto": 0, "explicit": 1, "implicit": 2}


@dataclass(frozen=True)
class CosimCase:
    label: str
    fmu: Path
    stop_time: float
    interval: float
    outputs: Sequence[str]


def integrator_run(unzipped: Path, case: CosimCase, integrator: int) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """One Co-Simulation run; returns the outputs and the integrator's counts."""
    import fmpy

    messages: list[str] = []

    def logger(env: Any, instance: Any, status: int, category: bytes, message: bytes) -> None:
        if category == b"logStatistics":
            messages.append(message.decode())

    res = fmpy.simulate_fmu(str(unzipped), fmi_type="CoSimulation", stop_time=case.stop_time,
                            output_interval=case.interval, output=list(case.outputs),
                            start_values={"_cs_integrator": integrator}, debug_logging=True, logger=logger)
    stats: dict[str, Any] = {}
    for message in messages:
        if message.startswith("integrator statistics"):
            stats = {k: (int(v) if v.isdigit() else v) for k, v in re.findall(r"(\w+)=(\w+)", message)}
    stats["switch_times"] = [float(m.rsplit("=", 1)[1]) for m in messages if m.startswith("switched")]
    return {name: np.asarray(res[name], dtype=float) for name in ("time", *case.outputs)}, stats


def bench_case(case: CosimCase, repeats: int) -> dict[str, Any]:
    from fmpy import extract

    if not case.fmu.is_file():
        return {"unavailable": f"no FMU at {case.fmu}"}
    result: dict[str, Any] = {"model": case.label, "stop_time": case.stop_time, "output_interval": case.interval}
    unzipped = Path(extract(str(case.fmu)))
    try:
        runs = {}
        for name, code in INTEGRATORS.items():
            runs[name], stats = integrator_run(unzipped, case, code)
            result[name] = {**median_time(lambda: integrator_run(unzipped, case, code), repeats), **stats}
        result["implicit_vs_explicit_max_range_error"] = {
            name: float(np.max(np.abs(runs["implicit"][name] - runs["explicit"][name])) / max(np.ptp(runs["explicit"][name]), 1e-300))
            for name in case.outputs
        }
        result["explicit_over_implicit_time"] = result["explicit"]["median_s"] / result["implicit"]["median_s"]
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    return result


def build_stiff_fmu(out_dir: Path) -> Path:
    from .fmu.build import build_fmu_from_dae
    from .fmu.dae import load_dae_source

    dae = load_dae_source(STIFF_MODEL_FILE.read_text(encoding="utf-8"), "StiffServoReservoir")
    return build_fmu_from_dae(dae, out_dir, experiment={"StartTime": 0.0, "StopTime": 86400.0, "Tolerance": 1e-8})


def bench_cosim_integrators(fmu_dir: Path, repeats: int, log: Callable[[str], None] = lambda _m: None) -> dict[str, Any]:
    """Both integrators on the stiff test model and on OpenLoopPlant (its FMU in ``fmu_dir``)."""
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="kaplan-cosim-") as tmp:
        try:
            stiff = build_stiff_fmu(Path(tmp))
        except Exception as error:  # a failed build is a result to report
            out["stiff"] = {"unavailable": f"{type(error).__name__}: {error}"}
        else:
            log("co-simulation integrators: StiffServoReservoir")
            out["stiff"] = bench_case(CosimCase("StiffServoReservoir", stiff, 86400.0, 432.0, ("y", "h")), repeats)
    # At 100 s communication steps the steps are mostly set by the caller; at 5000 s by the integrator.
    for key, interval in (("open_loop", 100.0), ("open_loop_coarse", 5000.0)):
        log(f"co-simulation integrators: OpenLoopPlant, {interval:g} s communication steps")
        out[key] = bench_case(CosimCase("OpenLoopPlant", fmu_dir / "OpenLoopPlant.fmu", 200000.0, interval,
                                        ("dam.h", "penstock.Q", "turbine.M_in")), repeats)
    return out


def format_cosim_rows(section: dict[str, Any]) -> list[tuple[str, str]]:
    rows: list[tuple[str, str]] = []
    for key, sec in section.items():
        if "unavailable" in sec:
            rows.append((f"CS integrators, {key}", f"n/a ({sec['unavailable']})"))
            continue
        label = f"CS {sec['model']} {sec['stop_time']:.0f} s / {sec['output_interval']:g} s"
        for name in INTEGRATORS:
            r = sec[name]
            rows.append((f"{label}: {name}",
                         f"{r['median_s'] * 1000:.1f} ms, {r.get('steps', '?')} steps ({r.get('rejected', '?')} rejected), "
                         f"{r.get('rhs', '?')} RHS, {r.get('jacobians', '?')} Jacobians"))
        worst = max(sec["implicit_vs_explicit_max_range_error"].values())
        rows.append((f"{label}: explicit / implicit time; max |implicit - explicit| / range",
                     f"{sec['explicit_over_implicit_time']:.1f}x; {worst:.1e}"))
    return rows
