"""What a class's documentation page shows, read from its file without a Modelica tool.

The library keeps one class per file (tests/test_library_structure.py), so a class's own text is its
file: the header gives the restriction and description, the class annotation the Documentation, and
the public declarations before the first equation or algorithm section the parameters and connectors.
Parameters and connectors of library base classes are collected from their files too.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

from ..library import ModelicaClass
from .scan import annotation_string, matching, statements, string_end, strip_comments, top_level, unescape

_PREFIXES = r"(?:(?:final|parameter|constant|input|output|flow|stream|discrete|inner|outer|replaceable|redeclare|each)\s+)*"
_DECLARATION = re.compile(rf"(?P<prefixes>{_PREFIXES})(?P<type>[A-Za-z_][\w.]*)\s*(?P<tdims>\[[^\]]*\])?\s+(?P<name>[A-Za-z_]\w*)\s*")
_HEADER = re.compile(
    r"(?P<prefixes>(?:(?:partial|encapsulated|final|expandable|operator|pure|impure)\s+)*)"
    r"(?P<restriction>model|block|connector|record|type|package|function|class)\s+(?P<name>\w+)\s*")
_SECTION_END = re.compile(r"^(?:initial\s+)?(?:equation|algorithm)\b")


@dataclass(frozen=True)
class Parameter:
    name: str
    type: str
    unit: str
    default: str
    description: str
    group: str
    final: bool = False
    inherited_from: str = ""


@dataclass(frozen=True)
class Connector:
    name: str
    type: str
    description: str
    condition: str = ""
    inherited_from: str = ""


@dataclass(frozen=True)
class ClassDoc:
    """A class as its page shows it."""

    name: str
    restriction: str
    partial: bool
    description: str
    info: str
    path: Path
    short_of: str = ""  # the right-hand side of a short class definition (``type X = Real(...)``)
    bases: tuple[str, ...] = ()
    parameters: tuple[Parameter, ...] = ()
    connectors: tuple[Connector, ...] = ()
    unit: str = ""  # a type's own unit


@dataclass(frozen=True)
class _Own:
    doc: ClassDoc
    declarations: tuple[dict, ...] = field(default=())


def _top_level(text: str, pattern: str) -> int:
    """Offset of the first match of ``pattern`` outside strings and brackets, else -1."""
    regex = re.compile(pattern)
    for i in top_level(text):
        if text[i] == '"':
            if pattern == '"':
                return i
        elif regex.match(text, i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            return i
    return -1


def _description(text: str) -> str:
    """The concatenated string literals at the start of ``text`` ("a" + "b")."""
    parts, i = [], 0
    while i < len(text):
        if text[i] == '"':
            j = string_end(text, i)
            parts.append(unescape(text[i:j]))
            i = j
        elif text[i] in " \t\n+":
            i += 1
        else:
            break
    return "".join(parts)


def _declaration(statement: str) -> dict | None:
    m = _DECLARATION.match(statement)
    if m is None:
        return None
    pos = m.end()
    if statement[pos:pos + 1] == "[":
        pos = matching(statement, pos)
        while statement[pos:pos + 1].isspace():
            pos += 1
    modifier = ""
    if statement[pos:pos + 1] == "(":
        end = matching(statement, pos)
        modifier, pos = statement[pos:end], end
    rest = statement[pos:]
    annotation = ""
    at = _top_level(rest, r"annotation\b")
    if at >= 0:
        annotation, rest = rest[at:], rest[:at]
    quote = _top_level(rest, '"')
    description = _description(rest[quote:]) if quote >= 0 else ""
    before = (rest[:quote] if quote >= 0 else rest).strip()
    condition = ""
    cond_at = _top_level(before, r"if\b")
    if cond_at >= 0:
        condition, before = before[cond_at + 2:].strip(), before[:cond_at].strip()
    default = before[1:].strip() if before.startswith("=") else ""
    if not default:
        bound = re.search(r"(?:^|[(,\s])start\s*=\s*([^,()]+)", modifier)
        default = f"start {bound.group(1).strip()}" if bound else ""
    group = re.search(r'group\s*=\s*"([^"]*)"', annotation)
    tab = re.search(r'tab\s*=\s*"([^"]*)"', annotation)
    unit = re.search(r'\bunit\s*=\s*"([^"]*)"', modifier)
    prefixes = m.group("prefixes").split()
    return {"prefixes": prefixes, "type": m.group("type"), "name": m.group("name"), "default": " ".join(default.split()),
            "description": description, "condition": " ".join(condition.split()),
            "group": " / ".join(x.group(1) for x in (tab, group) if x), "unit": unit.group(1) if unit else ""}


def _split_header(text: str, cls: ModelicaClass) -> tuple[re.Match, str]:
    body = re.sub(r"^\s*within[^;]*;", "", text, count=1)
    m = _HEADER.search(body)
    if m is None:
        raise ValueError(f"{cls.path}: no class header")
    return m, body


def _own(cls: ModelicaClass) -> _Own:
    text = strip_comments(cls.path.read_text(encoding="utf-8"))
    header, body = _split_header(text, cls)
    after = body[header.end():]
    doc_at = after.find("Documentation")
    info = annotation_string(after[doc_at:], "info") if doc_at >= 0 else None
    short = ""
    unit = ""
    description = ""
    declarations: list[dict] = []
    bases: list[str] = []
    if after.startswith("="):
        rhs = after[1:]
        cut = _top_level(rhs, '"')
        ann = _top_level(rhs, r"annotation\b")
        ends = [x for x in (cut, ann, rhs.find(";")) if x >= 0]
        short = " ".join(rhs[:min(ends)].split())
        description = _description(rhs[cut:]) if cut >= 0 else ""
        u = re.search(r'\bunit\s*=\s*"([^"]*)"', short)
        unit = u.group(1) if u else ""
    else:
        description = _description(after)
        end = re.search(rf"^\s*end\s+{header.group('name')}\s*;", after, flags=re.MULTILINE)
        inner = after[:end.start()] if end else after
        inner = inner[len(inner) - len(inner.lstrip()):]
        if inner.startswith('"'):
            inner = inner[string_end(inner, 0):]
            while inner.lstrip().startswith("+"):
                inner = inner.lstrip()[1:].lstrip()
                inner = inner[string_end(inner, 0):] if inner.startswith('"') else inner
        public = True
        for statement in statements(inner):
            word = statement.split(None, 1)
            while word and word[0] in ("public", "protected"):
                public = word[0] == "public"
                statement = word[1] if len(word) > 1 else ""
                word = statement.split(None, 1)
            if not statement or _SECTION_END.match(statement):
                break
            if statement.startswith("annotation"):
                continue
            if statement.startswith("extends"):
                m = re.match(r"extends\s+([\w.]+)", statement)
                if m:
                    bases.append(m.group(1))
                continue
            if not public or statement.startswith(("import", "encapsulated")):
                continue
            parsed = _declaration(statement)
            if parsed:
                declarations.append(parsed)
    doc = ClassDoc(cls.name, cls.restriction, cls.partial, description, info or "", cls.path, short, tuple(bases),
                   unit=unit)
    return _Own(doc, tuple(declarations))


def type_units(classes: Mapping[str, ModelicaClass]) -> dict[str, str]:
    """The unit of every type of the library (``type Pressure = Real(final unit="Pa")``)."""
    out = {}
    for name, cls in classes.items():
        if cls.restriction == "type":
            own = _own(cls).doc
            if own.unit:
                out[name] = own.unit
    return out


def read_class(cls: ModelicaClass, classes: Mapping[str, ModelicaClass], units: Mapping[str, str] | None = None
               ) -> ClassDoc:
    """The page content of ``cls``; ``classes`` (full name -> class) resolves base classes and connectors."""
    units = type_units(classes) if units is None else units
    connectors = {n for n, c in classes.items() if c.restriction == "connector"}
    own = _own(cls)
    params: list[Parameter] = []
    conns: list[Connector] = []
    seen: set[str] = set()

    def collect(item: _Own, inherited_from: str, depth: int) -> None:
        if depth > 20:
            raise ValueError(f"{cls.name}: base classes nest deeper than 20 levels")
        for base in item.doc.bases:
            if base in classes:
                collect(_own(classes[base]), base, depth + 1)
        for d in item.declarations:
            if d["name"] in seen:
                continue
            if "parameter" in d["prefixes"] or "constant" in d["prefixes"]:
                seen.add(d["name"])
                params.append(Parameter(d["name"], d["type"], d["unit"] or units.get(d["type"], ""), d["default"],
                                        d["description"], d["group"], "final" in d["prefixes"], inherited_from))
            elif d["type"] in connectors:
                seen.add(d["name"])
                conns.append(Connector(d["name"], d["type"], d["description"], d["condition"], inherited_from))

    collect(own, "", 0)
    doc = own.doc
    return ClassDoc(doc.name, doc.restriction, doc.partial, doc.description, doc.info, doc.path, doc.short_of,
                    doc.bases, tuple(params), tuple(conns), doc.unit)
