#!/usr/bin/env python3
"""Tune a hydro unit's speed governor by Kundur's temporary-droop rule and check it.

Rt = [2.3 - (Tw - 1)*0.15]*Tw/Tm and Tr = [5.0 - (Tw - 1)*0.5]*Tw with Tm = 2H (Kundur, Power System
Stability and Control, section 9.2); the linearised HYGOV loop with these settings gives the margins
and the frequency after a load step; unless --no-fmu, the island load step of the library's example
(KaplanHydro.Examples.IslandLoadStep) runs on its FMU with the equivalent PI gains Kp = 1/Rt,
Ki = 1/(Rt*Tr). Defaults: the reference Kaplan unit (Tw = 1.498 s, H = 3 s).
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from kaplantools.cli import output_folder, require_writable
from kaplantools.governor.design import PlantData, design_governor, tuning_table_markdown, tuning_table_text
from kaplantools.governor.tuning import TuningRuleError
from kaplantools.paths import DEFAULT_FMU_DIR
from kaplantools.turbine.reference import reference_unit

UNIT = reference_unit()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    defaults = PlantData()
    parser.add_argument("--Tw", type=float, default=round(UNIT.Tw, 3),
                        help=f"water starting time [s] (default: the reference unit's {UNIT.Tw:.3f})")
    parser.add_argument("--H", type=float, default=UNIT.H_inertia,
                        help=f"inertia constant [s] (default: the reference unit's {UNIT.H_inertia:g})")
    parser.add_argument("--R", type=float, default=defaults.R, help=f"permanent droop [pu] (default {defaults.R:g})")
    parser.add_argument("--Tg", type=float, default=defaults.Tg, help=f"gate servo time constant [s] (default {defaults.Tg:g})")
    parser.add_argument("--Tf", type=float, default=defaults.Tf, help=f"speed filter time constant [s] (default {defaults.Tf:g})")
    parser.add_argument("--At", type=float, default=defaults.At, help=f"turbine gain [pu] (default {defaults.At:g})")
    parser.add_argument("--q0", type=float, default=defaults.q0, help=f"operating flow [pu] (default {defaults.q0:g})")
    parser.add_argument("--qNL", type=float, default=defaults.qNL, help=f"no-load flow [pu] (default {defaults.qNL:g})")
    parser.add_argument("--D", type=float, default=defaults.D, help=f"load damping [pu/pu] (default {defaults.D:g})")
    parser.add_argument("--droop-on-gate", action="store_true",
                        help="feed the permanent droop back from the gate position (the library's DroopPIDGovernor) "
                             "instead of the gate setpoint (HYGOV)")
    parser.add_argument("--dP", type=float, default=defaults.dP, help=f"load step [pu] (default {defaults.dP:g})")
    parser.add_argument("--out", type=output_folder, default=None,
                        help="folder for the figures, governor.json and governor.md")
    parser.add_argument("--no-fmu", action="store_true", help="skip the island load step on the FMU")
    parser.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR / "governor",
                        help="where the island example's tunable FMU is (built there if missing; default build/fmus/governor)")
    args = parser.parse_args(argv)
    require_writable(parser, args.out, folder=True, expected_bytes=10 << 20)  # figures, governor.json/.md

    plant = PlantData(R=args.R, Tg=args.Tg, Tf=args.Tf, At=args.At, q0=args.q0, qNL=args.qNL, D=args.D, dP=args.dP,
                      droop_on_gate=args.droop_on_gate)
    try:
        design = design_governor(args.Tw, args.H, plant)
    except TuningRuleError as error:
        print(f"design_governor: {error}", file=sys.stderr)
        return 1
    except ValueError as error:  # a loop parameter out of range (LoopParameters says which)
        print(f"design_governor: {error}", file=sys.stderr)
        return 1

    island = None
    if not args.no_fmu:
        from kaplantools.fmu.errors import FmuBuildError, FmuSimulationError
        from kaplantools.governor.island import IslandModelMissing, simulate_island, tunable_simulator

        try:
            island = simulate_island(design.settings, tunable_simulator(args.fmu_dir), R=args.R)
        except IslandModelMissing as error:
            print(f"design_governor: {error}; run with --no-fmu for the linear design alone", file=sys.stderr)
            return 1
        except (FmuBuildError, FmuSimulationError) as error:
            # A failed run is a result of the settings (or of the build), not a bug of the script: say why.
            print(f"design_governor: island load step failed: {' '.join(str(error).split())}", file=sys.stderr)
            return 1

    print(tuning_table_text([design]))
    numbers = design.to_dict()
    load = numbers["load_step"]
    print(f"linear loop, load step {plant.dP:g} pu: nadir {load['nadir_Hz']:+.4f} Hz, steady "
          f"{50.0 * load['steady_dw_pu']:+.4f} Hz (droop -dP/(At/R + D)), settles (2 %) in "
          f"{load['settling_time_2pc_s'] or float('inf'):.1f} s")
    if island is not None:
        numbers["island"] = island.to_dict()
        print(f"FMU {island.model}: nadir {island.nadir_Hz:.4f} Hz (dip {island.f_rated - island.nadir_Hz:.4f} Hz), "
              f"final {island.final_Hz:.4f} Hz, settles (2 %) in {island.settling_time_s:.1f} s after the step")
    if args.out is not None:
        for path in write_outputs(args.out, design, island, numbers):
            print(f"wrote {path}")
    return 0


def write_outputs(out: Path, design, island, numbers: dict) -> list[Path]:
    """Figures, governor.json and governor.md, written to a staging folder first and then moved into ``out``.

    The staging folder lies inside ``out`` (checked before the work), not beside it: the folder
    that holds ``out`` may be one this user cannot write.
    """
    from kaplantools.governor.figures import plot_bode, plot_load_steps

    out.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(dir=out, prefix=".staging-") as staging_name:
        staging = Path(staging_name)
        figures = [plot_bode([design], staging / "governor_bode.png"),
                   plot_load_steps([design], staging / "governor_load_step.png", island)]
        (staging / "governor.json").write_text(json.dumps(numbers, indent=2) + "\n")
        lines = ["# Governor tuning (Kundur section 9.2, linearised HYGOV loop)", "", tuning_table_markdown([design]), ""]
        if island is not None:
            lines.append(f"Island load step on the FMU of `{island.model}`: nadir {island.nadir_Hz:.4f} Hz, "
                         f"final {island.final_Hz:.4f} Hz, settling (2 %) {island.settling_time_s:.1f} s.")
            lines.append("")
        lines += [f"![{p.stem}]({p.name})" for p in figures]
        (staging / "governor.md").write_text("\n".join(lines) + "\n")
        for produced in sorted(staging.iterdir()):
            produced.replace(out / produced.name)
            written.append(out / produced.name)
    return written


if __name__ == "__main__":
    sys.exit(main())
