"""Log-log plot (and merged JSON) of ``scripts/benchmark.py --section scale`` results.

  scripts/scale_plot.py results/scale_20_40_80.json results/scale_160.json ... --out docs/scale_n_sweep.png
      [--json results/scale.json]

Each input is a benchmark JSON file with a "scale" section (for instance one run per N, so that each
measurement stays short); their rows are merged by N (a later file wins) and the log-log slopes between
N = 80 and 640 recomputed.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from kaplantools.cli import output_file
from kaplantools.scale_benchmark import merge_scale_results, plot_scale


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("inputs", type=Path, nargs="+", help="benchmark JSON files with a 'scale' section")
    p.add_argument("--out", type=output_file(".png"), required=True, help="the plot (a .png file)")
    p.add_argument("--json", type=output_file(".json"), help="also write the merged scale section here")
    args = p.parse_args(argv)
    results = []
    for path in args.inputs:
        if not path.is_file():
            p.error(f"{path}: no such file")
        data = json.loads(path.read_text(encoding="utf-8"))
        if "scale" not in data:
            p.error(f"{path}: no 'scale' section (run scripts/benchmark.py --section scale)")
        results.append(data["scale"])
    merged = merge_scale_results(results)
    print(f"written {plot_scale(merged, args.out)}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.json.with_name(f".{args.json.name}.part")
        tmp.write_text(json.dumps(merged, indent=2) + "\n", encoding="utf-8")
        tmp.replace(args.json)
        print(f"written {args.json}")
    for key, value in merged["slopes"].items():
        print(f"slope {key}: {value:.3g}" if isinstance(value, float) else f"{key}: {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
