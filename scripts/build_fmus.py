#!/usr/bin/env python3
"""Build FMI 2.0 FMUs of the KaplanHydro examples (or of the named models).

  scripts/build_fmus.py [--tool auto|omc|rumoca] [--out build/fmus] [MODEL ...]
  scripts/build_fmus.py --write-mos [PATH]
  scripts/build_fmus.py --file path/to/MyPlant.mo [--path DIR ...] [--out DIR] MyPlant

MODEL is a full name (KaplanHydro.Examples.OpenLoopPlant) or an example's short
name (OpenLoopPlant).  --tool auto uses omc when it is on PATH, else the
rumoca + CasADi route.  --write-mos only writes the OpenModelica script that
exports every example (default scripts/build_fmus.mos, the committed copy; rerun
it after adding an example) and builds nothing.  --file builds the named
models (full names, at least one) of a file outside the library with the
rumoca route; --path (repeatable) adds library roots, such as a Modelica
Standard Library installation; the KaplanHydro root is always one.

With --tool omc and ccache on PATH, omc compiles through ccache, so that its
simulation runtime, the same C files in every FMU, is compiled once
(kaplantools.omc.ccache; $KAPLANHYDRO_OMC_CCACHE=off exports without it).
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from kaplantools.cli import output_folder, require_writable
from kaplantools.fmu.build import TOOLS, build_all, resolve_tool
from kaplantools.fmu.errors import FmuBuildError
from kaplantools.fmu.omc import write_mos
from kaplantools.fmu.user_model import build_user_fmu
from kaplantools.library import example_models, qualified_name
from kaplantools.omc.ccache import ccache_env
from kaplantools.paths import DEFAULT_FMU_DIR, LIBRARY_DIR, REPO_ROOT

MOS_PATH = REPO_ROOT / "scripts" / "build_fmus.mos"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", choices=TOOLS, default="auto")
    parser.add_argument("--out", type=output_folder, default=DEFAULT_FMU_DIR, help="output directory (default: build/fmus)")
    parser.add_argument("--write-mos", nargs="?", type=Path, const=MOS_PATH, default=None, metavar="PATH",
                        help="write the OpenModelica script of every example to PATH "
                             "(default: scripts/build_fmus.mos) and build nothing")
    parser.add_argument("--file", type=Path, default=None, metavar="FILE",
                        help="build MODEL(s) defined in this Modelica file outside the library (rumoca route)")
    parser.add_argument("--path", type=Path, action="append", default=[], metavar="DIR",
                        help="with --file: a further library root, e.g. a Modelica Standard Library folder (repeatable)")
    parser.add_argument("models", nargs="*", metavar="MODEL")
    args = parser.parse_args(argv)
    if args.write_mos is not None:
        require_writable(parser, args.write_mos, folder=False, expected_bytes=1 << 20)
    else:
        require_writable(parser, args.out, folder=True, expected_bytes=100 << 20)  # an FMU is a few MB
    if args.path and args.file is None:
        parser.error("--path needs --file")
    if args.file is not None:
        return _build_file(parser, args)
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
    via = ""
    if tool == "omc":
        # omc's export works in a folder of tempfile's (kaplantools.fmu.omc), so that is the base folder.
        try:
            launcher = ccache_env(os.environ, Path(tempfile.gettempdir()))
        except ValueError as error:
            print(f"error: {error}", file=sys.stderr)
            return 1
        os.environ.update(launcher)
        via = " through ccache" if launcher else ""
    t0 = time.perf_counter()
    try:
        paths = build_all(args.out, tool=tool, models=models)
    except FmuBuildError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    for path in paths:
        print(path)
    print(f"built {len(paths)} FMU(s) with {tool}{via} in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


def _build_file(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    if not args.models:
        parser.error("--file needs the name of the model(s) to build")
    if args.write_mos is not None or args.tool == "omc":
        parser.error("--file builds with the rumoca route only")
    t0 = time.perf_counter()
    try:
        paths = [build_user_fmu(args.file, model, args.out, args.path) for model in args.models]
    except FmuBuildError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    for path in paths:
        print(path)
    print(f"built {len(paths)} FMU(s) from {args.file} with rumoca in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
