"""The symbolic equation system of a flattened model, ready for index reduction.

Unknowns are *nodes* ``(variable index, derivative order)``: a variable that
rumoca reports as a state contributes its value (order 0) and its first
derivative (order 1); index reduction may add higher orders later.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .dae import ExpressionTranslator, FlatDae, MessagePart, NumberPart, Variable
from .discrete import DISCRETE_ROLES, PRE_ROLES, DiscreteSystem, translate_discrete
from .errors import StructuralError, UnsupportedModelError

Node = tuple[int, int]

PARAMETER_ROLES = ("parameter", "constant")
ALGEBRAIC_ROLES = ("algebraic", "output")


def node_name(dae: FlatDae, node: Node) -> str:
    """The FMI name of a node: ``x``, ``der(x)``, ``der(x,2)``."""
    name = dae.variables[node[0]].name
    if node[1] == 0:
        return name
    if node[1] == 1:
        return f"der({name})"
    return f"der({name},{node[1]})"


@dataclass(frozen=True)
class ParameterInfo:
    variable: Variable
    independent: bool
    # Value as an expression of the independent parameter symbols.
    expression: ca.SX
    default: float
    # fixed=false: an unknown of the initialisation (default = its start value, the Newton guess).
    free: bool = False


@dataclass(frozen=True)
class AssertInfo:
    failed: ca.SX  # 1 when the assertion fails, in terms of all system symbols
    parts: list[MessagePart]
    values: list[ca.SX]  # one per NumberPart in parts, same order
    level: str


@dataclass
class EquationSystem:
    dae: FlatDae
    time: ca.SX
    parameters: list[ParameterInfo]
    p_sym: dict[int, ca.SX]  # variable index -> symbol (every parameter)
    u_sym: dict[int, ca.SX]  # variable index -> symbol (top-level inputs)
    node_sym: dict[Node, ca.SX]
    equations: list[ca.SX]
    asserts: list[AssertInfo]
    # Start value of every order-0 node and input as an expression of the parameter symbols.
    start: dict[int, ca.SX] = field(default_factory=dict)
    # Time derivatives of top-level inputs that index reduction needed; they
    # become extra FMU inputs named der(u).
    u_der_sym: dict[int, ca.SX] = field(default_factory=dict)
    # Event indicators: lhs - rhs of the relations that rumoca marks as roots.
    event_indicators: list[ca.SX] = field(default_factory=list)
    # Residuals of the initial equations, with their Modelica text; a fixed=false
    # parameter's binding is one of them.
    initial_equations: list[ca.SX] = field(default_factory=list)
    initial_texts: list[str] = field(default_factory=list)

    # Discrete variables (piecewise constant, changed at events only) and their update.
    d_sym: dict[int, ca.SX] = field(default_factory=dict)
    discrete: DiscreteSystem | None = None

    def known_symbols(self) -> list[tuple[str, ca.SX, Variable, int]]:
        """The FMU inputs, then the discrete variables: the ``u`` vector of the generated functions."""
        return self.input_symbols() + [(self.dae.variables[i].name, s, self.dae.variables[i], 0)
                                       for i, s in self.d_sym.items()]

    def input_symbols(self) -> list[tuple[str, ca.SX, Variable, int]]:
        """(FMI name, symbol, variable, derivative order) of every FMU input, in order."""
        out = [(self.dae.variables[i].name, s, self.dae.variables[i], 0) for i, s in self.u_sym.items()]
        out += [(f"der({self.dae.variables[i].name})", s, self.dae.variables[i], 1) for i, s in self.u_der_sym.items()]
        return out

    def input_derivative(self, index: int) -> ca.SX:
        if index not in self.u_der_sym:
            self.u_der_sym[index] = ca.SX.sym(f"der({self.dae.variables[index].name})")
        return self.u_der_sym[index]

    def new_node(self, node: Node) -> ca.SX:
        if node not in self.node_sym:
            self.node_sym[node] = ca.SX.sym(node_name(self.dae, node))
        return self.node_sym[node]

    def parameter_values(self) -> dict[int, float]:
        return {p.variable.index: p.default for p in self.parameters}


def build_system(dae: FlatDae) -> EquationSystem:
    time = ca.SX.sym("time")
    p_sym: dict[int, ca.SX] = {}
    u_sym: dict[int, ca.SX] = {}
    node_sym: dict[Node, ca.SX] = {}
    d_sym: dict[int, ca.SX] = {}
    pre_sym: dict[tuple[str, int], ca.SX] = {}
    for var in dae.variables:
        if var.role in DISCRETE_ROLES:
            d_sym[var.index] = ca.SX.sym(var.name)
        elif var.role in PARAMETER_ROLES:
            p_sym[var.index] = ca.SX.sym(var.name)
        elif var.role == "input":
            u_sym[var.index] = ca.SX.sym(var.name)
        elif var.role == "state":
            node_sym[(var.index, 0)] = ca.SX.sym(var.name)
            node_sym[(var.index, 1)] = ca.SX.sym(f"der({var.name})")
        elif var.role in ALGEBRAIC_ROLES:
            node_sym[(var.index, 0)] = ca.SX.sym(var.name)
        else:
            raise UnsupportedModelError(
                f"{dae.model}: variable {var.name} has role {var.role!r}; only continuous models are supported"
            )

    def lookup(role: str, index: int) -> ca.SX:
        if role in PARAMETER_ROLES:
            return p_sym[index]
        if role == "input":
            return u_sym[index]
        if role == "derivative":
            if (index, 1) not in node_sym:
                raise UnsupportedModelError(f"{dae.model}: der({dae.variables[index].name}) of a non-state")
            return node_sym[(index, 1)]
        if role in ("state", *ALGEBRAIC_ROLES):
            return node_sym[(index, 0)]
        if role in DISCRETE_ROLES:
            return d_sym[index]
        if role in PRE_ROLES:
            return pre_sym.setdefault((role, index), ca.SX.sym(f"pre({dae.variables[index].name})"))
        raise UnsupportedModelError(f"{dae.model}: reference to a {role!r} variable is not supported")

    tr = ExpressionTranslator(dae, lookup, time)
    parameters = _parameters(dae, tr, p_sym)
    equations = [ca.SX(e) for e in tr.equations()]
    if pre_sym:
        raise UnsupportedModelError(f"{dae.model}: pre() outside a when-clause is not supported")
    asserts = []
    for spec in dae.asserts:
        parts = tr.message_parts(spec.message)
        values = [ca.SX(tr.expr(p.node)) for p in parts if isinstance(p, NumberPart)]
        if spec.guard is not None:
            failed = ca.SX(tr.condition(spec.guard))
        else:
            failed = ca.logic_not(ca.SX(tr.expr(spec.condition)))
        asserts.append(AssertInfo(failed=failed, parts=parts, values=values, level=spec.level))
    start = {}
    for index in [i for (i, order) in node_sym if order == 0] + list(u_sym):
        var = dae.variables[index]
        start[index] = ca.SX(tr.element(var.start, var.element)) if var.start is not None else ca.SX(0.0)
    for index in d_sym:
        var = dae.variables[index]
        start[index] = ca.SX(tr.element(var.start, var.element)) if var.start is not None else ca.SX(0.0)
    # Asserts inside inlined functions, one per call site (and loop iteration) where the body ran.
    for holds, parts, values, level in tr.functions.assertions():
        asserts.append(AssertInfo(failed=ca.logic_not(ca.SX(holds)), parts=parts,
                                  values=[ca.SX(v) for v in values], level=level))
    indicators = [z for z in (tr.zero_crossing(r) for r in dict.fromkeys(dae.roots)) if z is not None]
    system = EquationSystem(dae, time, parameters, p_sym, u_sym, node_sym, equations, asserts, start,
                            event_indicators=[ca.SX(z) for z in indicators], d_sym=d_sym,
                            discrete=translate_discrete(dae, dae.discrete, tr.expr, d_sym, pre_sym))
    add_initial_equations(system, tr)
    return system


def add_initial_equations(system: EquationSystem, tr: ExpressionTranslator) -> None:
    """The ``initial equation`` sections and the bindings of fixed=false parameters."""
    from .render import render_equation, render_node

    dae = system.dae
    for node in dae.initial_residuals:
        system.initial_equations.append(ca.SX(tr.expr(node)))
        system.initial_texts.append(render_equation(dae, node))
    for info in system.parameters:
        var = info.variable
        if info.free and var.binding is not None:
            system.initial_equations.append(system.p_sym[var.index] - ca.SX(tr.element(var.binding, var.element)))
            system.initial_texts.append(f"{var.name} = {render_node(dae, var.binding)}")


def _parameters(dae: FlatDae, tr: ExpressionTranslator, p_sym: dict[int, ca.SX]) -> list[ParameterInfo]:
    """Split parameters into independent ones and those bound to other parameters."""
    raw: dict[int, ca.SX] = {}
    for index in p_sym:
        var = dae.variables[index]
        node = var.binding if var.binding is not None else var.start
        if var.fixed is False:
            # Determined at initialisation; the start value is the guess, a binding an initial equation.
            node = var.start
        raw[index] = ca.SX(tr.element(node, var.element)) if node is not None else ca.SX(0.0)
    # By name (parameter names are unique): one symvar per binding instead of one
    # depends_on per pair keeps large array parameters (tables) linear in their size.
    parameter_names = {s.name() for s in p_sym.values()}
    independent = {
        i for i, e in raw.items()
        if dae.variables[i].fixed is False or not any(v.name() in parameter_names for v in ca.symvar(e))
    }
    dep_idx = [i for i in p_sym if i not in independent]
    resolved = {i: raw[i] for i in p_sym}
    # Bindings may chain through other dependent parameters; substitute until only
    # independent symbols remain (a cycle would never settle).
    dep_syms = [p_sym[i] for i in dep_idx]
    for _ in range(len(dep_idx) + 1):
        if not dep_idx:
            break
        current = ca.vertcat(*[resolved[i] for i in dep_idx])
        if not ca.depends_on(current, ca.vertcat(*dep_syms)):
            break
        new = ca.substitute([current], dep_syms, [resolved[i] for i in dep_idx])[0]
        for k, i in enumerate(dep_idx):
            resolved[i] = new[k]
    else:
        raise StructuralError(f"{dae.model}: parameter bindings are cyclic")
    ind_idx = [i for i in p_sym if i in independent]
    ind_syms = [p_sym[i] for i in ind_idx]
    ind_vals = _independent_values(raw, ind_idx, p_sym)
    default_of = dict(zip(ind_idx, ind_vals))
    if dep_idx:
        # One substitution for all dependent parameters keeps large tables linear in their size.
        dependent = ca.vertcat(*[resolved[i] for i in dep_idx])
        if ind_syms:
            dependent = ca.substitute([dependent], ind_syms, ind_vals)[0]
        default_of.update(zip(dep_idx, (float(v) for v in np.array(ca.evalf(dependent)).ravel())))
    out = []
    for index in p_sym:
        expr = resolved[index] if index not in independent else p_sym[index]
        out.append(ParameterInfo(dae.variables[index], index in independent, ca.SX(expr), default_of[index],
                                 free=dae.variables[index].fixed is False))
    return out


def _independent_values(raw: dict[int, ca.SX], independent: list[int], p_sym: dict[int, ca.SX]) -> list[float]:
    """Values of the independent parameters; a fixed=false one's start (its guess) may name others."""
    fixed = [i for i in independent if not ca.symvar(raw[i])]
    values = {i: float(ca.evalf(raw[i])) for i in fixed}
    syms, vals = [p_sym[i] for i in fixed], [values[i] for i in fixed]
    for i in independent:
        if i not in values:
            e = ca.substitute([raw[i]], syms, vals)[0] if syms else raw[i]
            rest = ca.symvar(e)
            # A guess that still names dependent parameters: those count as 0 here.
            e = ca.substitute([e], rest, [0.0] * len(rest))[0] if rest else e
            values[i] = float(ca.evalf(e))
    return [values[i] for i in independent]
