"""Where the harness finds a diagram's sheet on OMEdit's screen (kaplantools.omedit.sheet), without OMEdit.

The images are drawn here the way OMEdit draws a new model: a grey background, a white square sheet inside a
grey border line, light grey grid lines across it every tenth of its width; the expected centre and scale
are the ones the image was drawn with.
"""
from __future__ import annotations

import numpy as np
import pytest

from kaplantools.omedit.sheet import find_sheet


def _screen(width: int, height: int, left: int, top: int, side: int) -> np.ndarray:
    """A boolean "is white" image with a sheet of ``side`` px between its border lines at (left, top)."""
    white = np.zeros((height, width), dtype=bool)
    white[top + 1:top + side, left + 1:left + side] = True  # inside the border lines
    for k in range(1, 10):  # the grid: 1 px lines, not pure white
        white[top + k * side // 10, left:left + side] = False
        white[top:top + side, left + k * side // 10] = False
    return white


def test_the_sheet_is_found_through_its_grid_lines() -> None:
    white = _screen(1330, 750, 301, 25, 718)
    sheet = find_sheet(white, offset=(264, 122))
    # Drawn with its centre at 301 + 359 (+ the offset) and 718 px for 200 units.
    assert sheet.x == pytest.approx(264 + 301 + 359, abs=0.5)
    assert sheet.y == pytest.approx(122 + 25 + 359, abs=0.5)
    assert sheet.scale == pytest.approx(718 / 200, rel=1e-3)
    assert sheet.point(-100, 100) == (264 + 301, 122 + 25)  # the sheet's top-left corner
    assert sheet.point(0, 0) == (round(264 + 301 + 359), round(122 + 25 + 359))


def test_a_docked_messages_browser_and_a_tab_label_are_not_the_sheet() -> None:
    """A smaller sheet above a white band across the whole width (the docked Messages browser) and a small
    white patch (its tab's label), as after a Check Model."""
    white = _screen(1330, 750, 390, 20, 540)
    white[600:603, 0:41] = True  # the "All" tab
    white[640:750, :] = True  # the browser's text area
    sheet = find_sheet(white)
    assert sheet.x == pytest.approx(390 + 270, abs=0.5) and sheet.y == pytest.approx(20 + 270, abs=0.5)
    assert sheet.scale == pytest.approx(540 / 200, rel=1e-3)


def test_no_sheet_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="no white pixel"):
        find_sheet(np.zeros((100, 100), dtype=bool))
    band = np.zeros((750, 1330), dtype=bool)
    band[100:200, 300:1000] = True  # wide and low: a dialog, not the square extent of a diagram
    with pytest.raises(ValueError, match="not a square sheet"):
        find_sheet(band)
