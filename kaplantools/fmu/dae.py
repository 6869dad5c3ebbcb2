"""The flattened DAE exported by rumoca (``Model.to_dict("dae")``) as CasADi expressions.

rumoca stores every expression as one node of a shared graph; nodes refer to
each other by index, and the operands of n-ary nodes (built-in calls,
if-expressions) are laid out consecutively in ``expressions.operands`` in node
order, so each such node's operand slice is found by a running offset.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import casadi as ca

from .discrete import DiscreteSpec, parse_discrete
from .errors import FmuBuildError, UnsupportedModelError

Symbolic = Any  # casadi.SX or casadi.MX

# Modelica's String(Real) prints six significant digits unless told otherwise.
DEFAULT_SIGNIFICANT_DIGITS = 6

_UNARY_BUILTINS: dict[str, Callable[[Symbolic], Symbolic]] = {
    "abs": ca.fabs,
    "sqrt": ca.sqrt,
    "sin": ca.sin,
    "cos": ca.cos,
    "tan": ca.tan,
    "asin": ca.asin,
    "acos": ca.acos,
    "atan": ca.atan,
    "sinh": ca.sinh,
    "cosh": ca.cosh,
    "tanh": ca.tanh,
    "exp": ca.exp,
    "log": ca.log,
    "log10": lambda x: ca.log(x) / ca.log(10.0),
    "sign": ca.sign,
    "floor": ca.floor,
    "ceil": ca.ceil,
    # noEvent only changes event handling; the FMU evaluates relations literally.
    "no_event": lambda x: x,
}

_BINARY_BUILTINS: dict[str, Callable[[Symbolic, Symbolic], Symbolic]] = {
    "min": ca.fmin,
    "max": ca.fmax,
    "atan2": ca.atan2,
    # smooth(order, expr) is a hint to the tool; its value is expr.
    "smooth": lambda _order, x: x,
    # homotopy(actual, simplified) evaluates to actual outside initialisation.
    "homotopy": lambda actual, _simplified: actual,
    "div": lambda a, b: ca.sign(a / b) * ca.floor(ca.fabs(a / b)),
    "mod": lambda a, b: a - ca.floor(a / b) * b,
    "rem": lambda a, b: a - ca.sign(a / b) * ca.floor(ca.fabs(a / b)) * b,
}

_BINARY_OPERATORS: dict[str, Callable[[Symbolic, Symbolic], Symbolic]] = {
    "add": lambda a, b: a + b,
    "subtract": lambda a, b: a - b,
    "multiply": lambda a, b: a * b,
    "divide": lambda a, b: a / b,
    "power": lambda a, b: a**b,
    "greater": lambda a, b: a > b,
    "greater_equal": lambda a, b: a >= b,
    "less": lambda a, b: a < b,
    "less_equal": lambda a, b: a <= b,
    "equal": lambda a, b: a == b,
    "not_equal": lambda a, b: a != b,
    "and": ca.logic_and,
    "or": ca.logic_or,
}
_BOOLEAN_OPERATORS = {"greater", "greater_equal", "less", "less_equal", "equal", "not_equal", "and", "or"}

_UNARY_OPERATORS: dict[str, Callable[[Symbolic], Symbolic]] = {
    "negate": lambda a: -a,
    "minus": lambda a: -a,
    "plus": lambda a: a,
    "not": ca.logic_not,
}


@dataclass(frozen=True)
class Variable:
    """One scalar of the flattened model, under its flat Modelica name."""

    index: int
    name: str
    role: str
    value_type: str
    unit: str | None
    description: str | None
    start: int | None
    binding: int | None
    fixed: bool | None
    state_select: str
    is_tunable: bool
    evaluable: bool
    declared_causality: str


@dataclass(frozen=True)
class NumberPart:
    """A ``String(value, ...)`` conversion inside an assert message."""

    node: int
    kind: str  # "real", "integer" or "boolean"
    significant_digits: int = DEFAULT_SIGNIFICANT_DIGITS
    minimum_length: int = 0
    left_justified: bool = True
    format: str | None = None


MessagePart = str | NumberPart


@dataclass(frozen=True)
class AssertSpec:
    """``assert(condition, message)``: the guard is true when the assertion fails."""

    guard: int | None  # index into FlatDae.conditions (errors)
    message: int  # expression node of the message
    level: str = "error"
    condition: int | None = None  # expression node that must hold (warnings)


@dataclass
class FlatDae:
    """The parts of rumoca's DAE export the FMU route uses."""

    model: str
    variables: list[Variable]
    nodes: list[Any]
    operands: list[int]
    residuals: list[int]
    conditions: list[Any]
    relations: list[int]
    asserts: list[AssertSpec]
    operand_offsets: list[int] = field(default_factory=list)
    # Relations (indices into ``relations``) whose sign changes are events.
    roots: list[int] = field(default_factory=list)
    # Instants at which a relation of time alone switches (e.g. time < startTime).
    time_events: list[float] = field(default_factory=list)
    # when/elsewhen assignments, reinit, sample clocks (see discrete.py).
    discrete: DiscreteSpec = field(default_factory=DiscreteSpec)

    @classmethod
    def from_dict(cls, export: Mapping[str, Any], model: str) -> "FlatDae":
        storage = export["storage"]
        _refuse_unsupported(storage, model)
        value_types = storage["value_types"]
        variables = []
        for index, raw in enumerate(storage["variables"]):
            vtype = value_types[raw["value_type"]]
            if vtype.get("dimensions"):
                raise UnsupportedModelError(f"{model}: array variable {raw['name']} is not supported")
            attrs = raw["attributes"]
            fixed = attrs.get("fixed")
            if isinstance(fixed, list):
                fixed = bool(fixed[0]) if fixed else None
            variables.append(
                Variable(
                    index=index,
                    name=raw["name"],
                    role=raw["role"],
                    value_type=vtype["scalar"],
                    unit=attrs.get("unit"),
                    description=attrs.get("description"),
                    start=attrs.get("start"),
                    binding=attrs.get("binding"),
                    fixed=fixed,
                    state_select=str(attrs.get("state_select") or "Default"),
                    is_tunable=bool(attrs.get("is_tunable")),
                    evaluable=bool(attrs.get("evaluable")),
                    declared_causality=str(attrs.get("declared_causality") or "none"),
                )
            )
        expressions = storage["expressions"]
        residuals = []
        for op in storage["continuous_equation_operations"]:
            if "residual" not in op:
                raise UnsupportedModelError(f"{model}: equation operation {sorted(op)} is not supported")
            residuals.append(op["residual"]["residual"])
        asserts = []
        for action in storage.get("event_actions", []):
            kind = action["kind"]
            if isinstance(kind, dict) and "assert" in kind:
                spec = kind["assert"]
                asserts.append(AssertSpec(guard=action["guard"], message=spec["message"]))
            elif isinstance(kind, dict) and "warning" in kind:
                # AssertionLevel.warning: rumoca keeps the condition itself (not a guard).
                spec = kind["warning"]
                asserts.append(AssertSpec(guard=None, message=spec["message"], level="warning", condition=spec["condition"]))
            # Other actions (reinit, ...) are read, or refused, by parse_discrete below.
        dae = cls(
            model=model,
            variables=variables,
            nodes=expressions["nodes"],
            operands=expressions["operands"],
            residuals=residuals,
            conditions=[c["node"] for c in storage.get("conditions", [])],
            relations=[r["relation"]["expression"] for r in storage.get("relations", [])],
            asserts=asserts,
        )
        dae.operand_offsets = _operand_offsets(dae.nodes)
        dae.discrete = parse_discrete(export, model, variables, dae.nodes)
        dae.roots = [r["root"]["relation"] for r in storage.get("roots", []) if "root" in r]
        for event in storage.get("time_events", []):
            if "instant" not in event:
                raise UnsupportedModelError(f"{model}: time event {sorted(event)} is not supported")
            instant = event["instant"]
            dae.time_events.append(float(instant["num"]) / float(instant["den"]))
        dae.time_events = sorted(set(dae.time_events))
        return dae

    def operands_of(self, node: int) -> list[int]:
        body = next(iter(self.nodes[node].values()))
        start = self.operand_offsets[node]
        return self.operands[start : start + int(body["operand_count"])]


def load_dae(library: Path, model: str) -> FlatDae:
    """Flatten ``model`` from the package file ``library`` with rumoca."""
    import rumoca

    try:
        compiled = rumoca.Session().load(str(library), model=model)
        export = compiled.to_dict("dae")
    except rumoca.RumocaError as error:
        raise FmuBuildError(f"rumoca could not flatten {model} from {library}: {error}") from error
    return FlatDae.from_dict(export, model)


def load_dae_source(source: str, model: str) -> FlatDae:
    """Flatten ``model`` from Modelica source text (used for small self-contained models)."""
    import rumoca

    compiled = rumoca.Session().loads(source, model=model)
    return FlatDae.from_dict(compiled.to_dict("dae"), model)


def _refuse_unsupported(storage: Mapping[str, Any], model: str) -> None:
    if storage.get("initialization_equation_operations"):
        raise UnsupportedModelError(
            f"{model}: initial equations are not supported by the FMU route; "
            "give the states start values with fixed=true instead"
        )
    for key, what in [
        ("model_event_transactions", "when-equations/reinit"),
        ("previous_values", "pre()"),
        ("delays", "delay()"),
        ("functions", "user-defined functions"),
    ]:
        if storage.get(key):
            raise UnsupportedModelError(f"{model}: {what} are not supported by the FMU route")


def _operand_offsets(nodes: Sequence[Any]) -> list[int]:
    offsets, running = [], 0
    for node in nodes:
        offsets.append(running)
        if isinstance(node, dict):
            body = next(iter(node.values()))
            if isinstance(body, dict) and "operand_count" in body:
                running += int(body["operand_count"])
    return offsets


class ExpressionTranslator:
    """Turns DAE expression nodes into CasADi expressions.

    ``lookup(role, variable_index)`` supplies the symbol of a coordinate:
    role is "parameter", "state", "derivative", "algebraic", "input", ... as
    written by rumoca; ``time`` is the symbol for the independent variable.
    """

    def __init__(self, dae: FlatDae, lookup: Callable[[str, int], Symbolic], time: Symbolic) -> None:
        self.dae = dae
        self.lookup = lookup
        self.time = time
        self._memo: dict[int, Symbolic] = {}

    def expr(self, node: int) -> Symbolic:
        if node not in self._memo:
            self._memo[node] = self._translate(node)
        return self._memo[node]

    def zero_crossing(self, relation: int) -> Symbolic | None:
        """lhs - rhs of an ordering relation (an event indicator), or None for other relations."""
        (kind, body), = self.dae.nodes[self.dae.relations[relation]].items()
        if kind != "binary" or body["operator"] not in ("greater", "greater_equal", "less", "less_equal"):
            return None
        return self.expr(body["lhs"]) - self.expr(body["rhs"])

    def condition(self, index: int) -> Symbolic:
        """A rumoca condition (relation, discrete expression, negation, ...) as 0/1."""
        cond = self.dae.conditions[index]
        if cond == "always":
            return 1.0
        if cond == "never":
            return 0.0
        (kind, arg), = cond.items()
        if kind == "relation":
            return self.expr(self.dae.relations[arg])
        if kind in ("discrete", "expression"):
            return self.expr(arg)
        if kind == "not":
            return ca.logic_not(self.condition(arg))
        if kind in ("and", "or"):
            parts = [self.condition(i) for i in (arg.values() if isinstance(arg, dict) else arg)]
            out = parts[0]
            for p in parts[1:]:
                out = ca.logic_and(out, p) if kind == "and" else ca.logic_or(out, p)
            return out
        raise UnsupportedModelError(f"{self.dae.model}: condition kind {kind!r} is not supported")

    def _translate(self, node: int) -> Symbolic:
        raw = self.dae.nodes[node]
        (kind, body), = raw.items()
        if kind == "literal":
            (ltype, value), = body.items()
            if ltype == "string":
                raise UnsupportedModelError(f"{self.dae.model}: string value outside an assert message")
            # Enumeration literals arrive as their ordinal, like Modelica's Integer(e).
            return float(value)
        if kind == "coordinate":
            if body == "time":
                return self.time
            (role, index), = body.items()
            return self.lookup(role, index)
        if kind == "binary":
            op = body["operator"]
            if op not in _BINARY_OPERATORS:
                raise UnsupportedModelError(f"{self.dae.model}: operator {op!r} is not supported")
            return _BINARY_OPERATORS[op](self.expr(body["lhs"]), self.expr(body["rhs"]))
        if kind == "unary":
            op = body["operator"]
            if op not in _UNARY_OPERATORS:
                raise UnsupportedModelError(f"{self.dae.model}: operator {op!r} is not supported")
            return _UNARY_OPERATORS[op](self.expr(body["operand"]))
        if kind == "builtin":
            name = body["builtin"]
            args = [self.expr(i) for i in self.dae.operands_of(node)]
            if name in _UNARY_BUILTINS and len(args) == 1:
                return _UNARY_BUILTINS[name](args[0])
            if name in _BINARY_BUILTINS and len(args) == 2:
                return _BINARY_BUILTINS[name](args[0], args[1])
            raise UnsupportedModelError(f"{self.dae.model}: built-in {name}() with {len(args)} arguments is not supported")
        if kind == "conditional":
            ops = self.dae.operands_of(node)
            # if c1 then e1 elseif c2 then e2 ... else en, laid out as c1, e1, c2, e2, ..., en
            out = self.expr(ops[-1])
            for k in range(len(ops) - 3, -1, -2):
                out = ca.if_else(self.expr(ops[k]), self.expr(ops[k + 1]), out)
            return out
        raise UnsupportedModelError(f"{self.dae.model}: expression kind {kind!r} is not supported")

    # -- assert messages -------------------------------------------------------------

    def message_parts(self, node: int) -> list[MessagePart]:
        """Split a message expression into literal text and String() conversions."""
        raw = self.dae.nodes[node]
        (kind, body), = raw.items()
        if kind == "literal" and "string" in body:
            return [body["string"]]
        if kind == "binary" and body["operator"] == "add":
            return _merge_text(self.message_parts(body["lhs"]) + self.message_parts(body["rhs"]))
        if kind == "string_conversion":
            return [self._number_part(body)]
        raise UnsupportedModelError(f"{self.dae.model}: assert message node {kind!r} is not supported")

    def _number_part(self, body: Mapping[str, Any]) -> NumberPart:
        def const(key: str) -> Any:
            ref = body.get(key)
            if ref is None:
                return None
            (kind, value), = self.dae.nodes[ref].items()
            if kind != "literal":
                raise UnsupportedModelError(f"{self.dae.model}: String() option {key} must be a literal")
            return next(iter(value.values()))

        digits = const("significant_digits")
        min_len = const("minimum_length")
        left = const("left_justified")
        return NumberPart(
            node=body["value"],
            kind=self._value_kind(body["value"]),
            significant_digits=int(digits) if digits is not None else DEFAULT_SIGNIFICANT_DIGITS,
            minimum_length=int(min_len) if min_len is not None else 0,
            left_justified=bool(left) if left is not None else True,
            format=const("format"),
        )

    def _value_kind(self, node: int) -> str:
        (kind, body), = self.dae.nodes[node].items()
        if kind == "literal":
            (ltype, _), = body.items()
            return {"integer": "integer", "enumeration": "integer", "boolean": "boolean"}.get(ltype, "real")
        if kind == "coordinate" and body != "time":
            (_, index), = body.items()
            vtype = self.dae.variables[index].value_type
            return {"integer": "integer", "enumeration": "integer", "boolean": "boolean"}.get(vtype, "real")
        if kind == "binary" and body["operator"] in _BOOLEAN_OPERATORS:
            return "boolean"
        if kind == "unary" and body["operator"] == "not":
            return "boolean"
        return "real"


def _merge_text(parts: list[MessagePart]) -> list[MessagePart]:
    merged: list[MessagePart] = []
    for part in parts:
        if isinstance(part, str) and merged and isinstance(merged[-1], str):
            merged[-1] = merged[-1] + part
        else:
            merged.append(part)
    return merged
