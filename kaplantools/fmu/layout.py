"""Value references and FMI attributes of every exposed variable.

The C wrapper keeps all values in one ``double`` array indexed by value
reference, laid out in sections: states, state derivatives, inputs,
parameters (independent and calculated), then every other computed quantity.
Value references are unique across types, so the Integer/Boolean accessors
use the same array.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from .blt import CausalModel
from .dae import Variable
from .discrete import frozen_parameters
from .errors import UnsupportedModelError
from .system import Node, node_name


@dataclass(frozen=True)
class ScalarVariable:
    vr: int
    name: str
    type: str  # "Real", "Integer", "Boolean"
    causality: str
    variability: str
    initial: str | None
    start: float | None
    unit: str | None = None
    description: str | None = None
    derivative_of: int | None = None  # vr of the state this is the derivative of


@dataclass
class FmuLayout:
    model_name: str
    variables: list[ScalarVariable]
    n_states: int
    n_inputs: int
    n_parameters: int
    n_other: int
    # Positions (within the parameter section) of the independent parameters.
    independent: list[int]
    # Positions (within the state section) fed by start-value expressions.
    other_nodes: list[Node] = field(default_factory=list)
    n_event_indicators: int = 0
    # Discrete variables: the last n_discrete entries of the input section (the u vector).
    n_discrete: int = 0

    @property
    def off_discrete(self) -> int:
        return self.off_input + self.n_inputs - self.n_discrete

    @property
    def off_der(self) -> int:
        return self.n_states

    @property
    def off_input(self) -> int:
        return 2 * self.n_states

    @property
    def off_param(self) -> int:
        return self.off_input + self.n_inputs

    @property
    def off_other(self) -> int:
        return self.off_param + self.n_parameters

    @property
    def n_values(self) -> int:
        return self.off_other + self.n_other

    def by_name(self) -> dict[str, ScalarVariable]:
        return {v.name: v for v in self.variables}


# Enumerations are exposed as Integer, by their ordinal (Modelica's Integer(e): 1 = first literal).
# FMI 2.0 would need a TypeDefinitions/EnumerationType with the literal names for an Enumeration
# variable, and rumoca 0.10.2's DAE export carries neither the enumeration's type name nor its
# literals (only value type "enumeration" and the ordinal); an Enumeration without items is what
# the FMI Compliance Checker rejects ("Could not get item name for enum variable"). The variable's
# description says that the number is an ordinal.
_FMI_TYPE = {"real": "Real", "integer": "Integer", "boolean": "Boolean", "enumeration": "Integer"}
ENUMERATION_NOTE = "enumeration, as its ordinal: 1 = the type's first literal"


def _description(var: Variable) -> str | None:
    """The variable's description; for an enumeration, with the note that its Integer is an ordinal."""
    if var.value_type != "enumeration":
        return var.description
    return f"{var.description} ({ENUMERATION_NOTE})" if var.description else ENUMERATION_NOTE


def make_layout(model: CausalModel, model_name: str, x0: list[float] | None = None) -> FmuLayout:
    """``x0``: the initial states at the default parameters, used as the states' start attributes."""
    reduced = model.reduced
    system = reduced.system
    dae = system.dae
    param_values = system.parameter_values()
    p_syms = list(system.p_sym.values())
    p_vals = [param_values[i] for i in system.p_sym]
    variables: list[ScalarVariable] = []

    def evaluate(expr: ca.SX) -> float:
        e = ca.substitute([expr], p_syms, p_vals)[0] if p_syms else expr
        rest = ca.symvar(e)
        if rest:
            e = ca.substitute([e], rest, [0.0] * len(rest))[0]
        return float(ca.evalf(e))

    def meta(node_index: int) -> tuple[str | None, str | None]:
        var = dae.variables[node_index]
        return var.unit, var.description

    for k, s in enumerate(reduced.states):
        unit, desc = meta(s[0])
        if x0 is not None:
            start = float(x0[k])
        else:
            start = evaluate(system.start[s[0]]) if s[1] == 0 else 0.0
        variables.append(ScalarVariable(k, node_name(dae, s), "Real", "local", "continuous", "exact", start, unit, desc))
    state_set = set(reduced.states)
    nx = len(reduced.states)
    for k, s in enumerate(reduced.states):
        d = reduced.derivative_of(s)
        if d in state_set:
            raise UnsupportedModelError(f"{dae.model}: {node_name(dae, d)} is both a state and a state derivative")
        unit = _derivative_unit(dae.variables[s[0]].unit, d[1])
        variables.append(ScalarVariable(nx + k, node_name(dae, d), "Real", "local", "continuous", "calculated", None, unit, None, derivative_of=k))
    vr = 2 * nx
    for name, _, var, order in system.input_symbols():
        start = evaluate(system.start[var.index]) if order == 0 else 0.0
        unit = var.unit if order == 0 else _derivative_unit(var.unit, order)
        desc = _description(var) if order == 0 else f"time derivative of {var.name} (0: piecewise-constant input)"
        variables.append(ScalarVariable(vr, name, _FMI_TYPE.get(var.value_type, "Real"), "input",
                                        "continuous" if var.value_type == "real" else "discrete", None,
                                        start, unit, desc))
        vr += 1
    held = system.discrete.held if system.discrete is not None else set()
    for index in system.d_sym:
        var = dae.variables[index]
        ftype = _FMI_TYPE.get(var.value_type, "Real")
        causality = "output" if var.role == "output" or (var.declared_causality == "output" and "." not in var.name) else "local"
        # A variable assigned only in when-branches starts at its start value; the others are computed.
        if index in held:
            variables.append(ScalarVariable(vr, var.name, ftype, causality, "discrete", "exact",
                                            evaluate(system.start[index]), var.unit, _description(var)))
        else:
            variables.append(ScalarVariable(vr, var.name, ftype, causality, "discrete", "calculated", None,
                                            var.unit, _description(var)))
        vr += 1
    independent: list[int] = []
    frozen = frozen_parameters(system)  # fixed by sample() when the FMU was built
    for k, info in enumerate(system.parameters):
        var = info.variable
        ftype = _FMI_TYPE.get(var.value_type)
        if ftype is None:
            raise UnsupportedModelError(f"{dae.model}: parameter {var.name} of type {var.value_type} is not supported")
        if info.free:
            # fixed=false: the initialisation determines it (initialization.py).
            independent.append(k)
            variables.append(ScalarVariable(vr, var.name, ftype, "calculatedParameter", "fixed", "calculated", None,
                                            var.unit, _description(var)))
        elif info.independent:
            independent.append(k)
            if (var.evaluable and not var.is_tunable) or var.index in frozen:
                # Already folded into the flattened equations: changing it could not act.
                variables.append(ScalarVariable(vr, var.name, ftype, "local", "constant", "exact", info.default, var.unit, _description(var)))
            else:
                variables.append(ScalarVariable(vr, var.name, ftype, "parameter", "fixed", "exact", info.default, var.unit, _description(var)))
        else:
            variables.append(ScalarVariable(vr, var.name, ftype, "calculatedParameter", "fixed", "calculated", None, var.unit, _description(var)))
        vr += 1
    exposed = {variables[k].name for k in range(len(variables))}
    others = [n for n in reduced.unknowns if node_name(dae, n) not in exposed]
    for n in others:
        var = dae.variables[n[0]]
        unit = var.unit if n[1] == 0 else _derivative_unit(var.unit, n[1])
        causality = "output" if var.role == "output" or (var.declared_causality == "output" and "." not in var.name) else "local"
        variables.append(ScalarVariable(vr, node_name(dae, n), "Real", causality, "continuous", "calculated", None, unit,
                                        var.description if n[1] == 0 else None))
        vr += 1
    return FmuLayout(
        model_name=model_name,
        variables=variables,
        n_states=nx,
        n_inputs=len(system.known_symbols()),
        n_parameters=len(system.parameters),
        n_other=len(others),
        independent=independent,
        other_nodes=others,
        n_event_indicators=len(system.event_indicators),
        n_discrete=len(system.d_sym),
    )


def _derivative_unit(unit: str | None, order: int) -> str | None:
    if not unit:
        return None
    if unit == "1":
        return "1/s" if order == 1 else f"1/s{order}"
    return f"{unit}/s" if order == 1 else f"{unit}/s{order}"
