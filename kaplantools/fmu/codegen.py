"""CasADi functions of a causalised model and their C code, plus the wrapper's data header.

Generated functions (prefixed with the model identifier):

* ``<id>_param(p_independent) -> (p_all, z0)`` -- dependent parameter bindings, and the start values
  of the nonlinear blocks' unknowns: where their Newton iterations start after a parameter change
* ``<id>_factor(t, x, u, p_all) -> cache`` -- the factors of the linear blocks whose matrix does not
  depend on time (:mod:`.blt`), for the parameters and the key states/inputs at hand
* ``<id>_start(t, u, p_all) -> (x0, p_free, residual)`` -- the initialisation problem solved by
  Newton (:mod:`.initialization`): initial states, fixed=false parameters, scaled residuals and
  scaled Newton steps
* ``<id>_eval(t, x, u, p) -> (xdot, others, z, checks)`` -- derivatives, every other variable, the
  solution of the nonlinear blocks (the next evaluation's warm start) and the convergence measures
  of the blocks that can fail (:func:`.blt._newton_check`, :func:`.blt._finite_check`), which the
  wrapper compares with the tolerance of the experiment
* ``<id>_assert(t, x, u, p_all) -> (failed, message_values)`` -- assert guards and String() arguments
* ``<id>_passert(p_all) -> (failed, message_values)`` -- the asserts whose condition and message read
  parameters only (the others' entries are 0), checked before the start is solved
* ``<id>_events(t, x, u, p_all) -> (z, checks)`` -- event indicators (lhs - rhs of the model's relations)
  and the convergence measures of the blocks they were computed on
* ``<id>_checks(t, x, u, p) -> checks`` -- the convergence measures alone: the wrapper evaluates them
  before every other function that solves the blocks (asserts, discrete update, derivatives), at the
  same point and from the same warm start, so that those functions never use a block that did not solve;
  ``<id>_dchecks`` the same on the plain model where the derivatives solve on it (see below)
* ``<id>_update(t, x, u, p_all, pre_d, pre_c, ticks, init) -> (d, x_new, c, terminate)`` -- one event
  iteration of the discrete equations (:mod:`.discrete`)
* ``<id>_scales(t, x, u, p_all) -> s`` -- hysteresis scale of the event indicators of stored relations
* ``<id>_dstart(p_all) -> d0`` -- start values of the discrete variables

``u`` is the FMU inputs followed by the discrete variables.  ``p`` is the parameters followed
by the cache and the warm start (``p_all`` alone for ``_start``, ``_dstart`` and ``_factor``): the
wrapper keeps the cache current before every call (:mod:`.blt`).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca

from .blt import CHECK_WIDTH, CausalModel
from .discrete import (RELATION_HYSTERESIS, discrete_start_function, discrete_start_values, discrete_update_function,
                       indicator_hysteresis, indicator_scale_function)
from .initialization import initial_problem
from .jacobian import jacobian_functions
from .layout import FmuLayout

WRAPPER_TEMPLATE = Path(__file__).with_name("wrapper.c")
STIFF_TEMPLATE = Path(__file__).with_name("rosenbrock.inc")


#: gcc's optimisation level of the functions an FMU calls once per run (parameters, start values, parameter
#: asserts, discrete start values): their code is as large as the evaluation's (the start problem's
#: Jacobian is the largest function of all), and -O2 took 6x the time of -O0 on it, for a call per run.
#: On x86-64 every level does the same IEEE double operations (SSE2, no contraction into FMA without
#: -march), so the values do not depend on it (tests/test_fmu_build_scale.py).
ONCE_PER_RUN_OPTIMIZATION = "-O0"
#: The functions of every step (evaluation, asserts, events, Jacobian, directional derivatives): -O2 without
#: the passes whose time grows faster than the function on this straight-line code (CasADi has already
#: eliminated its common subexpressions, and every value is stored once): partial redundancy elimination
#: (tree PRE, RTL GCSE), dead store elimination (tree, RTL), and value numbering's alias walk capped at 100
#: queries per access. Measured with gcc 12 -ftime-report on WaterHammer's evaluation file, N = 80 to 320:
#: -O2 2.15 -> 13.8 s (log-log slope 1.33), this set 1.77 -> 8.1 s (1.10). None of them changes a floating-point
#: operation (no -ffast-math, no FMA contraction without -march): the values are the same to the bit
#: (tests/test_fmu_build_scale.py).
RUN_TIME_OPTIMIZATION = ("-O2 -fno-tree-pre -fno-gcse -fno-tree-dse -fno-dse "
                         "--param=sccvn-max-alias-queries-per-access=100")
#: The derivatives (Jacobian, directional derivatives) at -O0 where their C file is larger than
#: LARGE_DERIVATIVES_BYTES. Only Co-Simulation's Rosenbrock method (once per step, next to an LU of the n x n
#: Jacobian) and fmi2GetDirectionalDerivative call them; the sweep loops' CVODE takes difference quotients.
#: On WaterHammer N = 640 (2.5 MB of C) gcc took 29.7 s and 0.62 GB with the run-time options, 2.1 s and
#: 0.19 GB at -O0; the values are the same to the bit (tests/test_fmu_build_scale.py). Below the size the
#: file is cheap to compile and a small model's Jacobian is a larger part of a Rosenbrock step.
LARGE_DERIVATIVES_OPTIMIZATION = "-O0"
#: WaterHammer's derivative file has 0.33 MB at N = 80, 1.25 MB at N = 320.
LARGE_DERIVATIVES_BYTES = 1_000_000


@dataclass(frozen=True)
class GeneratedSources:
    files: list[Path]
    c_files: list[Path]
    # gcc's -O option of each C file (by name); compiled in parallel, one process per file.
    optimization: dict[str, str] = field(default_factory=dict)

    def optimization_of(self, c_file: Path) -> str:
        return self.optimization.get(c_file.name, RUN_TIME_OPTIMIZATION)


def model_functions(model: CausalModel, layout: FmuLayout, prefix: str) -> list[ca.Function]:
    system = model.reduced.system
    # The start, once per run, solves on the plain model; every run-time function reads the cache.
    plain, model = model, model.for_evaluation()
    ind_syms = [system.p_sym[system.parameters[k].variable.index] for k in layout.independent]
    p_ind = ca.vertcat(*ind_syms) if ind_syms else ca.SX(0, 1)
    p_exprs = ca.vertcat(*[p.expression for p in system.parameters]) if system.parameters else ca.SX(0, 1)
    f_param = ca.Function(f"{prefix}_param", [p_ind], [p_exprs, _newton_start(plain, p_exprs, ind_syms)],
                          ["p_ind"], ["p", "z0"])
    f_factor = ca.Function(f"{prefix}_factor", [plain.t, plain.x, plain.u, plain.p], [plain.cache],
                           ["t", "x", "u", "p"], ["cache"])

    f_start = initial_problem(plain, f"{prefix}_start", warn=False).checked

    ins = [model.t, model.x, model.u, model.p]
    f_eval = _eval_function(model, plain, layout, f"{prefix}_eval")
    # Same outputs with the cached blocks solved on the spot, for keys that move on every call.
    f_direct = _eval_function(plain.direct, plain, layout, f"{prefix}_eval_direct") if plain.direct else None

    failed = model.substitute_mx([a.failed for a in system.asserts])
    values = model.substitute_mx([v for a in system.asserts for v in a.values])
    f_assert = ca.Function(
        f"{prefix}_assert",
        ins,
        [ca.vertcat(*failed) if failed else ca.MX(0, 1), ca.vertcat(*values) if values else ca.MX(0, 1)],
        ["t", "x", "u", "p"],
        ["failed", "values"],
    )
    f_passert = parameter_assert_function(system, f"{prefix}_passert")
    events = model.substitute_mx(system.event_indicators)
    # The checks share the indicators' block solves (one graph): the indicators are evaluated on every
    # integrator step, so they are not solved twice.
    f_events = ca.Function(f"{prefix}_events", ins, [ca.vertcat(*events) if events else ca.MX(0, 1), model.checks],
                           ["t", "x", "u", "p"], ["z", "checks"])
    f_checks = ca.Function(f"{prefix}_checks", ins, [model.checks], ["t", "x", "u", "p"], ["checks"])
    f_update = discrete_update_function(model, f"{prefix}_update")
    f_scales = indicator_scale_function(model, f"{prefix}_scales")
    f_dstart = discrete_start_function(plain, f"{prefix}_dstart")
    # Generated C writes only structural non-zeros; the wrapper expects dense vectors.
    f_dchecks = None
    if plain.cache_key_x or plain.cache_key_u:
        # The cache depends on states or inputs: the derivatives must see that dependence, so they
        # factorise on every call (the plain model) and ignore the cache part of p.
        f_jac, f_dd = (_on_extended_p(f, plain.n_extra) for f in jacobian_functions(plain, layout, prefix))
        # Their blocks are the plain model's (Newton from the start values): checked on it.
        f_dchecks = _on_extended_p(ca.Function(f"{prefix}_dchecks", [plain.t, plain.x, plain.u, plain.p],
                                               [plain.checks], ["t", "x", "u", "p"], ["checks"]), plain.n_extra)
    else:
        f_jac, f_dd = jacobian_functions(model, layout, prefix)
    # In the order of write_sources' C files: once per run, then every step, then the derivatives.
    once = (f_param, f_start, f_passert, f_dstart)
    steps = (f_factor, f_eval, *([f_direct] if f_direct else []), f_assert, f_events, f_checks,
             *([f_dchecks] if f_dchecks else []), f_update, f_scales)
    return [_dense(f) for f in (*once, *steps, f_jac, f_dd)]


#: write_sources' C files: (suffix of the file name, number of model_functions in it, gcc -O option).
DERIVATIVES_SUFFIX = "_casadi_deriv"


def _source_groups(n_functions: int) -> list[tuple[str, int, str]]:
    return [("_casadi_init", 4, ONCE_PER_RUN_OPTIMIZATION), ("_casadi", n_functions - 6, RUN_TIME_OPTIMIZATION),
            (DERIVATIVES_SUFFIX, 2, RUN_TIME_OPTIMIZATION)]


def parameter_assert_function(system, name: str) -> ca.Function:
    """The asserts of parameters alone, as functions of every parameter (the FMU's ``p_all``).

    They are evaluated after the parameters are computed and before the start problem is solved,
    so that a bad parameter is reported by its component's own assert rather than by an equation
    of the start that its value left without a solution.  An assert that also reads a variable
    gets 0 (not failed) here: it is checked with the others once the start is solved.
    """
    p_syms = list(system.p_sym.values())
    p_vec = ca.vertcat(*p_syms) if p_syms else ca.SX(0, 1)
    names = {s.name() for s in p_syms}

    def parameters_only(e: ca.SX) -> bool:
        return all(v.name() in names for v in ca.symvar(e))

    failed, values = [], []
    for a in system.asserts:
        only = parameters_only(a.failed) and all(parameters_only(v) for v in a.values)
        failed.append(a.failed if only else ca.SX(0.0))
        values += [v if only else ca.SX(0.0) for v in a.values]
    return ca.Function(name, [p_vec], [ca.vertcat(*failed) if failed else ca.SX(0, 1),
                                       ca.vertcat(*values) if values else ca.SX(0, 1)], ["p"], ["failed", "values"])


def _eval_function(view: CausalModel, plain: CausalModel, layout: FmuLayout, name: str) -> ca.Function:
    others = ca.vertcat(*[view.values[n] for n in layout.other_nodes]) if layout.other_nodes else ca.MX(0, 1)
    warm = ca.vertcat(*[view.values[n] for n in plain.warm_nodes]) if plain.warm_nodes else ca.MX(0, 1)
    return ca.Function(name, [view.t, view.x, view.u, view.p], [view.state_derivatives(), others, warm, view.checks],
                       ["t", "x", "u", "p"], ["xdot", "w", "z", "checks"])


#: Characters of a block's equations in the wrapper's failure message (the message buffer holds 4096).
MAX_BLOCK_TEXT = 1500


#: Characters of one equation in a block's message.
MAX_EQUATION_TEXT = 300


def _equation_text(eq: ca.SX) -> str:
    """``lhs = rhs`` of a residual ``lhs - rhs`` of the index-reduced system, in its symbols' Modelica names.

    The symbolic form is the one solved (after expansion of arrays and loops and after index reduction),
    so each text is exactly one scalar equation of the block; shared subexpressions print as ``@k``.
    """
    text = f"{eq.dep(0)} = {eq.dep(1)}" if eq.is_op(ca.OP_SUB) else f"{eq} = 0"
    return text if len(text) <= MAX_EQUATION_TEXT else text[:MAX_EQUATION_TEXT] + "..."


def block_texts(model: CausalModel) -> tuple[list[str], list[int]]:
    """For each checked block: its unknowns and equations in Modelica names, and 1 if it is nonlinear."""
    from .system import node_name

    reduced = model.reduced
    texts, newton = [], []
    for b in model.checked_blocks:
        block = model.blocks[b]
        unknowns = ", ".join(node_name(reduced.system.dae, n) for n in block.unknowns)
        equations = "; ".join(_equation_text(reduced.equations[e]) for e in block.equations)
        text = f"block {b + 1} of {len(model.blocks)} (unknowns {unknowns}; equations {equations})"
        if len(text) > MAX_BLOCK_TEXT:
            text = text[:MAX_BLOCK_TEXT] + "...)"
        texts.append(text)
        newton.append(0 if block.linear else 1)
    return texts, newton


def _newton_start(model: CausalModel, p_exprs: ca.SX, ind_syms: list[ca.SX]) -> ca.SX:
    """Start values of the nonlinear blocks' unknowns in terms of the independent parameters.

    As the plain model's Newton start (build._unknown_guess): a derivative starts at 0, and a
    start value that names something other than a parameter counts it as 0.
    """
    system = model.reduced.system
    if not model.warm_nodes:
        return ca.SX(0, 1)
    starts = ca.vertcat(*[system.start[n[0]] if n[1] == 0 else ca.SX(0.0) for n in model.warm_nodes])
    p_syms = list(system.p_sym.values())
    if p_syms:
        starts = ca.substitute([starts], p_syms, [p_exprs[k] for k in range(len(p_syms))])[0]
    names = {s.name() for s in ind_syms}
    rest = [v for v in ca.symvar(starts) if v.name() not in names]
    return ca.substitute([starts], rest, [ca.SX(0.0)] * len(rest))[0] if rest else starts


def _on_extended_p(f: ca.Function, n_extra: int) -> ca.Function:
    """``f`` with its ``p`` input (the fourth) extended by ``n_extra`` entries that it ignores."""
    ins = [ca.MX.sym(f.name_in(i), f.size1_in(i), f.size2_in(i)) for i in range(f.n_in())]
    n_p = f.size1_in(3)
    ins[3] = ca.MX.sym("p", n_p + n_extra)
    args = list(ins)
    args[3] = ins[3][:n_p] if n_p else ca.MX(0, 1)
    outs = f.call(args)
    return ca.Function(f.name(), ins, outs, f.name_in(), f.name_out())


def _dense(f: ca.Function) -> ca.Function:
    if all(f.sparsity_out(i).is_dense() for i in range(f.n_out())) and all(
        f.sparsity_in(i).is_dense() for i in range(f.n_in())
    ):
        return f
    ins = [ca.MX.sym(f.name_in(i), f.size1_in(i), f.size2_in(i)) for i in range(f.n_in())]
    outs = f(*ins)
    outs = [outs] if isinstance(outs, ca.MX) else list(outs)
    return ca.Function(f.name(), ins, [ca.densify(o) for o in outs], f.name_in(), f.name_out())


def _c_string(text: str) -> str:
    return json.dumps(text, ensure_ascii=True)


def _c_array(ctype: str, name: str, values: list[str]) -> str:
    items = values if values else ["0"]  # C forbids empty arrays
    return f"static const {ctype} {name}[{len(items)}] = {{{', '.join(items)}}};\n"


def write_sources(model: CausalModel, layout: FmuLayout, identifier: str, guid: str, out_dir: Path,
                  tolerance: float = 1e-6) -> GeneratedSources:
    """Sources of the FMU; ``tolerance`` is the Co-Simulation integrator's default relative tolerance."""
    out_dir.mkdir(parents=True, exist_ok=True)
    functions = model_functions(model, layout, identifier)
    # One C file per group, compiled in parallel, each at the -O level its calls are worth.
    c_names, h_names, optimization = [], [], {}
    offset = 0
    for suffix, count, level in _source_groups(len(functions)):
        name = f"{identifier}{suffix}.c"
        gen = ca.CodeGenerator(name, {"with_header": True, "casadi_real": "double"})
        for f in functions[offset: offset + count]:
            gen.add(f)
        offset += count
        gen.generate(str(out_dir) + "/")
        c_names.append(name)
        h_names.append(f"{identifier}{suffix}.h")
        if suffix == DERIVATIVES_SUFFIX and (out_dir / name).stat().st_size > LARGE_DERIVATIVES_BYTES:
            level = LARGE_DERIVATIVES_OPTIMIZATION
        optimization[name] = level

    system = model.reduced.system
    init = initial_problem(model, f"{identifier}_start", warn=False)
    check_texts, check_newton = block_texts(model)
    defaults = [0.0] * layout.n_values
    for var in layout.variables:
        if var.start is not None:
            defaults[var.vr] = var.start
    for k, info in enumerate(system.parameters):
        defaults[layout.off_param + k] = info.default
    for k, value in enumerate(discrete_start_values(system)):
        defaults[layout.off_discrete + k] = value

    parts: list[str] = []
    starts = [0]
    warnings = []
    value_index = 0
    for a in system.asserts:
        for part in a.parts:
            if isinstance(part, str):
                parts.append(f"{{PART_TEXT, {_c_string(part)}, -1, 0, 0, 1}}")
            else:
                kind = {"integer": "PART_INTEGER", "boolean": "PART_BOOLEAN"}.get(part.kind, "PART_REAL")
                fmt = _c_string(part.format) if part.format else "NULL"
                parts.append(
                    f"{{{kind}, {fmt}, {value_index}, {part.significant_digits}, {part.minimum_length}, {int(part.left_justified)}}}"
                )
                value_index += 1
        starts.append(len(parts))
        warnings.append("1" if a.level.lower() == "warning" else "0")

    empty_part = '{PART_TEXT, "", -1, 0, 0, 1}'
    sizes = [(f.sz_arg(), f.sz_res(), f.sz_iw(), f.sz_w()) for f in functions]
    header = [
        "/* Generated model data for the FMI wrapper. */",
        "#ifndef MODEL_DATA_H",
        "#define MODEL_DATA_H",
        *[f'#include "{h}"' for h in h_names],
        f"#define MODEL_GUID {_c_string(guid)}",
        f"#define MODEL_IDENTIFIER_STRING {_c_string(identifier)}",
        f"#define DEFAULT_TOLERANCE {float(tolerance)!r}",
        f"#define N_STATES {layout.n_states}",
        f"#define N_INPUTS {layout.n_inputs}",
        f"#define N_PARAMETERS {layout.n_parameters}",
        f"#define N_CACHE {model.n_cache}",
        f"#define N_WARM {len(model.warm_nodes)}",
        f"#define N_CACHE_KEY_X {len(model.cache_key_x)}",
        f"#define N_CACHE_KEY_U {len(model.cache_key_u)}",
        _c_array("int", "CACHE_KEY_X", [str(k) for k in model.cache_key_x]),
        _c_array("int", "CACHE_KEY_U", [str(k) for k in model.cache_key_u]),
        f"#define N_INDEPENDENT {len(layout.independent)}",
        f"#define N_OTHER {layout.n_other}",
        f"#define N_VALUES {layout.n_values}",
        f"#define OFF_DER {layout.off_der}",
        f"#define OFF_INPUT {layout.off_input}",
        f"#define OFF_PARAM {layout.off_param}",
        f"#define OFF_OTHER {layout.off_other}",
        f"#define N_ASSERTS {len(system.asserts)}",
        f"#define N_ASSERT_VALUES {value_index}",
        f"#define MAX_ARG {max(s[0] for s in sizes)}",
        f"#define MAX_RES {max(s[1] for s in sizes)}",
        f"#define MAX_IW {max(s[2] for s in sizes)}",
        f"#define MAX_W {max(s[3] for s in sizes)}",
        f"#define FN_PARAM {identifier}_param",
        f"#define FN_FACTOR {identifier}_factor",
        f"#define FN_EVAL_DIRECT {identifier}_eval_direct" if model.n_cache else "",
        f"#define FN_START {identifier}_start",
        f"#define FN_EVAL {identifier}_eval",
        f"#define FN_ASSERT {identifier}_assert",
        f"#define FN_PASSERT {identifier}_passert",
        f"#define FN_EVENTS {identifier}_events",
        f"#define FN_CHECKS {identifier}_checks",
        f"#define FN_DCHECKS {identifier}_{'dchecks' if model.cache_key_x or model.cache_key_u else 'checks'}",
        f"#define FN_JAC {identifier}_jac",
        f"#define FN_DD {identifier}_dd",
        f"#define N_EVENT_INDICATORS {len(system.event_indicators)}",
        f"#define FN_UPDATE {identifier}_update",
        # The update also solves the blocks at the pre() values of the discrete variables (discrete.py).
        f"#define UPDATE_AT_PRE {int(any(role == 'pre_algebraic' for role, _ in system.discrete.pre_sym))}",
        f"#define RELATION_HYSTERESIS {RELATION_HYSTERESIS!r}",
        f"#define FN_SCALES {identifier}_scales",
        f"#define FN_DSTART {identifier}_dstart",
        f"#define N_SCALES {len(system.discrete.indicator_scales)}",
        _c_array("int", "INDICATOR_CONDITION", [str(a) for a, _ in indicator_hysteresis(system.dae)]),
        _c_array("double", "INDICATOR_SIGN", [repr(float(s)) for _, s in indicator_hysteresis(system.dae)]),
        f"#define N_DISCRETE {layout.n_discrete}",
        f"#define OFF_DISCRETE {layout.off_discrete}",
        f"#define N_CONDITIONS {system.discrete.pre_c.numel()}",
        f"#define N_CLOCKS {len(system.discrete.clocks)}",
        f"#define N_TERMINATES {len(system.discrete.terminates)}",
        f"static const char *TERMINATE_MESSAGES[{max(1, len(system.discrete.terminates))}] = "
        f"{{{', '.join(_c_string(m) for _, m in system.discrete.terminates) or 'NULL'}}};",
        _c_array("double", "CLOCK_START", [repr(float(c.start)) for c in system.discrete.clocks]),
        _c_array("double", "CLOCK_INTERVAL", [repr(float(c.interval)) for c in system.discrete.clocks]),
        "typedef enum { PART_TEXT, PART_REAL, PART_INTEGER, PART_BOOLEAN } PartKind;",
        "typedef struct { PartKind kind; const char *text; int value_index; int digits; int min_length; int left_justified; } MessagePart;",
        _c_array("int", "INDEPENDENT", [str(k) for k in layout.independent]),
        _c_array("double", "DEFAULT_VALUES", [repr(float(v)) for v in defaults]),
        f"static const MessagePart MESSAGE_PARTS[{max(1, len(parts))}] = {{{', '.join(parts or [empty_part])}}};",
        _c_array("int", "ASSERT_PART_START", [str(s) for s in starts]),
        _c_array("int", "ASSERT_IS_WARNING", warnings),
        f"#define N_FREE {len(init.free_parameters)}",
        f"#define N_INIT_EQ {len(init.equation_texts)}",
        f"#define N_INIT_UNKNOWNS {len(init.unknown_texts)}",
        _c_array("int", "FREE_PARAM", [str(k) for k in init.free_parameters]),
        _c_array("char *const", "INIT_EQ_TEXT", [_c_string(t) for t in init.equation_texts]),
        _c_array("char *const", "INIT_UNKNOWN_TEXT", [_c_string(t) for t in init.unknown_texts]),
        _c_array("char *const", "PARAMETER_NAMES", [_c_string(p.variable.name) for p in system.parameters]),
        f"#define N_CHECKS {len(check_texts)}",
        f"#define CHECK_WIDTH {CHECK_WIDTH}",
        _c_array("int", "CHECK_IS_NEWTON", [str(k) for k in check_newton]),
        _c_array("char *const", "CHECK_TEXT", [_c_string(t) for t in check_texts]),
        f"#define N_TIME_EVENTS {len(system.dae.time_events)}",
        _c_array("double", "TIME_EVENTS", [repr(float(t)) for t in system.dae.time_events]),
        "#endif",
        "",
    ]
    data_h = out_dir / "model_data.h"
    data_h.write_text("\n".join(header))
    wrapper = out_dir / "fmi2_wrapper.c"
    wrapper.write_text(WRAPPER_TEMPLATE.read_text())
    # Included by the wrapper, not compiled on its own.
    stiff = out_dir / STIFF_TEMPLATE.name
    stiff.write_text(STIFF_TEMPLATE.read_text())
    generated = [out_dir / n for pair in zip(c_names, h_names) for n in pair]
    return GeneratedSources(files=[wrapper, stiff, data_h, *generated], c_files=[wrapper, *(out_dir / n for n in c_names)],
                            optimization=optimization)
