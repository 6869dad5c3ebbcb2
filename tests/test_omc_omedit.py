"""What OMEdit shows, read through omc's API: icons, diagrams, parameter dialogs, documentation.

The classes come from kaplantools.library, so a new class faces the same checks.
"""
from __future__ import annotations


import pytest

from kaplantools.library import library_classes
from kaplantools.omc.annotations import GRAPHIC_PRIMITIVES, ClassView
from kaplantools.paths import LIBRARY_DIR

CLASSES = [c for c in library_classes(LIBRARY_DIR) if c.restriction in ("model", "block", "connector", "record")]
RESTRICTION = {c.name: c.restriction for c in library_classes(LIBRARY_DIR)}
# Components a user drags into a diagram: every model, block and connector outside Examples and Icons.
COMPONENTS = [c.name for c in CLASSES if not c.name.startswith(("KaplanHydro.Examples.", "KaplanHydro.Icons."))
              and not c.partial]
EXAMPLE_CLASSES = [c.name for c in CLASSES if c.name.startswith("KaplanHydro.Examples.")]


@pytest.fixture(scope="session")
def views(omc_class_views: dict[str, ClassView]) -> dict[str, ClassView]:
    # The session's query (tests/conftest.py), shared with the gallery's test: it must cover every class here.
    assert set(omc_class_views) == {c.name for c in CLASSES}
    return omc_class_views


def _drawable(type_name: str) -> bool:
    """A component OMEdit draws: an instance of a library model, block or connector."""
    return RESTRICTION.get(type_name) in ("model", "block", "connector")


@pytest.mark.parametrize("name", COMPONENTS)
def test_every_component_has_an_icon(views: dict[str, ClassView], name: str) -> None:
    graphics = views[name].all_icon_graphics()
    assert graphics, f"{name}: OMEdit would show an empty icon"
    assert all(g.name in GRAPHIC_PRIMITIVES for g in graphics)
    # Models and blocks show their instance name (connectors are too small for one).
    if RESTRICTION[name] in ("model", "block"):
        assert any(g.name == "Text" and "%name" in g.args[9] for g in graphics), f"{name}: no %name label"


@pytest.mark.parametrize("name", [c.name for c in CLASSES])
def test_every_drawable_component_is_placed_and_every_visible_connection_drawn(views: dict[str, ClassView],
                                                                               name: str) -> None:
    view = views[name]
    placed = {e.name for e in view.all_elements() if e.placement is not None}
    for element in view.elements:
        # An outer element is the plant's inner one, drawn where that is declared.
        if _drawable(element.type_name) and not element.protected and element.inner_outer != "outer":
            assert element.placement is not None, f"{name}.{element.name}: no Placement, OMEdit cannot draw it"
    for connection in view.connections:
        ends = {connection.start.split(".")[0], connection.end.split(".")[0]}
        if ends <= placed:  # a connect to a protected, unplaced connector is not shown
            assert connection.line is not None and len(connection.line.args[3]) >= 2, (
                f"{name}: connect({connection.start}, {connection.end}) has no line in the diagram")


@pytest.mark.parametrize("name", EXAMPLE_CLASSES)
def test_every_example_places_every_component_and_draws_every_connection(views: dict[str, ClassView],
                                                                         name: str) -> None:
    view = views[name]
    elements = [e for e in view.all_elements() if _drawable(e.type_name) and e.inner_outer != "outer"]
    assert elements, f"{name}: an example with no components"
    assert all(e.placement is not None for e in elements), [e.name for e in elements if e.placement is None]
    connections = view.all_connections()
    assert connections and all(c.line is not None for c in connections)
    for c in connections:
        assert len(c.line.args[3]) >= 2


def _box(element) -> tuple[float, float, float, float]:
    a = element.placement.args
    ox, oy = (a[1] or 0.0), (a[2] or 0.0)
    xs, ys = sorted((ox + a[3], ox + a[5])), sorted((oy + a[4], oy + a[6]))
    return xs[0], ys[0], xs[1], ys[1]


@pytest.mark.parametrize("name", EXAMPLE_CLASSES)
def test_no_two_components_of_an_example_overlap(views: dict[str, ClassView], name: str) -> None:
    placed = [e for e in views[name].all_elements() if e.placement is not None and _drawable(e.type_name)]
    for i, first in enumerate(placed):
        for second in placed[i + 1:]:
            a, b = _box(first), _box(second)
            overlap = min(a[2], b[2]) - max(a[0], b[0]) > 0 and min(a[3], b[3]) - max(a[1], b[1]) > 0
            assert not overlap, f"{name}: {first.name} {a} and {second.name} {b} are drawn on top of each other"


@pytest.mark.parametrize("name", [c.name for c in CLASSES])
def test_every_public_non_final_parameter_shows_in_a_dialog_group(views: dict[str, ClassView], name: str) -> None:
    for element in views[name].elements:
        if element.variability == "parameter" and not element.protected and not element.final:
            where = element.dialog_tab_and_group
            assert where is not None and all(where), f"{name}.{element.name}: no Dialog(group=...)"


@pytest.mark.parametrize("name", [c.name for c in CLASSES])
def test_every_class_has_documentation(views: dict[str, ClassView], name: str) -> None:
    assert views[name].documentation.strip().startswith("<html>"), f"{name}: no Documentation(info=...)"


@pytest.mark.parametrize("name", EXAMPLE_CLASSES)
def test_every_example_diagram_reads_well(views: dict[str, ClassView], name: str) -> None:
    """No connection through a label, no overlapping components or labels, only orthogonal lines."""
    from kaplantools.omc.layout import layout_problems

    problems = layout_problems(views[name], views)
    assert not problems, f"{name}:\n" + "\n".join(map(str, problems))
