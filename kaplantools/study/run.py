"""The main job: run the section 3.3 study and write figures, numbers and the report."""
from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from kaplantools.control.report import control_markdown, run_design_study, write_figures
from kaplantools.control.simulation import Backend
from kaplantools.fmu.provenance import describe
from kaplantools.library import short_name
from kaplantools.outputs import check_output_location
from kaplantools.study.fcr import fcr_markdown, run_fcr_study, write_fcr_figures
from kaplantools.study.governor import governor_markdown, governor_numbers, run_governor_study, write_governor_figures
from kaplantools.study.kaplan import kaplan_markdown, run_kaplan_study, write_kaplan_figures
from kaplantools.simulation.simulators import fmu_simulator, native_simulator
from kaplantools.study.claims import evaluate_claims
from kaplantools.study.experiments import EXPERIMENTS, PLANT_MODEL, run_experiments
from kaplantools.study.report import plot_experiment, write_report, write_results_json
from kaplantools.study.river import river_markdown, river_numbers, run_river_study, write_river_figures
from kaplantools.study.ror import ror_markdown, ror_numbers, run_ror_study, write_ror_figures
from kaplantools.study.waterway import run_waterway_study, waterway_markdown, waterway_numbers, write_waterway_figures

#: Free space asked for the report's figures and files: the bound scripts/reproduce.py checks too.
REPORT_BYTES = 50 << 20

PREAMBLE = (
    "Every experiment is a parameter variant of `KaplanHydro.Examples.OpenLoopPlant` "
    "(thesis section 3.2.3 data otherwise: start at h = 18 m, Q = 200 m3/s, delta = 25 deg, "
    "theta = 45 deg), changed through start values and run for 200 000 s. "
    "Each figure shows both cases on one axis; each table compares the thesis's claim with "
    "the model's number."
)


def reproduce(out_dir: Path, fmu_dir: Path, simulator: str = "fmu",
              progress: Callable[[str], None] | None = None, waterway_simulator: str = "native",
              tool: str = "rumoca") -> Path:
    """Run every experiment and write ``out_dir``/{fig_*.png, results.json, report.md}.

    Everything is simulated before anything is written, and the files are written to
    a staging folder first, so a failed run leaves ``out_dir`` as it was.
    """
    for chosen in (simulator, waterway_simulator):
        if chosen not in ("fmu", "native"):
            raise ValueError(f"unknown simulator {chosen!r}: use 'fmu' or 'native'")
    # Before the minutes of work: OutputLocationError if out_dir (and so the staging folder in it) cannot be written.
    check_output_location(out_dir, REPORT_BYTES, folder=True)
    started = time.perf_counter()
    run = fmu_simulator(fmu_dir, tool=tool) if simulator == "fmu" else native_simulator
    results = run_experiments(run, progress=progress)
    claims = evaluate_claims(results)
    if progress is not None:
        progress("[4.2] identifying the level loop, designing the PI, running the closed loop")
    control_study = run_design_study(backend=Backend(simulator), fmu_dir=fmu_dir / "control")
    control_numbers = control_study.to_dict()
    if progress is not None:
        progress(f"[waterway] water hammer, surge tank, rigid against elastic ({waterway_simulator})")
    # Native by default: its closed-form checks were established on rumoca's simulator; the FMUs of the
    # waterway examples are compared with it in tests/test_fmu_build.py.
    waterway = run_waterway_study(fmu_simulator(fmu_dir / "waterway") if waterway_simulator == "fmu"
                                  else native_simulator)
    if progress is not None:
        progress(f"[river] a flood wave along a 30 km reach ({waterway_simulator})")
    river = run_river_study(fmu_simulator(fmu_dir / "river") if waterway_simulator == "fmu" else native_simulator)
    if progress is not None:
        progress("[run-of-river] a two-day flood through a three-unit plant (FMU)")
    # The FMU route whatever the simulator: rumoca's native simulator does not get through the two days.
    ror = run_ror_study(fmu_simulator(fmu_dir / "ror", tool=tool))
    if progress is not None:
        progress("[Kaplan] efficiency curves and the double-regulation step")
    kaplan_results = run_kaplan_study(run)
    if progress is not None:
        progress("[governor] tuning table, island load step, load rejection, HYGOV on a grid")
    governor = run_governor_study(run)
    if progress is not None:
        progress("[FCR] FCR-N, FCR-D up and FCR-D down prequalification of the reference unit (one operating condition)")
    fcr_results = run_fcr_study(fmu_dir)
    elapsed = time.perf_counter() - started

    out_dir.mkdir(parents=True, exist_ok=True)
    # Staged inside out_dir, which was checked before the work; the folder holding it may be read-only.
    with tempfile.TemporaryDirectory(dir=out_dir, prefix=".staging-") as staging_name:
        staging = Path(staging_name)
        figures = {exp.key: plot_experiment(exp, results[exp.key], staging) for exp in EXPERIMENTS}
        control_figures = write_figures(control_study, staging)
        waterway_figures = write_waterway_figures(waterway, staging)
        river_figures = write_river_figures(river, staging)
        ror_figures = write_ror_figures(ror, staging)
        kaplan_figures = write_kaplan_figures(kaplan_results, staging)
        governor_figures = write_governor_figures(governor, staging)
        fcr_figures = write_fcr_figures(fcr_results, staging)
        write_results_json(results, claims, staging / "results.json",
                           {"control": control_numbers, "waterway": waterway_numbers(waterway),
                            "river": river_numbers(river), "ror": ror_numbers(ror), "governor": governor_numbers(governor), "fcr": fcr_results,
                            "simulator": simulator, "waterway_simulator": waterway_simulator, "wall_time_s": elapsed,
                            "fmu_tool": tool if simulator == "fmu" else None})
        backend = (f"the FMU of {PLANT_MODEL} {describe(fmu_dir / f'{short_name(PLANT_MODEL)}.fmu')}, in fmpy "
                   "(Model Exchange, CVode)" if simulator == "fmu" else "rumoca's native simulator")
        write_report(results, claims, figures, staging / "report.md", PREAMBLE + f" Simulated with {backend}.",
                     appendix=control_markdown(control_numbers, control_figures) + "\n\n"
                     + waterway_markdown(waterway, waterway_figures) + "\n\n"
                     + river_markdown(river, river_figures) + "\n\n"
                     + ror_markdown(ror, ror_figures) + "\n\n"
                     + kaplan_markdown(kaplan_results, kaplan_figures) + "\n\n"
                     + governor_markdown(governor, governor_figures) + "\n\n"
                     + fcr_markdown(fcr_results, fcr_figures))
        for produced in sorted(staging.iterdir()):
            produced.replace(out_dir / produced.name)
    if progress is not None:
        progress(f"done in {elapsed:.1f} s")
    return out_dir / "report.md"
