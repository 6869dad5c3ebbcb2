"""Measure the FMU route against rumoca's native simulator on this machine.

Prints a table and writes ``results/benchmark.json``. By default it first
builds every example FMU into ``build/fmus`` (timed); ``--no-build`` reuses them.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from kaplantools.cli import output_file
from kaplantools.benchmark import DEFAULT_SECTIONS, SECTIONS, BenchmarkConfig, format_table, run_benchmarks
from kaplantools.paths import DEFAULT_FMU_DIR, DEFAULT_RESULTS_DIR
from kaplantools.river.benchmark import OUTPUTS as RIVER_OUTPUTS
from kaplantools.sweep.engine import default_workers

RIVER_BENCHES = tuple(RIVER_OUTPUTS)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    p.add_argument("--out", type=output_file(".json"), default=DEFAULT_RESULTS_DIR / "benchmark.json",
                   help="JSON file of the figures (default: results/benchmark.json)")
    p.add_argument("--repeats", type=int, default=5, help="repeats per measurement (median reported)")
    p.add_argument("--sweep-cases", type=int, default=200)
    p.add_argument("--large-sweep-cases", type=int, default=1000)
    p.add_argument("--workers", type=int, default=default_workers(), help="workers of the 'all cores' sweeps")
    p.add_argument("--no-build", action="store_true", help="reuse the FMUs in --fmu-dir instead of building them")
    p.add_argument("--section", action="append", choices=SECTIONS, metavar="NAME",
                   help=f"run only this section (repeatable; default: {', '.join(DEFAULT_SECTIONS)})")
    p.add_argument("--scale-n", type=int, nargs="+", default=[20, 40, 80, 160, 320, 640], metavar="N",
                   help="cells N of the WaterHammer models of --section scale")
    p.add_argument("--scale-cs-max-n", type=int, metavar="N",
                   help="--section scale: run Co-Simulation only up to N cells (default: every N)")
    p.add_argument("--scale-plot", type=output_file(".png"), default=DEFAULT_RESULTS_DIR / "scale.png",
                   help="log-log plot of --section scale (default: results/scale.png)")
    p.add_argument("--dask-memory-cases", type=int, nargs="*", default=[1000, 10000, 100000], metavar="N",
                   help="case counts of the dask peak-memory measurement (none: skip it)")
    p.add_argument("--river-scenarios", type=int, nargs="*", default=[100], metavar="N",
                   help="scenario counts of the year study in --section river (none: skip it)")
    p.add_argument("--river-benches", nargs="*", choices=RIVER_BENCHES, default=list(RIVER_BENCHES), metavar="NAME",
                   help=f"reach benches of --section river (default and choices: {', '.join(RIVER_BENCHES)}; "
                        f"none: the year study alone)")
    args = p.parse_args(argv)
    if any(n < 1 for n in args.river_scenarios):
        p.error(f"--river-scenarios: a scenario count must be at least 1, got {args.river_scenarios}")
    if args.scale_cs_max_n is not None and args.scale_cs_max_n < 1:
        p.error(f"--scale-cs-max-n: the number of cells N must be at least 1, got {args.scale_cs_max_n}")
    if any(n < 1 for n in args.scale_n):
        p.error(f"--scale-n: the number of cells N must be at least 1, got {args.scale_n}")
    config = BenchmarkConfig(fmu_dir=args.fmu_dir, repeats=args.repeats, sweep_cases=args.sweep_cases,
                             large_sweep_cases=args.large_sweep_cases, build=not args.no_build,
                             workers=args.workers, sections=tuple(args.section or DEFAULT_SECTIONS),
                             scale_ns=tuple(args.scale_n), scale_cs_max_n=args.scale_cs_max_n,
                             dask_memory_cases=tuple(args.dask_memory_cases),
                             river_scenarios=tuple(args.river_scenarios),
                             river_benches=tuple(args.river_benches))
    results = run_benchmarks(config, log=lambda msg: print(f"benchmark: {msg} ...", file=sys.stderr, flush=True))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    if "scale" in results:
        from kaplantools.scale_benchmark import plot_scale

        print(f"written {plot_scale(results['scale'], args.scale_plot)}")
    print(format_table(results))
    print(f"\nwritten {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
