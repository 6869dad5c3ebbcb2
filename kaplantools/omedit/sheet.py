"""Where a diagram's white sheet is on a screenshot of OMEdit's drawing area.

OMEdit draws a class's coordinate extent (-100..100 in both directions for a new model) as a white
sheet with a light grid over a grey background, and fits it to the view; the screen position of a
diagram point follows from the sheet's centre and its pixels per unit. Light grid lines (1 px, not
pure white) cross the sheet, and other white areas can share the screenshot (the docked Messages
browser below the view is white across the whole width; a tab's label is a small white patch).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Rows of white broken by at most this many non-white rows (the grid lines) count as one sheet.
GRID_GAP = 3


@dataclass(frozen=True)
class Sheet:
    """The sheet's centre (screen px) and scale (px per diagram unit)."""

    x: float
    y: float
    scale: float

    def point(self, x: float, y: float) -> tuple[int, int]:
        """The pixel of diagram point (x, y); the diagram's y axis points up, the screen's down."""
        return int(round(self.x + x * self.scale)), int(round(self.y - y * self.scale))


def find_sheet(white: np.ndarray, units: float = 200.0, offset: tuple[int, int] = (0, 0)) -> Sheet:
    """The sheet on a boolean image (True where a pixel is white); ``offset`` is the image's top-left pixel
    on the screen. The sheet is the tallest band of rows whose white spans less than 90 % of the image's
    width and is mostly white within that span; it must be as tall as it is wide (a square extent)."""
    if white.ndim != 2 or not white.any():
        raise ValueError("find_sheet: no white pixel in the image")
    height, width = white.shape
    counts = white.sum(axis=1)
    rows = np.flatnonzero(counts)
    first = np.array([np.flatnonzero(white[r])[0] for r in rows])
    last = np.array([np.flatnonzero(white[r])[-1] for r in rows])
    span = last - first + 1
    keep = rows[(span < 0.9 * width) & (counts[rows] >= 0.5 * span)]
    if keep.size == 0:
        raise ValueError("find_sheet: no band of white narrower than the image")
    bands, start = [], keep[0]
    for previous, row in zip(keep[:-1], keep[1:]):
        if row - previous > GRID_GAP + 1:
            bands.append((start, previous))
            start = row
    bands.append((start, keep[-1]))
    y0, y1 = max(bands, key=lambda band: band[1] - band[0])
    band = white[y0:y1 + 1]
    cols = np.flatnonzero(band.sum(axis=0) >= 0.5 * band.shape[0])
    x0, x1 = cols.min(), cols.max()
    w, h = x1 - x0, y1 - y0
    if w < 20 or abs(w - h) > 0.03 * w + 2:
        raise ValueError(f"find_sheet: the white band is {w + 1} x {h + 1} px, not a square sheet")
    # The white runs from the pixel after the sheet's border line to the one before the opposite line.
    return Sheet(offset[0] + (x0 + x1) / 2, offset[1] + (y0 + y1) / 2, (w + h + 4) / 2 / units)
