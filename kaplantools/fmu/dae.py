"""The flattened DAE exported by rumoca (``Model.to_dict("dae")``) as CasADi expressions.

rumoca stores every expression as one node of a shared graph; nodes refer to
each other by index, and the operands of n-ary nodes (built-in calls,
if-expressions) are laid out consecutively in ``expressions.operands`` in node
order, so each such node's operand slice is found by a running offset.
"""
from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

import casadi as ca
import numpy as np

from . import arrays
from .discrete import DiscreteSpec, parse_discrete
from .errors import FmuBuildError, UnsupportedModelError
from .functions import FunctionInliner, SourceMap, explain_compile_error, library_sources
from .switching import event_roots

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
# Roles of the coordinates that are parameters (as kaplantools.fmu.system reads them).
_PARAMETER_ROLES = ("parameter", "constant")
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
    # 1-based position within its array variable (``()`` for a scalar); ``start``
    # and ``binding`` are then expressions of the whole array.
    element: tuple[int, ...] = ()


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
    # Relations that rumoca marks as roots but only asserts read: checked after each step instead.
    assert_roots: list[int] = field(default_factory=list)
    # Instants at which a relation of time alone switches (e.g. time < startTime).
    time_events: list[float] = field(default_factory=list)
    # Arrays (:mod:`.arrays`): rumoca's variable index -> scalar index, or an
    # object array of the scalar indices of its elements.
    coordinates: list[Any] = field(default_factory=list)
    subscripts: list[Any] = field(default_factory=list)
    subscript_offsets: list[int] = field(default_factory=list)
    domains: list[Any] = field(default_factory=list)
    # ``for`` loops and array equations: (domain, scalar view, body nodes, provenance).
    structured: list[tuple[int, str, list[int], Any]] = field(default_factory=list)
    functions: list[Any] = field(default_factory=list)
    sources: SourceMap = field(default_factory=SourceMap)
    # Residual nodes of the ``initial equation`` sections (lhs - rhs).
    initial_residuals: list[int] = field(default_factory=list)
    # when/elsewhen assignments, reinit, sample clocks (see discrete.py).
    discrete: DiscreteSpec = field(default_factory=DiscreteSpec)

    @classmethod
    def from_dict(cls, export: Mapping[str, Any], model: str) -> "FlatDae":
        storage = export["storage"]
        _refuse_unsupported(storage, model)
        value_types = storage["value_types"]
        variables: list[Variable] = []
        coordinates: list[Any] = []
        for raw in storage["variables"]:
            vtype = value_types[raw["value_type"]]
            if vtype.get("record_name") or vtype.get("record_fields"):
                raise UnsupportedModelError(f"{model}: record variable {raw['name']} is not supported")
            attrs = raw["attributes"]
            elements = arrays.element_names(raw["name"], vtype.get("dimensions") or [])
            fixed_all = attrs.get("fixed")
            scalar_indices = []
            for flat, (name, element) in enumerate(elements):
                fixed = fixed_all
                if isinstance(fixed, list):
                    # One entry per element, or one for all (``each fixed``).
                    fixed = bool(fixed[flat if len(fixed) == len(elements) else 0]) if fixed else None
                scalar_indices.append(len(variables))
                variables.append(
                    Variable(
                        index=len(variables),
                        name=name,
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
                        element=element,
                    )
                )
            if vtype.get("dimensions"):
                positions = np.empty(tuple(int(d) for d in vtype["dimensions"]), dtype=object)
                positions.reshape(-1)[:] = scalar_indices
                coordinates.append(positions)
            else:
                coordinates.append(scalar_indices[0])
        expressions = storage["expressions"]
        residuals = []
        structured = []
        for op in storage["continuous_equation_operations"]:
            if "residual" in op:
                residuals.append(op["residual"]["residual"])
            elif "structured" in op:
                body = op["structured"]
                structured.append((body["domain"], body["scalar_view"], list(body["bodies"]), body.get("provenance")))
            else:
                raise UnsupportedModelError(f"{model}: equation operation {sorted(op)} is not supported")
        initial_residuals = []
        for op in storage.get("initialization_equation_operations", []):
            if "residual" not in op:
                raise UnsupportedModelError(f"{model}: initial equation operation {sorted(op)} is not supported")
            initial_residuals.append(op["residual"]["residual"])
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
            coordinates=coordinates,
            subscripts=list(expressions.get("subscripts", [])),
            domains=list(storage.get("domains", [])),
            structured=structured,
            functions=list(storage.get("functions", [])),
            sources=SourceMap.from_export(export),
            initial_residuals=initial_residuals,
        )
        dae.operand_offsets = _operand_offsets(dae.nodes)
        dae.subscript_offsets = _subscript_offsets(dae.nodes)
        dae.discrete = parse_discrete(export, model, coordinates, dae.nodes)
        dae.roots = [r["root"]["relation"] for r in storage.get("roots", []) if "root" in r]
        # rumoca makes a relation of time that only a discrete variable reads (``closed = time < t_open``) a time
        # event at the parameters' default values, with no root: a changed t_open would then never switch it. An
        # event indicator for every stored relation keeps each switch where the current parameters put it.
        for cond in dae.conditions:
            if isinstance(cond, Mapping) and "relation" in cond and int(cond["relation"]) not in dae.roots:
                dae.roots.append(int(cond["relation"]))
        # Relations that only asserts read are checked after each step, not root-found (switching.py).
        switching = event_roots(dae)
        dae.assert_roots = [r for r in dae.roots if r not in switching]
        dae.roots = switching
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

    def subscripts_of(self, node: int) -> list[Any]:
        body = next(iter(self.nodes[node].values()))
        start = self.subscript_offsets[node]
        return self.subscripts[start : start + int(body["subscript_count"])]

    def scalar_variable(self, raw_index: int) -> Variable:
        """The (first) scalar variable of rumoca's variable ``raw_index``."""
        coordinate = self.coordinates[raw_index] if self.coordinates else raw_index
        if isinstance(coordinate, np.ndarray):
            coordinate = coordinate.reshape(-1)[0] if coordinate.size else None
        if coordinate is None:
            raise UnsupportedModelError(f"{self.model}: reference to an empty array variable")
        return self.variables[coordinate]


def load_dae(library: Path, model: str, roots: Sequence[Path] = ()) -> FlatDae:
    """Flatten ``model`` from the file ``library`` with rumoca; ``roots``: folders holding other libraries."""
    import rumoca

    try:
        session = rumoca.Session(roots=[str(r) for r in roots]) if roots else rumoca.Session()
        compiled = session.load(str(library), model=model)
        export = compiled.to_dict("dae")
    except BaseException as error:  # rumoca's internal panics derive from BaseException
        _raise_on_panic(error, model)
        if not isinstance(error, rumoca.RumocaError):
            raise
        explained = explain_compile_error(str(error), model, library_sources(Path(library)))
        if explained:
            raise UnsupportedModelError(explained) from error
        raise FmuBuildError(f"rumoca could not flatten {model} from {library}: {error}") from error
    return FlatDae.from_dict(export, model)


def load_dae_source(source: str, model: str) -> FlatDae:
    """Flatten ``model`` from Modelica source text (used for small self-contained models)."""
    import rumoca

    try:
        compiled = rumoca.Session().loads(source, model=model)
    except BaseException as error:  # rumoca's internal panics derive from BaseException
        _raise_on_panic(error, model)
        if not isinstance(error, rumoca.RumocaError):
            raise
        explained = explain_compile_error(str(error), model, {"input.mo": source})
        if explained:
            raise UnsupportedModelError(explained) from error
        raise
    return FlatDae.from_dict(compiled.to_dict("dae"), model)


def _raise_on_panic(error: BaseException, model: str) -> None:
    if type(error).__name__ == "PanicException":
        raise FmuBuildError(f"rumoca 0.10.2 failed internally while flattening {model}: {error}") from error


def _refuse_unsupported(storage: Mapping[str, Any], model: str) -> None:
    for key, what in [
        ("model_event_transactions", "when-equations/reinit"),
        ("previous_values", "pre()"),
        ("delays", "delay()"),
    ]:
        if storage.get(key):
            raise UnsupportedModelError(f"{model}: {what} are not supported by the FMU route")


def _subscript_offsets(nodes: Sequence[Any]) -> list[int]:
    """Index and array-update nodes take their subscripts consecutively, in node order."""
    offsets, running = [], 0
    for node in nodes:
        offsets.append(running)
        if isinstance(node, dict):
            body = next(iter(node.values()))
            if isinstance(body, dict) and "subscript_count" in body:
                running += int(body["subscript_count"])
    return offsets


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
        self._memo: dict[Any, Symbolic] = {}
        # Values of the loop binders in scope: (domain, ordinal) -> integer.
        self._binders: dict[tuple[int, int], int] = {}
        self.functions = FunctionInliner(self, dae.functions, dae.sources)
        # Parameter symbols met so far, by name: the variable behind each (see structural_value).
        self._parameter_of: dict[str, int] = {}
        self._structural: dict[int, float | None] = {}
        # The symbols of array variables by (role, variable): the same in every loop iteration, where the memo
        # starts afresh, and in every node that reads them (rumoca writes a node per iteration of an assert's
        # loop): looked up anew, an array of N elements read in a loop over N cells cost N^2 look-ups.
        self._arrays: dict[tuple[str, Any], np.ndarray] = {}

    def expr(self, node: int) -> Symbolic:
        """The value of ``node``: a CasADi scalar or float, or an object array of them (:mod:`.arrays`)."""
        if node not in self._memo:
            self._memo[node] = self._translate(node)
        return self._memo[node]

    def scalar(self, node: int) -> Symbolic:
        value = self.expr(node)
        if arrays.is_array(value):
            raise UnsupportedModelError(f"{self.dae.model}: an array of shape {value.shape} where a scalar is expected")
        return value

    def element(self, node: int, element: tuple[int, ...]) -> Symbolic:
        """Element ``element`` (1-based) of the value of ``node``; a scalar applies to every element (``each``)."""
        value = self.expr(node)
        if not arrays.is_array(value):
            return value
        if element and value.ndim == len(element):
            return arrays.subscript(value, [("index", float(e)) for e in element])
        raise UnsupportedModelError(f"{self.dae.model}: an array of shape {value.shape} for element {list(element)}")

    def equations(self) -> list[Symbolic]:
        """Every scalar residual: plain equations, then each ``for`` iteration and array-equation element."""
        out = [r for node in self.dae.residuals for r in arrays.flatten(self.expr(node))]
        for domain, view, bodies, provenance in self.dae.structured:
            points = arrays.domain_points(self.dae.domains, domain)
            if view == "BinderSubstitution":
                for point in points:
                    with self.binders(point), self.fresh_scope():
                        out += [r for node in bodies for r in arrays.flatten(self.expr(node))]
            elif view == "RowMajorProjection":
                for node in bodies:
                    values = arrays.flatten(self.expr(node))
                    if len(values) != len(points):
                        raise UnsupportedModelError(
                            f"{self.dae.model}: array equation ({self.dae.sources.where(provenance)}) has "
                            f"{len(values)} elements for an index range of {len(points)}"
                        )
                    out += values
            else:
                raise UnsupportedModelError(
                    f"{self.dae.model}: structured equation view {view!r} ({self.dae.sources.where(provenance)}) is not supported"
                )
        return out

    @contextmanager
    def binders(self, values: Mapping[tuple[int, int], int]) -> Iterator[None]:
        saved = dict(self._binders)
        self._binders.update(values)
        try:
            with self.fresh_scope():
                yield
        finally:
            self._binders = saved

    @contextmanager
    def fresh_scope(self) -> Iterator[None]:
        """Translate anew inside a loop iteration or function statement, whose values differ from the outside."""
        saved = self._memo
        self._memo = {}
        try:
            yield
        finally:
            self._memo = saved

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
            if role == "binder":
                key = (body["binder"]["domain"], body["binder"]["ordinal"])
                if key not in self._binders:
                    raise UnsupportedModelError(f"{self.dae.model}: a loop index used outside its loop")
                return float(self._binders[key])
            if role == "function_parameter":
                return self.functions.argument(index["function"], index["ordinal"])
            coordinate = self.dae.coordinates[index] if self.dae.coordinates else index
            if isinstance(coordinate, np.ndarray):
                key = (role, index)
                if key not in self._arrays:
                    self._arrays[key] = (np.frompyfunc(lambda i: self._coordinate(role, i), 1, 1)(coordinate)
                                         if coordinate.size else coordinate)
                return self._arrays[key]
            return self._coordinate(role, coordinate)
        if kind == "binary":
            op = body["operator"]
            lhs, rhs = self.expr(body["lhs"]), self.expr(body["rhs"])
            if op == "multiply":
                return arrays.multiply(lhs, rhs)
            if op.startswith("elementwise_") and op[len("elementwise_"):] in _BINARY_OPERATORS:
                op = op[len("elementwise_"):]
            if op not in _BINARY_OPERATORS:
                raise UnsupportedModelError(f"{self.dae.model}: operator {op!r} is not supported")
            if body["operator"] == "power" and (arrays.is_array(lhs) or arrays.is_array(rhs)):
                raise UnsupportedModelError(f"{self.dae.model}: matrix power '^' (use '.^' element-wise)")
            if body["operator"] == "divide" and arrays.is_array(rhs):
                raise UnsupportedModelError(f"{self.dae.model}: division by an array (use './')")
            return arrays.elementwise(_BINARY_OPERATORS[op], lhs, rhs)
        if kind == "unary":
            op = body["operator"]
            if op not in _UNARY_OPERATORS:
                raise UnsupportedModelError(f"{self.dae.model}: operator {op!r} is not supported")
            return arrays.elementwise(_UNARY_OPERATORS[op], self.expr(body["operand"]))
        if kind == "builtin":
            name = body["builtin"]
            args = [self.expr(i) for i in self.dae.operands_of(node)]
            if name in _UNARY_BUILTINS and len(args) == 1 and not (name in ("min", "max")):
                return arrays.elementwise(_UNARY_BUILTINS[name], args[0])
            if name in _BINARY_BUILTINS and len(args) == 2:
                return arrays.elementwise(_BINARY_BUILTINS[name], args[0], args[1])
            value = arrays.array_builtin(name, args)
            if value is not None:
                return value
            raise UnsupportedModelError(f"{self.dae.model}: built-in {name}() with {len(args)} arguments is not supported")
        if kind == "conditional":
            ops = self.dae.operands_of(node)
            # if c1 then e1 elseif c2 then e2 ... else en, laid out as c1, e1, c2, e2, ..., en.
            # A condition that is constant (a loop index, a structural parameter) selects its branch
            # without translating the others, which may index out of range (if i > 1 then x[i-1] ...).
            pending = []
            for k in range(0, len(ops) - 1, 2):
                cond = self.expr(ops[k])
                number = arrays.constant(cond)
                if number is None:
                    pending.append((cond, ops[k + 1]))
                elif number:
                    out = self.expr(ops[k + 1])
                    break
            else:
                out = self.expr(ops[-1])
            for cond, branch in reversed(pending):
                out = arrays.elementwise(ca.if_else, cond, self.expr(branch), out)
            return out
        if kind == "array":
            return arrays.from_list([self.expr(i) for i in self.dae.operands_of(node)])
        if kind == "range":
            start = arrays.constant(self.expr(body["start_expression"]))
            stop = arrays.constant(self.expr(body["stop_expression"]))
            step_node = body.get("explicit_step_expression")
            step = arrays.constant(self.expr(step_node)) if step_node is not None else 1.0
            if start is None or stop is None or step is None:
                raise UnsupportedModelError(f"{self.dae.model}: a range whose bounds are not structural constants")
            values = arrays.binder_values({"lower": start, "upper": stop, "step": step})
            return arrays.from_list([float(v) for v in values]) if values else np.empty((0,), dtype=object)
        if kind == "index":
            return arrays.subscript(self.expr(body["base"]), self._subscripts(node))
        if kind == "array_update":
            return arrays.update(self.expr(body["base"]), self._subscripts(node), self.expr(body["value"]))
        if kind == "comprehension":
            # Nested inside another loop or comprehension, whose binders are already set.
            points = arrays.domain_points(self.dae.domains, body["domain"], with_parents=False)
            items = []
            for point in points:
                with self.binders(point):
                    items.append(self.expr(body["body"]))
            return arrays.from_list(items) if items else np.empty((0,), dtype=object)
        if kind == "call":
            owner = body["owner"]
            key = ("call", owner)
            if key not in self._memo:
                call = self.dae.nodes[owner]["call"]
                arguments = [self.expr(i) for i in self.dae.operands_of(owner)]
                self._memo[key] = self.functions.call(call["function"], arguments)
            return self._memo[key][body["output"]]
        if kind == "function_value":
            return self.functions.value(body["function"], body["value"])
        raise UnsupportedModelError(f"{self.dae.model}: expression kind {kind!r} is not supported")

    def _coordinate(self, role: str, index: int) -> Symbolic:
        symbol = self.lookup(role, index)
        if role in _PARAMETER_ROLES and isinstance(symbol, (ca.SX, ca.MX)) and symbol.is_symbolic():
            self._parameter_of[symbol.name()] = index
        return symbol

    def structural_value(self, value: Symbolic) -> float | None:
        """The number of ``value`` when it reads only parameters that cannot change after the build
        (rumoca's evaluable and not tunable ones, such as array sizes and ``final`` parameters bound to
        them), else None.

        Those parameters are constants of the FMU (:mod:`.layout`), so a subscript such as ``p[n]``
        with ``final parameter Integer n = max(N, 1)`` is one element, not a run-time choice among
        all of them: the choice would couple every element into one equation and grow the code with
        the square of the array's size.
        """
        number = arrays.constant(value)
        if number is not None or arrays.is_array(value) or not isinstance(value, (ca.SX, ca.MX)):
            return number
        symbols = ca.symvar(value)
        numbers = []
        for symbol in symbols:
            index = self._parameter_of.get(symbol.name())
            number = self._fixed_parameter(index) if index is not None else None
            if number is None:
                return None
            numbers.append(number)
        result = ca.evalf(ca.substitute([ca.SX(value)], symbols, numbers)[0]) if symbols else ca.evalf(value)
        return float(result)

    def _fixed_parameter(self, index: int) -> float | None:
        if index in self._structural:
            return self._structural[index]
        var = self.dae.variables[index]
        self._structural[index] = None  # a cyclic binding stays unevaluated
        node = var.binding if var.binding is not None else var.start
        if var.role not in _PARAMETER_ROLES or not var.evaluable or var.is_tunable or var.fixed is False or node is None:
            return None
        number = self.structural_value(self.element(node, var.element))
        self._structural[index] = number
        return number

    def _subscripts(self, node: int) -> list[tuple[str, Symbolic]]:
        out: list[tuple[str, Symbolic]] = []
        for sub in self.dae.subscripts_of(node):
            kind = sub["kind"]
            if kind == "whole":
                out.append(("whole", None))
            elif "index" in kind:
                position = self.expr(kind["index"])
                number = self.structural_value(position)
                out.append(("index", position if number is None else number))
            elif "slice" in kind:
                out.append(("slice", self.expr(kind["slice"])))
            else:
                raise UnsupportedModelError(
                    f"{self.dae.model}: subscript {kind!r} ({self.dae.sources.where(sub.get('provenance'))}) is not supported"
                )
        return out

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
            (role, index), = body.items()
            if role in ("binder", "function_parameter"):
                return "integer" if role == "binder" else "real"
            vtype = self.dae.scalar_variable(index).value_type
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
