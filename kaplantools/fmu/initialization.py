"""Initial states from ``start``/``fixed`` attributes (initial equations are not supported).

A state whose variable has ``fixed=true`` starts at its start value.  After
index reduction some fixed variables are no longer states (e.g. a level ``h``
when the reservoir mass ``m = rho*A*h`` is the state); each of them gives one
condition ``var(t0, x0, u0, p) = start`` that determines one state without a
fixed start.  Those states are solved for with Newton's method
(``fast_newton``, code-generated); the remaining free states use their start
values.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .blt import CausalModel
from .errors import StructuralError
from .system import Node, node_name


def _mx_of_parameters(model: CausalModel, expr: ca.SX) -> ca.MX:
    """An SX expression of parameter symbols as MX in the model's ``p``; others are 0."""
    system = model.reduced.system
    p_syms = list(system.p_sym.values())
    rest = [s for s in ca.symvar(expr) if not any(s.name() == q.name() for q in p_syms)]
    if rest:
        expr = ca.substitute([expr], rest, [0.0] * len(rest))[0]
    if not p_syms:
        return ca.MX(ca.evalf(expr))
    f = ca.Function("start_expr", [ca.vertcat(*p_syms)], [expr])
    return f(model.p)


def initial_state_function(model: CausalModel, name: str) -> ca.Function:
    """``name(t, u, p) -> x0``."""
    reduced = model.reduced
    system = reduced.system
    dae = system.dae
    states = reduced.states
    starts = [
        _mx_of_parameters(model, system.start[s[0]]) if s[1] == 0 else ca.MX(0.0) for s in states
    ]
    fixed_state = [s[1] == 0 and bool(dae.variables[s[0]].fixed) for s in states]
    conditions: list[Node] = [
        n for n in reduced.unknowns if n[1] == 0 and bool(dae.variables[n[0]].fixed)
    ]
    free = [k for k, f in enumerate(fixed_state) if not f]
    x0 = ca.vertcat(*starts) if starts else ca.MX(0, 1)
    if not conditions:
        return ca.Function(name, [model.t, model.u, model.p], [x0], ["t", "u", "p"], ["x0"])
    if len(conditions) > len(free):
        raise StructuralError(
            f"{dae.model}: more fixed start values than states to satisfy them; over-determined: "
            + ", ".join(node_name(dae, n) for n in conditions)
        )
    residual = ca.vertcat(*[model.values[n] for n in conditions]) - ca.vertcat(
        *[_mx_of_parameters(model, system.start[n[0]]) for n in conditions]
    )
    solve_for = _choose_states(residual, model.x, free, len(conditions), dae.model)
    n_x, n_u, n_p = model.x.numel(), model.u.numel(), model.p.numel()
    others = [k for k in range(n_x) if k not in solve_for]
    # Newton needs (unknowns, parameters) as two purely symbolic arguments:
    # slice one parameter vector into time, inputs, parameters and the other states.
    f_res = ca.Function(f"{name}_conditions", [model.t, model.x, model.u, model.p], [residual])
    z = ca.MX.sym("z", len(solve_for))
    prm = ca.MX.sym("prm", 1 + n_u + n_p + len(others))
    x_full: list[ca.MX] = [ca.MX(0.0)] * n_x
    for j, k in enumerate(solve_for):
        x_full[k] = z[j]
    for j, k in enumerate(others):
        x_full[k] = prm[1 + n_u + n_p + j]
    g_expr = f_res(prm[0], ca.vertcat(*x_full), prm[1 : 1 + n_u], prm[1 + n_u : 1 + n_u + n_p])
    g = ca.Function(f"{name}_residual", [z, prm], [g_expr])
    rf = ca.rootfinder(f"{name}_newton", "fast_newton", g, {"abstol": 1e-10, "max_iter": 50})
    z_guess = ca.vertcat(*[starts[k] for k in solve_for])
    z_sol = rf(z_guess, ca.vertcat(model.t, model.u, model.p, *[starts[k] for k in others]))
    x_out = list(starts)
    for j, k in enumerate(solve_for):
        x_out[k] = z_sol[j]
    return ca.Function(name, [model.t, model.u, model.p], [ca.vertcat(*x_out)], ["t", "u", "p"], ["x0"])


def _choose_states(residual: ca.MX, x: ca.MX, free: list[int], count: int, model: str) -> list[int]:
    """Free states that the conditions determine: generic rank of d residual / d x."""
    pattern = np.array(ca.DM(ca.jacobian(residual, x).sparsity(), 1)) != 0
    rng = np.random.default_rng(54321)
    num = np.where(pattern, rng.uniform(0.5, 2.0, pattern.shape), 0.0)
    chosen: list[int] = []
    for k in free:
        trial = chosen + [k]
        if np.linalg.matrix_rank(num[:, trial]) == len(trial):
            chosen = trial
        if len(chosen) == count:
            return chosen
    raise StructuralError(f"{model}: the fixed start values cannot be met by the free states")
