"""The library in the real OMEdit, driven headless: one OMEdit for the whole module (it takes 0.5-3 min
to start, most of it listing the compiler's built-in OpenModelica package). In order: the start; a plant
built by drag-and-drop (first, while the Messages browser is folded away); every example opened in
diagram and icon view and checked from the GUI, its Messages-browser entries read from OMEdit's
communication log (kaplantools.omedit.log); a simulation and a plot from the GUI; last, the dragged
plant's omc check, FMU build and comparison, which ran in the background meanwhile.

Skipped with the reason where OMEdit is missing; required in CI ($KAPLANHYDRO_REQUIRE_OMEDIT, .ci/run).
Screenshots go to $KAPLANHYDRO_OMEDIT_SHOTS when set (docs/omedit/ holds the committed ones), else to
the test's temporary folder.
"""
from __future__ import annotations

import os
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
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


def _rgb(path: Path) -> np.ndarray:
    import matplotlib.image as mpimg

    return np.atleast_3d(mpimg.imread(path))[..., :3]  # an all-grey screen is saved as a grey PNG


def _drawn(rgb: np.ndarray) -> float:
    """Share of the canvas that is neither the white sheet nor the grey grid (i.e. drawn by the model)."""
    return float((rgb.std(axis=2) > 0.08).mean())


def _red(rgb: np.ndarray) -> np.ndarray:
    """Where the plot's first curve colour (red) is."""
    if rgb.shape[2] != 3:
        return np.zeros(rgb.shape[:2], dtype=bool)
    return (rgb[..., 0] > 0.8) & (rgb[..., 1] < 0.3) & (rgb[..., 2] < 0.3)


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


# The plant of Examples.OpenLoopPlant, built by hand: (class, where it is dropped [diagram units]).
_COMPONENTS = "KaplanHydro.Components."
HAND_BUILT_PARTS = {
    "environment": ("KaplanHydro.Environment", (-80, 70)),
    "waterSource": (_COMPONENTS + "Waterway.WaterSource", (-80, 20)),
    "dam": (_COMPONENTS + "Waterway.Dam", (-50, 20)),
    "penstock": (_COMPONENTS + "Waterway.Penstock", (-20, 14)),
    "wicketGate": (_COMPONENTS + "Turbines.WicketGate", (10, 14)),
    "kaplanTurbine": (_COMPONENTS + "Turbines.KaplanTurbine", (40, 14)),
    "tailwater": (_COMPONENTS + "Waterway.Tailwater", (80, 14)),
    "turbineInertia": (_COMPONENTS + "Mechanics.TurbineInertia", (40, -30)),
    "generatorLoad": (_COMPONENTS + "Mechanics.GeneratorLoad", (80, -30)),
}
#: Connector centres in each class's own coordinates (their Placement annotations; PartialTwoPort's
#: port_a/port_b for the penstock, gate and turbine). A dropped component is 20 x 20 units: a tenth.
CONNECTORS = {
    "waterSource.port": (100, 0), "dam.port_a": (-100, 40), "dam.port_b": (100, -60),
    "penstock.port_a": (-100, 0), "penstock.port_b": (100, 0),
    "wicketGate.port_a": (-100, 0), "wicketGate.port_b": (100, 0),
    "kaplanTurbine.port_a": (-100, 0), "kaplanTurbine.port_b": (100, 0), "kaplanTurbine.flange": (0, -100),
    "tailwater.port": (-100, 0), "turbineInertia.flange_a": (-100, 0), "turbineInertia.flange_b": (100, 0),
    "generatorLoad.flange": (-100, 0),
}
HAND_BUILT_CONNECTIONS = [
    ("waterSource.port", "dam.port_a"), ("dam.port_b", "penstock.port_a"),
    ("penstock.port_b", "wicketGate.port_a"), ("wicketGate.port_b", "kaplanTurbine.port_a"),
    ("kaplanTurbine.port_b", "tailwater.port"), ("kaplanTurbine.flange", "turbineInertia.flange_a"),
    ("turbineInertia.flange_b", "generatorLoad.flange"),
]
#: Two parameters typed into the components' parameter dialogs: (component, parameter, value, the
#: field's position in that dialog [px from its top-left corner], measured on this OMEdit's dialogs).
HAND_SET = [("waterSource", "Q_fixed", "180", (143, 350)), ("penstock", "L", "1200", (109, 319))]
#: The names Examples.OpenLoopPlant gives the same components.
OPEN_LOOP_NAMES = {"waterSource": "source", "wicketGate": "gate", "kaplanTurbine": "turbine",
                   "turbineInertia": "inertia", "generatorLoad": "generator"}


def _open_loop_name(variable: str) -> str:
    head, _, tail = variable.partition(".")
    return f"{OPEN_LOOP_NAMES.get(head, head)}.{tail}" if tail else variable


@dataclass
class DraggedPlant:
    """The model built by hand in OMEdit, and the work on it that needs no GUI, done meanwhile."""

    path: Path
    added: dict[str, str]  # OMEdit's addComponent call per expected component name
    connected: list[str]  # its addConnection calls
    reference: Future  # OpenLoopPlant's FMU (rumoca route)
    check: Future  # omc's replies to loading and checking the saved file
    build: Future  # scripts/build_fmus.py --file on the saved file (a CompletedProcess)
    folder: Path


@pytest.fixture(scope="module")
def background() -> Iterator[ThreadPoolExecutor]:
    """omc and the FMU builds run here while OMEdit is driven: OMEdit works on one core, they on the other."""
    pool = ThreadPoolExecutor(max_workers=2)
    yield pool
    pool.shutdown(wait=True, cancel_futures=True)


@pytest.fixture(scope="module")
def dragged_plant(omedit: OMEdit, shots: Path, background: ThreadPoolExecutor, omc_path: Path,
                  tmp_path_factory: pytest.TempPathFactory) -> DraggedPlant:
    """Examples.OpenLoopPlant's nine components dragged from the Libraries browser onto a new model,
    connected with the mouse, two parameters set in their dialogs, saved with Ctrl+S. Right after the
    start: the Messages browser is still folded away and the diagram has the whole model window."""
    import re
    import subprocess
    import sys

    from kaplantools.fmu.build import build_fmu
    from kaplantools.omc.runner import run_script
    from kaplantools.paths import REPO_ROOT

    model, folder = "DraggedPlant", tmp_path_factory.mktemp("dragged_plant")
    reference = background.submit(build_fmu, "KaplanHydro.Examples.OpenLoopPlant", folder / "reference",
                                  tool="rumoca")
    omedit.new_model(model)
    omedit.screenshot(folder / "new_model.png")  # kept for a failure's diagnosis
    screen = omedit.sheet().point
    rows = omedit.show_all_in_tree([class_name for class_name, _ in HAND_BUILT_PARTS.values()])

    added, origins = {}, {}
    for expected, (class_name, at) in HAND_BUILT_PARTS.items():
        call = omedit.place(model, class_name, screen(*at), row=rows[class_name])
        added[expected] = call.command
        name = re.match(r"addComponent\((\w+),", call.command).group(1)  # OMEdit's default name for the class
        origins[name] = tuple(map(float, re.search(r"origin=\{([-\d.e]+),([-\d.e]+)\}", call.command).groups()))

    def connector(ref: str) -> tuple[int, int]:
        component = ref.split(".")[0]
        if component not in origins:
            raise KeyError(f"{component} was not placed under its default name: {sorted(origins)}")
        (ox, oy), (px, py) = origins[component], CONNECTORS[ref]
        return screen(ox + px / 10, oy + py / 10)

    connected = [omedit.connect(connector(a), connector(b), model).command for a, b in HAND_BUILT_CONNECTIONS]
    for component, parameter, value, field in HAND_SET:
        omedit.set_parameter(screen(*origins[component]), component, model, field, value)
    omedit.click(screen(0, -80))  # an empty spot: the diagram has the focus and nothing is selected
    time.sleep(0.5)
    omedit.screenshot(shots / "omedit_drag_and_drop.png", CANVAS)
    saved = omedit.save_as(folder / f"{model}.mo", model)

    check = background.submit(run_script, [("loadSaved", f'loadFile("{saved.as_posix()}")'),
                                           ("check", f"checkModel({model})")], folder / "omc", omc=omc_path,
                              timeout=600)
    build = background.submit(subprocess.run, [sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"),
                                               "--file", str(saved), "--out", str(folder), model],
                              capture_output=True, text=True, cwd=REPO_ROOT, timeout=900)
    return DraggedPlant(saved, added, connected, reference, check, build, folder)


def test_a_plant_built_by_drag_and_drop_has_its_placements_connections_and_parameters(
        dragged_plant: DraggedPlant) -> None:
    """What a user expects in the saved file: the nine components under OMEdit's default names, each with a
    Placement; the seven connections, each with a Line; the two typed values as modifiers."""
    import re

    model = dragged_plant.path.stem
    for expected, command in dragged_plant.added.items():
        assert command.startswith(f"addComponent({expected},"), command
    for (a, b), command in zip(HAND_BUILT_CONNECTIONS, dragged_plant.connected):
        assert command.startswith(f"addConnection({a},{b},{model},"), command
    text = dragged_plant.path.read_text(encoding="utf-8")
    declarations = re.findall(r"^\s*(?:inner\s+)?([\w.]+)\s+(\w+)(\(.*?\))?\s+annotation\(\s*Placement\(",
                              text, flags=re.MULTILINE | re.DOTALL)
    assert {name: cls for cls, name, _ in declarations} == {n: c for n, (c, _) in HAND_BUILT_PARTS.items()}, text
    assert re.search(r"inner\s+KaplanHydro\.Environment\s+environment", text), text  # its defaultComponentPrefixes
    connections = re.findall(r"connect\(([\w.]+), ([\w.]+)\)\s+annotation\(\s*Line\(points", text)
    assert sorted(connections) == sorted(HAND_BUILT_CONNECTIONS), text
    for component, parameter, value, _ in HAND_SET:
        assert re.search(rf"\b{component}\({parameter} = {value}\)", text), text


@pytest.mark.parametrize("name", EXAMPLES, ids=short_name)
def test_example_opens_in_both_views_and_checks_from_the_gui(omedit: OMEdit, shots: Path, tmp_path: Path,
                                                             browser_entries: dict[str, list[str]],
                                                             example_rows: Callable[[str], tuple[int, int]],
                                                             name: str) -> None:
    mark = omedit.log.mark()
    omedit.open_class(name, at=example_rows(name))
    diagram = omedit.screenshot(shots / f"omedit_{short_name(name)}.png", CANVAS)
    omedit.click(ICON_VIEW)
    grey = _rgb(diagram).mean(axis=2)

    def icon_drawn(rgb: np.ndarray) -> bool:  # not the diagram any more, and something drawn
        return np.abs(rgb.mean(axis=2) - grey).mean() > 0.005 and _drawn(rgb) > 0.001

    icon = omedit.screenshot_until(tmp_path / f"icon_{short_name(name)}.png", CANVAS, icon_drawn, "the icon view")
    omedit.click(DIAGRAM_VIEW)
    check = omedit.check_model(name)
    found = messages(omedit.log.since(mark))
    browser_entries[name] = [str(m) for m in found] + ["Check Model: " + " ".join(check.reply.strip('"').split())]
    assert "completed successfully" in check.reply, check.reply
    assert not _library_problems(found), "\n".join(map(str, found))
    # Both views drew something, and different things (the icon is not the diagram).
    d, i = _drawn(_rgb(diagram)), _drawn(_rgb(icon))
    assert d > 0.001 and i > 0.001, (d, i)  # an empty sheet with its grid gives 0
    assert np.abs(grey - _rgb(icon).mean(axis=2)).mean() > 0.005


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
    shot = omedit.screenshot_until(shots / "omedit_plot.png", PLOT, lambda rgb: _red(rgb).mean() > 0.001, "the curve")
    time_s, level = read_variable(result, "dam.level")
    _, h_op = read_variable(result, "h_op")
    assert level[0] == pytest.approx(h_op[0], abs=1e-6) and h_op[0] == 6.0
    assert level[-1] > level[0] + 0.01
    late = time_s > 0.9 * time_s[-1]
    assert np.ptp(level[late]) < 1e-3 * np.ptp(level)
    # The curve is drawn: the plot's first curve colour (red) covers part of the plot area.
    assert _red(_rgb(shot)).mean() > 0.001


def test_the_dragged_plant_checks_in_omc_builds_with_file_and_matches_open_loop_plant(
        dragged_plant: DraggedPlant) -> None:
    """Last in the module: omc and the FMU builds ran meanwhile. omc checks the saved file without a warning,
    the project's FMU route builds it with --file, and it simulates like OpenLoopPlant given the same
    parameter values (the reference: OpenLoopPlant's FMU with every parameter in which the two differ set
    to the hand-built model's value), within 1e-6 of each signal's range."""
    from fmpy import read_model_description

    from kaplantools.fmu.simulate import simulate_fmu

    replies = dragged_plant.check.result(timeout=600)
    assert replies["loadSaved"].value.strip() == "true", replies["loadSaved"]
    assert "completed successfully" in replies["check"].value, replies["check"].value
    for reply in replies.values():
        assert "Warning" not in reply.messages and "Error" not in reply.messages, (reply.key, reply.messages)

    proc = dragged_plant.build.result(timeout=900)
    assert proc.returncode == 0, proc.stderr
    hand_built = dragged_plant.folder / f"{dragged_plant.path.stem}.fmu"
    reference = dragged_plant.reference.result(timeout=900)

    def parameters(fmu: Path) -> dict[str, str]:
        return {v.name: v.start for v in read_model_description(str(fmu)).modelVariables
                if v.causality == "parameter" and v.start is not None}

    own, theirs = parameters(hand_built), parameters(reference)
    differing = {_open_loop_name(n): float(s) for n, s in own.items()
                 if _open_loop_name(n) in theirs and float(theirs[_open_loop_name(n)]) != float(s)}
    # The two typed values are among them (OpenLoopPlant has Q_fixed = 200 and L = 1000).
    assert differing["source.Q_fixed"] == 180.0 and differing["penstock.L"] == 1200.0, differing
    # The same three states under both naming schemes: level, flow and rotor speed.
    signals = {"dam.h": "dam.h", "penstock.Q": "penstock.Q", "turbineInertia.w": "inertia.w"}
    stop, dt = 2000.0, 10.0
    ours = simulate_fmu(hand_built, stop, output_interval=dt, rtol=1e-9, outputs=list(signals))
    ref = simulate_fmu(reference, stop, output_interval=dt, rtol=1e-9, start_values=differing,
                       outputs=list(signals.values()))
    for own_signal, signal in signals.items():
        r, o = np.asarray(ref[signal]), np.asarray(ours[own_signal])
        assert np.ptp(r) > 0, f"{signal} is constant: no range to compare against"
        assert np.max(np.abs(o - r)) <= 1e-6 * np.ptp(r), (signal, np.max(np.abs(o - r)) / np.ptp(r))
