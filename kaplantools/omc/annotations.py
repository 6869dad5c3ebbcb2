"""What OMEdit shows of a class, read through omc's API as OMEdit reads it.

Per class: getIconAnnotation, getDiagramAnnotation, getInheritedClasses, getComponents with
getComponentAnnotations (placements, Dialog), getConnectionCount / getNthConnection /
getNthConnectionAnnotation, getDocumentationAnnotation.  Two omc runs answer every class
(the second asks for the connections, whose number the first one tells).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from ..paths import LIBRARY_PACKAGE
from .runner import run_script
from .values import Name, Record, parse_value

GRAPHIC_PRIMITIVES = ("Line", "Polygon", "Rectangle", "Ellipse", "Text", "Bitmap")


@dataclass(frozen=True)
class Element:
    """One component as getComponents and getComponentAnnotations describe it."""

    type_name: str
    name: str
    comment: str
    protected: bool
    final: bool
    variability: str  # "parameter", "constant", "discrete" or "unspecified"
    inner_outer: str  # "inner", "outer", "innerouter" or "none"
    annotations: tuple[Any, ...]

    def annotation(self, name: str) -> Record | None:
        return next((a for a in self.annotations if isinstance(a, Record) and a.name == name), None)

    @property
    def placement(self) -> Record | None:
        return self.annotation("Placement")

    @property
    def dialog_tab_and_group(self) -> tuple[str, str] | None:
        dialog = self.annotation("Dialog")
        return (dialog.args[0], dialog.args[1]) if dialog is not None else None


@dataclass(frozen=True)
class Connection:
    start: str
    end: str
    line: Record | None  # the Line of the connect's annotation, None when it draws nothing


@dataclass(frozen=True)
class Layer:
    """An Icon or Diagram annotation: coordinate extent and graphic primitives."""

    extent: tuple[float, float, float, float]
    graphics: tuple[Record, ...]

    @staticmethod
    def read(value: Any) -> "Layer":
        if not value:
            return Layer((-100.0, -100.0, 100.0, 100.0), ())
        extent = tuple(float(v) if v is not None else d for v, d in zip(value[:4], (-100, -100, 100, 100)))
        graphics = tuple(g for g in (value[8] if len(value) > 8 and value[8] else []) if isinstance(g, Record))
        return Layer(extent, graphics)  # type: ignore[arg-type]


@dataclass(frozen=True)
class ClassView:
    name: str
    icon: Layer
    diagram: Layer
    bases: tuple[str, ...]
    elements: tuple[Element, ...]
    connections: tuple[Connection, ...]
    documentation: str
    inherited: tuple["ClassView", ...] = field(default=())

    def all_icon_graphics(self) -> list[Record]:
        """Graphics as OMEdit draws them: the base classes' first, then the class's own."""
        return [g for base in self.inherited for g in base.all_icon_graphics()] + list(self.icon.graphics)

    def all_elements(self) -> list[Element]:
        return [e for base in self.inherited for e in base.all_elements()] + list(self.elements)

    def all_connections(self) -> list[Connection]:
        return [c for base in self.inherited for c in base.all_connections()] + list(self.connections)

    def all_diagram_graphics(self) -> list[Record]:
        return [g for base in self.inherited for g in base.all_diagram_graphics()] + list(self.diagram.graphics)


def query_classes(names: Sequence[str], workdir: Path, library: Path = LIBRARY_PACKAGE,
                  omc: Path | None = None) -> dict[str, ClassView]:
    """ClassView of every class in ``names`` (and of the library classes they inherit from)."""
    first = []
    for n in names:
        first += [(f"icon:{n}", f"getIconAnnotation({n})"), (f"diagram:{n}", f"getDiagramAnnotation({n})"),
                  (f"bases:{n}", f"getInheritedClasses({n})"), (f"components:{n}", f"getComponents({n})"),
                  (f"annotations:{n}", f"getComponentAnnotations({n})"),
                  (f"connections:{n}", f"getConnectionCount({n})"),
                  (f"documentation:{n}", f"getDocumentationAnnotation({n})")]
    replies = run_script(first, Path(workdir) / "classes", library, omc=omc)
    value = {key: parse_value(reply.value) for key, reply in replies.items() if key != "loadFile"}
    second = []
    for n in names:
        for i in range(1, int(value[f"connections:{n}"] or 0) + 1):
            second += [(f"connect:{i}:{n}", f"getNthConnection({n}, {i})"),
                       (f"line:{i}:{n}", f"getNthConnectionAnnotation({n}, {i})")]
    connects = {}
    if second:
        connects = {key: parse_value(reply.value) for key, reply in
                    run_script(second, Path(workdir) / "connections", library, omc=omc).items() if key != "loadFile"}
    plain: dict[str, ClassView] = {}
    for n in names:
        comps = value[f"components:{n}"] or []
        annos = value[f"annotations:{n}"] or []
        if len(annos) != len(comps):
            raise ValueError(f"{n}: omc gave {len(comps)} components but {len(annos)} annotation lists")
        elements = tuple(
            Element(_text(c[0]), _text(c[1]), c[2], c[3] == "protected", bool(c[4]), c[8], c[9], tuple(a or ()))
            for c, a in zip(comps, annos)
        )
        connections = []
        for i in range(1, int(value[f"connections:{n}"] or 0) + 1):
            start, end = connects[f"connect:{i}:{n}"][:2]
            line = next((g for g in connects[f"line:{i}:{n}"] or [] if isinstance(g, Record) and g.name == "Line"), None)
            connections.append(Connection(start, end, line))
        doc = value[f"documentation:{n}"]
        plain[n] = ClassView(n, Layer.read(value[f"icon:{n}"]), Layer.read(value[f"diagram:{n}"]),
                             tuple(_text(b) for b in value[f"bases:{n}"] or []), elements, tuple(connections),
                             doc[0] if doc else "")
    return {n: _with_bases(n, plain) for n in names}


def _with_bases(name: str, plain: dict[str, ClassView]) -> ClassView:
    view = plain[name]
    inherited = tuple(_with_bases(b, plain) for b in view.bases if b in plain)
    return ClassView(view.name, view.icon, view.diagram, view.bases, view.elements, view.connections,
                     view.documentation, inherited)


def _text(value: Any) -> str:
    return value.text if isinstance(value, Name) else str(value)
