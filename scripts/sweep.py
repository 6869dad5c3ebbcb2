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

The rows are written to ``<out>.partial`` in case order while the sweep runs; the complete
table then takes the name ``<out>`` by an atomic rename (an earlier ``<out>`` is untouched
until then). ``<out>.lock`` keeps a second sweep from writing the same output. Ctrl-C or
SIGTERM stops the sweep: no case is started any more, the running ones get ``--grace``
seconds, and the finished rows stay in ``<out>.partial``; ``--resume`` continues from there
and gives the same table as an uninterrupted run. A worker process that dies (a crash in
the FMU) costs only its case, which is run once more on a fresh worker and else recorded
as failed with the cause.

Exit status:
  0    the sweep completed (a case whose model failed is a row with status "failed")
  1    it completed, but every case failed; with --strict: any case failed
  2    nothing was run: a bad option or spec, a set-up error (e.g. a variable the model
       does not have, a parameter that cannot be set), an output that cannot be written,
       is locked by another sweep, or a partial output that --resume cannot continue
  3    the sweep did not complete: an infrastructure failure after cases had run (e.g. a
       lost cluster, a worker process that can no longer be started, a full disk); the
       finished rows are kept for --resume
  130  interrupted by SIGINT (Ctrl-C), 143 by SIGTERM; the finished rows are kept
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kaplantools.cli import output_file
from kaplantools.library import short_name
from kaplantools.paths import DEFAULT_FMU_DIR, DEFAULT_RESULTS_DIR
from kaplantools.sweep.engine import default_workers
from kaplantools.sweep.output import ProgressBar
from kaplantools.sweep.runners import DRIVERS, resolve_driver
from kaplantools.sweep.spec import (
    DEFAULT_OUTPUTS,
    load_spec,
    parse_range_option,
    parse_set_option,
    parse_values_option,
    spec_from_dict,
)
from kaplantools.sweep.stream import run_sweep_to_csv
from kaplantools.sweep.study_run import run_study_sweep


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("spec", nargs="?", type=Path, help="JSON sweep spec (else give --model and the options below)")
    p.add_argument("--model", help="example name, e.g. OpenLoopPlant, or a qualified class name")
    p.add_argument("--stop-time", type=float, help="simulated horizon [s]")
    p.add_argument("--interval", type=float, help="output interval [s]")
    p.add_argument("--output", action="append", metavar="NAME",
                   help=f"variable to summarise (repeatable; default {', '.join(DEFAULT_OUTPUTS)})")
    p.add_argument("--random", type=int, metavar="N", help="number of random cases")
    p.add_argument("--seed", type=int, help="seed of the random cases (with --random; default 0)")
    p.add_argument("--range", action="append", default=[], metavar="NAME=LOW:HIGH", help="random range (repeatable)")
    p.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...", help="grid values (repeatable)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="value fixed in every case")
    p.add_argument("--rtol", type=float, help="solver relative tolerance")
    p.add_argument("--inflow-csv", type=Path, metavar="CSV",
                   help="inflow series (columns time, Q_in) fed to the model's input Q_in in every case")
    p.add_argument("--workers", type=int, default=default_workers(), help="worker processes (default: all cores)")
    p.add_argument("--backend", choices=("fmu", "native"), default="fmu")
    p.add_argument("--driver", choices=DRIVERS, default="auto",
                   help="FMU simulation loop: auto (default: the compiled loop, a chunk of cases per call in C, "
                        "where it can run, else the lean loop), the package's lean Python loop, fmpy.simulate_fmu, "
                        "or the compiled loop; all give the same rows. The loop used is printed")
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    p.add_argument("--out", type=output_file(".csv"), help="CSV file (default results/sweep_<Model>.csv)")
    p.add_argument("--dask", metavar="ADDRESS",
                   help="run on the dask.distributed scheduler at ADDRESS, or on a new local cluster: local:N")
    p.add_argument("--chunk-size", type=int, default=16, help="cases per dask task (with --dask)")
    p.add_argument("--time-limit", type=float, metavar="SECONDS",
                   help="with --dask: a case running longer is killed and reported failed")
    p.add_argument("--resume", action="store_true",
                   help="continue the interrupted sweep whose rows are in <out>.partial (the same spec and options)")
    p.add_argument("--grace", type=float, default=10.0, metavar="SECONDS",
                   help="after Ctrl-C or SIGTERM, how long the running cases may finish (default 10)")
    p.add_argument("--strict", action="store_true", help="exit with status 1 when any case failed")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _conflicts(args: argparse.Namespace) -> str | None:
    """The first pair of options that contradict each other, as a usage message."""
    if args.random is not None and args.grid:
        return "--grid and --random exclude each other: give a grid or a random sample"
    if args.range and args.random is None:
        return "--range needs --random N (the number of random cases)"
    if args.seed is not None and args.random is None:
        return "--seed needs --random N"
    varied = {parse_values_option(g)[0] for g in args.grid} | {parse_range_option(r)[0] for r in args.range}
    fixed = {parse_set_option(item)[0] for item in args.set}
    both = sorted(varied & fixed)
    if both:
        return f"--set {both[0]} contradicts --grid/--range {both[0]}: a parameter is either fixed or varied"
    if args.workers < 1:
        return f"--workers must be at least 1, got {args.workers}"
    if args.chunk_size < 1:
        return f"--chunk-size must be at least 1, got {args.chunk_size}"
    if not args.grace >= 0:
        return f"--grace must be zero or positive, got {args.grace}"
    if args.time_limit is not None and not args.time_limit > 0:
        return f"--time-limit must be positive, got {args.time_limit}"
    return None


def _overrides(args: argparse.Namespace) -> dict[str, object]:
    """The spec keys given on the command line; they replace those of a spec file."""
    data: dict[str, object] = {}
    for key, value in (("model", args.model), ("stop_time", args.stop_time), ("output_interval", args.interval),
                       ("outputs", args.output), ("relative_tolerance", args.rtol)):
        if value is not None:
            data[key] = value
    if args.random is not None:
        data["random"] = {"n": args.random, "seed": args.seed or 0,
                          "ranges": dict(map(parse_range_option, args.range))}
    elif args.grid:
        data["grid"] = dict(map(parse_values_option, args.grid))
    if args.inflow_csv is not None:
        data["inflow"] = {"input": "Q_in", "csv": str(args.inflow_csv.resolve())}
    if args.set:
        data["fixed"] = dict(map(parse_set_option, args.set))
    return data


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        conflict = _conflicts(args)
    except ValueError as error:
        parser.error(str(error))
    if conflict:
        parser.error(conflict)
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
    driver = _driver(spec, args)
    outcome = run_study_sweep("sweep", out, lambda stop: run_sweep_to_csv(
        spec, out, backend=args.backend, fmu_dir=args.fmu_dir, driver=driver, workers=args.workers, dask=args.dask,
        chunk_size=args.chunk_size, time_limit=args.time_limit, resume=args.resume, stop=stop, grace=args.grace,
        progress=None if args.quiet else ProgressBar()), rows="cases")
    if isinstance(outcome, int):
        return outcome
    ok = outcome.rows - outcome.failed
    resumed = f" ({outcome.resumed} from the earlier run)" if outcome.resumed else ""
    print(f"{outcome.rows} runs{resumed}, {ok} ok, {outcome.failed} failed -> {out}")
    for reason, count in sorted(outcome.failures.items(), key=lambda item: -item[1]):
        print(f"  {count:5d} x {reason}")
    # A table of failures is still written for its reasons, but no script should take it for results.
    if outcome.rows and outcome.failed == outcome.rows:
        return 1
    return 1 if args.strict and outcome.failed else 0


def _driver(spec, args: argparse.Namespace) -> str:  # noqa: ANN001 - a SweepSpec
    """The FMU loop of the sweep, named on stderr; --driver as given where no FMU loop runs or no FMU is there
    yet (the sweep then stops with its own error)."""
    fmu = args.fmu_dir / f"{short_name(spec.qualified_model)}.fmu"
    if args.backend != "fmu" or not fmu.is_file():
        return args.driver
    if spec.inflow is not None or spec.indicators is not None:
        print("sweep: driver lean (inflow series and indicators run in the lean loop)", file=sys.stderr)
        return args.driver
    driver, why = resolve_driver(args.driver, fmu)
    print(f"sweep: driver {driver} ({why})", file=sys.stderr)
    return driver


if __name__ == "__main__":
    sys.exit(main())
