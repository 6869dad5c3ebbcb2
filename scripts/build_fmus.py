#!/usr/bin/env python3
"""Build FMI 2.0 FMUs of the KaplanHydro examples (or of the named models).

  scripts/build_fmus.py [--tool auto|omc|rumoca] [--out build/fmus] [MODEL ...]

MODEL is a full name (KaplanHydro.Examples.OpenLoopPlant) or an example's short
name (OpenLoopPlant).  --tool auto uses omc when it is on PATH, else the
rumoca + CasADi route.  The script also rewrites scripts/build_fmus.mos, the
OpenModelica script for the same examples.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from kaplantools.fmu.build import TOOLS, build_all, resolve_tool
from kaplantools.fmu.errors import FmuBuildError
from kaplantools.library import example_models
from kaplantools.fmu.omc import write_mos
from kaplantools.paths import DEFAULT_FMU_DIR, LIBRARY_DIR, REPO_ROOT

MOS_PATH = REPO_ROOT / "scripts" / "build_fmus.mos"


def _full_name(name: str, examples: list[str]) -> str:
    if "." in name:
        return name
    matches = [e for e in examples if e.rsplit(".", 1)[-1] == name]
    if not matches:
        raise SystemExit(f"unknown example {name!r}; examples: {', '.join(e.rsplit('.', 1)[-1] for e in examples)}")
    return matches[0]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", choices=TOOLS, default="auto")
    parser.add_argument("--out", type=Path, default=DEFAULT_FMU_DIR, help="output directory (default: build/fmus)")
    parser.add_argument("models", nargs="*", metavar="MODEL")
    args = parser.parse_args(argv)
    examples = example_models(LIBRARY_DIR)
    write_mos(MOS_PATH, examples)
    models = [_full_name(m, examples) for m in args.models] or examples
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
