"""Exact derivatives of a causalised model, generated with CasADi.

* ``<id>_jac(t, x, u, p) -> (J, dfdt)`` -- the dense state Jacobian ``df/dx``
  (column-major, as the C wrapper's LU factorisation reads it) and ``df/dt``;
  the Rosenbrock integrator of Co-Simulation uses both.
* ``<id>_dd(t, x, u, p, dx, du) -> (dxdot, dw)`` -- the forward (Jacobian-vector)
  product of the derivatives and of every other computed variable along a seed
  on the states and inputs; ``fmi2GetDirectionalDerivative`` picks the requested
  unknowns from it.

:func:`dependencies` gives the structural sparsity of the same map, for the
``dependencies`` attributes of ``ModelStructure``: a listed known may still
have a zero derivative at some point, an unlisted one never has.
"""
from __future__ import annotations

import casadi as ca

from .blt import CausalModel
from .layout import FmuLayout


def _others(model: CausalModel, layout: FmuLayout) -> ca.MX:
    return ca.vertcat(*[model.values[n] for n in layout.other_nodes]) if layout.other_nodes else ca.MX(0, 1)


def jacobian_functions(model: CausalModel, layout: FmuLayout, prefix: str) -> list[ca.Function]:
    xdot = model.state_derivatives()
    ins = [model.t, model.x, model.u, model.p]
    names = ["t", "x", "u", "p"]
    f_jac = ca.Function(f"{prefix}_jac", ins, [ca.jacobian(xdot, model.x), ca.jacobian(xdot, model.t)],
                        names, ["J", "dfdt"])
    seed_x = ca.MX.sym("dx", model.x.shape[0])
    seed_u = ca.MX.sym("du", model.u.shape[0])
    out = ca.vertcat(xdot, _others(model, layout))
    # Two products rather than one Jacobian: the generated code stays linear in the model size.
    d_out = ca.jtimes(out, model.x, seed_x) if model.x.shape[0] else ca.MX.zeros(out.shape[0], 1)
    if model.u.shape[0]:
        d_out = d_out + ca.jtimes(out, model.u, seed_u)
    nx = layout.n_states
    f_dd = ca.Function(f"{prefix}_dd", [*ins, seed_x, seed_u], [d_out[:nx], d_out[nx:]],
                       [*names, "dx", "du"], ["dxdot", "dw"])
    return [f_jac, f_dd]


def dependencies(model: CausalModel, layout: FmuLayout) -> dict[int, list[int]]:
    """Value reference of each derivative and other variable -> value references of the states and inputs it depends on."""
    xdot = model.state_derivatives()
    out = ca.vertcat(xdot, _others(model, layout))
    # Knowns are the states and the FMU inputs; the discrete variables at the end of u are
    # neither (they change at events only) and are not listed.
    nx, nu = layout.n_states, layout.n_inputs - layout.n_discrete
    known = ca.vertcat(model.x, model.u[:nu]) if nu else model.x
    known_vrs = list(range(nx)) + [layout.off_input + k for k in range(nu)]
    unknown_vrs = [layout.off_der + k for k in range(nx)] + [layout.off_other + k for k in range(layout.n_other)]
    if out.shape[0] == 0 or known.shape[0] == 0:
        return {vr: [] for vr in unknown_vrs}
    sp = ca.jacobian_sparsity(out, known)
    rows: dict[int, list[int]] = {vr: [] for vr in unknown_vrs}
    for r, cidx in zip(*sp.get_triplet()):
        rows[unknown_vrs[r]].append(known_vrs[cidx])
    return {vr: sorted(v) for vr, v in rows.items()}
