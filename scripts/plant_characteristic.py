"""Plant characteristic of a run-of-river plant at the normal pond level (kaplantools.plant).

Writes plant_characteristic.csv (plant discharge, units in service, plant power, plant efficiency, net head) and
plant_characteristic.png into the folder --out. Example::

    python scripts/plant_characteristic.py --out results/plant
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kaplantools.plant.characteristic import Plant, characteristic
from kaplantools.plant.output import write_characteristic


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, help="folder for the table and the figure")
    p.add_argument("--units", type=int, default=3, help="number of identical reference units (default 3)")
    p.add_argument("--z-pond", type=float, default=100.0, help="normal pond level [m] (default 100)")
    p.add_argument("--points", type=int, default=60, help="number of plant discharges (default 60)")
    args = p.parse_args(argv)
    try:
        plant = Plant(n_units=args.units, z_pond=args.z_pond)
        points = characteristic(plant, args.points)
    except ValueError as error:
        p.error(str(error))
    for path in write_characteristic(points, args.out):
        sys.stdout.write(f"{path}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
