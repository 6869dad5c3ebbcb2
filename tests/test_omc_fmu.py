"""FMUs exported by OpenModelica (scripts/build_fmus.py --tool omc) pass the FMI Compliance Checker in
Model Exchange and Co-Simulation and agree with the project-built FMU of the same example."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from omc_support import OmcFmus
from fmu_support import EXAMPLES, BuiltFmus, built_fmus, recorded_key_variables
from kaplantools.fmu.compliance import check_fmu, euler_check_step
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.library import experiment_annotation, short_name
from kaplantools.omc.compare import comparison_grid, deviations

TIGHT = 1e-9
ME_STEPS = 1000


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


@pytest.mark.parametrize("model", EXAMPLES)
def test_omc_fmu_is_fmi2_model_exchange_and_co_simulation(omc_fmus: OmcFmus, model: str) -> None:
    md = read_model_description(str(omc_fmus.path(model)))
    assert md.fmiVersion == "2.0" and md.modelExchange is not None and md.coSimulation is not None
    assert md.generationTool.startswith("OpenModelica")
    assert float(md.defaultExperiment.stopTime) == experiment_annotation(model)["StopTime"]


# Known open differences of omc's Co-Simulation (CVODE at the experiment's tolerance) from the
# project's FMU on an example's own variables; each still runs and must still fail (strict), so a
# fix shows up as an unexpected pass:
OMC_CS_KNOWN_OPEN = {
    # omc's CS reacts to the gate step at t = 10 s about one communication step late
    # (1.4e-2 pu in turbine.q at t = 10.2 s, fading with the water time constant).
    "KaplanHydro.Examples.IEEETurbineGateStep": "omc CS reacts to the time event one communication step late",
    # turbine.eta deviates 1.9e-3 for half a second (t = 193-193.5 s), bound 9.3e-4; 1e-9 elsewhere.
    "KaplanHydro.Examples.KaplanEfficiencyCurve": "omc CS deviates in turbine.eta around t = 193 s",
    # penstockElastic.p[20] deviates 196 Pa on the wave fronts, bound 147 Pa: pointwise values on a
    # front measure timing, which issue-style checks compare by peaks and arrival times instead.
    "KaplanHydro.Examples.GateStepElastic": "omc CS pressure on wave fronts beyond the pointwise bound",
    # The same late reaction to the speed-reference step at t = 5 s: omc's CS trajectories are the project FMU's
    # delayed by one communication step (0.1 s); hygov.c deviates 1.7e-2 at t = 5.1 s (bound 7.8e-4), and
    # compared with the project FMU shifted by 0.1 s every key variable agrees within 1.4e-5 (grid.delta 1.5e-4).
    "KaplanHydro.Examples.GridConnectedHYGOV": "omc CS reacts to the time event one communication step late",
}


def _with_known_open(models: list[str]) -> list:
    return [pytest.param(m, marks=pytest.mark.xfail(strict=True, reason=OMC_CS_KNOWN_OPEN[m]))
            if m in OMC_CS_KNOWN_OPEN else m for m in models]


@pytest.mark.parametrize("model", _with_known_open(EXAMPLES))
def test_omc_fmu_passes_the_checker_in_co_simulation(fmucheck_path: Path, omc_fmus: OmcFmus, fmus: BuiltFmus,
                                                     model: str) -> None:
    exp = experiment_annotation(model)
    result = check_fmu(omc_fmus.path(model), "cs", exp["StopTime"], exp["Interval"], checker=fmucheck_path)
    assert result.ok, "\n".join(result.error_lines()) or result.log[-2000:]
    # With --fmiFlags=s:cvode the CS part integrates with CVODE at the experiment's tolerance (1e-6),
    # so it meets the project FMU within the tolerance-limited bound of tests/test_omc_simulate.py.
    cs = result.trajectories
    names = recorded_key_variables(model, cs.names)
    ref = simulate_fmu(fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=names, rtol=TIGHT)
    grid = comparison_grid([cs, ref], 0.0, exp["StopTime"], exp["Interval"])
    for name in names:
        want = np.interp(grid, ref.time, ref[name])
        err = np.abs(np.interp(grid, cs.time, cs[name]) - want).max()
        assert err <= 1000 * exp.get("Tolerance", 1e-6) * np.abs(want).max(), f"{model} {name}"


@pytest.mark.parametrize("model", EXAMPLES)
def test_omc_fmu_passes_the_checker_in_model_exchange(fmucheck_path: Path, omc_fmus: OmcFmus, model: str) -> None:
    step = min(euler_check_step(omc_fmus.path(model), ME_STEPS), experiment_annotation(model)["StopTime"] / ME_STEPS)
    result = check_fmu(omc_fmus.path(model), "me", ME_STEPS * step, step, checker=fmucheck_path)
    assert result.ok, "\n".join(result.error_lines()) or result.log[-2000:]


@pytest.mark.parametrize("model", EXAMPLES)
def test_omc_fmu_agrees_with_the_project_fmu_within_1e_4_of_the_range(omc_fmus: OmcFmus, fmus: BuiltFmus,
                                                                      model: str) -> None:
    exp = experiment_annotation(model)
    recorded = {v.name for v in read_model_description(str(fmus.path(model))).modelVariables}
    names = recorded_key_variables(model, recorded)
    ours = simulate_fmu(fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=names, rtol=TIGHT)
    theirs = simulate_fmu(omc_fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=names,
                          rtol=TIGHT)
    grid = comparison_grid([ours, theirs], 0.0, exp["StopTime"], exp["Interval"])
    found = deviations(ours, theirs, names, grid)
    worst = max(found, key=found.get)
    assert found[worst] <= 1e-4, f"{model}: omc FMU vs project FMU: {worst} deviates {found[worst]:.2e} of its range"
