"""Report section of the FCR prequalification: the reference unit's result in one operating condition, for FCR-N
and FCR-D in both directions.

Runs :func:`kaplantools.fcr.prequalification.run_prequalification` on the two test-bench FMUs (built into
``fmu_dir`` when missing) for high load and high droop, the document's first operating condition, and
renders the pass/fail table and the figures of :mod:`kaplantools.fcr.report`.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from kaplantools.fcr.prequalification import (DEFAULT_PRODUCTS, PRODUCTS, FcrTestPlan, default_conditions,
                                              run_prequalification)
from kaplantools.fcr.report import figures, markdown


def run_fcr_study(fmu_dir: Path, workers: int = 2) -> list[dict[str, Any]]:
    from kaplantools.fmu.build import build_fmu

    for spec in PRODUCTS.values():
        if not (fmu_dir / f"{spec['model']}.fmu").is_file():
            build_fmu(f"KaplanHydro.Examples.FCR.{spec['model']}", fmu_dir)
    # All three products: FCR-D downwards is a product of its own (its own capacity and the per-entity limit on
    # the downward direction), on the same bench as FCR-D upwards.
    return run_prequalification(fmu_dir, default_conditions()[:1], FcrTestPlan(), workers=workers,
                                products=DEFAULT_PRODUCTS)


def write_fcr_figures(results: list[dict[str, Any]], out_dir: Path) -> list[Path]:
    return figures(results, out_dir)


def fcr_markdown(results: list[dict[str, Any]], figure_paths: list[Path]) -> str:
    body = markdown(results).split("\n", 2)[2]  # the table without its own title
    lines = ["## Frequency containment reserves: prequalification for FCR-N, FCR-D upwards and FCR-D downwards", "",
             "The reference Kaplan unit with the governor settings of `Control.Governors.FCRN` and `FCRD` on the test "
             "benches of `KaplanHydro.Examples.FCR` (test frequency in place of the governor's frequency input, "
             "generator on a 50 Hz bus), high load (gate 0.7) and high droop; the whole procedure and its "
             "choices: docs/fcr.md, `scripts/fcr_prequalification.py`.", "", body]
    lines += [f"![{p.stem}]({p.name})" for p in figure_paths]
    return "\n".join(lines) + "\n"
