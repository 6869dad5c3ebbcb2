"""Causalisation of the index-1 system: matching, BLT sorting (Tarjan), block solves.

Each strongly connected block is solved on its own.  A block whose Jacobian
does not depend on its unknowns is linear and solved exactly: a scalar by
division, a larger one by CasADi's sparse QR on the numbers at run time.
Other blocks use Newton's method (CasADi ``fast_newton``, which can be
code-generated) started from the unknowns' start values.  The result is one CasADi function
per block, chained in an MX graph whose inputs are time, states, inputs and
parameters.

At run time Newton starts from the block's last solution instead (a *warm start*):
consecutive evaluations of an integrator lie close together, while the start values
may lie far from the solution once the plant has moved (a valve's pressure drop
during a closure).  The FMU keeps the last finite solution of every nonlinear block
after the cache in the parameter vector and goes back to the start values when the
parameters change and when a warm-started evaluation fails.

A larger linear block whose matrix ``A`` does not depend on time need not be
factorised on every evaluation: ``A`` is a function of the parameters and of
the few states and inputs it reads (directly or through earlier blocks), the
block's *key*; in the plants those are constant over long stretches (a blade
angle held by its servomotor) or change at events only.  The block's solution
``z = A⁻¹(-b)`` splits into ``z = c0 + G·b_V``: ``b_V`` are the rows of the
right-hand side that vary (depend on time, states or inputs),
``G = -A⁻¹[:, V]`` and ``c0`` the solution for the other, parameter-only, rows.
``c0`` and ``G`` are the block's part of the *cache*, computed with the same QR
once per parameter set and key (the FMU recomputes it when a parameter or a key
value changes, so that no evaluation uses the factors of another point; a key value
is factorised once two consecutive evaluations ask for it, before that the evaluation
solves on the spot with the ``direct`` model).  Both ways agree to round-off; which
one an evaluation takes depends on the FMI call sequence only.
:meth:`CausalModel.for_evaluation` gives the causal model in which such
blocks read their cache from the parameter vector extended by it (the generated
functions' ``p``); the plain model keeps the per-call QR and stays a function of
time, states, inputs and parameters: the initialisation solves on it, and so do the
derivative functions when the key is not empty (they must see how the factors change
with the key states).  :func:`check_evaluation` compares the two at build time.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from .errors import StructuralError
from .index_reduction import ReducedSystem
from .system import Node, node_name
from .tearing import tear


# A cached block costs n*(|V| + 1) numbers and as many multiply-adds per evaluation; beyond
# this size the sparse QR of a large sparse block can be the cheaper one, so it is kept.
MAX_CACHE_ENTRIES = 20000


@dataclass(frozen=True)
class Block:
    equations: list[int]
    unknowns: list[Node]
    linear: bool
    # Linear, matrix of parameters only: solved from the parameter cache (see the module docstring).
    cached: bool = False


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
    # The cache of the cached blocks as an MX expression of x, u and p (empty: none), and the
    # positions in x and u of its key: the states and inputs it depends on.
    cache: ca.MX = field(default_factory=lambda: ca.MX(0, 1))
    cache_key_x: list[int] = field(default_factory=list)
    cache_key_u: list[int] = field(default_factory=list)
    # The unknowns of the nonlinear blocks, in the order of the warm start after the cache,
    # and the numbers the plain model's Newton iterations start from.
    warm_nodes: list[Node] = field(default_factory=list)
    warm_guess: list[float] = field(default_factory=list)
    # Convergence measures of the checked blocks (CHECK_WIDTH numbers each, see _check_values) and
    # their positions in ``blocks``: every nonlinear block and every linear one that can be singular.
    checks: ca.MX = field(default_factory=lambda: ca.MX(0, 1))
    checked_blocks: list[int] = field(default_factory=list)
    # The model whose p is [parameters; cache; warm start] and whose cached blocks read the cache,
    # and the same with the cached blocks solved by QR on every call (for keys that keep moving).
    evaluation: "CausalModel | None" = None
    direct: "CausalModel | None" = None

    @property
    def n_cache(self) -> int:
        return int(self.cache.numel())

    @property
    def n_extra(self) -> int:
        """Entries of the run-time functions' p after the parameters: the cache, then the warm start."""
        return self.n_cache + len(self.warm_nodes)

    def for_evaluation(self) -> "CausalModel":
        """The model the run-time functions are generated from (``p`` extended by the cache)."""
        return self.evaluation if self.evaluation is not None else self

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
            out.append(inline_call(f, [self.symbols[s.name()] for s in syms]))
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


@dataclass
class _Solve:
    """How one block is solved: enough to build its solution again on other symbols."""

    unknowns: list[Node]
    others: list[ca.SX]  # the block's known symbols
    kind: str  # "scalar", "qr", "newton"
    fn: ca.Function  # scalar: the solution; qr: (A, b); newton: the root finder
    constant: ca.DM | None = None  # scalar without knowns: its value; newton: the start values
    # Cached qr blocks: the varying rows V, b_V as a function of the knowns, the offset in the cache.
    varying: list[int] | None = None
    varying_rhs: ca.Function | None = None
    cache_offset: int = 0
    # (z, knowns) -> the block's convergence measures (_check_values); None: a block that cannot fail.
    check: ca.Function | None = None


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
    u = ca.MX.sym("u", len(system.known_symbols()))
    p = ca.MX.sym("p", len(system.p_sym))
    varying = [s for s in (t, x, u) if s.numel()]
    key_x: set[int] = set()
    key_u: set[int] = set()

    def depends_on_time_states_inputs(e: ca.MX) -> list[bool]:
        rows = [False] * e.numel()
        for s in varying:
            rows = [a or b for a, b in zip(rows, ca.which_depends(e, s, 1, True))]
        return rows

    known, values = _known_symbols(reduced, t, x, u, p)
    blocks: list[Block] = []
    solves: list[_Solve] = []
    cache_parts: list[ca.MX] = []
    n_cache = 0
    warm_nodes: list[Node] = []
    warm_guess: list[float] = []
    guess = start_guess or {}
    checks: list[ca.MX] = []
    checked: list[int] = []
    for b, comp in enumerate(comps):
        zs = [match[e] for e in comp]
        z = ca.vertcat(*[system.node_sym[n] for n in zs])
        r = ca.vertcat(*[reduced.equations[e] for e in comp])
        others = [s for s in ca.symvar(r) if not ca.depends_on(z, s)]
        args = [known[s.name()] for s in others]
        jac = ca.jacobian(r, z)
        linear = not ca.depends_on(jac, z)
        cached = False
        if linear and len(zs) == 1:
            r0 = ca.substitute(r, z, ca.DM.zeros(z.shape))
            sol = -r0 / jac
            solve = _Solve(zs, others, "scalar", ca.Function(f"blk{b}", others, [sol]),
                           constant=None if others else ca.evalf(sol))
            # A coefficient that is not a number can be zero at run time (a singular block).
            if not jac.is_constant():
                solve.check = _finite_check(b, z)
        elif linear:
            # Numeric sparse QR at run time (code-generated by CasADi): a symbolic
            # elimination of a badly scaled block (pressures ~1e5, flows ~1e-3..1e5)
            # loses digits that Householder QR on the numbers keeps.
            r0 = ca.substitute(r, z, ca.DM.zeros(z.shape))
            solve = _Solve(zs, others, "qr", ca.Function(f"blk{b}", others, [jac, r0]),
                           check=_finite_check(b, z))
            # call() with a list: a Function without inputs called as f() would return a dict.
            a_mx, b_mx = (ca.MX(m) for m in solve.fn.call(args))
            a_vec = ca.vec(a_mx)
            # A matrix of time changes on every call: nothing to keep.
            if not ca.depends_on(a_vec, t):
                rows = [i for i, v in enumerate(depends_on_time_states_inputs(b_mx)) if v]
                size = len(zs) * (len(rows) + 1)
                if size <= MAX_CACHE_ENTRIES:
                    cached = True
                    solve.varying, solve.cache_offset = rows, n_cache
                    solve.varying_rhs = ca.Function(f"rhs{b}", others, [ca.vertcat(*[r0[i] for i in rows])])
                    cache_parts.append(_cache_expression(a_mx, b_mx, rows))
                    n_cache += size
                    for sym, key in ((x, key_x), (u, key_u)):
                        if sym.numel():
                            key.update(i for i, d in enumerate(ca.which_depends(a_vec, sym, 1, False)) if d)
        else:
            g = ca.Function(f"res{b}", [z, ca.vertcat(*others)], [r])
            rf = ca.rootfinder(f"newton{b}", "fast_newton", g, {"abstol": 1e-12, "max_iter": 100})
            rf = _torn_newton(b, r, z, others, system) or rf
            z0 = ca.DM([guess.get(n, 0.0) for n in zs])
            solve = _Solve(zs, others, "newton", rf, constant=z0, check=_newton_check(b, z, others, r, jac))
            warm_nodes += zs
            warm_guess += [float(v) for v in z0.full().ravel()]
        res = _solve_plain(solve, known)
        _assign(solve, res, known, values, system)
        if solve.check is not None:
            checks.append(_check_values(solve, res, known))
            checked.append(b)
        solves.append(solve)
        blocks.append(Block(equations=comp, unknowns=zs, linear=linear, cached=cached))
    missing = [node_name(system.dae, n) for n in reduced.unknowns if n not in values]
    if missing:
        raise StructuralError(f"unsolved unknowns: {missing}")
    model = CausalModel(reduced=reduced, blocks=blocks, t=t, x=x, u=u, p=p, values=values, symbols=known)
    if n_cache:
        model.cache = ca.vertcat(*cache_parts)
        model.cache_key_x, model.cache_key_u = sorted(key_x), sorted(key_u)
    model.warm_nodes, model.warm_guess = warm_nodes, warm_guess
    model.checks = ca.vertcat(*checks) if checks else ca.MX(0, 1)
    model.checked_blocks = checked
    if model.n_extra:
        model.evaluation = _evaluation_model(model, solves)
    if model.n_cache:
        model.direct = _evaluation_model(model, solves, use_cache=False)
    return model


def _torn_newton(b: int, r: ca.SX, z: ca.SX, others: list[ca.SX], system) -> ca.Function | None:
    """``(z0, knowns) -> z`` of a nonlinear block by Newton on its tearing variables (tearing.py), or None
    when tearing does not make the block smaller; called like the rootfinder of the whole block."""
    names = {s.name() for s in system.p_sym.values()}
    defaults = {system.p_sym[i.variable.index].name(): i.default for i in system.parameters}
    torn = tear(r, z, names, defaults)
    if torn is None:
        return None
    z_t = ca.vertcat(*[z[j] for j in torn.tearing])
    knowns = ca.vertcat(*others) if others else ca.SX(0, 1)
    g = ca.Function(f"res{b}_torn", [z_t, knowns], [torn.residual])
    rf = ca.rootfinder(f"newton{b}", "fast_newton", g, {"abstol": 1e-12, "max_iter": 100})
    explicit = ca.Function(f"torn{b}", [z_t, knowns], [torn.solution])
    z0 = ca.MX.sym("z0", z.numel())
    k = ca.MX.sym("k", knowns.numel())
    t_sol = rf(ca.vertcat(*[z0[j] for j in torn.tearing]), k)
    return ca.Function(f"newton{b}_torn", [z0, k], [explicit(t_sol, k)])


def _known_symbols(reduced: ReducedSystem, t: ca.MX, x: ca.MX, u: ca.MX, p: ca.MX
                   ) -> tuple[dict[str, ca.MX], dict[Node, ca.MX]]:
    """Time, inputs, parameters and states by symbol name, and the states as nodes."""
    system = reduced.system
    known: dict[str, ca.MX] = {system.time.name(): t}
    for k, (_, sym, _, _) in enumerate(system.known_symbols()):
        known[sym.name()] = u[k]
    for k, i in enumerate(system.p_sym):
        known[system.p_sym[i].name()] = p[k]
    values: dict[Node, ca.MX] = {}
    for k, s in enumerate(reduced.states):
        known[system.node_sym[s].name()] = x[k]
        values[s] = x[k]
    return known, values


def inline_call(f: ca.Function, args: list[ca.MX]) -> ca.MX:
    """The one output of the SX function ``f`` on ``args``, its operations written into the MX graph.

    A call node per small block costs the generated C a dozen lines of argument set-up per call and
    per derivative (the Jacobian and directional derivatives call a derivative function of each
    block): inlined, a block of one equation is its few arithmetic lines (docs/scale.md).
    """
    return f.call(args, True, False)[0]


def _solve_plain(solve: _Solve, known: dict[str, ca.MX], newton_start: ca.MX | None = None) -> ca.MX:
    """The block's solution on the symbols ``known``, factorising a linear block on every call.

    A nonlinear block starts Newton from ``newton_start``, by default from the start values.
    """
    args = [known[s.name()] for s in solve.others]
    if solve.kind == "scalar":
        return inline_call(solve.fn, args) if args else ca.MX(solve.constant)
    if solve.kind == "qr":
        a_mx, b_mx = (ca.MX(m) for m in solve.fn.call(args))
        return ca.solve(a_mx, -b_mx, "qr")
    return solve.fn(solve.constant if newton_start is None else newton_start, ca.vertcat(*args))


#: Numbers per checked block in CausalModel.checks.
CHECK_WIDTH = 2
#: A scaled residual at round-off level (about 500 units in the last place): see _newton_check.
BACKWARD_ERROR = 1e-13


def _terms(e: ca.SX) -> list[ca.SX]:
    """The additive terms of a scalar expression (sums, differences and negations flattened)."""
    if e.is_op(ca.OP_ADD) or e.is_op(ca.OP_SUB):
        return _terms(e.dep(0)) + _terms(e.dep(1))
    if e.is_op(ca.OP_NEG):
        return _terms(e.dep(0))
    return [e]


def scaled_residuals(r: ca.SX) -> ca.SX:
    """|r_i| / (1 + sum_k |t_ik|) for each equation r_i with additive terms t_ik (see _newton_check)."""
    n = r.numel()
    scale = ca.vertcat(*[1.0 + sum(ca.fabs(t) for t in _terms(r[i])) for i in range(n)]) if n else ca.SX(0, 1)
    return ca.fabs(r) / scale if n else ca.SX(0, 1)


def _newton_check(b: int, z: ca.SX, others: list[ca.SX], r: ca.SX, jac: ca.SX) -> ca.Function:
    """The convergence measures of a nonlinear block at a returned iterate ``z``.

    * the scaled residual max_i |r_i| / (1 + sum_k |t_ik|), each equation's residual relative to the
      size of its additive terms t_ik (they are computed for the residual anyway, so the measure
      costs a few additions);
    * the scaled Newton step max_j |s_j| / (1 + |z_j|) with s = (dr/dz)^-1 r, the first-order
      distance to the root, weighted as the integrators weigh the states (nominal 1).

    Both are ~1e-16 at a converged solution; the FMU compares them with a tolerance derived from the
    experiment's relative tolerance (wrapper.c, solve_tolerance).  The step is not finite where the
    Jacobian is singular at the iterate: then the residual alone decides.  A block of more than one
    unknown solves for the step by numeric sparse QR at run time: the Jacobian and its QR cost as much
    as a Newton iteration.  In every block the step counts only where the residual is above round-off:
    an iterate whose scaled residual is below BACKWARD_ERROR solves the block exactly for equations
    perturbed by that fraction of their terms, as well as floating point can, and a large step there
    would only measure the block's condition (or a slope that is small next to the terms), not a failed
    iteration.
    """
    k = ca.vertcat(*others) if others else ca.SX(0, 1)
    n = z.numel()
    residual = ca.mmax(scaled_residuals(r))
    if n == 1:
        # The same round-off cut-off as below: at a residual of a few units in the last place of its
        # terms, r / jac is noise divided by a small slope (a flat or badly scaled equation).
        step = ca.if_else(residual > BACKWARD_ERROR, ca.fabs(r / jac) / (1.0 + ca.fabs(z)), 0.0, True)
        return ca.Function(f"check{b}", [z, k], [ca.vertcat(residual, step)])
    measure = ca.Function(f"check{b}_residual", [z, k], [residual])
    newton = ca.Function(f"check{b}_newton", [z, k], [jac, r])
    z_mx, k_mx = ca.MX.sym("z", n), ca.MX.sym("k", k.numel())
    res_mx = measure(z_mx, k_mx)
    jac_mx, r_mx = newton(z_mx, k_mx)
    step_mx = ca.mmax(ca.fabs(ca.solve(jac_mx, r_mx, "qr")) / (1.0 + ca.fabs(z_mx)))
    step_mx = ca.if_else(res_mx > BACKWARD_ERROR, step_mx, 0.0, True)
    return ca.Function(f"check{b}", [z_mx, k_mx], [ca.vertcat(res_mx, step_mx)])


def _finite_check(b: int, z: ca.SX) -> ca.Function:
    """A linear block fails when its solution is not finite: a singular matrix (or coefficient) makes
    the QR's back substitution (the division) produce inf or NaN."""
    return ca.Function(f"check{b}", [z, ca.SX(0, 1)], [ca.vertcat(ca.sum1(z), ca.SX(0.0))])


def _check_values(solve: _Solve, res: ca.MX, known: dict[str, ca.MX]) -> ca.MX:
    if solve.kind == "newton":
        args = [known[s.name()] for s in solve.others]
        return solve.check(res, ca.vertcat(*args) if args else ca.MX(0, 1))
    return inline_call(solve.check, [res, ca.MX(0, 1)])


def _assign(solve: _Solve, res: ca.MX, known: dict[str, ca.MX], values: dict[Node, ca.MX], system) -> None:
    for k, n in enumerate(solve.unknowns):
        values[n] = res[k] if len(solve.unknowns) > 1 else res
        known[system.node_sym[n].name()] = values[n]


def _cache_expression(a_mx: ca.MX, b_mx: ca.MX, rows: list[int]) -> ca.MX:
    """[c0; vec(G)] of a cached block from its matrix (of p and the key) and right-hand side.

    One QR solve with |V| + 1 right-hand sides: -b with the varying rows left out gives c0,
    the negated unit vectors of the varying rows give the columns of G.
    """
    n = a_mx.shape[0]
    keep = ca.DM([0.0 if i in set(rows) else 1.0 for i in range(n)])
    rhs = [-(b_mx * keep)]
    if rows:
        unit = ca.DM.zeros(n, len(rows))
        for j, i in enumerate(rows):
            unit[i, j] = -1.0
        rhs.append(ca.MX(unit))
    sol = ca.solve(a_mx, ca.horzcat(*rhs), "qr")
    return ca.vec(sol)


def _evaluation_model(model: CausalModel, solves: list[_Solve], use_cache: bool = True) -> CausalModel:
    """The causal model on p = [parameters; cache; warm start]: cached blocks cost one product
    c0 + G·b_V, nonlinear blocks start Newton from the warm start."""
    reduced = model.reduced
    system = reduced.system
    n_p = model.p.numel()
    p_ext = ca.MX.sym("p", n_p + model.n_extra)
    known, values = _known_symbols(reduced, model.t, model.x, model.u, p_ext[:n_p] if n_p else ca.MX(0, 1))
    warm = n_p + model.n_cache
    checks: list[ca.MX] = []
    for solve in solves:
        if solve.kind == "newton":
            res = _solve_plain(solve, known, p_ext[warm: warm + len(solve.unknowns)])
            warm += len(solve.unknowns)
        elif solve.varying is None or not use_cache:
            res = _solve_plain(solve, known)
        else:
            start = n_p + solve.cache_offset
            size = len(solve.unknowns) * (len(solve.varying) + 1)
            res = _cached_solution(solve, p_ext[start: start + size], [known[s.name()] for s in solve.others])
        _assign(solve, res, known, values, system)
        if solve.check is not None:
            checks.append(_check_values(solve, res, known))
    return replace(model, p=p_ext, values=values, symbols=known, cache=ca.MX(0, 1), cache_key_x=[], cache_key_u=[],
                   warm_nodes=[], warm_guess=[], evaluation=None, direct=None,
                   checks=ca.vertcat(*checks) if checks else ca.MX(0, 1))


def _cached_solution(solve: _Solve, cache: ca.MX, args: list[ca.MX]) -> ca.MX:
    """c0 + G·b_V as one SX function: straight-line code, n·|V| multiply-adds."""
    n, rows = len(solve.unknowns), solve.varying
    c = ca.SX.sym("cache", n * (len(rows) + 1))
    b_v = ca.SX.sym("b", len(rows))
    z = c[:n] + (ca.mtimes(ca.reshape(c[n:], n, len(rows)), b_v) if rows else 0)
    apply = ca.Function(f"{solve.fn.name()}_cached", [c, b_v], [z])
    if not rows:
        return apply(cache, ca.MX(0, 1))
    return apply(cache, ca.MX(solve.varying_rhs.call(args)[0]))


def check_evaluation(model: CausalModel, t: float, x: list[float], u: list[float], p: list[float],
                     rel_tol: float = 1e-8) -> None:
    """The run-time model (factors from the cache, Newton from the start values) against the plain one.

    Both solve the same blocks; they may differ by the round-off of two ways of solving a linear
    block (relative to each value and to the largest value of the model, from which small ones
    may be differences).
    """
    ev = model.evaluation
    if ev is None:
        return
    nodes = sorted(model.values)
    plain = ca.Function("plain", [model.t, model.x, model.u, model.p], [ca.vertcat(*[model.values[n] for n in nodes])])
    fast = ca.Function("fast", [ev.t, ev.x, ev.u, ev.p], [ca.vertcat(*[ev.values[n] for n in nodes])])
    factor = ca.Function("factor", [model.t, model.x, model.u, model.p], [model.cache])
    p_ext = ca.vertcat(ca.DM(p), factor(t, x, u, p), ca.DM(model.warm_guess))
    a = np.asarray(plain(t, x, u, p)).ravel()
    b = np.asarray(fast(t, x, u, p_ext)).ravel()
    with np.errstate(invalid="ignore"):
        bound = rel_tol * (np.abs(a) + 1e-4 * float(np.max(np.abs(a), initial=0.0)))
        bad = [k for k in range(len(nodes)) if not (abs(a[k] - b[k]) <= bound[k]) and np.isfinite(a[k])]
    if bad:
        names = ", ".join(f"{node_name(model.reduced.system.dae, nodes[k])} {a[k]:.6g} vs {b[k]:.6g}" for k in bad[:5])
        raise StructuralError(f"{model.reduced.system.dae.model}: the run-time evaluation (cached factors) differs "
                              f"from the per-call solve at the start point: {names}")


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
