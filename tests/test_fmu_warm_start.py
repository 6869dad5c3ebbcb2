"""Warm-started Newton in the FMU's nonlinear blocks (kaplantools/fmu/blt.py, wrapper.c eval_model).

WaterHammer's valve law Q = tau*Q_nominal*dp/sqrt(dp_nominal*sqrt(dp^2 + dp_small^2)) makes the
block of the valve and the pipe's last cell nonlinear; the FMU starts its Newton iteration from
the block's last solution, which it resets to the start values (dp = dp_nominal) when the
parameters are computed. The results then depend on the FMI call sequence, and must be the same
for the same sequence: a fresh instance and a reused one (fmi2Reset), the lean Python loop and
the compiled loop. A warm start left over from another parameter set, or from before a reset,
would change the converged solutions in their last bits and break these equalities.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.fmu.blt import causalize
from kaplantools.fmu.build import _unknown_guess, build_fmu
from kaplantools.fmu.dae import load_dae
from kaplantools.fmu.index_reduction import reduce_index
from kaplantools.fmu.system import build_system, node_name
from kaplantools.paths import LIBRARY_PACKAGE
from kaplantools.sweep.compiled import CompiledRunner
from kaplantools.sweep.runners import FmuRunner

WATER_HAMMER = "KaplanHydro.Examples.WaterHammer"
OUTPUTS = ("penstock.p[20]", "valve.Q", "valve.dp", "penstock.Q")
STOP, INTERVAL = 1.5, 0.01
#: Each case moves the valve's operating point: another closure time, static head and nominal drop, or initial flow.
CASES = [{"T_c": 0.6}, {"H0": 200.0, "v0": 1.0}, {}, {"T_c": 0.2, "t_close": 0.3}]


@pytest.fixture(scope="module")
def fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_fmu(WATER_HAMMER, tmp_path_factory.mktemp("warm_fmus"))


def test_the_valve_block_is_nonlinear_and_starts_at_dp_nominal() -> None:
    reduced = reduce_index(build_system(load_dae(LIBRARY_PACKAGE, WATER_HAMMER)))
    guess = _unknown_guess(reduced)
    causal = causalize(reduced, guess)
    dae = reduced.system.dae
    names = [node_name(dae, n) for n in causal.warm_nodes]
    assert "valve.dp" in names
    # Valve.mo: dp(start = dp_nominal); WaterHammer binds dp_nominal to the static head rho*g*H0.
    dp = next(n for n in causal.warm_nodes if node_name(dae, n) == "valve.dp")
    nominal = next(p.default for p in reduced.system.parameters if p.variable.name == "valve.dp_nominal")
    assert guess[dp] == nominal == 1000.0 * 9.8 * 300.0  # rho, g of KaplanHydro.Environment


def test_a_reused_instance_equals_a_fresh_one_case_by_case(fmu: Path, tmp_path: Path) -> None:
    reused = FmuRunner(fmu, tmp_path / "reused", STOP, INTERVAL, OUTPUTS, 1e-8, "lean")
    try:
        for k, case in enumerate(CASES):
            fresh = FmuRunner(fmu, tmp_path / f"fresh{k}", STOP, INTERVAL, OUTPUTS, 1e-8, "lean")
            try:
                a, b = reused.run(case), fresh.run(case)
            finally:
                fresh.close()
            for name in OUTPUTS:
                assert np.array_equal(a.values[name], b.values[name]), (case, name)
    finally:
        reused.close()
    # The closure happened inside the horizon (the valve's flow went from v0*A to zero).
    assert abs(a.values["valve.Q"][0]) > 1.0 and abs(a.values["valve.Q"][-1]) < 1e-6


def test_the_compiled_loop_equals_the_lean_loop_to_the_bit(fmu: Path, tmp_path: Path) -> None:
    # Same FMI calls in the same order: the same warm starts, hence the same trajectories.
    lean = FmuRunner(fmu, tmp_path / "lean", STOP, INTERVAL, OUTPUTS, 1e-8, "lean")
    compiled = CompiledRunner(fmu, tmp_path / "compiled", STOP, INTERVAL, OUTPUTS, 1e-8)
    try:
        for case in CASES:
            a, b = lean.run(case), compiled.run(case)
            assert np.array_equal(a.time, b.time)
            for name in OUTPUTS:
                assert np.array_equal(a.values[name], b.values[name]), (case, name)
    finally:
        lean.close()
        compiled.close()
