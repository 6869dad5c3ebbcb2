"""FMUs exported by OpenModelica (scripts/build_fmus.py --tool omc) pass the FMI Compliance Checker in
Model Exchange and Co-Simulation and agree with the project-built FMU of the same example."""
from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy import simulate_fmu as fmpy_simulate

from omc_support import OMC_TIGHT_KNOWN_OPEN, OmcFmus, reference_rtol, tight_excess, with_known_open
from tool_gate import tool_or_skip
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


def _ccache() -> Path:
    found = shutil.which("ccache")
    if found is None:
        raise FileNotFoundError("ccache is not on PATH")
    return Path(found)


def test_omc_compiled_the_fmus_through_ccache(omc_fmus: OmcFmus) -> None:
    """With ccache on PATH, scripts/build_fmus.py --tool omc compiles through it (kaplantools.omc.ccache), so
    that omc's simulation runtime is compiled once for all examples. The sign in the binary: the source paths
    of the runtime's messages are relative to the build folder (ccache's base folder), not in omc's temporary
    export folder (<prefix>.fmutmp/sources/...), as a compile without ccache leaves them."""
    tool_or_skip(_ccache, "ccache", "install ccache (e.g. apt-get install ccache, or from https://ccache.dev)")
    model = "KaplanHydro.Examples.OpenLoopPlant"
    with zipfile.ZipFile(omc_fmus.path(model)) as fmu:
        binary = fmu.read(f"binaries/linux64/{short_name(model)}.so")
    assert b"../util/" in binary
    assert b".fmutmp/sources/util/" not in binary


# Known open differences of omc's Co-Simulation (CVODE at the experiment's tolerance) from the
# project's FMU on an example's own variables; each still runs and must still fail (strict), so a
# fix shows up as an unexpected pass:
OMC_CS_KNOWN_OPEN = {
    # omc's CS applies a time event that falls inside a communication step at the end of that step (see the
    # test below); driven by fmuCheck it does so for these events too (one step late):
    # 1.4e-2 pu in turbine.q at t = 10.2 s, fading with the water time constant.
    "KaplanHydro.Examples.IEEETurbineGateStep": "omc CS applies the gate step at the end of the communication step",
    # The load step at t = 10 s one 0.1 s step late: 0.1*0.1/(2H) = 1.7e-3 pu of speed; measured 1.8e-3 of
    # generator.w's size, bound 1e-3.
    "KaplanHydro.Examples.IslandLoadStep": "omc CS applies the load step at the end of the communication step",
    # The speed-reference step at t = 5 s one 0.1 s step late: hygov.c deviates 1.7e-2 at t = 5.1 s (bound 7.8e-4).
    "KaplanHydro.Examples.GridConnectedHYGOV": "omc CS applies the reference step at the end of the communication step",
    # The breaker opening at t = 5 s one 0.05 s step late: the free rotor accelerates at 1/(2H) = 0.17 pu/s, so the
    # speed runs 8e-3 pu behind; measured 4.8e-3 of generator.w's size, bound 1e-3.
    "KaplanHydro.Examples.LoadRejectionGoverned": "omc CS applies the breaker opening at the end of the communication step",
    # turbine.eta deviates 1.9e-3 for half a second (t = 193-193.5 s), bound 9.3e-4; 1e-9 elsewhere.
    "KaplanHydro.Examples.KaplanEfficiencyCurve": "omc CS deviates in turbine.eta around t = 193 s",
    # penstockElastic.p[20] deviates 196 Pa on the wave fronts, bound 147 Pa: pointwise values on a
    # front measure timing, which issue-style checks compare by peaks and arrival times instead.
    "KaplanHydro.Examples.GateStepElastic": "omc CS pressure on wave fronts beyond the pointwise bound",
}


def _with_known_open(models: list[str]) -> list:
    return with_known_open(models, OMC_CS_KNOWN_OPEN)


class _CsChecks:
    """fmuCheck's Co-Simulation run of an omc-built FMU at the experiment's interval, once per example."""

    def __init__(self, checker: Path, omc_fmus: OmcFmus) -> None:
        self._checker, self._fmus, self._runs = checker, omc_fmus, {}

    def __getitem__(self, model: str):
        if model not in self._runs:
            exp = experiment_annotation(model)
            self._runs[model] = check_fmu(self._fmus.path(model), "cs", exp["StopTime"], exp["Interval"],
                                          checker=self._checker)
        return self._runs[model]


@pytest.fixture(scope="module")
def omc_cs_checks(fmucheck_path: Path, omc_fmus: OmcFmus) -> _CsChecks:
    return _CsChecks(fmucheck_path, omc_fmus)


@pytest.mark.parametrize("model", EXAMPLES)
def test_omc_fmu_passes_the_checker_in_co_simulation(omc_cs_checks: _CsChecks, model: str) -> None:
    result = omc_cs_checks[model]
    assert result.ok, "\n".join(result.error_lines()) or result.log[-2000:]


@pytest.mark.parametrize("model", _with_known_open(EXAMPLES))
def test_omc_co_simulation_meets_the_project_fmu_within_the_tolerance_bound(omc_cs_checks: _CsChecks, fmus: BuiltFmus,
                                                                            model: str) -> None:
    exp = experiment_annotation(model)
    result = omc_cs_checks[model]
    assert result.ok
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


def test_omc_co_simulation_applies_a_time_event_inside_a_communication_step_at_the_step_end(
        omc_fmus: OmcFmus, fmus: BuiltFmus) -> None:
    """The cause of the time-event entries above, shown with fmpy as the Co-Simulation master: IEEETurbineGateStep's
    gate step at t = 10 s falls inside the communication step 9.9-10.2 s of a 0.3 s grid. The project's CS FMU
    locates it there (turbine.q at 10.2 s has risen, 0.630097 as in its Model Exchange run), omc's CS FMU applies it
    at the end of that step (turbine.q at 10.2 s still 0.6). On a grid with a communication point at 10 s both
    agree. Driven by fmuCheck at 0.1 s, omc's CS applies these events one step late as well, as it does for an event
    inside a step: fmuCheck's communication points presumably lie a rounding error off the event times (measured
    effect, not read from fmuCheck's sources)."""
    model = "KaplanHydro.Examples.IEEETurbineGateStep"
    runs = {}
    for label, path in (("omc", omc_fmus.path(model)), ("project", fmus.path(model))):
        for interval in (0.3, 0.1):
            res = fmpy_simulate(str(path), fmi_type="CoSimulation", stop_time=12.0, output_interval=interval,
                                output=["turbine.q"])
            runs[label, interval] = dict(zip(np.round(res["time"], 6), res["turbine.q"]))
    me = simulate_fmu(fmus.path(model), 12.0, output_interval=0.1, outputs=["turbine.q"], rtol=TIGHT)
    risen = float(np.interp(10.2, me.time, me["turbine.q"]))
    assert risen > 0.62  # the gate step 0.6 -> 0.9 has begun to raise the flow
    assert runs["project", 0.3][10.2] == pytest.approx(risen, abs=1e-4)
    assert runs["omc", 0.3][10.2] == pytest.approx(0.6, abs=1e-12)
    assert runs["omc", 0.1][10.2] == pytest.approx(risen, abs=1e-4)


@pytest.mark.parametrize("model", EXAMPLES)
def test_omc_fmu_passes_the_checker_in_model_exchange(fmucheck_path: Path, omc_fmus: OmcFmus, model: str) -> None:
    step = min(euler_check_step(omc_fmus.path(model), ME_STEPS), experiment_annotation(model)["StopTime"] / ME_STEPS)
    result = check_fmu(omc_fmus.path(model), "me", ME_STEPS * step, step, checker=fmucheck_path)
    assert result.ok, "\n".join(result.error_lines()) or result.log[-2000:]


@pytest.mark.parametrize("model", with_known_open(EXAMPLES, OMC_TIGHT_KNOWN_OPEN))
def test_omc_fmu_agrees_with_the_project_fmu_within_1e_4_of_the_range(omc_fmus: OmcFmus, fmus: BuiltFmus,
                                                                      model: str) -> None:
    exp = experiment_annotation(model)
    recorded = {v.name for v in read_model_description(str(fmus.path(model))).modelVariables}
    names = recorded_key_variables(model, recorded)
    # The bus-held speed of the FCR benches: against a reference at 1e-11 and in units of rtol |w| (omc_support).
    ours = simulate_fmu(fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=names,
                        rtol=reference_rtol(model, TIGHT))
    theirs = simulate_fmu(omc_fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=names,
                          rtol=TIGHT)
    grid = comparison_grid([ours, theirs], 0.0, exp["StopTime"], exp["Interval"])
    found = deviations(ours, theirs, names, grid)
    excess = tight_excess(model, ours, theirs, names, grid, TIGHT)
    worst = max(excess, key=excess.get)
    assert excess[worst] <= 1, (f"{model}: omc FMU vs project FMU: {worst} deviates {found[worst]:.2e} of its range, "
                                f"{excess[worst]:.2f} times its bound")
