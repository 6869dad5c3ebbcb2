"""Every project-built example FMU passes the FMI Compliance Checker in Model Exchange and Co-Simulation.

Co-Simulation runs the example's experiment at its output interval.  Model Exchange runs the checker's
forward Euler for 1000 steps at half the largest stable step 2/|fastest eigenvalue| (the 1 s blade
servomotor limits it to 2 s), so that a failure means the FMU, not an unstable integrator.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fmu_support import EXAMPLES, BuiltFmus, built_fmus
from kaplantools.fmu.compliance import (FMUCHECK_ENV, FmuCheckerNotFoundError, check_fmu, euler_check_step, euler_step_limit,
                                        find_fmucheck)
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.library import experiment_annotation

ME_STEPS = 1000


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


@pytest.mark.parametrize("model", EXAMPLES)
def test_project_fmu_passes_the_checker_in_co_simulation(fmucheck_path: Path, fmus: BuiltFmus, model: str) -> None:
    exp = experiment_annotation(model)
    result = check_fmu(fmus.path(model), "cs", exp["StopTime"], exp["Interval"], checker=fmucheck_path)
    assert result.ok, "\n".join(result.error_lines()) or result.log[-2000:]
    assert result.trajectories is not None
    assert result.trajectories.time[-1] == pytest.approx(exp["StopTime"])
    # The checker's run is the FMU's own Co-Simulation; it ends where fmpy's Model Exchange run ends,
    # compared at the first state (every example has one; not every example has a dam).
    state = first_state(fmus.path(model))
    me = simulate_fmu(fmus.path(model), exp["StopTime"], output_interval=exp["Interval"], outputs=[state])
    assert result.trajectories[state][-1] == pytest.approx(me[state][-1], rel=1e-4)


@pytest.mark.parametrize("model", EXAMPLES)
def test_project_fmu_passes_the_checker_in_model_exchange(fmucheck_path: Path, fmus: BuiltFmus, model: str) -> None:
    limit = euler_step_limit(fmus.path(model))
    step = min(euler_check_step(fmus.path(model), ME_STEPS), experiment_annotation(model)["StopTime"] / ME_STEPS)
    result = check_fmu(fmus.path(model), "me", ME_STEPS * step, step, checker=fmucheck_path)
    assert result.ok, "\n".join(result.error_lines()) or result.log[-2000:]
    assert np.all(np.isfinite(result.trajectories[first_state(fmus.path(model))]))


def first_state(fmu: Path) -> str:
    """Name of the FMU's first continuous state (the variable its first derivative is the derivative of)."""
    from fmpy import read_model_description

    derivatives = read_model_description(str(fmu)).derivatives
    assert derivatives, f"{fmu.name} has no continuous state"
    return derivatives[0].variable.derivative.name


def test_euler_step_limit_is_set_by_the_blade_servo(fmus: BuiltFmus) -> None:
    # KaplanTurbine: T_servo*der(theta) = theta_command - theta with T_servo = 1 s, eigenvalue -1/s:
    # forward Euler is stable below 2 s; the plant's other modes are slower (thesis plant: ~38 s).
    assert euler_step_limit(fmus.path("KaplanHydro.Examples.OpenLoopPlant")) == pytest.approx(2.0, rel=1e-5)


def test_a_missing_checker_is_a_clear_error(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(FMUCHECK_ENV, str(tmp_path / "no-fmuCheck"))
    with pytest.raises(FmuCheckerNotFoundError, match="no-fmuCheck"):
        find_fmucheck()


def test_bad_check_arguments_are_rejected(fmus: BuiltFmus) -> None:
    fmu = fmus.path("KaplanHydro.Examples.OpenLoopPlant")
    with pytest.raises(ValueError, match="OpenLoopPlant.fmu: unknown check mode 'xml'"):
        check_fmu(fmu, "xml", 10, 1)
    with pytest.raises(ValueError, match="step"):
        check_fmu(fmu, "cs", 10, 0)


def test_a_checker_error_makes_the_result_fail(fmucheck_path: Path, fmus: BuiltFmus, tmp_path: Path) -> None:
    # An FMU whose binary is missing cannot be loaded: the checker must report an error.
    import zipfile

    src = fmus.path("KaplanHydro.Examples.OpenLoopPlant")
    broken = tmp_path / "OpenLoopPlant.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(broken, "w") as zout:
        for item in zin.namelist():
            if not item.startswith("binaries/"):
                zout.writestr(item, zin.read(item))
    result = check_fmu(broken, "cs", 1000, 100, checker=fmucheck_path)
    assert not result.ok and (result.errors > 0 or result.returncode != 0)


def test_enumerations_are_integer_ordinals_and_the_fmu_validates(fmus: BuiltFmus) -> None:
    # WaterHammer: ElasticPenstock.friction (KaplanHydro.Types.PipeFriction, Coefficient = 1) and
    # ValveClosure law (KaplanHydro.Types.ValveClosure) are enumerations. rumoca's export has no
    # literal names, so they are Integer ordinals (layout.py), which FMI 2.0 and fmpy accept.
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    from kaplantools.fmu.layout import ENUMERATION_NOTE

    fmu = fmus.path("KaplanHydro.Examples.WaterHammer")
    assert validate_fmu(str(fmu)) == []
    by_name = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    for name in ("penstock.friction", "valve.law"):
        assert by_name[name].type == "Integer" and by_name[name].declaredType is None
        assert ENUMERATION_NOTE in by_name[name].description
    assert by_name["penstock.friction"].start == "1"  # friction = PipeFriction.Coefficient, the first literal
