"""Write the default Kaplan hill chart and cam table as Modelica records (KaplanHydro/Data)."""
from __future__ import annotations

import argparse
from pathlib import Path

from kaplantools.turbine.modelica import DATA_DIR, write_records


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=DATA_DIR, help="folder of the records (default: KaplanHydro/Data)")
    args = parser.parse_args(argv)
    for path in write_records(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
