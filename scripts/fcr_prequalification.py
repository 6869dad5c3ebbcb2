"""Prequalification of the reference Kaplan unit for FCR-N and FCR-D on the test-bench FMUs.

    python scripts/fcr_prequalification.py --out DIR [--fmu-dir DIR] [--workers 2] [--conditions all|one] [--tune]

Builds the two bench FMUs (KaplanHydro.Examples.FCR.FCRNTest, FCRDTest) into --fmu-dir unless they are
there, runs every test of FCR-N, FCR-D upwards and FCR-D downwards in parallel through the sweep engine,
evaluates the requirements and writes DIR/report.md, DIR/fcr_prequalification.json and the Bode, Nyquist and
performance figures. With --tune the governor settings are first searched (kaplantools.fcr.tuning): FCR-N on
the linearised unit, FCR-D on the linearised unit (stability) and the FMU's ramp test (activation, energy,
deactivation); the prequalification is then run with the chosen ones, which confirms them on the nonlinear FMU.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from kaplantools.fcr.errors import FcrInputError
from kaplantools.fcr.prequalification import PRODUCTS, FcrTestPlan, default_conditions, run_prequalification
from kaplantools.fcr.report import write_report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="folder for report.md, the JSON and the figures")
    parser.add_argument("--fmu-dir", type=Path, default=Path("build/fcr_fmus"), help="folder of the bench FMUs")
    parser.add_argument("--workers", type=int, default=2, help="parallel simulation processes")
    parser.add_argument("--conditions", choices=("all", "one"), default="all",
                        help="all four operating conditions, or only high load with high droop")
    parser.add_argument("--amplitude", type=float, default=0.1, help="sine amplitude [Hz] (document: 0.1)")
    parser.add_argument("--transient", type=float, default=600.0, help="simulated time before the fitted periods [s]")
    parser.add_argument("--tune", action="store_true",
                        help="search the governor settings on the linearised unit, then confirm them on the FMU")
    args = parser.parse_args(argv)
    try:
        plan = FcrTestPlan(amplitude=args.amplitude, t_transient=args.transient)
        conditions = default_conditions()
        if args.conditions == "one":
            conditions = conditions[:1]
        build_s = ensure_fmus(args.fmu_dir)
        t0 = time.perf_counter()
        settings, tuning = None, None
        if args.tune:
            from kaplantools.fcr.tuning import tune_fcrd, tune_fcrn

            tuning = tune_fcrn(args.fmu_dir / "FCRNTest.fmu", conditions[0].y_op)
            best = tuning["best"]
            if best is None:
                raise FcrInputError("tuning: no candidate setting meets the FCR-N requirements on the linearised unit")
            tuning_d = tune_fcrd(args.fmu_dir / "FCRDTest.fmu", conditions[0].y_op, workers=args.workers)
            best_d = tuning_d["best"]
            if best_d is None:
                raise FcrInputError("tuning: no candidate setting qualifies for FCR-D on the FMU's ramp test")
            tuning["fcrd"] = tuning_d
            settings = {"FCR-N": best.settings(), "FCR-D": best_d.settings(), "FCR-D down": best_d.settings()}
        results = run_prequalification(args.fmu_dir, conditions, plan, workers=args.workers, settings=settings)
        seconds = time.perf_counter() - t0
    except FcrInputError as error:
        print(f"fcr_prequalification: {error}", file=sys.stderr)
        return 2
    extra = {"run_seconds": seconds, "build_seconds": build_s, "amplitude_Hz": plan.amplitude}
    if tuning is not None:
        from dataclasses import asdict

        extra["tuning"] = {"best": asdict(tuning["best"]), "candidates": [asdict(c) for c in tuning["candidates"]],
                           "fcrd": {"best": asdict(tuning["fcrd"]["best"]),
                                    "candidates": [asdict(c) for c in tuning["fcrd"]["candidates"]]}}
    paths = write_report(results, args.out, extra, seconds)
    for p in paths.values():
        print(p)
    return 0


def ensure_fmus(fmu_dir: Path) -> float:
    """Build the bench FMUs that are missing; the build time [s] (0 when both were there)."""
    from kaplantools.fmu.build import build_fmu

    t0 = time.perf_counter()
    for spec in PRODUCTS.values():
        if not (fmu_dir / f"{spec['model']}.fmu").is_file():
            build_fmu(f"KaplanHydro.Examples.FCR.{spec['model']}", fmu_dir)
    return time.perf_counter() - t0


if __name__ == "__main__":
    sys.exit(main())
