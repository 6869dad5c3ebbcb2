"""Discrete behaviour: ``when``/``elsewhen``, ``pre``, ``reinit``, ``edge``, ``change``, ``initial()``, ``sample``.

rumoca 0.10.2's DAE export describes discrete behaviour as data:

* discrete variables have role ``discrete_real`` (``discrete Real``) or
  ``discrete_value`` (Integer, Boolean); ``pre(v)`` is a coordinate
  ``pre_state``/``pre_discrete_value``/``pre_discrete_real``/``pre_algebraic``;
* ``discrete_value_owners`` give Integer/Boolean values per branch, either
  ``always`` (``b = x > 0.3``) or ``when`` a trigger condition rises;
  ``discrete_real_equations`` give residuals ``v - expr`` for discrete Reals;
  the branches of an ``elsewhen`` chain are listed in source order;
* ``event_actions`` carry ``reinit`` (besides asserts);
* ``conditions`` are relations, discrete expressions (``edge(b)`` arrives as
  ``b and not pre(b)``, ``change(b)`` as ``b <> pre(b)``), ``initial``, a
  periodic clock (``sample(start, interval)``, with start and interval
  evaluated by rumoca, so they are fixed when the FMU is built) or
  ``any_rise`` (``when {c1, c2}``).

A ``when`` fires when its condition rises: it is true now and was false
before (``pre``).  The FMU keeps the condition values of the previous event
iteration; relations are therefore stored values that change at events only.
An integrator locates a crossing only to its root tolerance, possibly just
before the switching point, where the relation would still have its old value
and the crossing would be lost; so the event indicator of a stored relation is
offset by RELATION_HYSTERESIS * max(1, |lhs|, |rhs|) towards its new side
(:func:`indicator_hysteresis`), and the located event lies just past the switch.
sample() parameters are frozen (:func:`frozen_parameters`).

:func:`discrete_update_function` builds one CasADi function for an event
iteration, ``update(t, x, u, p, pre_d, pre_c, ticks, init) -> (d, x, c)``: ``u``
holds the inputs followed by the current discrete values, ``pre_d`` the
discrete values before this iteration, ``pre_c`` the condition values,
``ticks`` which sample clocks tick now, ``init`` 1 during initialisation (for
``initial()``).  The wrapper repeats it with ``pre_d`` fixed until the
discrete values settle (so ``edge(up)`` sees the new ``up``), then applies the
``reinit`` values, and iterates the FMI event loop until ``d == pre_d``.

``terminate(message)`` (a literal message) ends the simulation: Model Exchange
reports ``terminateSimulation``, ``fmi2DoStep`` returns ``fmi2Discard`` with
``fmi2Terminated`` true at the event time.

Anything else (clocked synchronous equations, a computed ``terminate``
message, a ``reinit`` of a variable that is not a state) is refused at build time with its name and
source line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import casadi as ca

from .errors import UnsupportedModelError

DISCRETE_ROLES = ("discrete_real", "discrete_value")
PRE_ROLES = ("pre_state", "pre_discrete_value", "pre_discrete_real", "pre_algebraic")

# Offset of the event indicators of stored relations, relative to max(1, |lhs|, |rhs|): the
# located crossing lies this far past the switching point, beyond the root-location error of
# an integrator at tight tolerances and the rounding of lhs - rhs, so the relation evaluates
# to its new value there.
RELATION_HYSTERESIS = 1e-9


@dataclass(frozen=True)
class Branch:
    trigger: int | None  # index into conditions; None: always active
    value: int  # expression node


@dataclass(frozen=True)
class Assignment:
    """The value of one discrete variable: the first active branch, else its pre() value."""

    target: int  # variable index
    branches: tuple[Branch, ...]


@dataclass(frozen=True)
class Reinit:
    state: int  # variable index
    trigger: int
    value: int
    at: str = ""  # source line, for errors found after index reduction


@dataclass(frozen=True)
class SampleClock:
    """``sample(start, interval)``: ticks at start + k * interval, k = 0, 1, ..."""

    start: float
    interval: float


@dataclass(frozen=True)
class Terminate:
    trigger: int
    message: str


@dataclass
class DiscreteSpec:
    assignments: list[Assignment] = field(default_factory=list)
    reinits: list[Reinit] = field(default_factory=list)
    terminates: list[Terminate] = field(default_factory=list)
    clocks: list[SampleClock] = field(default_factory=list)
    # Names written in the sample(start, interval) calls and in the time events discrete variables read:
    # rumoca evaluates those, so the parameters they name cannot be changed in the FMU (see frozen_parameters).
    sample_names: set[str] = field(default_factory=set)

    @property
    def empty(self) -> bool:
        return not (self.assignments or self.reinits or self.clocks or self.terminates)


class SourceLines:
    """Maps rumoca's source spans to ``file:line`` for error messages."""

    def __init__(self, export: Mapping[str, Any]) -> None:
        self._files: dict[int, tuple[str, str]] = {}
        for entry in (export.get("source_map") or {}).get("files", []):
            ident, name, text = entry[0], entry[1], entry[2]
            self._files[int(ident)] = (str(name), str(text or ""))

    def where(self, item: Mapping[str, Any] | None) -> str:
        span = ((item or {}).get("provenance") or {}).get("span") if isinstance(item, Mapping) else None
        if not span:
            return "unknown line"
        name, text = self._files.get(int(span["source"]), ("<model>", ""))
        if not text:
            return name
        line = text.count("\n", 0, int(span["start"])) + 1
        return f"{name}:{line}"

    def text(self, item: Mapping[str, Any] | None) -> str:
        """The source text of the span."""
        span = ((item or {}).get("provenance") or {}).get("span") if isinstance(item, Mapping) else None
        if not span:
            return ""
        _, text = self._files.get(int(span["source"]), ("", ""))
        return text[int(span["start"]) : int(span["end"])]

    def snippet(self, item: Mapping[str, Any] | None) -> str:
        """The source line the span starts on."""
        span = ((item or {}).get("provenance") or {}).get("span") if isinstance(item, Mapping) else None
        if not span:
            return ""
        _, text = self._files.get(int(span["source"]), ("", ""))
        start = int(span["start"])
        begin = text.rfind("\n", 0, start) + 1
        end = text.find("\n", start)
        return text[begin : end if end >= 0 else len(text)].strip()


def _refuse(model: str, construct: str, lines: SourceLines, item: Mapping[str, Any] | None,
            hint: str = "") -> UnsupportedModelError:
    snippet = lines.snippet(item)
    shown = f" ({snippet!r})" if snippet else ""
    return UnsupportedModelError(
        f"{model}: {construct} at {lines.where(item)}{shown} is not supported by the FMU route{hint}"
    )


def _trigger(model: str, activation: Any, lines: SourceLines, item: Mapping[str, Any]) -> int | None:
    if activation == "always":
        return None
    if isinstance(activation, Mapping) and "when" in activation:
        when = activation["when"]
        if when["trigger"] != when["guard"]:
            raise _refuse(model, "a guarded when-branch", lines, item)
        return int(when["trigger"])
    raise _refuse(model, f"discrete activation {activation!r}", lines, item)


def parse_discrete(export: Mapping[str, Any], model: str, coordinates: Sequence[Any],
                   nodes: Sequence[Any]) -> DiscreteSpec:
    """The discrete parts of the export, or an :class:`UnsupportedModelError` naming what is not handled."""
    storage = export["storage"]
    lines = SourceLines(export)
    spec = DiscreteSpec()
    for own in storage.get("clock_ownerships", []):
        if own.get("sampled"):
            variable = int(own["variable"])
            # Point at the clocked equation that defines the variable, else at its declaration.
            where: Mapping[str, Any] = {"provenance": {"span": _declaration_span(export, variable)}}
            for equation in storage.get("discrete_real_equations", []):
                if _solved_for_discrete(nodes, int(equation["residual"]))[0] == variable:
                    where = equation
            raise _refuse(model, f"a clocked synchronous equation (Clock, sample(x, clock), hold) for "
                                 f"{storage['variables'][variable]['name']}", lines, where, "; use when sample(start, interval)")
    for clock in storage.get("clocks", []):
        kind = clock.get("kind", {})
        periodic = kind.get("periodic") if isinstance(kind, Mapping) else None
        if not periodic or "lattice" not in periodic or periodic.get("anchor", "absolute") != "absolute":
            raise _refuse(model, f"clock {kind!r}", lines, clock)
        lattice = periodic["lattice"]
        period = float(lattice["period"]["num"]) / float(lattice["period"]["den"])
        phase = float(lattice["phase"]["num"]) / float(lattice["phase"]["den"])
        if not period > 0.0:
            raise _refuse(model, f"sample() with interval {period}", lines, clock)
        spec.clocks.append(SampleClock(start=phase, interval=period))
        call = lines.text(clock)
        spec.sample_names |= {n for n in re.findall(r"[A-Za-z_][A-Za-z0-9_.]*", call) if n != "sample"}
    by_target: dict[int, list[Branch]] = {}
    for owner in storage.get("discrete_value_owners", []):
        if owner.get("structure") is not None:
            raise _refuse(model, "a structured discrete assignment", lines, owner)
        targets = list(owner["targets"])
        for branch in owner["branches"]:
            trigger = _trigger(model, branch["activation"], lines, branch)
            values = branch["values"]
            if len(values) != len(targets):
                raise _refuse(model, "a multi-valued discrete assignment", lines, branch)
            for target, value in zip(targets, values):
                by_target.setdefault(int(target), []).append(Branch(trigger, int(value["value"])))
    for equation in storage.get("discrete_real_equations", []):
        trigger = _trigger(model, equation["activation"], lines, equation)
        target, value = _solved_for_discrete(nodes, int(equation["residual"]))
        if target is None:
            raise _refuse(model, "a discrete Real equation not of the form v = expression", lines, equation)
        by_target.setdefault(target, []).append(Branch(trigger, value))
    for target, branches in by_target.items():
        spec.assignments.append(Assignment(target, tuple(branches)))
    for action in storage.get("event_actions", []):
        kind = action["kind"]
        if not isinstance(kind, Mapping):
            raise _refuse(model, f"event action {kind!r}", lines, action)
        if "reinitialize" in kind:
            if action["trigger"] != action["guard"]:
                raise _refuse(model, "a guarded reinit()", lines, action)
            body = kind["reinitialize"]
            at = f"{lines.where(action)} ({lines.snippet(action)!r})"
            spec.reinits.append(Reinit(int(body["state"]), int(action["trigger"]), int(body["value"]), at))
        elif "terminate" in kind:
            (mkind, mbody), = nodes[kind["terminate"]["message"]].items()
            if action["trigger"] != action["guard"] or mkind != "literal" or "string" not in mbody:
                raise _refuse(model, "terminate() with a computed message", lines, action)
            spec.terminates.append(Terminate(int(action["trigger"]), str(mbody["string"])))
        elif not ("assert" in kind or "warning" in kind):
            raise _refuse(model, f"event action {sorted(kind)}", lines, action)
    conditions = storage.get("conditions", [])
    for item in conditions:
        _check_condition(model, item["node"], lines, item)
    spec.sample_names |= _discrete_time_event_names(storage, lines)
    return _scalar_targets(spec, model, coordinates, lines)


def _span(item: Mapping[str, Any]) -> tuple[int, int, int] | None:
    span = ((item or {}).get("provenance") or {}).get("span")
    return (int(span["source"]), int(span["start"]), int(span["end"])) if span else None


def _discrete_time_event_names(storage: Mapping[str, Any], lines: SourceLines) -> set[str]:
    """Names in the time events that a discrete variable reads (``closed = time < t_open``).

    rumoca evaluates such a relation of time into a time event at the parameters' default values and gives the
    discrete variable no event indicator, so the variable switches at that instant only: the parameters named in
    it are frozen like those of sample() (a changed t_open is refused instead of silently ignored). A relation of
    time in a continuous equation is evaluated where it stands and follows a changed parameter; it is left alone.
    """
    owners = []
    for owner in storage.get("discrete_value_owners", []):
        owners += [_span(owner)] + [_span(b) for b in owner.get("branches", [])]
    owners += [_span(e) for e in storage.get("discrete_real_equations", [])]
    owners = [o for o in owners if o is not None]
    names: set[str] = set()
    for event in storage.get("time_events", []):
        span = _span(event)
        if span and any(o[0] == span[0] and o[1] <= span[1] and span[2] <= o[2] for o in owners):
            names |= {n for n in re.findall(r"[A-Za-z_][A-Za-z0-9_.]*", lines.text(event)) if n != "time"}
    return names


def _scalar_targets(spec: DiscreteSpec, model: str, coordinates: Sequence[Any], lines: "SourceLines") -> DiscreteSpec:
    """rumoca names variables by their declaration; the route numbers scalars (arrays are scalarised)."""

    def scalar(raw: int, what: str) -> int:
        coordinate = coordinates[raw] if coordinates else raw
        if not isinstance(coordinate, int):
            raise UnsupportedModelError(f"{model}: {what} of an array variable is not supported by the FMU route")
        return coordinate

    spec.assignments = [Assignment(scalar(a.target, "a when-assignment"), a.branches) for a in spec.assignments]
    spec.reinits = [Reinit(scalar(r.state, "reinit()"), r.trigger, r.value, r.at) for r in spec.reinits]
    return spec


def _declaration_span(export: Mapping[str, Any], variable: int) -> Any:
    decl = export["storage"]["variables"][variable].get("declaration") or {}
    return decl.get("span")


def _check_condition(model: str, cond: Any, lines: SourceLines, item: Mapping[str, Any]) -> None:
    if cond in ("always", "never", "initial"):
        return
    if isinstance(cond, Mapping) and len(cond) == 1:
        (kind, _), = cond.items()
        if kind in ("relation", "discrete", "expression", "clock", "any_rise", "not", "and", "or"):
            return
    raise _refuse(model, f"when-condition {cond!r}", lines, item)


def _solved_for_discrete(nodes: Sequence[Any], residual: int) -> tuple[int | None, int]:
    """``v - expr`` with ``v`` a discrete Real coordinate: (v, expr)."""
    (kind, body), = nodes[residual].items()
    if kind == "binary" and body["operator"] == "subtract":
        (lkind, lbody), = nodes[body["lhs"]].items()
        if lkind == "coordinate" and isinstance(lbody, Mapping) and "discrete_real" in lbody:
            return int(lbody["discrete_real"]), int(body["rhs"])
    return None, residual


def indicator_hysteresis(dae: Any) -> list[tuple[int, int]]:
    """Per event indicator (in the order system.build_system makes them): the condition that stores
    its relation and the sign of the relation (+1: true for lhs - rhs > 0, -1: for < 0).

    (-1, 0) for indicators without stored relation, and for every indicator of a model without
    discrete behaviour, whose FMUs keep evaluating relations literally.
    """
    out = []
    stored = {}
    for k, cond in enumerate(dae.conditions):
        if isinstance(cond, Mapping) and "relation" in cond:
            stored.setdefault(int(cond["relation"]), k)
    for r in dict.fromkeys(dae.roots):
        (kind, body), = dae.nodes[dae.relations[r]].items()
        if kind != "binary" or body["operator"] not in ("greater", "greater_equal", "less", "less_equal"):
            continue  # no indicator (see ExpressionTranslator.zero_crossing)
        sign = 1 if body["operator"] in ("greater", "greater_equal") else -1
        if dae.discrete.empty or r not in stored:
            out.append((-1, 0))
        else:
            out.append((stored[r], sign))
    return out


# --------------------------------------------------------------------- symbolic form


@dataclass
class DiscreteSystem:
    """The discrete spec as SX expressions of the system's symbols plus the event-iteration symbols."""

    order: list[int]  # discrete variable indices, in the order of the d vector
    d_sym: dict[int, ca.SX]
    pre_sym: dict[tuple[str, int], ca.SX]  # (role, variable index) -> symbol of pre(v)
    condition_levels: list[ca.SX]  # value of each condition now (any_rise: 0)
    fired: dict[int, ca.SX]  # trigger condition index -> 1 when it fires
    values: list[ca.SX]  # new value of each d entry
    reinits: list[tuple[int, ca.SX, ca.SX, str]]  # (state variable index, fired, value, source line)
    terminates: list[tuple[ca.SX, str]]  # (fired, message)
    pre_c: ca.SX
    ticks: ca.SX
    init: ca.SX
    clocks: list[SampleClock]
    # Variables assigned only in when-branches keep their value between events (initial="exact").
    held: set[int] = field(default_factory=set)
    # max(1, |lhs|, |rhs|) of each event indicator's relation: the scale of its hysteresis
    # (empty for a model without discrete behaviour).
    indicator_scales: list[ca.SX] = field(default_factory=list)


def translate_discrete(dae: Any, spec: DiscreteSpec, expr: Callable[[int], ca.SX],
                       d_sym: dict[int, ca.SX], pre_sym: dict[tuple[str, int], ca.SX]) -> DiscreteSystem:
    """``expr(node)``: the model's expression translator (pre() coordinates fill ``pre_sym``)."""
    # A model without discrete behaviour keeps no condition values (its update function is trivial).
    conditions = dae.conditions if not spec.empty else []
    n_c = len(conditions)
    pre_c = ca.SX.sym("#pre_c", n_c) if n_c else ca.SX(0, 1)
    ticks = ca.SX.sym("#ticks", len(spec.clocks)) if spec.clocks else ca.SX(0, 1)
    init = ca.SX.sym("#init")  # "#": no clash with a Modelica name

    def level(k: int) -> ca.SX:
        cond = conditions[k]
        if cond == "always":
            return ca.SX(1.0)
        if cond == "never":
            return ca.SX(0.0)
        if cond == "initial":
            return init
        (kind, arg), = cond.items()
        if kind == "relation":
            return ca.SX(expr(dae.relations[arg]))
        if kind in ("discrete", "expression"):
            return ca.SX(expr(arg))
        if kind == "clock":
            return ticks[int(arg)]
        if kind == "not":
            return ca.logic_not(level(int(arg)))
        if kind in ("and", "or"):
            parts = [level(int(i)) for i in (arg.values() if isinstance(arg, Mapping) else arg)]
            out = parts[0]
            for p in parts[1:]:
                out = ca.logic_and(out, p) if kind == "and" else ca.logic_or(out, p)
            return out
        if kind == "any_rise":
            return ca.SX(0.0)
        raise UnsupportedModelError(f"{dae.model}: when-condition kind {kind!r} is not supported")

    def fires(k: int) -> ca.SX:
        cond = conditions[k]
        if isinstance(cond, Mapping) and "any_rise" in cond:
            arg = cond["any_rise"]
            parts = [fires(int(i)) for i in (arg.values() if isinstance(arg, Mapping) else arg)]
            out = parts[0]
            for p in parts[1:]:
                out = ca.logic_or(out, p)
            return out
        return ca.logic_and(level(k), ca.logic_not(pre_c[k]))

    levels = [level(k) for k in range(n_c)]
    fired: dict[int, ca.SX] = {}
    order = list(d_sym)
    values = []
    held = set()
    by_target = {a.target: a for a in spec.assignments}
    for index in order:
        assignment = by_target.get(index)
        role = dae.variables[index].role
        previous = pre_sym.setdefault((f"pre_{role}", index), ca.SX.sym(f"pre({dae.variables[index].name})"))
        if assignment is None:
            # Declared discrete but never assigned: it keeps its start value.
            values.append(previous)
            held.add(index)
            continue
        out = previous
        if all(b.trigger is not None for b in assignment.branches):
            held.add(index)
        for branch in reversed(assignment.branches):
            value = ca.SX(expr(branch.value))
            if branch.trigger is None:
                out = value
            else:
                if branch.trigger not in fired:
                    fired[branch.trigger] = fires(branch.trigger)
                out = ca.if_else(fired[branch.trigger], value, out)
        values.append(out)
    reinits = []
    for r in spec.reinits:
        if r.trigger not in fired:
            fired[r.trigger] = fires(r.trigger)
        reinits.append((r.state, fired[r.trigger], ca.SX(expr(r.value)), r.at))
    terminates = []
    for term in spec.terminates:
        if term.trigger not in fired:
            fired[term.trigger] = fires(term.trigger)
        terminates.append((fired[term.trigger], term.message))
    scales = []
    if not spec.empty:
        for r in dict.fromkeys(dae.roots):
            (kind, body), = dae.nodes[dae.relations[r]].items()
            if kind == "binary" and body["operator"] in ("greater", "greater_equal", "less", "less_equal"):
                lhs, rhs = ca.SX(expr(body["lhs"])), ca.SX(expr(body["rhs"]))
                scales.append(ca.fmax(1.0, ca.fmax(ca.fabs(lhs), ca.fabs(rhs))))
    return DiscreteSystem(order, d_sym, pre_sym, levels, fired, values, reinits, terminates, pre_c, ticks, init,
                          list(spec.clocks), held, scales)


def frozen_parameters(system: Any) -> set[int]:
    """Parameters (variable indices) the sample() ticks depend on, and the parameters those are bound to.

    rumoca folds sample(start, interval) to numbers, so the FMU exposes these parameters as
    constants rather than let a changed value disagree with the ticks.  Names are matched by
    their last components (``Ts`` in ``gov.Ts``), which may freeze a same-named parameter of
    another component too: that is safe, a wrong tick is not.
    """
    names = system.dae.discrete.sample_names
    if not names:
        return set()
    out = set()
    for info in system.parameters:
        name = info.variable.name
        if any(name == n or name.endswith("." + n) for n in names):
            out.add(info.variable.index)
            out |= {i for i, sym in system.p_sym.items() if ca.depends_on(info.expression, sym)}
    return out


def discrete_start_values(system: Any) -> list[float]:
    """Start values of the discrete variables (the pre() values at initialisation) at the default parameters."""
    syms = list(system.p_sym.values())
    vals = [p.default for p in system.parameters]
    out = []
    for index in system.d_sym:
        e = ca.substitute([system.start[index]], syms, vals)[0] if syms else system.start[index]
        rest = ca.symvar(e)
        if rest:
            raise UnsupportedModelError(
                f"{system.dae.model}: the start value of {system.dae.variables[index].name} must be a parameter expression"
            )
        out.append(float(ca.evalf(e)))
    return out


# --------------------------------------------------------------------- CasADi function


def discrete_update_function(model: Any, name: str) -> ca.Function:
    """``name(t, x, u, p, pre_d, pre_c, ticks, init) -> (d, x_new, c, terminate)`` on the causal model ``model``."""
    from .errors import StructuralError
    from .system import node_name

    reduced = model.reduced
    system = reduced.system
    dae = system.dae
    ds: DiscreteSystem = system.discrete
    n_d = len(ds.order)
    pre_d = ca.MX.sym("pre_d", n_d) if n_d else ca.MX(0, 1)
    pre_c = ca.MX.sym("pre_c", ds.pre_c.numel()) if ds.pre_c.numel() else ca.MX(0, 1)
    ticks = ca.MX.sym("ticks", ds.ticks.numel()) if ds.ticks.numel() else ca.MX(0, 1)
    init = ca.MX.sym("init")
    known: dict[str, ca.MX] = dict(model.symbols)
    for k, index in enumerate(ds.order):
        known[ds.pre_sym[(f"pre_{dae.variables[index].role}", index)].name()] = pre_d[k]
    for k in range(ds.pre_c.numel()):
        known[ds.pre_c[k].name()] = pre_c[k]
    for k in range(ds.ticks.numel()):
        known[ds.ticks[k].name()] = ticks[k]
    known[ds.init.name()] = init
    # pre(v) of a state is its value at the start of the iteration (reinit acts after it).
    n_u_ext = model.u.numel() - n_d
    u_pre = ca.vertcat(model.u[:n_u_ext], pre_d) if n_u_ext else pre_d
    node_list = sorted(model.values)
    all_values = ca.Function("values_at", [model.t, model.x, model.u, model.p],
                             [ca.vertcat(*[model.values[n] for n in node_list])])
    values_pre = all_values(model.t, model.x, u_pre, model.p) if node_list else None
    for (role, index), sym in ds.pre_sym.items():
        if sym.name() in known:
            continue
        if role == "pre_state" or role == "pre_algebraic":
            node = (index, 0)
            if node not in model.values:
                raise UnsupportedModelError(f"{dae.model}: pre({dae.variables[index].name}) of a variable the FMU does not compute")
            known[sym.name()] = values_pre[node_list.index(node)] if role == "pre_algebraic" else model.values[node]
        else:
            raise UnsupportedModelError(f"{dae.model}: pre() of {dae.variables[index].name} ({role}) is not supported")

    def mx(e: ca.SX) -> ca.MX:
        syms = ca.symvar(e)
        if not syms:
            return ca.MX(ca.evalf(e))
        missing = [s.name() for s in syms if s.name() not in known]
        if missing:
            raise UnsupportedModelError(f"{dae.model}: discrete equation refers to {missing}, which the FMU does not compute")
        f = ca.Function("f", syms, [e])
        return f(*[known[s.name()] for s in syms])

    d_new = ca.vertcat(*[mx(v) for v in ds.values]) if n_d else ca.MX(0, 1)
    x_new = [model.x[k] for k in range(model.x.numel())]
    for state, fired, value, at in ds.reinits:
        node = (state, 0)
        if node not in reduced.states:
            raise UnsupportedModelError(
                f"{dae.model}: reinit({dae.variables[state].name}, ...) at {at} of a variable that is not a state of "
                "the index-reduced system is not supported by the FMU route (index reduction chose another state)"
            )
        k = reduced.states.index(node)
        x_new[k] = ca.if_else(mx(fired), mx(value), x_new[k])
    levels = ca.vertcat(*[mx(c) for c in ds.condition_levels]) if ds.condition_levels else ca.MX(0, 1)
    # A discrete value that depends on itself within one iteration (not through pre) has no
    # defined solution order: refuse it rather than iterate to an arbitrary point.
    if n_d:
        d_cur = model.u[n_u_ext:]
        dep = ca.DM(ca.jacobian(d_new, d_cur).sparsity(), 1).full() != 0
        cycle = _cycle(dep)
        if cycle:
            names = ", ".join(dae.variables[ds.order[k]].name for k in cycle)
            raise StructuralError(f"{dae.model}: the discrete variables {names} depend on each other at the same "
                                  "event instant (an algebraic loop of discrete equations)")
    x_out = ca.vertcat(*x_new) if x_new else ca.MX(0, 1)
    return ca.Function(name, [model.t, model.x, model.u, model.p, pre_d, pre_c, ticks, init],
                       [d_new, x_out, levels, ca.vertcat(*[mx(f) for f, _ in ds.terminates]) if ds.terminates else ca.MX(0, 1)],
                       ["t", "x", "u", "p", "pre_d", "pre_c", "ticks", "init"], ["d", "x_new", "c", "terminate"])


def discrete_start_function(model: Any, name: str) -> ca.Function:
    """``name(p) -> d0``: start values of the discrete variables from the parameters."""
    system = model.reduced.system
    discrete_start_values(system)  # refuses start values that are not parameter expressions
    starts = model.substitute_mx([system.start[i] for i in system.d_sym])
    return ca.Function(name, [model.p], [ca.vertcat(*starts) if starts else ca.MX(0, 1)], ["p"], ["d0"])


def indicator_scale_function(model: Any, name: str) -> ca.Function:
    """``name(t, x, u, p) -> s``: the hysteresis scale of each event indicator (none without discrete behaviour)."""
    scales = model.substitute_mx(model.reduced.system.discrete.indicator_scales)
    return ca.Function(name, [model.t, model.x, model.u, model.p],
                       [ca.vertcat(*scales) if scales else ca.MX(0, 1)], ["t", "x", "u", "p"], ["s"])


def _cycle(dep: Any) -> list[int]:
    """Some cycle (as node list) of the directed graph dep[i, j] (i depends on j), or []."""
    n = dep.shape[0]
    state = [0] * n

    def visit(i: int, path: list[int]) -> list[int]:
        state[i] = 1
        path.append(i)
        for j in range(n):
            if dep[i, j]:
                if state[j] == 1:
                    return path[path.index(j):]
                if state[j] == 0:
                    found = visit(j, path)
                    if found:
                        return found
        path.pop()
        state[i] = 2
        return []

    for i in range(n):
        if state[i] == 0:
            found = visit(i, [])
            if found:
                return found
    return []
