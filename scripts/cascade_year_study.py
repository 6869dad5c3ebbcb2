"""Year study of a three-plant cascade: energy and spill of each plant per inflow scenario.

Writes into the folder --out: ``cascade_year_scenarios.csv`` (one row per scenario), the figure
``cascade_year_energy_spill.png`` and ``cascade_year_study.md``. Examples::

    python scripts/cascade_year_study.py --scenarios 100 --workers 2 --out results/cascade_year/
    python scripts/cascade_year_study.py --scenarios 3 --days 10 --out /tmp/cascade_year/

The FMU build/fmus/ThreePlantCascadeYear.fmu is built first when it is missing.

The scenarios' rows are written to ``cascade_year_scenarios.csv.partial`` while the study runs and the
table takes its name when it is complete; a second study into the same folder is refused while the first
runs. Ctrl-C or SIGTERM stops the study with the finished rows kept, and ``--resume`` continues it to the
table of an uninterrupted run (give the same options). Exit status as scripts/sweep.py: 0 done, 1 every
scenario failed, 2 nothing was run (bad options, a locked output, a partial output to resume or that
--resume cannot continue), 3 stopped by a failure of the machinery (rows kept), 130/143 interrupted.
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
from kaplantools.sweep.engine import default_workers
from kaplantools.sweep.inflow import add_scenario_options, hydrograph_from_options
from kaplantools.sweep.output import ProgressBar
from kaplantools.sweep.study_run import run_study_sweep


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_scenario_options(p, DEFAULT_HYDROGRAPH, default_workers())
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    p.add_argument("--out", type=output_folder, default=DEFAULT_RESULTS_DIR / "cascade_year", help="output folder")
    p.add_argument("--resume", action="store_true",
                   help="continue the interrupted study whose rows are in <out>/cascade_year_scenarios.csv.partial "
                        "(the same options)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    require_writable(p, args.out, folder=True, expected_bytes=(10 << 20) + 2048 * max(args.scenarios, 0))
    try:
        setup = CascadeYearSetup(scenarios=args.scenarios, days=args.days,
                                 hydrograph=hydrograph_from_options(args, DEFAULT_HYDROGRAPH))
        setup.spec()
    except ValueError as error:
        print(f"cascade_year_study: {error}", file=sys.stderr)
        return 2
    if not (args.fmu_dir / "ThreePlantCascadeYear.fmu").is_file():
        from kaplantools.fmu.build import build_fmu

        build_fmu(MODEL, args.fmu_dir)
    csv_path = args.out / "cascade_year_scenarios.csv"
    start = time.perf_counter()
    outcome = run_study_sweep("cascade_year_study", csv_path, lambda stop: run_cascade_year(
        setup, csv_path, args.fmu_dir, workers=args.workers, progress=None if args.quiet else ProgressBar(),
        resume=args.resume, stop=stop))
    if isinstance(outcome, int):
        return outcome
    seconds = time.perf_counter() - start
    results = read_cascade_results(csv_path)
    figures = plot_cascade_year(results, setup, args.out)
    report = write_cascade_report(results, setup, csv_path, figures, args.out / "cascade_year_study.md",
                                  seconds=seconds, workers=args.workers, resumed=outcome.resumed)
    print(f"{results.seeds.size} scenarios ok, {results.failed} failed in {seconds:.1f} s -> {report}")
    return 1 if results.seeds.size == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
