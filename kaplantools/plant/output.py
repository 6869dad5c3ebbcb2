"""The plant characteristic's table (CSV) and figure, each written atomically."""
from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Sequence

from kaplantools.outputs import atomic_path, atomic_write_text

from .characteristic import Point

COLUMNS = ("Q_m3_s", "units_in_service", "P_MW", "eta_plant", "H_net_m")


def csv_text(points: Sequence[Point]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for p in points:
        writer.writerow([f"{p.Q:.6g}", p.units, f"{p.P / 1e6:.6g}", f"{p.eta:.6g}", f"{p.H_net:.6g}"])
    return buffer.getvalue()


def write_characteristic(points: Sequence[Point], out_dir: Path) -> list[Path]:
    """``plant_characteristic.csv`` and ``plant_characteristic.png`` in ``out_dir``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    table = atomic_write_text(out_dir / "plant_characteristic.csv", csv_text(points))
    q = [p.Q for p in points]
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(7, 9))
    series = [([p.P / 1e6 for p in points], "plant power [MW]"), ([100 * p.eta for p in points], "plant efficiency [%]"),
              ([p.units for p in points], "units in service [-]"), ([p.H_net for p in points], "net head [m]")]
    for ax, (values, label) in zip(axes, series):
        ax.plot(q, values, drawstyle="steps-mid" if "units" in label else "default")
        ax.set_ylabel(label)
        ax.grid(True)
    axes[-1].set_xlabel("plant discharge [m3/s]")
    axes[0].set_title("Run-of-river plant at the normal pond level")
    fig.tight_layout()
    figure = out_dir / "plant_characteristic.png"
    with atomic_path(figure) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return [table, figure]
