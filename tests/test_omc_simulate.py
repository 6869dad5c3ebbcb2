"""Every example simulates in OpenModelica and agrees with rumoca's native simulator and the project's FMU.

Two comparisons (deviation = max|err| / range of the variable, kaplantools.omc.compare):
- at the example's own experiment annotation (omc's default DASSL, Tolerance 1e-6): each simulator's
  global error grows to 10-1000 x its local tolerance (omc and rumoca's native run of DamLevelControl
  differ by 1.6e-4 of the gate angle's size there, by 1.3e-6 of its range at tolerance 1e-9), so the
  bound there is 1000 x Tolerance of the variable's largest magnitude;
- with every solver at tolerance 1e-9 (the only change to the experiment): what is left is the
  difference between the compilers' equations, and it must stay within 1e-4 of each variable's range
  (for the generator speed held by the 50 Hz bus in the FCR benches: against a reference at 1e-11, within a
  multiple of rtol |w|; tests/omc_support.py says why).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fmu_support import EXAMPLES, NATIVE_TWIN, BuiltFmus, built_fmus, recorded_key_variables
from omc_support import OMC_TIGHT_KNOWN_OPEN, reference_rtol, tight_excess, with_known_open
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.library import experiment_annotation
from kaplantools.simulation.native import simulate_native
from kaplantools.omc.compare import comparison_grid, deviations
from kaplantools.omc.simulation import OmcSimulation, simulate_models
from kaplantools.simulation.trajectories import Trajectories

TIGHT = 1e-9
# Top-level inputs cannot be driven in rumoca's native simulator: an example with inputs is compared with
# its native twin (tests/fmu_support.py NATIVE_TWIN, shared with tests/test_fmu_build.py).



@pytest.fixture(scope="session")
def omc_runs(omc_path: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, float | None], OmcSimulation]:
    # Each example is compiled once; the run at 1e-9 reruns that executable (checked against omc's own
    # simulate(..., tolerance=1e-9) below), which halves omc's compilations in the suite.
    return simulate_models(EXAMPLES, tmp_path_factory.mktemp("omc_simulate"), omc=omc_path, tolerances=(None, TIGHT),
                           reuse_build=True)


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


def _references(model: str, fmus: BuiltFmus, names: list[str], rtol: float | None) -> dict[str, Trajectories]:
    exp = experiment_annotation(model)
    native = simulate_native(NATIVE_TWIN.get(model, model), exp["StopTime"], exp["Interval"], outputs=names, rtol=rtol)
    fmu = simulate_fmu(fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=names,
                       rtol=rtol or exp.get("Tolerance", 1e-6))
    return {"rumoca native": native, "project FMU": fmu}


@pytest.mark.parametrize("model", EXAMPLES)
def test_example_simulates_in_omc_with_its_experiment(omc_runs, model: str) -> None:
    run = omc_runs[(model, None)]
    exp = experiment_annotation(model)
    assert "The simulation finished successfully" in run.log
    assert [m for m in run.messages if m.kind in ("Error", "Warning")] == []
    t = run.trajectories.time
    assert t[0] == 0.0 and t[-1] == pytest.approx(exp["StopTime"])
    # One point per Interval (and the event points on top).
    assert len(np.unique(t)) == pytest.approx(exp["StopTime"] / exp["Interval"] + 1, abs=5)


@pytest.mark.parametrize("model", EXAMPLES)
def test_omc_at_the_experiment_tolerance_agrees_with_native_and_fmu(omc_runs, fmus: BuiltFmus, model: str) -> None:
    omc = omc_runs[(model, None)].trajectories
    names = recorded_key_variables(model, omc.names)
    assert names, f"{model}: none of the key variables recorded"
    exp = experiment_annotation(model)
    bound = 1000 * exp.get("Tolerance", 1e-6)
    for label, ref in _references(model, fmus, names, None).items():
        grid = comparison_grid([omc, ref], 0.0, exp["StopTime"], exp["Interval"])
        for name in names:
            scale = np.abs(np.interp(grid, ref.time, ref[name])).max()
            err = np.abs(np.interp(grid, omc.time, omc[name]) - np.interp(grid, ref.time, ref[name])).max()
            assert err <= bound * max(scale, 1e-12), f"{model} {name}: omc vs {label} {err / scale:.2e} of its size"


@pytest.mark.parametrize("model", with_known_open(EXAMPLES, OMC_TIGHT_KNOWN_OPEN))
def test_omc_agrees_with_native_and_fmu_within_1e_4_of_the_range(omc_runs, fmus: BuiltFmus, model: str) -> None:
    omc = omc_runs[(model, TIGHT)].trajectories
    names = recorded_key_variables(model, omc.names)
    exp = experiment_annotation(model)
    # The bus-held speed of the FCR benches: against a reference at 1e-11 and in units of rtol |w| (omc_support).
    for label, ref in _references(model, fmus, names, reference_rtol(model, TIGHT)).items():
        grid = comparison_grid([omc, ref], 0.0, exp["StopTime"], exp["Interval"])
        assert len(grid) >= 0.9 * exp["StopTime"] / exp["Interval"]
        found = deviations(ref, omc, names, grid)
        excess = tight_excess(model, ref, omc, names, grid, TIGHT)
        worst = max(excess, key=excess.get)
        assert excess[worst] <= 1, (f"{model}: omc vs {label}: {worst} deviates {found[worst]:.2e} of its range, "
                                    f"{excess[worst]:.2f} times its bound")


def test_the_rerun_at_1e_9_gives_what_omcs_own_simulation_at_1e_9_gives(omc_runs, omc_path: Path, tmp_path: Path) -> None:
    """The session's runs at 1e-9 rerun the executable compiled for the experiment, with the tolerance of its
    setup file changed. omc's own simulate(..., tolerance=1e-9), compiled afresh, must give the same numbers
    to the bit: nothing but that setting differs between the two routes."""
    model = "KaplanHydro.Examples.DamLevelControl"
    own = simulate_models([model], tmp_path, omc=omc_path, tolerances=(TIGHT,))[(model, TIGHT)].trajectories
    rerun = omc_runs[(model, TIGHT)].trajectories
    assert "The simulation finished successfully" in omc_runs[(model, TIGHT)].log
    assert own.names == rerun.names and len(own.names) > 5
    np.testing.assert_array_equal(own.time, rerun.time)
    for name in own.names:
        np.testing.assert_array_equal(own[name], rerun[name], err_msg=name)
