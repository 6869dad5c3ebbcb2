#!/usr/bin/env python3
"""Build FMI 2.0 FMUs of the KaplanHydro examples (or of the named models).

  scripts/build_fmus.py [--tool auto|omc|rumoca] [--out build/fmus] [MODEL ...]
  scripts/build_fmus.py --write-mos [PATH]

MODEL is a full name (KaplanHydro.Examples.OpenLoopPlant) or an example's short
name (OpenLoopPlant).  --tool auto uses omc when it is on PATH, else the
rumoca + CasADi route.  --write-mos only writes the OpenModelica script that
exports every example (default scripts/build_fmus.mos, the committed copy; rerun
it after adding an example) and builds nothing.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from kaplantools.cli import output_folder
from kaplantools.fmu.build import TOOLS, build_all, resolve_tool
from kaplantools.fmu.errors import FmuBuildError
from kaplantools.fmu.omc import write_mos
from kaplantools.library import example_models, qualified_name
from kaplantools.paths import DEFAULT_FMU_DIR, LIBRARY_DIR, REPO_ROOT

MOS_PATH = REPO_ROOT / "scripts" / "build_fmus.mos"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", choices=TOOLS, default="auto")
    parser.add_argument("--out", type=output_folder, default=DEFAULT_FMU_DIR, help="output directory (default: build/fmus)")
    parser.add_argument("--write-mos", nargs="?", type=Path, const=MOS_PATH, default=None, metavar="PATH",
                        help="write the OpenModelica script of every example to PATH "
                             "(default: scripts/build_fmus.mos) and build nothing")
    parser.add_argument("models", nargs="*", metavar="MODEL")
    args = parser.parse_args(argv)
    examples = example_models(LIBRARY_DIR)
    if args.write_mos is not None:
        if args.models:
            parser.error("--write-mos writes the script of every example; give no MODEL")
        print(write_mos(args.write_mos, examples))
        return 0
    try:
        models = [qualified_name(m) for m in args.models] or examples
    except KeyError as error:
        print(f"error: {error.args[0]}", file=sys.stderr)
        return 1
    tool = resolve_tool(args.tool)
    t0 = time.perf_counter()
    try:
        paths = build_all(args.out, tool=tool, models=models)
    except FmuBuildError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    for path in paths:
        print(path)
    print(f"built {len(paths)} FMU(s) with {tool} in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
