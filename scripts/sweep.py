"""Run an example model over a grid or a random sample of parameters; one CSV row per run.

Examples::

    python scripts/sweep.py spec.json --workers 2 --out results/sweep.csv
    python scripts/sweep.py --model OpenLoopPlant --stop-time 200000 --interval 1000 \\
        --random 200 --seed 1 --range source.Q_fixed=50:600 --range dam.A=1e4:1e6
    python scripts/sweep.py --model OpenLoopPlant --stop-time 86400 --interval 600 \\
        --grid source.Q_fixed=100,200,300 --grid turbine.r=1.5,2,3
    python scripts/sweep.py spec.json --dask tcp://scheduler:8786 --time-limit 60 --out big.csv
    python scripts/sweep.py spec.json --dask local:2 --out sweep.csv

With ``--dask`` the sweep runs on a dask.distributed cluster (``local:N`` starts one of N
workers on this machine, loopback only) and the CSV is written while the runs finish, in
case order; ``--time-limit`` stops a case that runs longer (it is killed, and its row says
"time limit").

The FMU ``build/fmus/<Model>.fmu`` must exist (``--backend native`` runs rumoca instead).
Exit status: 0 when any run succeeded, 1 when every run failed (the CSV is still
written), 2 for a bad spec or set-up, e.g. a variable the model does not have
(nothing is written then).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kaplantools.cli import output_file
from kaplantools.library import short_name
from kaplantools.paths import DEFAULT_FMU_DIR, DEFAULT_RESULTS_DIR
from kaplantools.sweep.engine import SweepSetupError, default_workers, run_sweep
from kaplantools.sweep.output import ProgressBar, failure_counts, write_csv
from kaplantools.sweep.runners import DRIVERS
from kaplantools.sweep.spec import (
    DEFAULT_OUTPUTS,
    parse_range_option,
    load_spec,
    parse_values_option,
    spec_from_dict,
)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("spec", nargs="?", type=Path, help="JSON sweep spec (else give --model and the options below)")
    p.add_argument("--model", help="example name, e.g. OpenLoopPlant, or a qualified class name")
    p.add_argument("--stop-time", type=float, help="simulated horizon [s]")
    p.add_argument("--interval", type=float, help="output interval [s]")
    p.add_argument("--output", action="append", metavar="NAME",
                   help=f"variable to summarise (repeatable; default {', '.join(DEFAULT_OUTPUTS)})")
    p.add_argument("--random", type=int, metavar="N", help="number of random cases")
    p.add_argument("--seed", type=int, default=0, help="seed of the random cases")
    p.add_argument("--range", action="append", default=[], metavar="NAME=LOW:HIGH", help="random range (repeatable)")
    p.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...", help="grid values (repeatable)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="value fixed in every case")
    p.add_argument("--rtol", type=float, help="solver relative tolerance")
    p.add_argument("--inflow-csv", type=Path, metavar="CSV",
                   help="inflow series (columns time, Q_in) fed to the model's input Q_in in every case")
    p.add_argument("--workers", type=int, default=default_workers(), help="worker processes (default: all cores)")
    p.add_argument("--backend", choices=("fmu", "native"), default="fmu")
    p.add_argument("--driver", choices=DRIVERS, default="lean",
                   help="FMU simulation loop: the package's lean Python loop, fmpy.simulate_fmu, or the compiled "
                        "loop (a chunk of cases per call in C, about 6x faster); all give the same rows")
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    p.add_argument("--out", type=output_file(".csv"), help="CSV file (default results/sweep_<Model>.csv)")
    p.add_argument("--dask", metavar="ADDRESS",
                   help="run on the dask.distributed scheduler at ADDRESS, or on a new local cluster: local:N")
    p.add_argument("--chunk-size", type=int, default=16, help="cases per dask task (with --dask)")
    p.add_argument("--time-limit", type=float, metavar="SECONDS",
                   help="with --dask: a case running longer is killed and reported failed")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _overrides(args: argparse.Namespace) -> dict[str, object]:
    """The spec keys given on the command line; they replace those of a spec file."""
    data: dict[str, object] = {}
    for key, value in (("model", args.model), ("stop_time", args.stop_time), ("output_interval", args.interval),
                       ("outputs", args.output), ("relative_tolerance", args.rtol)):
        if value is not None:
            data[key] = value
    if args.random is not None:
        data["random"] = {"n": args.random, "seed": args.seed, "ranges": dict(map(parse_range_option, args.range))}
    elif args.grid:
        data["grid"] = dict(map(parse_values_option, args.grid))
    if args.inflow_csv is not None:
        data["inflow"] = {"input": "Q_in", "csv": str(args.inflow_csv.resolve())}
    if args.set:
        fixed = {}
        for item in args.set:
            name, _, value = item.partition("=")
            fixed[name.strip()] = float(value)
        data["fixed"] = fixed
    return data


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        overrides = _overrides(args)
        spec = spec_from_dict(overrides) if args.spec is None else load_spec(args.spec, overrides)
        model = spec.qualified_model
    except (ValueError, OSError) as error:
        print(f"sweep: {error}", file=sys.stderr)
        return 2
    except KeyError as error:
        print(f"sweep: {error.args[0]}", file=sys.stderr)
        return 2
    out = args.out or DEFAULT_RESULTS_DIR / f"sweep_{short_name(model)}.csv"
    if args.time_limit is not None and args.dask is None:
        print("sweep: --time-limit needs --dask (e.g. --dask local:2)", file=sys.stderr)
        return 2
    if args.dask is not None:
        return _run_on_dask(args, spec, out)
    try:
        rows = run_sweep(spec, workers=args.workers, backend=args.backend, fmu_dir=args.fmu_dir,
                         progress=None if args.quiet else ProgressBar(), driver=args.driver)
    except (FileNotFoundError, SweepSetupError, ValueError) as error:
        print(f"sweep: {error}", file=sys.stderr)
        return 2
    write_csv(rows, spec.parameter_names, spec.outputs, out, spec.indicator_columns)
    failed = sum(not r.ok for r in rows)
    print(f"{len(rows)} runs, {len(rows) - failed} ok, {failed} failed -> {out}")
    for reason, count in sorted(failure_counts(rows).items(), key=lambda item: -item[1]):
        print(f"  {count:5d} x {reason}")
    # A table of failures is still written for its reasons, but no script should take it for results.
    return 1 if rows and failed == len(rows) else 0


def _run_on_dask(args: argparse.Namespace, spec, out: Path) -> int:
    from kaplantools.sweep.dask_engine import run_sweep_dask

    try:
        summary = run_sweep_dask(spec, args.dask, out, backend=args.backend, fmu_dir=args.fmu_dir,
                                 driver=args.driver, chunk_size=args.chunk_size, time_limit=args.time_limit,
                                 progress=None if args.quiet else ProgressBar())
    except (FileNotFoundError, SweepSetupError, ValueError, OSError) as error:
        print(f"sweep: {error}", file=sys.stderr)
        return 2
    print(f"{summary.rows} runs, {summary.rows - summary.failed} ok, {summary.failed} failed -> {out}")
    for reason, count in sorted(summary.failures.items(), key=lambda item: -item[1]):
        print(f"  {count:5d} x {reason}")
    return 1 if summary.rows and summary.failed == summary.rows else 0


if __name__ == "__main__":
    sys.exit(main())
