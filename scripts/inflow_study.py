"""Monte Carlo study: N one-year inflow scenarios of the dam-level-controlled plant.

Writes into the folder --out: ``inflow_scenarios.csv`` (one row per scenario), histograms of
the annual energy and of the lowest level, and ``inflow_study.md``. Examples::

    python scripts/inflow_study.py --scenarios 1000 --workers 2 --out results/inflow/
    python scripts/inflow_study.py --scenarios 1000 --dask local:2 --out results/inflow/
    python scripts/inflow_study.py --scenarios 5 --days 30 --out /tmp/inflow/

The FMU build/fmus/DamLevelControlIO.fmu is built first when it is missing.

The scenarios' rows are written to ``inflow_scenarios.csv.partial`` while the study runs and the table
takes its name when it is complete; a second study into the same folder is refused while the first runs.
Ctrl-C or SIGTERM stops the study with the finished rows kept, and ``--resume`` continues it to the
table of an uninterrupted run (give the same options). Exit status as scripts/sweep.py: 0 done, 1 every
scenario failed, 2 nothing was run (bad options, a locked output, a partial output to resume or that
--resume cannot continue), 3 stopped by a failure of the machinery (rows kept), 130/143 interrupted.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kaplantools.cli import output_folder, require_writable
from kaplantools.paths import DEFAULT_FMU_DIR, DEFAULT_RESULTS_DIR
from kaplantools.sweep.engine import default_workers
from kaplantools.sweep.inflow import Hydrograph, add_scenario_options, hydrograph_from_options
from kaplantools.sweep.inflow_study import MODEL, StudySetup, plot_histograms, read_results, run_study, write_report
from kaplantools.sweep.output import ProgressBar
from kaplantools.sweep.study_run import run_study_sweep


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_scenario_options(p, Hydrograph(), default_workers())
    p.add_argument("--level", type=float, default=5.5, help="level whose hours-below are counted [m]")
    p.add_argument("--dask", metavar="ADDRESS", help="run on a dask scheduler, or local:N")
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    p.add_argument("--out", type=output_folder, default=DEFAULT_RESULTS_DIR / "inflow", help="output folder")
    p.add_argument("--resume", action="store_true",
                   help="continue the interrupted study whose rows are in <out>/inflow_scenarios.csv.partial "
                        "(the same options)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    # The scenarios' CSV (a row is ~1 kB), the histograms and the report.
    require_writable(p, args.out, folder=True, expected_bytes=(10 << 20) + 1024 * max(args.scenarios, 0))
    try:
        setup = StudySetup(scenarios=args.scenarios, days=args.days, level_below=args.level,
                           hydrograph=hydrograph_from_options(args, Hydrograph()))
        setup.spec()
    except ValueError as error:
        print(f"inflow_study: {error}", file=sys.stderr)
        return 2
    fmu = args.fmu_dir / "DamLevelControlIO.fmu"
    if not fmu.is_file():
        from kaplantools.fmu.build import build_fmu

        build_fmu(MODEL, args.fmu_dir)
    csv_path = args.out / "inflow_scenarios.csv"
    outcome = run_study_sweep("inflow_study", csv_path, lambda stop: run_study(
        setup, csv_path, args.fmu_dir, workers=args.workers, dask=args.dask,
        progress=None if args.quiet else ProgressBar(), resume=args.resume, stop=stop))
    if isinstance(outcome, int):
        return outcome
    results = read_results(csv_path, setup.level_below)
    figures = plot_histograms(results, setup, args.out)
    report = write_report(results, setup, csv_path, figures, args.out / "inflow_study.md")
    print(f"{results.energy_MWh.size} scenarios ok, {results.failed} failed -> {report}")
    return 1 if results.energy_MWh.size == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
