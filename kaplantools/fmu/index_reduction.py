"""Structural index reduction: Pantelides' algorithm followed by dummy derivatives.

Pantelides (1988) finds the minimal set of equations to differentiate so that
every highest-order unknown can be matched to an equation.  The
dummy-derivative method (Mattsson & Söderlind 1993) then turns, level by level
from the highest differentiation order down, as many derivatives into plain
algebraic unknowns ("dummy derivatives") as there are differentiated
equations, choosing columns that keep the Jacobian of the differentiated
equations non-singular.  The remaining derivatives define the states.

State selection is static: the column choice uses the generic rank of the
Jacobian's sparsity pattern, and variables with ``fixed=true`` start values (or
``stateSelect`` prefer/always) are kept as states when a choice exists, so
the given initial conditions can be used directly.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .errors import StructuralError, UnsupportedModelError
from .system import EquationSystem, Node, node_name

_STATE_SELECT_RANK = {"never": 0, "avoid": 1, "default": 2, "prefer": 3, "always": 4}


@dataclass
class ReducedSystem:
    system: EquationSystem
    equations: list[ca.SX]
    states: list[Node]
    unknowns: list[Node]
    dummies: set[Node]
    differentiated: list[int]  # indices (into equations) of equations obtained by differentiation
    incidence: list[set[Node]] = field(default_factory=list)

    def derivative_of(self, state: Node) -> Node:
        return (state[0], state[1] + 1)


class _Pantelides:
    def __init__(self, system: EquationSystem) -> None:
        self.system = system
        self.equations: list[ca.SX] = list(system.equations)
        self.nodes: list[Node] = sorted(system.node_sym)
        self._by_name: dict[str, list[Node]] = {}
        self.incidence: list[set[Node]] = [self._incidence(e) for e in self.equations]
        self.derivative: dict[Node, Node] = {}  # A in Pantelides' notation
        for (i, k) in self.nodes:
            if (i, k + 1) in system.node_sym:
                self.derivative[(i, k)] = (i, k + 1)
        self.diff_eq: dict[int, int] = {}  # B
        self.origin: dict[int, int] = {}  # inverse of B
        self.assign: dict[Node, int] = {}

    def _incidence(self, eq: ca.SX) -> set[Node]:
        # By name through a table: a scan of every node per equation made the incidence quadratic in the model.
        if sum(map(len, self._by_name.values())) != len(self.system.node_sym):
            self._by_name = {}
            for n, s in self.system.node_sym.items():
                self._by_name.setdefault(s.name(), []).append(n)
        return {n for s in ca.symvar(eq) for n in self._by_name.get(s.name(), ())}

    def highest(self, node: Node) -> bool:
        return node not in self.derivative

    def run(self) -> None:
        highest = [n for n in self.system.node_sym if self.highest(n)]
        if len(highest) != len(self.equations):
            raise StructuralError(
                f"{self.system.dae.model}: {len(self.equations)} equations for {len(highest)} unknowns; the model is not balanced"
            )
        limit = 20 * max(1, len(self.equations))
        for k in range(len(self.system.equations)):
            i = k
            rounds = 0
            while True:
                self.color_v: set[Node] = set()
                self.color_e: set[int] = set()
                if self._augment(i):
                    break
                rounds += 1
                if rounds > limit:
                    raise StructuralError(f"{self.system.dae.model}: the equation system is structurally singular")
                for j in self.color_v:
                    self._add_derivative(j)
                for l in sorted(self.color_e):
                    self._differentiate(l)
                for j in self.color_v:
                    self.assign[self.derivative[j]] = self.diff_eq[self.assign[j]]
                i = self.diff_eq[i]

    def _augment(self, i: int) -> bool:
        self.color_e.add(i)
        candidates = sorted(j for j in self.incidence[i] if self.highest(j))
        for j in candidates:
            if j not in self.assign:
                self.assign[j] = i
                return True
        for j in candidates:
            if j not in self.color_v:
                self.color_v.add(j)
                if self._augment(self.assign[j]):
                    self.assign[j] = i
                    return True
        return False

    def _add_derivative(self, node: Node) -> Node:
        if node not in self.derivative:
            d = (node[0], node[1] + 1)
            self.system.new_node(d)
            self.derivative[node] = d
            self.nodes.append(d)
        return self.derivative[node]

    def _differentiate(self, l: int) -> None:
        eq = self.equations[l]
        inc = sorted(self.incidence[l])
        v = ca.vertcat(*[self.system.node_sym[n] for n in inc])
        dv = ca.vertcat(*[self.system.node_sym[self._add_derivative(n)] for n in inc])
        d = ca.jtimes(eq, v, dv) + ca.jacobian(eq, self.system.time)
        for index, u in self.system.u_sym.items():
            # A differentiated equation that reads an input needs der(input): the
            # FMU then gets it as an extra input (0 by default: piecewise-constant inputs).
            if ca.depends_on(eq, u):
                d = d + ca.jacobian(eq, u) * self.system.input_derivative(index)
        if self.system.u_der_sym and ca.depends_on(eq, ca.vertcat(*self.system.u_der_sym.values())):
            raise UnsupportedModelError(
                f"{self.system.dae.model}: index reduction would need a second time derivative of a top-level input"
            )
        d = ca.simplify(d) if d.nnz() < 200 else d
        self.equations.append(d)
        new = len(self.equations) - 1
        self.incidence.append(self._incidence(d))
        self.diff_eq[l] = new
        self.origin[new] = l


def reduce_index(system: EquationSystem) -> ReducedSystem:
    """Pantelides + dummy derivatives on ``system`` (which gains the new derivative nodes)."""
    pan = _Pantelides(system)
    pan.run()
    dummies = _select_dummies(pan)
    # A node is a state when it is differentiated (its derivative exists) and
    # neither it nor that derivative was made a dummy.
    states = sorted(
        n for n, d in pan.derivative.items() if n not in dummies and d not in dummies
    )
    state_set = set(states)
    unknowns = sorted(n for n in system.node_sym if n not in state_set)
    if len(unknowns) != len(pan.equations):
        raise StructuralError(
            f"{system.dae.model}: after index reduction {len(pan.equations)} equations remain for {len(unknowns)} unknowns"
        )
    return ReducedSystem(
        system=system,
        equations=pan.equations,
        states=states,
        unknowns=unknowns,
        dummies=dummies,
        differentiated=sorted(pan.origin),
        incidence=pan.incidence,
    )


def _select_dummies(pan: _Pantelides) -> set[Node]:
    system = pan.system
    dummies: set[Node] = set()
    level_eqs = [e for e in range(len(pan.equations)) if e not in pan.diff_eq and e in pan.origin]
    candidates = [n for n in system.node_sym if pan.highest(n) and n[1] > 0]
    while level_eqs:
        chosen = _choose_columns(pan, level_eqs, candidates)
        dummies.update(chosen)
        level_eqs = [pan.origin[e] for e in level_eqs if pan.origin[e] in pan.origin]
        candidates = [(n[0], n[1] - 1) for n in chosen if n[1] > 1]
    return dummies


def _dummy_priority(system: EquationSystem, node: Node) -> tuple:
    """Lower sorts first = preferred as a dummy derivative.

    Making ``node`` a dummy means its integral ``(i, k-1)`` is not a state.
    Keep as states, in this order: stateSelect always, variables the model
    differentiates itself whose start value is fixed, stateSelect prefer,
    variables whose start value is fixed (their initial condition is then
    given directly), variables the model itself differentiates, and low
    derivative orders.
    """
    var = system.dae.variables[node[0]]
    rank = _STATE_SELECT_RANK.get(var.state_select.lower(), 2)
    integral_is_base = node[1] == 1
    # A variable that the model differentiates itself and whose start is fixed (a
    # servo's T*der(theta) = theta_cmd - theta) outranks a mere stateSelect.prefer:
    # as a dummy its own ODE would be dropped and it would have to be recovered by
    # inverting a constraint, which can be singular at the start (theta from
    # Q = k(theta)*w at theta = 45 deg, where dk/dtheta = 0).
    own_fixed = integral_is_base and bool(var.fixed) and var.role == "state"
    return (rank >= 4, own_fixed, rank, integral_is_base and bool(var.fixed), integral_is_base and var.role == "state",
            -node[1], -node[0])


def _choose_columns(pan: _Pantelides, eqs: list[int], candidates: list[Node]) -> list[Node]:
    system = pan.system
    cols = sorted({n for e in eqs for n in pan.incidence[e] if n in set(candidates)}, key=lambda n: _dummy_priority(system, n))
    if len(cols) < len(eqs):
        raise StructuralError(f"{system.dae.model}: dummy-derivative selection found too few candidate derivatives")
    f = ca.vertcat(*[pan.equations[e] for e in eqs])
    jac = ca.jacobian(f, ca.vertcat(*[system.node_sym[n] for n in cols]))
    # Generic (structural) rank: the start point is no good for a numeric test
    # because algebraic variables mostly start at 0, which zeroes coefficients
    # such as the runner factor in Q = k*w.  Random entries on the sparsity
    # pattern are non-singular exactly when a structural choice exists (with
    # probability one); entries that are identically constant keep their value.
    rng = np.random.default_rng(12345)
    pattern = np.array(ca.DM(jac.sparsity(), 1)) != 0
    num = np.where(pattern, rng.uniform(0.5, 2.0, pattern.shape) * rng.choice([-1.0, 1.0], pattern.shape), 0.0)
    chosen: list[int] = []
    for k in range(len(cols)):
        trial = chosen + [k]
        if np.linalg.matrix_rank(num[:, trial]) == len(trial):
            chosen = trial
        if len(chosen) == len(eqs):
            break
    if len(chosen) < len(eqs):
        raise StructuralError(
            f"{system.dae.model}: no non-singular choice of dummy derivatives among "
            + ", ".join(node_name(system.dae, n) for n in cols)
        )
    return [cols[k] for k in chosen]
