"""The library in the real OMEdit, driven headless: one OMEdit for the whole module (it takes 1-3 min
to start, most of it listing the compiler's built-in OpenModelica package), every example opened in
diagram and icon view and checked from the GUI, its Messages-browser entries read from OMEdit's
communication log (kaplantools.omedit.log).

Skipped with the reason where OMEdit is missing; required in CI ($KAPLANHYDRO_REQUIRE_OMEDIT, .ci/run).
Screenshots go to $KAPLANHYDRO_OMEDIT_SHOTS when set (docs/omedit/ holds the committed ones), else to
the test's temporary folder.
"""
from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Callable, Iterator

import numpy as np
import pytest

from kaplantools.library import example_models, library_classes, short_name
from kaplantools.omedit.app import CANVAS, DIAGRAM_VIEW, ICON_VIEW, LAST_ROW, PLOT, OMEdit, find_omedit
from kaplantools.omedit.log import Message, messages
from kaplantools.omedit.tree import groups_that_fit, rows_of_all, visible_rows
from kaplantools.paths import LIBRARY_PACKAGE
from tool_gate import REQUIRE_OMEDIT_ENV, tool_or_skip

SHOTS_ENV = "KAPLANHYDRO_OMEDIT_SHOTS"
EXAMPLES = example_models()


@pytest.fixture(scope="module")
def omedit(tmp_path_factory: pytest.TempPathFactory) -> Iterator[OMEdit]:
    launcher = tool_or_skip(find_omedit, "OMEdit",
                            "install OpenModelica with OMEdit from https://openmodelica.org/download/, Xvfb, xdotool and "
                            "ImageMagick, and set $KAPLANHYDRO_OMEDIT to the OMEdit executable",
                            env=REQUIRE_OMEDIT_ENV)
    app = OMEdit(launcher, tmp_path_factory.mktemp("omedit"), (LIBRARY_PACKAGE,))
    t0 = time.perf_counter()
    try:
        app.start()
        app.start_seconds = time.perf_counter() - t0  # type: ignore[attr-defined]
        yield app
    finally:
        app.close()


@pytest.fixture(scope="module")
def example_rows(omedit: OMEdit) -> Callable[[str], tuple[int, int]]:
    """The row of an example: the Libraries browser is filtered down to a group of examples at a time (as
    many as it shows without scrolling), and each then opens with one double-click on its row (a filter
    and an expansion per example cost 3-4 s each)."""
    groups = groups_that_fit(EXAMPLES, LAST_ROW)
    shown: dict[str, tuple[int, int]] = {}

    def row(name: str) -> tuple[int, int]:
        if name not in shown:
            shown.clear()  # another filter moves every row
            shown.update(omedit.show_all_in_tree(next(g for g in groups if name in g)))
        return shown[name]

    return row


@pytest.fixture(scope="module")
def shots(tmp_path_factory: pytest.TempPathFactory) -> Path:
    explicit = os.environ.get(SHOTS_ENV)
    return Path(explicit) if explicit else tmp_path_factory.mktemp("omedit_shots")


@pytest.fixture(scope="module")
def browser_entries(shots: Path) -> Iterator[dict[str, list[str]]]:
    """Messages-browser entries per example, written to <shots>/omedit_messages.txt at the end (for docs/omedit.md)."""
    entries: dict[str, list[str]] = {}
    yield entries
    text = "".join(f"{name}\n" + "".join(f"  {e}\n" for e in found) for name, found in entries.items())
    tmp = shots / "omedit_messages.txt.tmp"
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(shots / "omedit_messages.txt")


def _library_problems(found: list[Message]) -> list[Message]:
    return [m for m in found if m.level in ("error", "warning") and m.concerns("KaplanHydro")]


def _drawn_fraction(path: Path) -> float:
    """Share of the canvas that is neither the white sheet nor the grey grid (i.e. drawn by the model)."""
    import matplotlib.image as mpimg

    rgb = np.atleast_3d(mpimg.imread(path))[..., :3]  # an all-grey screen is saved as a grey PNG
    return float((rgb.std(axis=2) > 0.08).mean())


def test_one_filter_shows_every_example_and_only_the_packages_on_their_way() -> None:
    """The rows the examples are opened from (no OMEdit needed): the combined filter keeps exactly the
    examples and the packages that hold them, in package.order order, as the filter of each one alone does."""
    pattern, rows = rows_of_all(EXAMPLES)
    shown = visible_rows(pattern)
    packages = {".".join(n.split(".")[:k]) for n in EXAMPLES for k in range(1, n.count(".") + 1)}
    assert set(shown) == set(EXAMPLES) | packages
    assert [shown[rows[n]] for n in EXAMPLES] == EXAMPLES
    # The order of the examples among the rows is their order under their own filters (package.order).
    library_order = [c.name for c in library_classes()]
    assert sorted(EXAMPLES, key=rows.get) == sorted(EXAMPLES, key=library_order.index)
    with pytest.raises(ValueError, match="NoSuchExample"):
        rows_of_all(["KaplanHydro.Examples.NoSuchExample"])
    # Cut into groups that the browser shows without scrolling: every example once, in order, every row on screen.
    groups = groups_that_fit(EXAMPLES, LAST_ROW)
    assert [n for g in groups for n in g] == EXAMPLES and len(groups) >= 2
    assert all(max(rows_of_all(g)[1].values()) <= LAST_ROW for g in groups)


def test_omedit_starts_with_the_library_and_no_message_about_it(omedit: OMEdit) -> None:
    found = messages(omedit.log.since(0))
    assert not _library_problems(found), "\n".join(map(str, found))
    # The settings of its own keep the network and the absent MSL out: a fresh start says nothing at all.
    assert found == [], "\n".join(map(str, found))
    assert any(c.command.startswith('loadFile("') and "KaplanHydro/package.mo" in c.command and
               c.reply.strip() == "true" for c in omedit.log.since(0))


@pytest.mark.parametrize("name", EXAMPLES, ids=short_name)
def test_example_opens_in_both_views_and_checks_from_the_gui(omedit: OMEdit, shots: Path, tmp_path: Path,
                                                             browser_entries: dict[str, list[str]],
                                                             example_rows: Callable[[str], tuple[int, int]],
                                                             name: str) -> None:
    mark = omedit.log.mark()
    omedit.open_class(name, at=example_rows(name))
    diagram = omedit.screenshot(shots / f"omedit_{short_name(name)}.png", CANVAS)
    omedit.click(ICON_VIEW)
    time.sleep(1.0)
    icon = omedit.screenshot(tmp_path / f"icon_{short_name(name)}.png", CANVAS)
    omedit.click(DIAGRAM_VIEW)
    check = omedit.check_model(name)
    found = messages(omedit.log.since(mark))
    browser_entries[name] = [str(m) for m in found] + ["Check Model: " + " ".join(check.reply.strip('"').split())]
    assert "completed successfully" in check.reply, check.reply
    assert not _library_problems(found), "\n".join(map(str, found))
    # Both views drew something, and different things (the icon is not the diagram).
    d, i = _drawn_fraction(diagram), _drawn_fraction(icon)
    assert d > 0.001 and i > 0.001, (d, i)  # an empty sheet with its grid gives 0
    import matplotlib.image as mpimg

    assert np.abs(np.atleast_3d(mpimg.imread(diagram))[..., :3].mean(axis=2)
                  - np.atleast_3d(mpimg.imread(icon))[..., :3].mean(axis=2)).mean() > 0.005


def test_an_example_simulates_and_plots_from_the_gui(omedit: OMEdit, shots: Path) -> None:
    """Simulation -> Simulate on GateStepResponse (opened above), then dam.level ticked in the Variables browser.

    What must come out follows from the model, not from a stored run: the level starts at the
    operating point h_op = 6 m (the dam's start value), and the gate step at t_step raises it
    (a larger angle throttles the outflow, see the model's documentation), to a new steady level
    (flat at the end).
    """
    from kaplantools.omedit.results import read_variable

    name = "KaplanHydro.Examples.GateStepResponse"
    omedit.switch_to(name)
    result = omedit.simulate(name)
    omedit.plot("dam.level")
    shot = omedit.screenshot(shots / "omedit_plot.png", PLOT)
    time_s, level = read_variable(result, "dam.level")
    _, h_op = read_variable(result, "h_op")
    assert level[0] == pytest.approx(h_op[0], abs=1e-6) and h_op[0] == 6.0
    assert level[-1] > level[0] + 0.01
    late = time_s > 0.9 * time_s[-1]
    assert np.ptp(level[late]) < 1e-3 * np.ptp(level)
    # The curve is drawn: the plot's first curve colour (red) covers part of the plot area.
    import matplotlib.image as mpimg

    rgb = np.atleast_3d(mpimg.imread(shot))[..., :3]
    red = ((rgb[..., 0] > 0.8) & (rgb[..., 1] < 0.3) & (rgb[..., 2] < 0.3) if rgb.shape[2] == 3
           else np.zeros(rgb.shape[:2], dtype=bool))
    assert red.mean() > 0.001

