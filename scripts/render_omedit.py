#!/usr/bin/env python3
"""Render every component's icon and every example's diagram from omc's annotations (what OMEdit shows).

  scripts/render_omedit.py [--out results/omedit]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kaplantools.omc.gallery import render_gallery
from kaplantools.omc.runner import OmcNotFoundError
from kaplantools.paths import DEFAULT_RESULTS_DIR


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=DEFAULT_RESULTS_DIR / "omedit")
    args = parser.parse_args(argv)
    try:
        paths = render_gallery(args.out)
    except OmcNotFoundError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
