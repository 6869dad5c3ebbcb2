"""The band linear solver of the sweep loops (kaplantools/sweep/band.py) against the dense one.

The band solver changes only how CVODE solves its Newton systems, not the equations: band and dense
trajectories are both solutions at the given tolerance and must agree within 10 rtol (the issue's
bound) of each signal's range or magnitude, the larger, at rtol 1e-9. The compiled and the lean loop must stay the same to the bit with the band solver. The
expected orderings come from the structure of the patterns written out here (a chain, the staggered
grid of an elastic pipe), not from the code under test.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from fmu_support import EXAMPLES, POINTS_BY_MODEL, built_fmus, compared_variables, experiment_stop_time
from kaplantools.fmu.unzipped import unzipped_fmu
from kaplantools.library import experiment_annotation, short_name
from kaplantools.sweep.band import (bandwidths, choose, choose_linear_solver, dense,
                                    reverse_cuthill_mckee, structural_pattern)
from kaplantools.sweep.compiled import CompiledRunner
from kaplantools.sweep.runners import FmuRunner
from time_limit import time_limit

RTOL = 1e-9


def staggered_grid(n: int) -> list[set[int]]:
    """The elastic pipe of N cells with its states in blocks, p_1..p_N then Q_1..Q_N: der(p_i) from
    Q_i and Q_i+1 (mass balance), der(Q_i) from p_i-1 and p_i (momentum balance)."""
    p, q = list(range(n)), list(range(n, 2 * n))
    rows: list[set[int]] = [set() for _ in range(2 * n)]
    for i in range(n):
        rows[p[i]] = {p[i], q[i]} | ({q[i + 1]} if i + 1 < n else set())
        rows[q[i]] = {q[i], p[i]} | ({p[i - 1]} if i > 0 else set())
    return rows


def test_reverse_cuthill_mckee_interleaves_the_staggered_grid():
    rows = staggered_grid(40)
    # In blocks the mass balance of p_i reaches Q_i+1 and the momentum balance of Q_i reaches p_i-1,
    # both N + 1 places away.
    assert bandwidths(rows, range(80)) == (41, 41)
    order = reverse_cuthill_mckee(rows)
    assert sorted(order) == list(range(80))
    # Interleaved (p_1, Q_1, p_2, Q_2, ... or its reverse) every state couples to its neighbours only.
    assert sum(bandwidths(rows, order)) <= 4
    solver = choose(rows)
    assert solver.kind == "band" and solver.permuted and solver.lower + solver.upper <= 4
    assert "band (lower" in solver.describe() and "reverse Cuthill-McKee" in solver.describe()


def test_a_band_in_the_fmus_order_is_kept_and_a_full_pattern_stays_dense():
    chain = [{i} | ({i - 1} if i else set()) | ({i + 1} if i < 9 else set()) for i in range(10)]
    solver = choose(chain)
    assert (solver.kind, solver.lower, solver.upper, solver.permuted) == ("band", 1, 1, False)
    full = [set(range(10)) for _ in range(10)]
    assert choose(full).kind == "dense"
    assert choose(full).describe().startswith("dense (band of width 19 not narrower than half of 10 states")


@pytest.fixture(scope="module")
def example_fmus(tmp_path_factory: pytest.TempPathFactory):
    return built_fmus(tmp_path_factory)


def _runs(fmu: Path, work: Path, stop: float, outputs, band, rtol=RTOL):
    return (_run(fmu, work / "band", stop, stop / 200, outputs, rtol, band),
            _run(fmu, work / "dense", stop, stop / 200, outputs, rtol, dense(len(band.order), "for the comparison")))


def _assert_close(a, b, outputs, rtol, label):
    """Within 10 rtol of the larger of each signal's range and magnitude: CVODE's rtol is relative to the
    value, and a signal that barely moves (the pressure next to the reservoir) has a range far below it."""
    for name in outputs:
        y = b.values[name]
        scale = max(float(np.ptp(y)), float(np.max(np.abs(y))), 1e-12)
        deviation = float(np.max(np.abs(a.values[name] - y))) / scale
        assert deviation <= 10 * rtol, f"{label} {name}: band and dense differ by {deviation:.3g} of the range"


#: The dense reference's tolerance: the issue's 1e-10, but SurgeTankOscillation's initialization does not
#: converge there (its scaled Newton step stalls at 5.7e-10 in tunnel.dp against the solve tolerance
#: max(rtol, 1e-10)), so its reference is at 1e-9, ten times tighter than the runs it judges.
REFERENCE_RTOL = {"KaplanHydro.Examples.SurgeTankOscillation": 1e-9}
#: The dense solver's own deviation from the reference is taken as the worst of these multiples of the
#: tested rtol: one tolerance alone is one sample of the step sequence, and it can land on a lucky one
#: (SurgeTankOscillation's tunnel.Q: 5e-8 of its scale at 1e-8, 8e-7 at 0.8e-8 and 1.3e-6 at 1.25e-8).
DENSE_SPREAD = (0.8, 1.0, 1.25)


def _run(fmu: Path, work: Path, stop: float, interval: float, outputs, rtol: float, solver):
    runner = CompiledRunner(fmu, work, stop, interval, outputs, rtol, linear_solver=solver)
    try:
        return runner.run({})
    finally:
        runner.close()


@pytest.mark.parametrize("model", EXAMPLES, ids=short_name)
def test_the_automatic_solver_is_as_accurate_as_dense_on_every_example(model, example_fmus, tmp_path):
    """Every example with the automatic choice at rtol 1e-8. Where the choice is dense, the rows are the
    dense runner's to the bit. Where it is the band, its deviation from the dense solver at rtol 1e-10
    (the issue's reference) must stay within 10 rtol of the signal's scale (its range or magnitude, the
    larger) or within three times the dense solver's own deviation at about the same tolerance: where a
    signal amplifies any change of the steps (the pressure waves' fronts, a tunnel's mass oscillation),
    two correct solvers at 1e-8 differ by more than 10 rtol, whatever their linear algebra."""
    fmu = example_fmus.path(model)
    folder = unzipped_fmu(fmu)
    md = read_model_description(str(folder))
    outputs = compared_variables(model)
    stop = experiment_stop_time(model)
    # At most the experiment's interval: CVODE takes at most 500 steps per output interval (fmpy's mxstep),
    # which the surge tank's acoustic ringing exceeds at rtol 1e-10 on a coarser grid.
    interval = min(stop / POINTS_BY_MODEL.get(model, 200), experiment_annotation(model).get("Interval", stop))
    n = md.numberOfContinuousStates
    automatic = choose_linear_solver(folder, md)
    with time_limit(150):
        band = _run(fmu, tmp_path / "automatic", stop, interval, outputs, 1e-8, automatic)
        if automatic.kind == "dense":
            same = _run(fmu, tmp_path / "dense", stop, interval, outputs, 1e-8, dense(n, "compared"))
            for name in outputs:
                assert np.array_equal(band.values[name], same.values[name]), name
            return
        ref = _run(fmu, tmp_path / "reference", stop, interval, outputs, REFERENCE_RTOL.get(model, 1e-10),
                   dense(n, "reference"))
        spread = [_run(fmu, tmp_path / f"dense{k}", stop, interval, outputs, k * 1e-8, dense(n, "compared"))
                  for k in DENSE_SPREAD]
    for name in outputs:
        y = ref.values[name]
        scale = max(float(np.ptp(y)), float(np.max(np.abs(y))), 1e-12)
        error = float(np.max(np.abs(band.values[name] - y)))
        dense_error = max(float(np.max(np.abs(run.values[name] - y))) for run in spread)
        assert error <= max(10 * 1e-8 * scale, 3 * dense_error), (
            f"{short_name(model)} {name} ({automatic.describe()}): band {error / scale:.3g}, "
            f"dense at most {dense_error / scale:.3g} of the scale off the reference")


@pytest.mark.parametrize("model", ["KaplanHydro.Examples.SurgeTankOscillation",
                                   "KaplanHydro.Examples.LoadRejectionGoverned",
                                   "KaplanHydro.Examples.CascadeOfTwoPlants"], ids=short_name)
def test_the_band_holds_the_jacobian_along_the_trajectory(model, example_fmus):
    """The coupling pattern must cover the Jacobian at every point a run reaches, not only where it was
    found: at 11 points of the experiment (states from a dense run), CVODE's band difference quotients
    (the columns k, k + w, k + 2w, ... of the band's order perturbed together, w = lower + upper + 1)
    must equal the dense ones column by column, and the dense ones must vanish outside the band. An
    entry outside the band would be added to another column's entries in the same row. Judged at 1e-6 of
    the row's largest entry: the nonlinear blocks' Newton iterations, warm-started from the last call,
    leave the right-hand side's value noise of their solve tolerance (seen: 6e-14 of the row)."""
    from ctypes import POINTER, c_double

    import fmpy
    from fmpy.simulation import instantiate_fmu

    folder = unzipped_fmu(example_fmus.path(model))
    md = read_model_description(str(folder))
    solver = choose_linear_solver(folder, md)
    assert solver.kind == "band", solver.describe()
    states = [d.variable.derivative.name for d in md.derivatives]
    nx = len(states)
    stop = experiment_stop_time(model)
    with time_limit(120):
        run = fmpy.simulate_fmu(str(folder), stop_time=stop, output_interval=stop / 10, output=states,
                                relative_tolerance=1e-8)
        fmu = instantiate_fmu(str(folder), md, "ModelExchange")
        try:
            fmu.setupExperiment(tolerance=1e-8, startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            while True:
                needed, terminate, *_ = fmu.newDiscreteStates()
                if terminate or not needed:
                    break
            fmu.enterContinuousTimeMode()

            def f(x: np.ndarray) -> np.ndarray:
                x = np.ascontiguousarray(x, dtype=float)
                dx = np.zeros(nx)
                fmu.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), nx)
                fmu.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), nx)
                return dx

            nominal = np.zeros(nx)
            fmu.getNominalsOfContinuousStates(nominal.ctypes.data_as(POINTER(c_double)), nx)
            position = {s: k for k, s in enumerate(solver.order)}
            width = solver.lower + solver.upper + 1
            for row in run:
                fmu.setTime(float(row["time"]))
                x = np.array([row[name] for name in states])
                f0 = f(x)
                # as the sweep's probe: relative to the state or its nominal (a closed gate's 0 would
                # otherwise get a step at which round-off swamps the quotient)
                step = np.sqrt(np.finfo(float).eps) * np.maximum(np.abs(x), nominal)
                full = np.zeros((nx, nx))
                for j in range(nx):
                    y = x.copy()
                    y[j] += step[j]
                    full[:, j] = (f(y) - f0) / step[j]
                banded = np.zeros((nx, nx))
                for group in range(min(width, nx)):
                    columns = [solver.order[k] for k in range(group, nx, width)]
                    y = x.copy()
                    y[columns] += step[columns]
                    fy = f(y)
                    for j in columns:
                        rows = [solver.order[r] for r in range(max(0, position[j] - solver.upper),
                                                               min(nx, position[j] + solver.lower + 1))]
                        banded[rows, j] = (fy[rows] - f0[rows]) / step[j]
                # per row: the rows' scales differ by many decades (a pipe cell's small capacitance)
                bound = 1e-6 * np.max(np.abs(full), axis=1, keepdims=True)
                excess = np.abs(banded - full) - bound
                worst = np.unravel_index(np.argmax(excess), full.shape)
                assert excess[worst] <= 0.0, (
                    f"t = {row['time']:g}: d der({states[worst[0]]}) / d {states[worst[1]]} "
                    f"{full[worst]:.6g} dense, {banded[worst]:.6g} band ({solver.describe()})")
        finally:
            fmu.terminate()
            fmu.freeInstance()


@pytest.fixture(scope="module")
def water_hammer_80(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from kaplantools.fmu.user_model import build_user_fmu
    from kaplantools.scale_benchmark import model_name, model_source

    folder = tmp_path_factory.mktemp("water_hammer_80")
    source = folder / f"{model_name(80)}.mo"
    source.write_text(model_source(80))
    with time_limit(600):
        return build_user_fmu(source, model_name(80), folder / "fmus")


def test_water_hammer_80_is_banded_and_agrees_with_dense(water_hammer_80, tmp_path):
    folder = unzipped_fmu(water_hammer_80)
    md = read_model_description(str(folder))
    # The declared dependencies are those of the equations: a cell couples to its neighbours and the
    # last one to the valve, a few states per row (a subscript by the structural parameter n is
    # evaluated at translation, tests/test_fmu_build_scale.py), so the band is there from the structure.
    structural = structural_pattern(md)
    assert structural is not None and max(len(r) for r in structural) <= 6
    solver = choose_linear_solver(folder, md)
    assert solver.kind == "band" and solver.lower + solver.upper <= 4, solver.describe()
    outputs = ["valve.Q", "penstock.p_elastic[80]", "penstock.p_elastic[1]", "penstock.Q_segment[40]"]
    with time_limit(120):
        band, ref = _runs(water_hammer_80, tmp_path, 3.0, outputs, solver)
    _assert_close(band, ref, outputs, RTOL, "WaterHammer N = 80")


def test_water_hammer_320_band_and_dense_agree_within_10_rtol(tmp_path_factory, tmp_path):
    """The issue's largest case, 642 states: band and dense LU in the compiled loop within 10 rtol at rtol
    1e-9, over 1.5 s: the valve's closure (0.1 to 0.4 s), the surge and the relief wave's return at
    0.1 + 2L/a = 1.3 s (L = 600 m, a = 1000 m/s)."""
    from kaplantools.fmu.user_model import build_user_fmu
    from kaplantools.scale_benchmark import model_name, model_source

    folder = tmp_path_factory.mktemp("water_hammer_320")
    source = folder / f"{model_name(320)}.mo"
    source.write_text(model_source(320))
    with time_limit(900):
        fmu = build_user_fmu(source, model_name(320), folder / "fmus")
    unzipped = unzipped_fmu(fmu)
    solver = choose_linear_solver(unzipped, read_model_description(str(unzipped)))
    assert solver.kind == "band" and solver.lower + solver.upper <= 4, solver.describe()
    outputs = ["valve.Q", "penstock.p_elastic[320]", "penstock.p_elastic[1]", "penstock.Q_segment[160]"]
    with time_limit(600):
        band, ref = _runs(fmu, tmp_path, 1.5, outputs, solver)
    _assert_close(band, ref, outputs, RTOL, "WaterHammer N = 320")


def test_water_hammer_80_compiled_and_lean_loops_are_the_same_to_the_bit_with_the_band(water_hammer_80, tmp_path):
    outputs = ["valve.Q", "penstock.p_elastic[80]", "dam.m"]
    lean = FmuRunner(water_hammer_80, tmp_path / "lean", 2.0, 0.01, outputs, 1e-6, "lean")
    compiled = CompiledRunner(water_hammer_80, tmp_path / "compiled", 2.0, 0.01, outputs, 1e-6)
    try:
        assert lean.linear_solver == compiled.linear_solver and compiled.linear_solver.kind == "band"
        with time_limit(120):
            a, b = lean.run({}), compiled.run({"T_c": 0.5})
            a2 = lean.run({"T_c": 0.5})
        assert not np.array_equal(a.values["valve.Q"], b.values["valve.Q"])  # the case's parameter was used
        for name in outputs:
            assert np.array_equal(a2.values[name], b.values[name]), name
    finally:
        lean.close()
        compiled.close()


def _without_dependencies(fmu: Path, into: Path) -> Path:
    """A copy of ``fmu`` whose ModelStructure lists no dependencies (FMI 2.0: each derivative may depend
    on every known), so that the band's pattern has to come from the probe."""
    import re
    import zipfile

    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(into, "w", zipfile.ZIP_DEFLATED) as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                data = re.sub(rb'\s(dependencies|dependenciesKind)="[^"]*"', b"", data)
            target.writestr(item, data)
    return into


def test_the_probed_pattern_is_cached_per_fmu(example_fmus, tmp_path, monkeypatch):
    from kaplantools.sweep import band

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    probed: list[str] = []
    probe = band._probe
    monkeypatch.setattr(band, "_probe", lambda folder, md: probed.append(str(folder)) or probe(folder, md))
    water_hammer = _without_dependencies(example_fmus.path("KaplanHydro.Examples.WaterHammer"), tmp_path / "wh.fmu")
    surge_tank = _without_dependencies(example_fmus.path("KaplanHydro.Examples.SurgeTankOscillation"),
                                       tmp_path / "st.fmu")

    def start(fmu: Path, name: str):
        runner = FmuRunner(fmu, tmp_path / name, 1.0, 0.1, ["valve.Q"], 1e-6, "lean")
        runner.close()
        return runner.linear_solver

    with time_limit(60):
        first = start(water_hammer, "first")
        assert len(probed) == 1 and first.kind == "band", (probed, first.describe())
        assert len(list((tmp_path / "cache" / "kaplanhydro" / "coupling-patterns").glob("*.json"))) == 1
        second = start(water_hammer, "second")
        assert len(probed) == 1, "the second runner start of the same FMU probed it again"
        assert second == first
        start(surge_tank, "other")
        assert len(probed) == 2, "another FMU was given the first one's pattern"
    # With its dependencies listed the FMU is never probed: the structure covers every point.
    folder = unzipped_fmu(example_fmus.path("KaplanHydro.Examples.WaterHammer"))
    assert choose_linear_solver(folder, read_model_description(str(folder))).kind == "band"
    assert len(probed) == 2
