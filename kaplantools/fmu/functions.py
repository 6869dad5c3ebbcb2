"""Modelica functions with ``algorithm`` sections, inlined as CasADi expressions.

rumoca 0.10.2 exports a function as a list of statements over numbered values
(outputs first, then protected locals): assignments, assignment groups (an
``if`` statement, already lowered to conditional expressions), ``for`` loops
over structural ranges, ``array_update`` for ``y[i] := ...`` and ``assert``
(collected and checked like the model's own asserts); an early ``return``
arrives lowered to guards.  Executing those statements on symbolic
arguments, with every ``for`` loop unrolled, gives the outputs as CasADi
expressions of the arguments, so automatic differentiation supplies the
derivatives that index reduction and the Jacobians need.  A
``derivative``/``smoothOrder`` annotation therefore needs no separate
treatment: the inlined body is differentiated exactly.  What cannot be
inlined -- external functions, and the ``while`` loops and ``break``
statements that rumoca 0.10.2 cannot export at all -- is refused with the
construct's name and its source line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from . import arrays
from .errors import UnsupportedModelError

if TYPE_CHECKING:
    from .dae import ExpressionTranslator

MAX_CALL_DEPTH = 64


@dataclass(frozen=True)
class SourceMap:
    """rumoca's ``source_map``: source id -> (file name, text), to turn spans into ``file:line``."""

    files: Mapping[int, tuple[str, str]] = field(default_factory=dict)

    @classmethod
    def from_export(cls, export: Mapping[str, Any]) -> "SourceMap":
        files = (export.get("source_map") or {}).get("files") or []
        return cls({int(f[0]): (str(f[1]), str(f[2])) for f in files})

    def where(self, provenance: Mapping[str, Any] | None) -> str:
        span = (provenance or {}).get("span") if isinstance(provenance, Mapping) else None
        if not span or int(span.get("source", -1)) not in self.files:
            return "unknown source line"
        name, text = self.files[int(span["source"])]
        line = text.count("\n", 0, int(span.get("start", 0))) + 1
        return f"{name}:{line}"


@dataclass
class _Frame:
    function: int
    arguments: list[Any]
    values: list[Any]


class FunctionInliner:
    """Runs exported function bodies on symbolic arguments for an :class:`ExpressionTranslator`."""

    def __init__(self, translator: "ExpressionTranslator", functions: Sequence[Mapping[str, Any]],
                 sources: SourceMap) -> None:
        self.tr = translator
        self.functions = functions
        self.sources = sources
        self.frames: list[_Frame] = []
        # assert(...) statements met while inlining: (condition that must hold, message parts,
        # values of the message's String() conversions, level); keyed to drop repeats.
        self._assertions: dict[str, tuple[Any, list[Any], list[Any], str]] = {}

    def assertions(self) -> list[tuple[Any, list[Any], list[Any], str]]:
        return list(self._assertions.values())

    def call(self, function: int, arguments: list[Any]) -> list[Any]:
        """All outputs of ``function`` applied to ``arguments``."""
        fn = self.functions[function]
        name = fn["name"]
        where = self.sources.where(fn.get("declaration"))
        if fn.get("external") is not None:
            raise UnsupportedModelError(
                f"{self.tr.dae.model}: external function {name} ({where}) is not supported by the FMU route"
            )
        if len(self.frames) >= MAX_CALL_DEPTH:
            raise UnsupportedModelError(f"{self.tr.dae.model}: function {name} ({where}) recurses too deeply")
        n_out = len(fn["outputs"])
        frame = _Frame(function, list(arguments), [None] * (n_out + len(fn.get("locals", []))))
        self.frames.append(frame)
        try:
            self._run(fn, fn["statements"], frame)
        finally:
            self.frames.pop()
        for k, value in enumerate(frame.values[:n_out]):
            if value is None:
                raise UnsupportedModelError(
                    f"{self.tr.dae.model}: function {name} ({where}) leaves output {fn['outputs'][k]['name']} unassigned"
                )
        return frame.values[:n_out]

    def argument(self, function: int, ordinal: int) -> Any:
        frame = self._frame(function)
        return frame.arguments[ordinal]

    def value(self, function: int, value: int) -> Any:
        frame = self._frame(function)
        current = frame.values[value]
        if current is None:
            fn = self.functions[function]
            names = [v["name"] for v in fn["outputs"]] + [v["name"] for v in fn.get("locals", [])]
            raise UnsupportedModelError(
                f"{self.tr.dae.model}: function {fn['name']} ({self.sources.where(fn.get('declaration'))}) "
                f"reads {names[value]} before assigning it"
            )
        return current

    def _frame(self, function: int) -> _Frame:
        if not self.frames or self.frames[-1].function != function:
            raise UnsupportedModelError(f"{self.tr.dae.model}: a function body expression outside its function")
        return self.frames[-1]

    def _run(self, fn: Mapping[str, Any], statements: Sequence[Mapping[str, Any]], frame: _Frame) -> None:
        for statement in statements:
            (kind, body), = statement.items()
            if kind == "assignment":
                frame.values[body["target"]] = self._evaluate(body["rhs"])
            elif kind == "assignment_group":
                # The branches of one if-statement: every right-hand side sees the values before the group.
                results = [(a["target"], self._evaluate(a["rhs"])) for a in body["assignments"]]
                for target, value in results:
                    frame.values[target] = value
            elif kind == "assertion":
                with self.tr.fresh_scope():
                    holds = self.tr.scalar(body["condition"])
                    parts = self.tr.message_parts(body["message"])
                    values = [self.tr.scalar(p.node) for p in parts if not isinstance(p, str)]
                level = str(body.get("level") or "error").lower()
                key = repr((str(holds), [p if isinstance(p, str) else (p.kind, p.significant_digits) for p in parts],
                            [str(v) for v in values], level))
                self._assertions.setdefault(key, (holds, parts, values, level))
            elif kind == "for":
                for point in arrays.domain_points(self.tr.dae.domains, body["domain"], with_parents=False):
                    with self.tr.binders(point):
                        self._run(fn, body["statements"], frame)
            else:
                where = self.sources.where(body.get("provenance") if isinstance(body, Mapping) else None)
                raise UnsupportedModelError(
                    f"{self.tr.dae.model}: function {fn['name']} ({where}): statement {kind!r} is not supported by the FMU route"
                )

    def _evaluate(self, node: int) -> Any:
        # Function values change from statement to statement: translate each right-hand side afresh.
        with self.tr.fresh_scope():
            return self.tr.expr(node)


# rumoca 0.10.2 stops before its DAE export on these function constructs.
_ROUTE_BLOCKERS = [
    (re.compile(r"\bwhile\b"), "`while` loop"),
    (re.compile(r"\bbreak\b"), "`break` statement"),
    (re.compile(r"\breturn\b"), "early `return`"),
]
_ROUMOCA_FUNCTION_ERROR = re.compile(r"unsupported Flat semantic owner `function[^`]*`: `([^`]+)`")


def explain_compile_error(message: str, model: str, sources: Mapping[str, str]) -> str | None:
    """A build-error message naming the function construct rumoca could not export, and its line.

    ``sources``: file name -> Modelica text of the sources rumoca read.
    """
    match = _ROUMOCA_FUNCTION_ERROR.search(message)
    if not match:
        return None
    name = match.group(1).split(".")[-1]
    for file, text in sources.items():
        for body_match in re.finditer(rf"\bfunction\s+{re.escape(name)}\b(.*?)\bend\s+{re.escape(name)}\s*;", text, re.S):
            body = _strip_comments(body_match.group(1))
            for pattern, what in _ROUTE_BLOCKERS:
                found = pattern.search(body)
                if found:
                    offset = body_match.start(1) + found.start()
                    line = text.count("\n", 0, offset) + 1
                    return (f"{model}: function {name} ({file}:{line}): {what} is not supported by the FMU route "
                            f"(rumoca 0.10.2 cannot export it: {message.strip()})")
    return f"{model}: function {name}: a construct in its algorithm is not supported by the FMU route ({message.strip()})"


def _strip_comments(text: str) -> str:
    """Blank out comments and strings, keeping offsets."""
    def blank(m: re.Match[str]) -> str:
        return re.sub(r"[^\n]", " ", m.group(0))
    return re.sub(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\])*"', blank, text, flags=re.S)


def library_sources(library: Path) -> dict[str, str]:
    """The Modelica files of a package directory (for locating a refused construct)."""
    root = library.parent if library.is_file() else library
    return {str(p): p.read_text(errors="replace") for p in sorted(root.rglob("*.mo"))}
