"""The ``ror`` section of scripts/benchmark.py: two simulated days of Examples.RunOfRiverPlant in the compiled loop,
next to omc's executable of the same class, and the FMU build time.

The bench is a class of its own outside the library (RunOfRiverPlant with the two-day experiment at a 60 s output
interval; the example's own experiment is its first hour), written into one Modelica file and built on both routes
from it. Runs alternate omc and the compiled loop so that a drift of the shared machine's speed acts on both alike;
each figure is the median of ``repeats`` runs. The build times are recorded once.
"""
from __future__ import annotations

import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

STOP_TIME = 2 * 86400.0
INTERVAL = 60.0
#: The issue's target for one run in the compiled loop [s].
TARGET_S = 2.0
BENCH = "RorBench.RunOfRiverPlant2Days"
SOURCE = """
package RorBench
  model RunOfRiverPlant2Days "RunOfRiverPlant over the two days of its flood"
    extends KaplanHydro.Examples.RunOfRiverPlant;
    annotation (experiment(StopTime={stop}, Interval={interval}, Tolerance=1e-06));
  end RunOfRiverPlant2Days;
end RorBench;
"""
OUTPUTS = ["pond.level", "Q_spill", "P_plant", "n_generating"]


def bench_ror(fmu_dir: Path, repeats: int, omc: Path | None,
              log: Callable[[str], None] = lambda _msg: None) -> dict[str, Any]:
    """Build seconds of both routes, the compiled loop's and omc's run seconds (median) and their ratio."""
    from kaplantools.fmu.user_model import build_user_fmu
    from kaplantools.sweep.compiled import CompiledRunner

    if repeats < 1:
        raise ValueError(f"ror benchmark: repeats must be at least 1, got {repeats}")
    out: dict[str, Any] = {"model": BENCH, "stop_time_s": STOP_TIME, "interval_s": INTERVAL, "repeats": repeats,
                           "driver": "compiled loop (ME, CVODE)", "target_s": TARGET_S,
                           "load_before": os.getloadavg()[0]}
    with tempfile.TemporaryDirectory(prefix="ror_bench_") as tmp:
        source = Path(tmp) / "RorBench.mo"
        source.write_text(SOURCE.format(stop=STOP_TIME, interval=INTERVAL), encoding="utf-8")
        executable = None
        if omc is not None:
            from kaplantools.omc.executable import build_executables

            log("omc buildModel of the run-of-river bench")
            executable = build_executables([BENCH], Path(tmp) / "omc", omc=omc, files=[source])[BENCH]
        log("RunOfRiverPlant: FMU build")
        t0 = time.perf_counter()
        fmu = build_user_fmu(source, BENCH, Path(fmu_dir) / "ror_bench")
        out["fmu_build_s"] = time.perf_counter() - t0
        runner = CompiledRunner(fmu, Path(tmp) / "compiled", STOP_TIME, INTERVAL, OUTPUTS, 1e-6)
        compiled, omc_s = [], []
        log(f"RunOfRiverPlant: {repeats} runs each")
        for _ in range(repeats):
            if executable is not None:
                omc_s.append(executable.run())
            t0 = time.perf_counter()
            runner.run_chunk([{}])
            compiled.append(time.perf_counter() - t0)
        runner.close()
    out.update({"compiled_s": statistics.median(compiled), "compiled_all_s": compiled})
    out["target_met"] = out["compiled_s"] <= TARGET_S
    if executable is not None:
        out.update({"omc_s": statistics.median(omc_s), "omc_all_s": omc_s, "omc_build_s": executable.build_seconds,
                    "ratio": out["compiled_s"] / statistics.median(omc_s)})
    out["load_after"] = os.getloadavg()[0]
    return out


def format_ror_rows(section: dict[str, Any]) -> list[tuple[str, str]]:
    omc = (f"; omc executable {section['omc_s']:.3f} s (ratio {section['ratio']:.2f}), omc build "
           f"{section['omc_build_s']:.0f} s" if "omc_s" in section else "; omc not available")
    return [("RunOfRiverPlant, 2 days / 60 s: compiled loop",
             f"{section['compiled_s']:.3f} s (target {section['target_s']:g} s: "
             f"{'met' if section['target_met'] else 'MISSED'}){omc}; FMU build {section['fmu_build_s']:.0f} s"),
            ("ror bench: load average before / after", f"{section['load_before']:.1f} / {section['load_after']:.1f}")]
