"""Causalisation of the index-1 system: matching, BLT sorting (Tarjan), block solves.

Each strongly connected block is solved on its own.  A block whose Jacobian
does not depend on its unknowns is linear and solved exactly: a scalar by
division, a larger one by CasADi's sparse QR on the numbers at run time.
Other blocks use Newton's method (CasADi ``fast_newton``, which can be
code-generated) started from the unknowns' start values.  The result is one CasADi function
per block, chained in an MX graph whose inputs are time, states, inputs and
parameters.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .errors import StructuralError
from .index_reduction import ReducedSystem
from .system import Node, node_name


@dataclass(frozen=True)
class Block:
    equations: list[int]
    unknowns: list[Node]
    linear: bool


@dataclass
class CausalModel:
    reduced: ReducedSystem
    blocks: list[Block]
    # Symbolic inputs of the generated functions.
    t: ca.MX
    x: ca.MX
    u: ca.MX
    p: ca.MX
    # Every node (state or unknown) as an MX expression of (t, x, u, p).
    values: dict[Node, ca.MX]
    # The same, plus time, inputs and parameters, keyed by the SX symbol's name.
    symbols: dict[str, ca.MX]

    def state_derivatives(self) -> ca.MX:
        r = self.reduced
        return ca.vertcat(*[self.values[r.derivative_of(s)] for s in r.states]) if r.states else ca.MX(0, 1)

    def substitute_mx(self, exprs: list[ca.SX]) -> list[ca.MX]:
        """Evaluate SX expressions of system symbols (nodes, t, u, p) on the causal solution."""
        out = []
        for e in exprs:
            syms = ca.symvar(e)
            if not syms:
                out.append(ca.MX(ca.evalf(e)))
                continue
            f = ca.Function("f", syms, [e])
            out.append(f(*[self.symbols[s.name()] for s in syms]))
        return out


def _match(n_eq: int, inc: list[list[Node]], unknowns: list[Node]) -> dict[int, Node]:
    eq_of: dict[Node, int] = {}

    def augment(e: int, seen: set[Node]) -> bool:
        for v in inc[e]:
            if v in seen:
                continue
            seen.add(v)
            if v not in eq_of or augment(eq_of[v], seen):
                eq_of[v] = e
                return True
        return False

    for e in range(n_eq):
        if not augment(e, set()):
            raise StructuralError("the index-reduced system is structurally singular (no complete matching)")
    return {e: v for v, e in eq_of.items()}


def _tarjan(n: int, succ: list[list[int]]) -> list[list[int]]:
    """Strongly connected components, dependencies first."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in range(n):
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on_stack.add(v)
            recurse = False
            for k in range(i, len(succ[v])):
                w = succ[v][k]
                if w not in index:
                    work.append((v, k + 1))
                    work.append((w, 0))
                    recurse = True
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            if recurse:
                continue
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(sorted(comp))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
    return out


def causalize(reduced: ReducedSystem, start_guess: dict[Node, float] | None = None) -> CausalModel:
    system = reduced.system
    unknown_set = set(reduced.unknowns)
    inc = [sorted(n for n in reduced.incidence[e] if n in unknown_set) for e in range(len(reduced.equations))]
    match = _match(len(reduced.equations), inc, reduced.unknowns)
    eq_of = {v: e for e, v in match.items()}
    succ = [sorted({eq_of[v] for v in inc[e] if v != match[e]}) for e in range(len(inc))]
    comps = _tarjan(len(inc), succ)

    t = ca.MX.sym("t")
    x = ca.MX.sym("x", len(reduced.states))
    inputs = system.known_symbols()
    u = ca.MX.sym("u", len(inputs))
    p = ca.MX.sym("p", len(system.p_sym))
    known: dict[str, ca.MX] = {system.time.name(): t}
    for k, (_, sym, _, _) in enumerate(inputs):
        known[sym.name()] = u[k]
    for k, i in enumerate(system.p_sym):
        known[system.p_sym[i].name()] = p[k]
    values: dict[Node, ca.MX] = {}
    for k, s in enumerate(reduced.states):
        known[system.node_sym[s].name()] = x[k]
        values[s] = x[k]

    blocks = []
    guess = start_guess or {}
    for b, comp in enumerate(comps):
        zs = [match[e] for e in comp]
        z = ca.vertcat(*[system.node_sym[n] for n in zs])
        r = ca.vertcat(*[reduced.equations[e] for e in comp])
        others = [s for s in ca.symvar(r) if not ca.depends_on(z, s)]
        jac = ca.jacobian(r, z)
        linear = not ca.depends_on(jac, z)
        if linear and len(zs) == 1:
            r0 = ca.substitute(r, z, ca.DM.zeros(z.shape))
            sol = -r0 / jac
            f = ca.Function(f"blk{b}", others, [sol])
            res = f(*[known[s.name()] for s in others]) if others else ca.MX(ca.evalf(sol))
        elif linear:
            # Numeric sparse QR at run time (code-generated by CasADi): a symbolic
            # elimination of a badly scaled block (pressures ~1e5, flows ~1e-3..1e5)
            # loses digits that Householder QR on the numbers keeps.
            r0 = ca.substitute(r, z, ca.DM.zeros(z.shape))
            f = ca.Function(f"blk{b}", others, [jac, r0])
            # call() with a list: a Function without inputs called as f() would return a dict.
            a_mx, b_mx = (ca.MX(m) for m in f.call([known[s.name()] for s in others]))
            res = ca.solve(a_mx, -b_mx, "qr")
        else:
            g = ca.Function(f"res{b}", [z, ca.vertcat(*others)], [r])
            rf = ca.rootfinder(f"newton{b}", "fast_newton", g, {"abstol": 1e-12, "max_iter": 100})
            z0 = ca.DM([guess.get(n, 0.0) for n in zs])
            res = rf(z0, ca.vertcat(*[known[s.name()] for s in others]))
        for k, n in enumerate(zs):
            values[n] = res[k] if len(zs) > 1 else res
            known[system.node_sym[n].name()] = values[n]
        blocks.append(Block(equations=comp, unknowns=zs, linear=linear))
    missing = [node_name(system.dae, n) for n in reduced.unknowns if n not in values]
    if missing:
        raise StructuralError(f"unsolved unknowns: {missing}")
    return CausalModel(reduced=reduced, blocks=blocks, t=t, x=x, u=u, p=p, values=values, symbols=known)


def check_solution(model: CausalModel, t: float, x: list[float], u: list[float], p: list[float],
                   rel_tol: float = 1e-8) -> None:
    """Put the causal solution back into every equation of the reduced system.

    Catches a wrong block solve before it turns into a wrong FMU: each
    residual must be small compared with the largest term of its equation.
    """
    reduced = model.reduced
    system = reduced.system
    nodes = sorted(model.values)
    f_vals = ca.Function("vals", [model.t, model.x, model.u, model.p], [ca.vertcat(*[model.values[n] for n in nodes])])
    node_vals = [float(v) for v in ca.DM(f_vals(t, x, u, p)).full().ravel()]
    named = {system.node_sym[n].name(): v for n, v in zip(nodes, node_vals)}
    named[system.time.name()] = t
    for k, (_, sym, _, _) in enumerate(system.known_symbols()):
        named[sym.name()] = u[k]
    for k, i in enumerate(system.p_sym):
        named[system.p_sym[i].name()] = p[k]
    bad = []
    for e, eq in enumerate(reduced.equations):
        syms = ca.symvar(eq)
        vec = ca.vertcat(*syms) if syms else ca.SX(0, 1)
        f = ca.Function("r", [vec], [eq, ca.jacobian(eq, vec)])
        point = [named[s.name()] for s in syms]
        r, jac = f(point)
        terms = np.abs(np.asarray(ca.DM(jac).full()).ravel() * np.asarray(point)) if syms else np.zeros(1)
        scale = max(1.0, float(np.max(terms)) if terms.size else 1.0)
        residual = float(r)
        if not np.isfinite(residual) or abs(residual) > rel_tol * scale:
            bad.append(f"{eq} = {residual:.3g}")
    if bad:
        raise StructuralError(
            f"{system.dae.model}: the solved system does not satisfy {len(bad)} equation(s) at the start point: "
            + "; ".join(bad[:5])
        )
