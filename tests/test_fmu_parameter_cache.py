"""The factor cache of linear blocks (kaplantools/fmu/blt.py): factorised once per parameter set and key.

OpenLoopPlant's 27-unknown linear block (pressures, flow derivatives and torques of the
waterway and the rotor) has a matrix built from parameters (L/A of the penstock, the inertias)
and from k_runner = 1/2*r*sin(2*theta)*A, i.e. from the blade angle theta, a state of the
blade servomotor. The FMU keeps the block's factors and recomputes them only when a parameter
or theta has changed. A stale cache would give another trajectory than a fresh instance, and
than rumoca's own simulator, for a parameter set that changes the matrix.
"""
from __future__ import annotations

import ctypes
import re
from pathlib import Path

import casadi as ca
import fmpy
import numpy as np
import pytest

from kaplantools.fmu import build as fmu_build
from kaplantools.fmu.blt import causalize
from kaplantools.fmu.dae import load_dae
from kaplantools.fmu.index_reduction import reduce_index
from kaplantools.fmu.system import build_system, node_name
from kaplantools.paths import LIBRARY_PACKAGE
from kaplantools.simulation.native import simulate_native
from kaplantools.sweep.runners import FmuRunner

OPEN_LOOP = "KaplanHydro.Examples.OpenLoopPlant"
OUTPUTS = ("dam.h", "penstock.Q", "turbine.w", "turbine.M_in")

#: Each case changes the block's matrix: penstock.L and penstock.A enter as L/A*der(Q), turbine.r
#: and turbine.A through k_runner, the inertias J through J*der(w). Run one after the other on
#: one instance, each case follows one with another matrix.
CASES = [
    {"penstock.L": 5000.0, "turbine.r": 3.0},
    {"penstock.L": 200.0, "penstock.A": 40.0, "turbine.r": 1.5, "turbine.A": 20.0},
    {"inertia.J": 40000.0, "generator.J": 2000.0, "turbine.r": 2.5},
    {},
]


@pytest.fixture(scope="module")
def open_loop_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return fmu_build.build_fmu(OPEN_LOOP, tmp_path_factory.mktemp("cache_fmus"))


def _causal(model: str):
    reduced = reduce_index(build_system(load_dae(LIBRARY_PACKAGE, model)))
    return reduced, causalize(reduced, fmu_build._unknown_guess(reduced))


def test_the_plants_linear_block_is_cached_with_the_blade_angle_as_key() -> None:
    reduced, causal = _causal(OPEN_LOOP)
    cached = [b for b in causal.blocks if b.cached]
    assert [len(b.unknowns) for b in cached] == [27]
    # k_runner = 1/2*r*sin(2*theta)*A is the only entry of the matrix that is not a parameter.
    assert [node_name(reduced.system.dae, reduced.states[i]) for i in causal.cache_key_x] == ["turbine.theta"]
    assert causal.cache_key_u == []


def test_the_cached_evaluation_equals_the_per_call_factorisation() -> None:
    # Reference: the plain causal model, which solves the block by QR on every evaluation.
    _, causal = _causal(OPEN_LOOP)
    x0, u0, p0 = fmu_build._default_point(causal)
    fast = causal.for_evaluation()
    nodes = sorted(causal.values)
    plain = ca.Function("plain", [causal.t, causal.x, causal.u, causal.p], [ca.vertcat(*[causal.values[n] for n in nodes])])
    cached = ca.Function("cached", [fast.t, fast.x, fast.u, fast.p], [ca.vertcat(*[fast.values[n] for n in nodes])])
    factor = ca.Function("factor", [causal.x, causal.u, causal.p], [causal.cache])
    rng = np.random.default_rng(3)
    for _ in range(5):
        # Away from the start point, with another blade angle (the key) each time.
        x = np.asarray(x0) * (1.0 + 0.2 * rng.standard_normal(len(x0)))
        p_ext = ca.vertcat(ca.DM(p0), factor(x, u0, p0))
        a = np.asarray(plain(1.0, x, u0, p0)).ravel()
        b = np.asarray(cached(1.0, x, u0, p_ext)).ravel()
        # Round-off of two ways of solving one system; the torques and pressures are ~1e6.
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(a)), np.max(np.abs(a - b))


def test_a_reused_instance_refactorises_after_a_parameter_change(open_loop_fmu: Path, tmp_path: Path) -> None:
    # One instance for all cases (fmi2Reset, fmi2SetReal on the parameters) against a fresh
    # instance per case: the cache is a function of the parameters and the key only, so both
    # must agree to the last bit; a stale cache would not.
    reused = FmuRunner(open_loop_fmu, tmp_path / "reused", 20000.0, 100.0, OUTPUTS, 1e-8, "lean")
    try:
        for k, case in enumerate(CASES):
            fresh = FmuRunner(open_loop_fmu, tmp_path / f"fresh{k}", 20000.0, 100.0, OUTPUTS, 1e-8, "lean")
            try:
                a, b = reused.run(case), fresh.run(case)
            finally:
                fresh.close()
            for name in OUTPUTS:
                assert np.array_equal(a.values[name], b.values[name]), (case, name)
    finally:
        reused.close()


@pytest.mark.parametrize("case", CASES[:3], ids=["long_penstock", "short_penstock_small_runner", "heavy_rotor"])
def test_a_sweep_over_matrix_parameters_matches_rumoca_native(open_loop_fmu: Path, tmp_path: Path, case) -> None:
    # Independent reference: rumoca's own simulator of the same parameter set. The FMU runs the
    # case after the other cases on one instance, so its factors were computed for another matrix first.
    stop, interval = 20000.0, 100.0
    runner = FmuRunner(open_loop_fmu, tmp_path / "lean", stop, interval, OUTPUTS, 1e-10, "lean")
    try:
        for other in CASES:
            if other != case:
                runner.run(other)
        fmu = runner.run(case)
    finally:
        runner.close()
    native = simulate_native(OPEN_LOOP, stop, interval, params=case, outputs=list(OUTPUTS), rtol=1e-10)
    for name in OUTPUTS:
        ref = np.asarray(native.values[name], dtype=float)
        got = np.interp(native.time, fmu.time, np.asarray(fmu.values[name], dtype=float))
        span = max(float(np.ptp(ref)), 1e-3 * max(1.0, float(np.max(np.abs(ref)))))
        assert np.max(np.abs(got - ref)) <= 1e-6 * span, (name, np.max(np.abs(got - ref)) / span)


def test_co_simulation_factorises_once_while_the_blade_angle_holds(open_loop_fmu: Path) -> None:
    # In OpenLoopPlant the servomotor holds theta at its command (der(theta) = 0 exactly), so the key
    # never changes: one factorisation for the whole run, against thousands of right-hand sides.
    messages: list[str] = []
    fmpy.simulate_fmu(str(open_loop_fmu), fmi_type="CoSimulation", stop_time=200000.0, output_interval=100.0,
                      output=["dam.h"], debug_logging=True,
                      logger=lambda _e, _i, _s, cat, msg: messages.append(msg.decode()) if cat == b"logStatistics" else None)
    stats = [m for m in messages if m.startswith("integrator statistics")]
    assert len(stats) == 1, messages
    counts = {k: int(v) for k, v in re.findall(r"(\w+)=(\d+)", stats[0])}
    assert counts["factors"] == 1 and counts["rhs"] > 1000, counts


def _derivatives_and_outputs(fmu_dir: str, md, refs: list[int], changes: dict[int, float], read_first: bool):
    """Initialise an ME instance, setting ``changes`` in initialisation mode, optionally after a read."""
    from fmpy.fmi2 import FMU2Model

    fmu = FMU2Model(guid=md.guid, unzipDirectory=fmu_dir, modelIdentifier=md.modelExchange.modelIdentifier,
                    instanceName="cache")
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        if read_first:
            fmu.getReal(refs)  # evaluates the model, and its cache, at the default parameters
        fmu.setReal(list(changes), list(changes.values()))
        fmu.exitInitializationMode()
        fmu.enterEventMode()
        fmu.newDiscreteStates()
        fmu.enterContinuousTimeMode()
        nx = md.numberOfContinuousStates
        dx = np.zeros(nx)
        fmu.getDerivatives(dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), nx)
        return dx, np.asarray(fmu.getReal(refs))
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_a_parameter_set_after_the_cache_was_computed_refactorises(open_loop_fmu: Path, tmp_path: Path) -> None:
    # FMI allows setting a parameter in initialisation mode after reading values, which has
    # computed the cache at the old parameters: the new parameters must bring new factors,
    # i.e. give what an instance that never saw the old parameters gives.
    from fmpy import extract, read_model_description

    unzipped = extract(str(open_loop_fmu), unzipdir=str(tmp_path / "fmu"))
    md = read_model_description(unzipped)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    refs = [vr[n] for n in OUTPUTS] + [vr["der(penstock.Q)"], vr["turbine.p_m"]]
    changes = {vr["penstock.L"]: 5000.0, vr["turbine.r"]: 3.0}
    first = _derivatives_and_outputs(unzipped, md, refs, changes, read_first=True)
    fresh = _derivatives_and_outputs(unzipped, md, refs, changes, read_first=False)
    default = _derivatives_and_outputs(unzipped, md, refs, {}, read_first=False)
    assert np.array_equal(first[0], fresh[0]) and np.array_equal(first[1], fresh[1])
    # The parameters moved the point, or the comparison would prove nothing.
    assert not np.allclose(fresh[0], default[0], rtol=1e-3)
