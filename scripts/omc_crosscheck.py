#!/usr/bin/env python3
"""Compare OpenModelica with the project's route on every example (or the named ones) and write the numbers.

  scripts/omc_crosscheck.py [--out results/omc_crosscheck.json] [MODEL ...]

Deviations are max|err| / range of each key variable; the table shows the largest per example.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from kaplantools.library import qualified_name
from kaplantools.omc.crosscheck import crosscheck, markdown
from kaplantools.paths import DEFAULT_RESULTS_DIR


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=DEFAULT_RESULTS_DIR / "omc_crosscheck.json")
    parser.add_argument("models", nargs="*", metavar="MODEL")
    args = parser.parse_args(argv)
    try:
        models = [qualified_name(m) for m in args.models] or None
    except KeyError as error:
        print(f"error: {error.args[0]}", file=sys.stderr)
        return 1
    data = crosscheck(models, progress=lambda line: print(line, file=sys.stderr, flush=True))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(data, indent=2))
    print(markdown(data))
    print(f"omc FMU export of {len(data['examples'])} example(s): {data['omc_fmu_build_s']:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
