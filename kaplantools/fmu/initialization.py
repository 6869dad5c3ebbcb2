"""The initialisation problem: consistent initial values of every variable at the start time.

As in the Modelica specification (section 8.6), the unknowns are all
variables of the index-reduced system at ``t0`` -- states, their
derivatives, algebraic variables, dummy derivatives -- plus the parameters
with ``fixed=false``; the equations are the system's equations (the
differentiated ones included: they hold at ``t0`` too) plus

* ``v = start`` for every variable with ``fixed=true``,
* the ``initial equation`` sections (e.g. ``der(x) = 0`` for a steady start),
* the binding of a ``fixed=false`` parameter, which then is an initial equation.

The counts are checked structurally at build time with a maximum matching:

* an equation left over (over-determined, or consistent but redundant, start)
  is a :class:`InitializationError` naming the surplus conditions and their
  variables;
* an unknown left over (under-determined start) is completed as the
  specification says: states get ``fixed=true``, i.e. start at their
  ``start`` values, in model order, as many as the matching needs; the
  completion is reported as an :class:`UnderdeterminedStartWarning` naming them.

The square system is solved with Newton's method on the exact sparse
Jacobian (CasADi ``fast_newton``, code-generated), started from the states'
start values and the causal solution there (start values where that is not
finite), with each equation divided by the size of its terms at the default
solution so that the stopping test is relative.  The generated function also returns the
convergence measures of the run-time blocks (:func:`.blt._newton_check`) at Newton's result: every
equation's residual scaled by the size of its additive terms, and every unknown's scaled Newton step
``|s_j| / (1 + |z_j|)`` with ``s = J⁻¹ r`` (computed only where the residual is above round-off), so
that the FMU can refuse a start that did not converge -- with the tolerance rule of the blocks,
``max(rtol, 1e-10)`` -- and name the equation with the largest residual or the unknown with the
largest step.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .blt import BACKWARD_ERROR, CausalModel, scaled_residuals
from .discrete import discrete_start_values
from .errors import StructuralError
from .system import Node, node_name

# The build's check of the start at the default parameters: every equation's scaled residual
# (1 + the sum of its terms' magnitudes) below this.  The FMU applies the run-time blocks' rule instead
# (scaled residual and scaled Newton step within max(rtol, 1e-10): wrapper.c, solve_start).
CONVERGENCE_TOLERANCE = 1e-8
NEWTON_ITERATIONS = 100
# Newton stops when every row-scaled residual is below this (see _newton_function).
NEWTON_TOLERANCE = 1e-12


class InitializationError(StructuralError):
    """The start is over-determined or inconsistent, or Newton did not converge."""


class UnderdeterminedStartWarning(UserWarning):
    """Free states were given fixed start values to complete the initialisation."""


@dataclass(frozen=True)
class InitialProblem:
    # (t, u, p) -> (x0, p_free, residual): states, fixed=false parameters, scaled residuals.
    function: ca.Function
    equation_texts: list[str]
    free_parameters: list[int]  # positions in system.parameters
    completed: list[str]  # states that had to start at their start values
    # (t, u, p) -> Jacobian of the equations at Newton's start point, for diagnosing a singular start.
    jacobian_at_guess: ca.Function | None = None
    # (t, u, p) -> (x0, p_free, residual, step): the same plus each unknown's scaled Newton step; the
    # unknowns' Modelica names in that order.
    checked: ca.Function | None = None
    unknown_texts: list[str] = field(default_factory=list)

    def singular_equations(self, t: float, u: list[float], p: list[float], limit: int = 6) -> list[str]:
        """The equations that are numerically dependent at Newton's start point (empty if none)."""
        if self.jacobian_at_guess is None:
            return []
        jac = np.asarray(ca.DM(self.jacobian_at_guess(t, u, p)))
        if jac.size == 0 or not np.all(np.isfinite(jac)):
            return []
        left, sv, _ = np.linalg.svd(jac)
        if sv[-1] > 1e-12 * max(sv[0], 1.0):
            return []
        # A combination of rows that vanishes: the equations that contradict or repeat each other.
        weights = np.abs(left[:, -1])
        order = [i for i in np.argsort(-weights) if weights[i] > 1e-6][:limit]
        return [self.equation_texts[i] for i in order]


def _match(incidence: list[list[int]], n_unknowns: int) -> dict[int, int]:
    """Maximum matching equation -> unknown (augmenting paths)."""
    owner: dict[int, int] = {}

    def augment(e: int, seen: set[int]) -> bool:
        for v in incidence[e]:
            if v in seen:
                continue
            seen.add(v)
            if v not in owner or augment(owner[v], seen):
                owner[v] = e
                return True
        return False

    for e in range(len(incidence)):
        augment(e, set())
    return {e: v for v, e in owner.items()}


def initial_problem(model: CausalModel, name: str, warn: bool = True) -> InitialProblem:
    reduced = model.reduced
    system = reduced.system
    dae = system.dae
    nodes: list[Node] = list(reduced.states) + list(reduced.unknowns)
    free = [k for k, info in enumerate(system.parameters) if info.free]
    free_syms = [system.p_sym[system.parameters[k].variable.index] for k in free]
    unknown_syms = [system.node_sym[n] for n in nodes] + free_syms
    position = {s.name(): j for j, s in enumerate(unknown_syms)}

    equations: list[ca.SX] = list(reduced.equations)
    texts = [_system_text(reduced, e) for e in range(len(equations))]
    n_model = len(equations)
    for n in nodes:
        var = dae.variables[n[0]]
        if n[1] == 0 and var.fixed:
            equations.append(system.node_sym[n] - system.start[n[0]])
            texts.append(f"{var.name} = {_start_text(system, n[0])} (fixed start value)")
    equations += system.initial_equations
    texts += [f"initial equation {t}" for t in system.initial_texts]

    def incidence_of(eq: ca.SX) -> list[int]:
        return sorted({position[s.name()] for s in ca.symvar(eq) if s.name() in position})

    incidence = [incidence_of(e) for e in equations]
    match = _match(incidence, len(unknown_syms))
    surplus = [e for e in range(len(equations)) if e not in match]
    if surplus:
        raise InitializationError(_overdetermined_message(dae.model, surplus, incidence, match, texts, n_model,
                                                          unknown_syms))
    completed: list[str] = []
    if len(match) < len(unknown_syms):
        for k, s in enumerate(reduced.states):
            if s[1] != 0 or dae.variables[s[0]].fixed:
                continue
            trial = incidence + [[position[system.node_sym[s].name()]]]
            trial_match = _match(trial, len(unknown_syms))
            if len(trial_match) > len(match):
                incidence, match = trial, trial_match
                equations.append(system.node_sym[s] - system.start[s[0]])
                texts.append(f"{node_name(dae, s)} = {_start_text(system, s[0])} (start value, completing the start)")
                completed.append(node_name(dae, s))
            if len(match) == len(unknown_syms):
                break
        if len(match) < len(unknown_syms):
            matched = set(match.values())
            missing = [unknown_syms[j].name() for j in range(len(unknown_syms)) if j not in matched]
            raise InitializationError(
                f"{dae.model}: the start is under-determined and fixing states at their start values cannot "
                f"complete it: nothing determines {', '.join(missing)}"
            )
        if warn:
            warnings.warn(
                f"{dae.model}: the initial equations and fixed start values leave {len(completed)} state(s) free; "
                f"they start at their start values (Modelica 8.6): {', '.join(completed)}",
                UnderdeterminedStartWarning,
                stacklevel=3,
            )
    function, jacobian_at_guess, checked = _newton_function(model, name, nodes, free, unknown_syms, equations)
    unknown_texts = [node_name(dae, n) for n in nodes] + [system.parameters[k].variable.name for k in free]
    return InitialProblem(function=function, equation_texts=texts, free_parameters=free, completed=completed,
                          jacobian_at_guess=jacobian_at_guess, checked=checked, unknown_texts=unknown_texts)


def initial_state_function(model: CausalModel, name: str) -> ca.Function:
    """``name(t, u, p) -> x0``: the initial states of :func:`initial_problem`, without warnings."""
    f = initial_problem(model, f"{name}_problem", warn=False).function
    t, u, p = model.t, model.u, model.p
    return ca.Function(name, [t, u, p], [f(t, u, p)[0]], ["t", "u", "p"], ["x0"])


def _newton_function(model: CausalModel, name: str, nodes: list[Node], free: list[int],
                     unknown_syms: list[ca.SX], equations: list[ca.SX]
                     ) -> tuple[ca.Function, ca.Function, ca.Function]:
    system = model.reduced.system
    inputs = system.known_symbols()  # FMU inputs, then the discrete variables
    u_syms = [s for _, s, _, _ in inputs]
    p_syms = list(system.p_sym.values())
    nx = len(model.reduced.states)
    n_nodes = len(nodes)
    node_syms = unknown_syms[:n_nodes]
    # Free parameters appear both as unknowns and in p; as unknowns they get their own symbols.
    free_new = [ca.SX.sym(f"init_{unknown_syms[n_nodes + j].name()}") for j in range(len(free))]
    g_sx = ca.vertcat(*equations)
    if free:
        g_sx = ca.substitute([g_sx], unknown_syms[n_nodes:], free_new)[0]
    z_sx = ca.vertcat(*node_syms, *free_new)
    t_sx = system.time
    u_sx = ca.vertcat(*u_syms) if u_syms else ca.SX(0, 1)
    p_sx = ca.vertcat(*p_syms) if p_syms else ca.SX(0, 1)
    f_res = ca.Function(f"{name}_equations", [z_sx, t_sx, u_sx, p_sx], [g_sx])
    start_sx = ca.vertcat(*[system.start[n[0]] if n[1] == 0 else ca.SX(0.0) for n in nodes]) if nodes else ca.SX(0, 1)
    f_guess = ca.Function(f"{name}_guess", [p_sx], [start_sx])

    # Parameters with the free ones replaced by unknowns, and the bindings that depend on them recomputed.
    ind = [k for k, info in enumerate(system.parameters) if info.independent]
    ind_syms = ca.vertcat(*[p_syms[k] for k in ind]) if ind else ca.SX(0, 1)
    f_param = ca.Function(f"{name}_param", [ind_syms], [ca.vertcat(*[p.expression for p in system.parameters])
                                                       if system.parameters else ca.SX(0, 1)])
    # The residual as one SX function, so that its Jacobian (Newton's and the
    # residual scaling's) is a compact sparse SX expression rather than MX forward AD.
    n_u, n_p = model.u.numel(), model.p.numel()
    z_s = ca.SX.sym("z", len(unknown_syms))
    prm_s = ca.SX.sym("prm", 1 + n_u + n_p)
    p_s = prm_s[1 + n_u :]
    if free:
        p_ind = [p_s[k] for k in ind]
        for j, k in enumerate(free):
            p_ind[ind.index(k)] = z_s[n_nodes + j]
        p_s = f_param(ca.vertcat(*p_ind))
    r_s = f_res(z_s, prm_s[0], prm_s[1 : 1 + n_u], p_s)
    t, u, p = model.t, model.u, model.p
    # Newton starts from the start values of the states and, for every other
    # variable, its value in the causal solution at those states (start values
    # alone are often singular guesses: an algebraic factor k = 0 in Q = k*w),
    # falling back on its start value where that is not finite.
    starts = f_guess(p)
    x_start = starts[:nx] if nx else ca.MX(0, 1)
    causal = ca.Function(f"{name}_causal", [t, model.x, u, p],
                         [ca.vertcat(*[model.values[n] for n in nodes[nx:]]) if n_nodes > nx else ca.MX(0, 1)])
    others = causal(t, x_start, u, p)
    others = ca.if_else(ca.fabs(others) < ca.inf, others, starts[nx:]) if n_nodes > nx else others
    guess = ca.vertcat(x_start, others, *[p[k] for k in free])
    params = ca.vertcat(t, u, p)
    jac_s = ca.jacobian(r_s, z_s)
    g_jac_unscaled = ca.Function(f"{name}_unscaled_jacobian", [z_s, prm_s], [jac_s])
    # The run-time blocks' measures (blt._newton_check): residuals scaled by their additive terms.
    measure = ca.Function(f"{name}_measure", [z_s, prm_s], [scaled_residuals(r_s)])
    newton = ca.Function(f"{name}_newton_step", [z_s, prm_s], [jac_s, r_s])

    def solve(row_scale: ca.DM) -> tuple[ca.MX, ca.MX]:
        """Newton on the equations divided by ``row_scale``; the solution and the scaled residuals."""
        inv = ca.DM(1.0 / np.asarray(row_scale).ravel()) if r_s.numel() else ca.DM(0, 1)
        g = ca.Function(f"{name}_residual", [z_s, prm_s], [r_s * inv])
        g_jac = ca.Function(f"{name}_jacobian", [z_s, prm_s], [ca.mtimes(ca.diag(inv), jac_s), r_s * inv])
        rf = ca.rootfinder(f"{name}_newton", "fast_newton", g,
                           {"abstol": NEWTON_TOLERANCE, "abstolStep": 1e-15, "max_iter": NEWTON_ITERATIONS,
                            "error_on_fail": False, "jacobian_function": g_jac})
        z_sol = rf(guess, params)
        return z_sol, measure(z_sol, params)

    # Rows scaled by the size of their terms at the default solution: Newton's
    # absolute tolerance then acts relatively, so it stops after a few iterations
    # instead of running into round-off on equations of pressures (~1e5 Pa).
    z_sol, _ = solve(ca.DM.ones(r_s.numel()))
    f_default = ca.Function(f"{name}_default", [t, u, p], [z_sol, g_jac_unscaled(z_sol, params)])
    z0, jac0 = f_default(0.0, _default_inputs(system), [info.default for info in system.parameters])
    with np.errstate(invalid="ignore", over="ignore"):
        row_scale = 1.0 + dense_abs(ca.DM(jac0)) @ np.abs(np.asarray(ca.DM(z0)).ravel())
    row_scale = np.where(np.isfinite(row_scale), row_scale, 1.0)
    z_sol, scaled = solve(ca.DM(row_scale))
    x0 = z_sol[:nx] if nx else ca.MX(0, 1)
    p_free = z_sol[n_nodes:] if free else ca.MX(0, 1)
    jacobian_at_guess = ca.Function(f"{name}_jacobian_at_guess", [t, u, p], [g_jac_unscaled(guess, params)])
    n_z = z_s.numel()
    if n_z:
        # The scaled Newton step at the result, where the residual is above round-off (as in the blocks:
        # below it a large step measures the system's condition, not a failed iteration).
        jac_sol, r_sol = newton(z_sol, params)
        step = ca.fabs(ca.solve(jac_sol, r_sol, "qr")) / (1.0 + ca.fabs(z_sol))
        step = ca.if_else(ca.mmax(scaled) > BACKWARD_ERROR, step, ca.MX.zeros(n_z, 1), True)
    else:
        step = ca.MX(0, 1)
    outs = ["x0", "p_free", "residual"]
    return (ca.Function(name, [t, u, p], [x0, p_free, scaled], ["t", "u", "p"], outs),
            jacobian_at_guess,
            ca.Function(name, [t, u, p], [x0, p_free, scaled, step], ["t", "u", "p"], [*outs, "step"]))


def dense_abs(matrix: ca.DM) -> np.ndarray:
    """|matrix| as a dense array, filled from its nonzeros.

    ``np.asarray`` of a DM goes through a Python list of every element, zeros included: at WaterHammer
    N = 640 (3 256 unknowns, three start problems per build) that was some 40 s of a profiled build. The
    dense product that follows is kept as it was, so that the row scales are the same to the bit.
    """
    dense = np.zeros(matrix.shape)
    rows, cols = matrix.sparsity().get_triplet()
    dense[np.asarray(rows, dtype=np.intp), np.asarray(cols, dtype=np.intp)] = np.abs(np.asarray(matrix.nonzeros()))
    return dense


def _default_inputs(system) -> list[float]:
    """Inputs at their start values (derivative inputs 0) at the default parameters, then the discrete starts."""

    p_syms = list(system.p_sym.values())
    values = [p.default for p in system.parameters]
    out = []
    for _, _, var, order in system.input_symbols():
        if order:
            out.append(0.0)
            continue
        e = system.start[var.index]
        e = ca.substitute([e], p_syms, values)[0] if p_syms else e
        rest = ca.symvar(e)
        e = ca.substitute([e], rest, [0.0] * len(rest))[0] if rest else e
        out.append(float(ca.evalf(e)))
    return out + discrete_start_values(system)


def _system_text(reduced, e: int) -> str:
    system = reduced.system
    dae = system.dae
    if e < len(dae.residuals):
        from .render import render_equation

        return render_equation(dae, dae.residuals[e])
    text = str(reduced.equations[e])
    if len(text) > 240:
        text = text[:240] + "..."
    return f"{text} = 0 (differentiated for index reduction)"


def _start_text(system, index: int) -> str:
    from .render import render_node

    var = system.dae.variables[index]
    return render_node(system.dae, var.start) if var.start is not None else "0"


def _overdetermined_message(model: str, surplus: list[int], incidence: list[list[int]], match: dict[int, int],
                            texts: list[str], n_model: int, unknown_syms: list[ca.SX]) -> str:
    """Name the conditions of the over-determined part (Dulmage-Mendelsohn: reachable by alternating paths)."""
    eq_of = {v: e for e, v in match.items()}
    seen_eq, seen_var = set(surplus), set()
    queue = list(surplus)
    while queue:
        e = queue.pop()
        for v in incidence[e]:
            if v not in seen_var:
                seen_var.add(v)
                if v in eq_of and eq_of[v] not in seen_eq:
                    seen_eq.add(eq_of[v])
                    queue.append(eq_of[v])
    conditions = [texts[e] for e in sorted(seen_eq) if e >= n_model]
    model_eqs = [texts[e] for e in sorted(seen_eq) if e < n_model]
    variables = sorted({unknown_syms[v].name() for e in seen_eq if e >= n_model for v in incidence[e]})
    text = (f"{model}: the start is over-determined: {len(surplus)} condition(s) too many for the variables "
            f"{', '.join(variables)}; the conflicting conditions are: " + "; ".join(conditions))
    if model_eqs:
        shown = model_eqs[:6]
        text += "; with the model equations: " + "; ".join(shown) + (" ..." if len(model_eqs) > len(shown) else "")
    return text
