"""Builds whose cost follows the model (docs/scale.md): each change to the build, and that it keeps the results."""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from kaplantools.fmu import arrays, blt, codegen
from kaplantools.fmu.blt import causalize
from kaplantools.fmu.index_reduction import reduce_index
from kaplantools.fmu.dae import ExpressionTranslator, load_dae, load_dae_source
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.fmu.system import build_system
from kaplantools.fmu.user_model import build_user_fmu, library_roots
from kaplantools.scale_benchmark import model_name, model_source
from time_limit import time_limit

N_SMALL = 4  # cells of the small WaterHammer of these tests (10 states)

SUBSCRIPTS = """model M
  parameter Integer N = 3;
  final parameter Integer n = max(N, 1);
  parameter Integer k = 2;
  Real x[n](each start = 1, each fixed = true);
  Real y;
  Real z;
equation
  for i in 1:n loop
    der(x[i]) = -i*x[i];
  end for;
  y = x[n];
  z = x[k];
end M;
"""


def _readers(system, name: str) -> int:
    symbol = next(v for v in system.node_sym.values() if v.name() == name)
    return sum(1 for e in system.equations if ca.depends_on(e, symbol))


def _water_hammer_source(tmp_path: Path, n: int) -> Path:
    source = tmp_path / f"{model_name(n)}.mo"
    source.write_text(model_source(n))
    return source


def _without_structural_subscripts(monkeypatch: pytest.MonkeyPatch) -> None:
    """The translation as it was: every subscript that is not a literal number chosen at run time."""
    monkeypatch.setattr(ExpressionTranslator, "structural_value", lambda self, value: arrays.constant(value))


def test_a_subscript_by_a_structural_parameter_is_one_element() -> None:
    # x[n] with n = max(N, 1), N sizing x: rumoca marks both as evaluable, not tunable, so x[n] is x[3].
    # x[k] with a tunable k stays a choice made at run time: it reads all three elements.
    system = build_system(load_dae_source(SUBSCRIPTS, "M"))
    y = next(v for v in system.node_sym.values() if v.name() == "y")
    y_equation = next(e for e in system.equations if ca.depends_on(e, y))
    assert sorted(v.name() for v in system.node_sym.values() if ca.depends_on(y_equation, v)) == ["x[3]", "y"]
    assert _readers(system, "x[1]") == 2  # der(x[1]) = -x[1] and z = x[k]
    assert _readers(system, "x[3]") == 3  # der(x[3]) = -3 x[3], y = x[3] and z = x[k]


def test_the_last_cell_of_the_penstock_couples_to_the_valve_only(tmp_path: Path) -> None:
    # ElasticPenstock's equations, counted by hand: Q_next[1] is read by Q_next[1] = Q_segment[2], the mass
    # balance of volume 1 and the pressure of volume 1; Q_next[n] = Q_b and port_b.p = p[n] read only cell n.
    # Before, the run-time choice p[n], Q_next[n] added one reader to every cell (4 instead of 3).
    with time_limit(60):
        dae = load_dae(_water_hammer_source(tmp_path, N_SMALL).resolve(), model_name(N_SMALL), roots=library_roots())
        system = build_system(dae)
    for i in range(1, N_SMALL + 1):
        assert _readers(system, f"penstock.Q_next[{i}]") == 3, i
        # p[i]: its definition, the momentum balance of segment i and p_prev[i + 1] = p[i] (port_b.p = p[n] for i = n)
        assert _readers(system, f"penstock.p[{i}]") == 3, i


NAMES = ["valve.Q", "penstock.p[1]", f"penstock.p[{N_SMALL}]", "penstock.Q_segment[2]"]
RTOL = 1e-10


def _run(fmu: Path):
    # The water hammer: the valve closes at 0.1-0.4 s, the pressure wave returns at 2L/a = 1.2 s.
    return simulate_fmu(fmu, 2.0, output_interval=0.01, outputs=NAMES, rtol=RTOL)


@pytest.fixture(scope="module")
def small_water_hammer(tmp_path_factory: pytest.TempPathFactory):
    """(model file, trajectories) of the small WaterHammer built by the current route, without the cache."""
    tmp = tmp_path_factory.mktemp("scale_new")
    source = _water_hammer_source(tmp, N_SMALL)
    with time_limit(180):
        fmu = build_user_fmu(source, model_name(N_SMALL), tmp / "fmus", cache=False)
        return source, _run(fmu)


def _old_beside_new(small_water_hammer, out: Path) -> None:
    """Rebuild (without the cache: its key does not see a patched route) and compare with the current build."""
    source, new = small_water_hammer
    with time_limit(180):
        old = _run(build_user_fmu(source, model_name(N_SMALL), out, cache=False))
    for name in NAMES:
        span = float(np.ptp(old[name]))
        assert span > 0, name
        assert np.max(np.abs(new[name] - old[name])) <= 10 * RTOL * span, name


def test_structural_subscripts_keep_the_trajectories(small_water_hammer, tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    # The same equations, solved as one nonlinear block with the valve before and cell by cell now: the
    # trajectories agree to the integration error at rtol 1e-10, within 10 rtol of each signal's range.
    _without_structural_subscripts(monkeypatch)
    _old_beside_new(small_water_hammer, tmp_path)


def test_inlined_blocks_keep_the_trajectories(small_water_hammer, tmp_path: Path,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    # The blocks' operations written into the evaluation instead of called: the same arithmetic.
    monkeypatch.setattr(blt, "inline_call", lambda f, args: f(*args))
    _old_beside_new(small_water_hammer, tmp_path)


def test_blocks_of_one_equation_are_inlined() -> None:
    # der(x[i]) = -i x[i], y = x[3], z = x[k]: every block is one equation, so the evaluation calls no function.
    model = causalize(reduce_index(build_system(load_dae_source(SUBSCRIPTS, "M"))))
    xdot = ca.Function("xdot", [model.t, model.x, model.u, model.p], [model.state_derivatives()])
    calls = [k for k in range(xdot.n_instructions()) if xdot.instruction_id(k) == ca.OP_CALL]
    assert not calls
    # The closed form of the right-hand side, which reads no parameter: der(x[i]) = -i x[i].
    x = np.array([1.0, 2.0, 3.0])
    value = xdot(0.0, x, ca.DM.zeros(model.u.numel()), ca.DM.zeros(model.p.numel()))
    assert np.array(value).ravel().tolist() == [-1.0, -4.0, -9.0]


def test_functions_of_the_start_at_o0_give_the_same_numbers(small_water_hammer, tmp_path: Path,
                                                            monkeypatch: pytest.MonkeyPatch) -> None:
    # The parameters, start values and parameter asserts compiled at -O2 as before: the same IEEE operations on
    # x86-64, so the same trajectories to the bit.
    assert codegen.ONCE_PER_RUN_OPTIMIZATION == "-O0"
    monkeypatch.setattr(codegen, "ONCE_PER_RUN_OPTIMIZATION", "-O2")
    source, new = small_water_hammer
    with time_limit(180):
        old = _run(build_user_fmu(source, model_name(N_SMALL), tmp_path, cache=False))
    for name in NAMES:
        assert np.array_equal(np.asarray(new[name]), np.asarray(old[name])), name


def test_run_time_functions_without_the_superlinear_passes_give_the_same_numbers(
        small_water_hammer, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The evaluation, asserts, events and derivatives compiled at plain -O2 as before: PRE, GCSE, dead store
    # elimination and the alias-walk cap move and drop stores and loads, never a floating-point operation,
    # so the trajectories are the same to the bit.
    assert codegen.RUN_TIME_OPTIMIZATION.split()[0] == "-O2" and "-fno-tree-pre" in codegen.RUN_TIME_OPTIMIZATION
    monkeypatch.setattr(codegen, "RUN_TIME_OPTIMIZATION", "-O2")
    source, new = small_water_hammer
    with time_limit(180):
        old = _run(build_user_fmu(source, model_name(N_SMALL), tmp_path, cache=False))
    for name in NAMES:
        assert np.array_equal(np.asarray(new[name]), np.asarray(old[name])), name


def test_each_c_file_is_compiled_at_its_level(tmp_path: Path) -> None:
    # SUBSCRIPTS' FMU: the start's functions in a C file of their own at -O0, the rest (the wrapper too) with
    # the run-time options.
    sources = _sources_of(SUBSCRIPTS, "M", tmp_path)
    levels = {c.name: sources.optimization_of(c) for c in sources.c_files}
    run_time = codegen.RUN_TIME_OPTIMIZATION
    assert levels == {"fmi2_wrapper.c": run_time, "M_casadi_init.c": "-O0", "M_casadi.c": run_time,
                      "M_casadi_deriv.c": run_time}
    init = (tmp_path / "M_casadi_init.c").read_text()
    assert "M_start(" in init and "M_param(" in init and "M_eval(" not in init
    assert "M_eval(" in (tmp_path / "M_casadi.c").read_text()


def _sources_of(source: str, model: str, out: Path):
    from kaplantools.fmu.build import _default_point, _unknown_guess
    from kaplantools.fmu.layout import make_layout

    reduced = reduce_index(build_system(load_dae_source(source, model)))
    causal = causalize(reduced, _unknown_guess(reduced))
    x0, _, _ = _default_point(causal)
    return codegen.write_sources(causal, make_layout(causal, model, x0), model, "{0}", out)


def test_start_guesses_in_one_substitution_are_those_of_one_per_unknown(tmp_path: Path) -> None:
    # Old and new side by side: the start value of each unknown, with the parameters' defaults and
    # anything else counted as 0, computed one unknown at a time as before.
    from kaplantools.fmu.build import _unknown_guess

    dae = load_dae(_water_hammer_source(tmp_path, N_SMALL).resolve(), model_name(N_SMALL), roots=library_roots())
    reduced = reduce_index(build_system(dae))
    system = reduced.system
    syms, vals = list(system.p_sym.values()), [p.default for p in system.parameters]
    expected = {}
    for n in reduced.unknowns:
        if n[1] == 0:
            e = ca.substitute([system.start[n[0]]], syms, vals)[0]
            rest = ca.symvar(e)
            e = ca.substitute([e], rest, [0.0] * len(rest))[0] if rest else e
            expected[n] = float(ca.evalf(e))
    assert _unknown_guess(reduced) == expected
    assert any(v != 0 for v in expected.values())


def test_the_incidence_by_name_table_is_that_of_a_scan_of_every_node() -> None:
    # Old and new side by side on an index-3 model (two masses coupled rigidly: Pantelides differentiates the
    # constraint twice and adds derivative nodes): each equation's unknowns, found by scanning every node.
    from test_fmu_index_reduction import TWO_MASSES

    reduced = reduce_index(build_system(load_dae_source(TWO_MASSES, "TwoMasses")))
    nodes = reduced.system.node_sym
    assert len(reduced.equations) > len(reduced.system.equations)  # equations were differentiated
    for eq, incidence in zip(reduced.equations, reduced.incidence):
        names = {s.name() for s in ca.symvar(eq)}
        assert incidence == {n for n, s in nodes.items() if s.name() in names}


def test_array_symbols_are_looked_up_once_not_once_per_loop_iteration(tmp_path: Path,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    # The penstock's loops over N cells read arrays of N elements: looked up afresh in every iteration that is
    # N^2 look-ups; once per array node it grows with N. Doubling N must not much more than double them.
    calls = []
    original = ExpressionTranslator._coordinate
    monkeypatch.setattr(ExpressionTranslator, "_coordinate",
                        lambda self, role, index: calls.append(index) or original(self, role, index))
    counts = []
    with time_limit(120):
        for n in (8, 16):
            calls.clear()
            dae = load_dae(_water_hammer_source(tmp_path, n).resolve(), model_name(n), roots=library_roots())
            build_system(dae)
            counts.append(len(calls))
    assert counts[1] <= 2.3 * counts[0], counts


def test_the_dense_absolute_jacobian_is_that_of_numpy_on_every_element() -> None:
    # Old and new side by side: |J| through numpy's conversion of every element (as before) and filled from the
    # nonzeros, on a sparse matrix with a structural zero stored, a negative zero, a NaN and an infinity.
    from kaplantools.fmu.initialization import dense_abs

    rng = np.random.default_rng(19)
    dense = rng.standard_normal((7, 5)) * (rng.random((7, 5)) < 0.4)
    dense[0, 0], dense[1, 2], dense[3, 4] = -0.0, np.nan, -np.inf
    matrix = ca.sparsify(ca.DM(dense))
    matrix = ca.DM(ca.Sparsity.triplet(7, 5, [*matrix.sparsity().get_triplet()[0], 6],
                                       [*matrix.sparsity().get_triplet()[1], 0]),
                   [*matrix.nonzeros(), 0.0]) if not matrix.has_nz(6, 0) else matrix
    expected = np.abs(np.asarray(matrix))
    got = dense_abs(matrix)
    assert got.shape == expected.shape
    assert np.array_equal(got, expected, equal_nan=True)
    assert np.array_equal(np.signbit(got), np.signbit(expected))


def test_large_derivatives_at_o0_give_the_same_numbers(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The derivative file at -O0 (as above its size bound) and with the run-time options (as below it): the same
    # IEEE operations, so fmi2GetDirectionalDerivative gives the same products to the bit, along every state,
    # at the start states at t = 0 and at t = 0.5 s (the valve's opening is a function of time).
    from fmpy import extract, read_model_description
    from test_fmu_stiff import _instantiate

    source = _water_hammer_source(tmp_path, N_SMALL)
    products = {}
    for tag, bound in (("o0", 0), ("run_time", codegen.LARGE_DERIVATIVES_BYTES)):
        monkeypatch.setattr(codegen, "LARGE_DERIVATIVES_BYTES", bound)
        with time_limit(180):
            fmu_path = build_user_fmu(source, model_name(N_SMALL), tmp_path / tag, cache=False)
        md = read_model_description(str(fmu_path))
        _, fmu = _instantiate(fmu_path, Path(extract(str(fmu_path), unzipdir=str(tmp_path / f"{tag}_unzipped"))),
                              "ModelExchange")
        try:
            fmu.newDiscreteStates()
            fmu.enterContinuousTimeMode()
            states = [d.variable.derivative.valueReference for d in md.derivatives]
            unknowns = [d.variable.valueReference for d in md.derivatives]
            rows = []
            for t in (0.0, 0.5):
                fmu.setTime(t)
                for vr in states:
                    rows.append(fmu.getDirectionalDerivative(unknowns, [vr], [1.0]))
            products[tag] = np.array(rows)
        finally:
            fmu.terminate()
            fmu.freeInstance()
    assert products["o0"].shape == (2 * (2 * N_SMALL + 2), 2 * N_SMALL + 2)
    assert np.count_nonzero(products["o0"]) > 0
    assert np.array_equal(products["o0"], products["run_time"])


def test_the_derivatives_of_a_large_model_are_compiled_at_o0(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The bound in bytes of the derivative file: SUBSCRIPTS' file (a few kB) is below the default, above 0.
    sources = _sources_of(SUBSCRIPTS, "M", tmp_path / "small")
    assert (tmp_path / "small" / "M_casadi_deriv.c").stat().st_size < codegen.LARGE_DERIVATIVES_BYTES
    assert sources.optimization_of(tmp_path / "small" / "M_casadi_deriv.c") == codegen.RUN_TIME_OPTIMIZATION
    monkeypatch.setattr(codegen, "LARGE_DERIVATIVES_BYTES", 0)
    sources = _sources_of(SUBSCRIPTS, "M", tmp_path / "large")
    levels = {c.name: sources.optimization_of(c) for c in sources.c_files}
    assert levels["M_casadi_deriv.c"] == "-O0" and levels["M_casadi.c"] == codegen.RUN_TIME_OPTIMIZATION
