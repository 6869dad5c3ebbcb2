"""Year study of a three-plant cascade: energy and spill of each plant per inflow scenario.

Writes into the folder --out: ``cascade_year_scenarios.csv`` (one row per scenario), the figure
``cascade_year_energy_spill.png`` and ``cascade_year_study.md``. Examples::

    python scripts/cascade_year_study.py --scenarios 100 --workers 2 --out results/cascade_year/
    python scripts/cascade_year_study.py --scenarios 3 --days 10 --out /tmp/cascade_year/

The FMU build/fmus/ThreePlantCascadeYear.fmu is built first when it is missing.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from kaplantools.cli import output_folder, require_writable
from kaplantools.paths import DEFAULT_FMU_DIR, DEFAULT_RESULTS_DIR
from kaplantools.river.cascade_year import (DEFAULT_HYDROGRAPH, MODEL, CascadeYearSetup, plot_cascade_year,
                                            read_cascade_results, run_cascade_year, write_cascade_report)
from kaplantools.sweep.engine import SweepSetupError, default_workers
from kaplantools.sweep.inflow import Hydrograph
from kaplantools.sweep.output import ProgressBar


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenarios", type=int, default=1000, help="number of scenarios (seeds 0..N-1)")
    p.add_argument("--days", type=float, default=365.0, help="length of each scenario [days]")
    p.add_argument("--mean", type=float, default=DEFAULT_HYDROGRAPH.mean, help="mean inflow [m3/s]")
    p.add_argument("--amplitude", type=float, default=DEFAULT_HYDROGRAPH.amplitude, help="relative seasonal swing")
    p.add_argument("--sigma", type=float, default=DEFAULT_HYDROGRAPH.sigma, help="std of the log of the random factor")
    p.add_argument("--workers", type=int, default=default_workers(), help="local worker processes")
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    p.add_argument("--out", type=output_folder, default=DEFAULT_RESULTS_DIR / "cascade_year", help="output folder")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    require_writable(p, args.out, folder=True, expected_bytes=(10 << 20) + 2048 * max(args.scenarios, 0))
    try:
        setup = CascadeYearSetup(scenarios=args.scenarios, days=args.days,
                                 hydrograph=Hydrograph(mean=args.mean, amplitude=args.amplitude, sigma=args.sigma))
        setup.spec()
    except ValueError as error:
        print(f"cascade_year_study: {error}", file=sys.stderr)
        return 2
    if not (args.fmu_dir / "ThreePlantCascadeYear.fmu").is_file():
        from kaplantools.fmu.build import build_fmu

        build_fmu(MODEL, args.fmu_dir)
    csv_path = args.out / "cascade_year_scenarios.csv"
    start = time.perf_counter()
    try:
        run_cascade_year(setup, csv_path, args.fmu_dir, workers=args.workers,
                         progress=None if args.quiet else ProgressBar())
    except (SweepSetupError, ValueError, OSError) as error:
        print(f"cascade_year_study: {error}", file=sys.stderr)
        return 2
    seconds = time.perf_counter() - start
    results = read_cascade_results(csv_path)
    figures = plot_cascade_year(results, setup, args.out)
    report = write_cascade_report(results, setup, csv_path, figures, args.out / "cascade_year_study.md",
                                  seconds=seconds, workers=args.workers)
    print(f"{results.seeds.size} scenarios ok, {results.failed} failed in {seconds:.1f} s -> {report}")
    return 1 if results.seeds.size == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
