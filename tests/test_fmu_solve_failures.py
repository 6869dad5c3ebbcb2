"""Solves that fail loudly (kaplantools/fmu/blt.py _newton_check, wrapper.c block_failure), start checks
in order, refused horizons, and the automatic Co-Simulation integrator on a stiff plant.

tests/models/NoRealRoot.mo has the nonlinear block z*z = t_end - time with t_end = 0.999: its real root
z = sqrt(t_end - t) ends at t_end, so that every simulator must stop there.  Before these checks the FMU
kept Newton's last iterate and reported success up to t = 3.  The expected values are that closed form
(z, and x = 2/3 (t_end^1.5 - (t_end - t)^1.5) for x' = z, x(0) = 0) and the time t_end where the root ends.
tests/models/NoRealRootEvents.mo reads the same block in event indicators and a when-clause, so that the paths
other than the model evaluation can be called on their own after t_end.

tests/models/SlowRoot.mo has triple roots (k*e^3 + c*e = 0, c tiny), where Newton converges linearly (e shrinks
by 2/3 an iteration) and stops once k*|e|^3 < 1e-12, i.e. |e| < 1e-6 for k = 1e6: the scaled Newton step there is
|e|/3 / (1 + |z|), between about 1e-7 and 3.4e-7 (closed form) -- a solve accepted at rtol 1e-6 and refused at 1e-9.
"""
from __future__ import annotations

import re
import shutil
import time
from ctypes import c_double as ca_double
from pathlib import Path
from typing import Any

import casadi as ca
import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.simulation import instantiate_fmu

from fmu_support import BuiltFmus, built_fmus
from time_limit import time_limit
from kaplantools.fmu import FmuSimulationError, ModelAssertionError, simulate_fmu
from kaplantools.fmu.blt import BACKWARD_ERROR, _newton_check
from kaplantools.fmu.build import build_fmu_from_dae
from kaplantools.fmu.dae import load_dae_source
from kaplantools.sweep.engine import FAILED, OK, run_cases
from kaplantools.sweep.runners import FmuRunnerFactory

MODELS = Path(__file__).resolve().parent / "models"
MODEL_FILE = MODELS / "NoRealRoot.mo"
SLOW_BLOCK_TEXT = "unknowns z; equations @1=(z-time), ((k*(@1*sq(@1)))+(c*(z-time))) = 0"
T_END = 0.999  # NoRealRoot.t_end
BLOCK_TEXT = "unknowns z; equations sq(z) = (t_end-time)"  # the block as solved: CasADi writes z*z as sq(z)
FAILED_AT = re.compile(r"did not converge at t = ([0-9.eE+-]+)")
CVODE_AT = re.compile(r"At t = ([0-9.eE+-]+)[ ,]")
# fmpy's CVode wrapper reports the FMU's fmi2Error in its right-hand-side callback as an exception that
# ctypes cannot raise (it prints it and CVode sees the failure): expected in the failing runs here.
pytestmark = pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
#: Every test here runs in seconds; the stiff-plant run took over 300 s before the stiffness probe.
TEST_TIME_LIMIT = 60


@pytest.fixture(autouse=True)
def _time_bound():
    with time_limit(TEST_TIME_LIMIT):
        yield


@pytest.fixture(scope="module")
def no_root_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    dae = load_dae_source(MODEL_FILE.read_text(), "NoRealRoot")
    return build_fmu_from_dae(dae, tmp_path_factory.mktemp("no_root"), experiment={"StopTime": 3.0, "Tolerance": 1e-6})


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


def _build(tmp_path_factory: pytest.TempPathFactory, name: str, stop_time: float) -> Path:
    dae = load_dae_source((MODELS / f"{name}.mo").read_text(), name)
    return build_fmu_from_dae(dae, tmp_path_factory.mktemp(name), experiment={"StopTime": stop_time, "Tolerance": 1e-6})


@pytest.fixture(scope="module")
def slow_root_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _build(tmp_path_factory, "SlowRoot", 1.0)


@pytest.fixture(scope="module")
def no_root_events_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _build(tmp_path_factory, "NoRealRootEvents", 3.0)


def _failure_times(text: str) -> list[float]:
    return [float(m) for m in FAILED_AT.findall(text)]


def test_the_block_solves_while_its_root_exists(no_root_fmu: Path) -> None:
    # The convergence check must not refuse a valid root, also where it approaches the double root z = 0.
    res = simulate_fmu(no_root_fmu, 0.99, 0.01, outputs=["z", "x"])
    t = res.time
    assert np.allclose(res["z"], np.sqrt(T_END - t), rtol=1e-6, atol=1e-9)
    assert np.allclose(res["x"], 2.0 / 3.0 * (T_END ** 1.5 - (T_END - t) ** 1.5), rtol=1e-4, atol=1e-7)


def test_model_exchange_fails_where_the_root_ends_naming_the_block(no_root_fmu: Path) -> None:
    with pytest.raises(FmuSimulationError) as error:
        simulate_fmu(no_root_fmu, 3.0, 0.01, outputs=["z", "x"])
    text = str(error.value)
    assert not isinstance(error.value, ModelAssertionError)
    assert "solving the nonlinear block" in text and BLOCK_TEXT in text, text
    assert "scaled residual" in text and "scaled Newton step" in text
    # The run stopped where the root ends, within one output interval (0.01 s): the last failed evaluation
    # lies after t_end and CVode's stopping time ("At t = ...") next to it. fmpy's callback turns the FMU's
    # fmi2Error into an exception that ctypes swallows, so CVode sees either an unrecoverable failure (it
    # stops at its last accepted time, before t_end) or a recoverable one (it retries with smaller steps
    # until it is stuck at t_end); both are failures at the root's end.
    stopped = _failure_times(text)[-1]
    cvode_stopped = float(CVODE_AT.search(text).group(1))
    assert T_END <= stopped < T_END + 0.01, text
    assert abs(cvode_stopped - T_END) < 0.01, text


def test_co_simulation_fails_where_the_root_ends_naming_the_block(no_root_fmu: Path) -> None:
    logged: list[tuple[int, str]] = []

    def logger(_env: Any, _name: Any, status: int, _category: Any, message: bytes) -> None:
        logged.append((int(status), message.decode()))

    with pytest.raises(Exception, match="fmi2DoStep failed"):
        fmpy.simulate_fmu(str(no_root_fmu), fmi_type="CoSimulation", stop_time=3.0, output_interval=0.01,
                          output=["z"], logger=logger)
    errors = [m for s, m in logged if s == 3]  # fmi2Error
    assert len(errors) == 1, errors
    text = errors[0]
    # First the smaller steps (down to the smallest allowed), then the block's own failure.
    assert text.startswith("internal step size too small after retrying with smaller steps"), text
    assert BLOCK_TEXT in text and "scaled residual" in text
    assert T_END <= _failure_times(text)[-1] < T_END + 1e-9, text


@pytest.mark.parametrize("driver", ["lean", "compiled"])
def test_a_sweep_row_of_a_case_without_a_root_fails_with_the_block_message(no_root_fmu: Path, driver: str) -> None:
    # t_end = 5 keeps the root over the whole horizon (an ok row); t_end = 0.5 ends it inside.
    factory = FmuRunnerFactory(no_root_fmu, 2.0, 0.1, ("z", "x"), 1e-6, driver)
    rows = run_cases(factory, [{"t_end": 5.0}, {"t_end": 0.5}], ("z", "x"), 2.0)
    assert rows[0].status == OK
    assert rows[0].results["z:final"] == pytest.approx(np.sqrt(5.0 - 2.0), rel=1e-6)
    assert rows[1].status == FAILED
    assert BLOCK_TEXT in rows[1].error and "did not converge" in rows[1].error, rows[1].error
    assert all(0.5 <= t < 0.501 for t in _failure_times(rows[1].error)[-1:]), rows[1].error


def test_setup_experiment_refuses_a_stop_time_before_the_start(no_root_fmu: Path) -> None:
    md = read_model_description(str(no_root_fmu))
    unzipped = extract(str(no_root_fmu))
    logged: list[str] = []

    def logger(_env: Any, _name: Any, _status: int, _category: Any, message: bytes) -> None:
        logged.append(message.decode())

    fmu = instantiate_fmu(unzipped, md, "CoSimulation", logger=logger)
    try:
        with pytest.raises(FMICallException) as error:
            fmu.setupExperiment(startTime=10.0, stopTime=5.0)
        assert error.value.status == 3  # fmi2Error
        assert logged and "the stop time must lie after the start time" in logged[-1], logged
        # A stop time equal to the start leaves nothing to simulate (before: accepted).
        with pytest.raises(FMICallException) as error:
            fmu.setupExperiment(startTime=10.0, stopTime=10.0)
        assert error.value.status == 3
        assert "start time 10 and stop time 10: the stop time must lie after the start time" in logged[-1], logged
        # Without stopTimeDefined the stop time is no end of the experiment.
        fmu.setupExperiment(startTime=10.0)
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


@pytest.mark.parametrize(("stop", "interval", "message"), [
    (-100.0, 10.0, "stop_time = -100.0 must be a finite time after the start (0)"),
    (0.0, 1.0, "stop_time = 0.0 must be a finite time after the start (0)"),
    (10.0, 0.0, "output_interval = 0.0 must be a positive, finite time"),
    (10.0, -1.0, "output_interval = -1.0 must be a positive, finite time"),
    # 1e12 points of 3 values (time, z, x) at 32 bytes each: 96 TB, far above the 1 GiB limit.
    (1e12, 1.0, "1e+12 output points"),
])
def test_simulate_fmu_refuses_bad_horizons_before_any_work(no_root_fmu: Path, stop: float, interval: float,
                                                            message: str) -> None:
    started = time.perf_counter()
    with pytest.raises(FmuSimulationError) as error:
        simulate_fmu(no_root_fmu, stop, interval, outputs=["z", "x"])
    assert message in str(error.value)
    if "points" in message:
        assert "coarser output_interval" in str(error.value)
    assert time.perf_counter() - started < 5.0  # refused up front (before: hung, or grew memory without end)


@pytest.mark.parametrize(("params", "message"), [
    ({"turbine.r": 0.0}, "KaplanTurbine: mean runner radius r = 0 m must be positive"),
    ({"penstock.A": 0.0}, "Penstock: cross-sectional area A = 0 m2 must be positive"),
    ({"penstock.A": float("nan")}, "Penstock: cross-sectional area A = nan m2 must be positive"),
])
def test_bad_parameters_are_blamed_on_their_own_component(fmus: BuiltFmus, params: dict[str, float],
                                                          message: str) -> None:
    # Before: "the initialization did not converge ... residual nan ... in source.Q_command = source.Q_fixed".
    with pytest.raises(ModelAssertionError) as error:
        simulate_fmu(fmus.path("KaplanHydro.Examples.OpenLoopPlant"), 10.0, 1.0, start_values=params, outputs=[])
    assert str(error.value) == message


def test_a_nan_parameter_without_an_assert_is_named(fmus: BuiltFmus) -> None:
    with pytest.raises(FmuSimulationError, match=r"parameter dam\.h_start is NaN"):
        simulate_fmu(fmus.path("KaplanHydro.Examples.OpenLoopPlant"), 10.0, 1.0,
                     start_values={"dam.h_start": float("nan")}, outputs=[])


def test_automatic_co_simulation_switches_to_rodas3_on_a_stiff_plant(fmus: BuiltFmus) -> None:
    # dam.A = 1e-6 m2 turns the reservoir level and the penstock flow into a fast, badly scaled oscillation:
    # the explicit method ran for more than 300 s on the 200000 s horizon, RODAS3 alone needs about 0.4 s.
    stats: list[str] = []

    def logger(_env: Any, _name: Any, _status: int, category: bytes, message: bytes) -> None:
        if category == b"logStatistics":
            stats.append(message.decode())

    started = time.perf_counter()
    res = fmpy.simulate_fmu(str(fmus.path("KaplanHydro.Examples.OpenLoopPlant")), fmi_type="CoSimulation",
                            stop_time=200000.0, output_interval=100.0, output=["dam.h"],
                            start_values={"dam.A": 1e-6, "_cs_integrator": 0}, debug_logging=True, logger=logger)
    elapsed = time.perf_counter() - started
    assert elapsed < 20.0, stats[-1:]
    assert any(m.startswith("switched to the implicit integrator") for m in stats), stats
    final = stats[-1]
    assert final.startswith("integrator statistics") and "final=implicit" in final, final
    # The same run with RODAS3 throughout reaches the same level (an independent integration).
    ref = fmpy.simulate_fmu(str(fmus.path("KaplanHydro.Examples.OpenLoopPlant")), fmi_type="CoSimulation",
                            stop_time=200000.0, output_interval=100.0, output=["dam.h"],
                            start_values={"dam.A": 1e-6, "_cs_integrator": 2})
    assert res["dam.h"][-1] == pytest.approx(ref["dam.h"][-1], rel=1e-4)


@pytest.mark.parametrize("route", ["simulate_fmu", "lean", "fmpy", "compiled"])
def test_the_block_tolerance_follows_the_experiments_tolerance(slow_root_fmu: Path, route: str) -> None:
    # Before, every route called fmi2SetupExperiment without the tolerance: the FMU checked at its default 1e-6
    # and accepted the solves of SlowRoot (scaled step ~3e-7) at rtol 1e-9 too.
    def run(rtol: float) -> tuple[bool, str, float]:
        if route == "simulate_fmu":
            try:
                res = simulate_fmu(slow_root_fmu, 1.0, 0.1, outputs=["z"], rtol=rtol)
            except FmuSimulationError as error:
                return False, str(error), np.nan
            return True, "", float(np.max(np.abs(res["z"] - res.time)))
        factory = FmuRunnerFactory(slow_root_fmu, 1.0, 0.1, ("z",), rtol, route)
        row = run_cases(factory, [{}], ("z",), 1.0)[0]
        return row.status == OK, row.error or "", abs(row.results["z:final"] - 1.0) if row.status == OK else np.nan

    solved, _, deviation = run(1e-6)
    assert solved
    # The block's iterates lie within 1e-6 of the root z = time (Newton's stop at k*|e|^3 < 1e-12); not closer
    # than 1e-8 either: the solve really is only that good (it is the tolerance that accepts it).
    assert 1e-8 < deviation < 1e-6, deviation
    solved, message, _ = run(1e-9)
    assert not solved
    assert SLOW_BLOCK_TEXT in message and "did not converge" in message, message
    assert "(tolerance 1e-09)" in message, message


def test_the_start_is_judged_by_the_blocks_measures_and_tolerance(slow_root_fmu: Path) -> None:
    # y_start = 1: the start problem's Newton ends within 1e-6 of the root y = 0 of k*y^3 + c*y = 0, with a scaled
    # residual of ~1e-12 (below the old fixed 1e-8, which accepted it at any rtol) and a scaled step of ~3e-7.
    res = simulate_fmu(slow_root_fmu, 1.0, 0.5, outputs=["y"], rtol=1e-6, start_values={"y_start": 1.0})
    assert 1e-8 < abs(res["y"][0]) < 1e-6
    with pytest.raises(FmuSimulationError) as error:
        simulate_fmu(slow_root_fmu, 1.0, 0.5, outputs=["y"], rtol=1e-9, start_values={"y_start": 1.0})
    text = str(error.value)
    assert "the initialization did not converge: largest scaled residual" in text, text
    step = re.search(r"largest scaled Newton step ([0-9.e+-]+) in y \(tolerance 1e-09\)", text)
    assert step and 1e-7 < float(step.group(1)) < 3.4e-7, text
    # The default start lies on the roots: nothing to refuse at the tight tolerance (the start alone: the run-time
    # block would fail after it, as the test above shows).
    md = read_model_description(str(slow_root_fmu))
    fmu = instantiate_fmu(extract(str(slow_root_fmu)), md, "ModelExchange")
    unzipped = fmu.unzipDirectory
    try:
        fmu.setupExperiment(tolerance=1e-9, startTime=0.0, stopTime=1.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        assert fmu.getReal([next(v.valueReference for v in md.modelVariables if v.name == "y")]) == [0.0]
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


def _ready_after_the_root_ends(fmu_path: Path, logged: list[tuple[int, str]]):  # noqa: ANN202 - fmpy's FMU2Model
    """An ME instance of NoRealRootEvents initialised at t = 0 and set to t = 2 (no root), nothing evaluated there."""
    md = read_model_description(str(fmu_path))

    def logger(_env: Any, _name: Any, status: int, _category: Any, message: bytes) -> None:
        logged.append((int(status), message.decode()))

    fmu = instantiate_fmu(extract(str(fmu_path)), md, "ModelExchange", logger=logger)
    fmu.setupExperiment(tolerance=1e-6, startTime=0.0, stopTime=3.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    while fmu.newDiscreteStates()[0]:
        pass
    fmu.enterContinuousTimeMode()
    fmu.setTime(2.0)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


@pytest.mark.parametrize("path", ["event indicators", "discrete update", "directional derivative"])
def test_every_path_that_solves_the_block_fails_on_it(no_root_events_fmu: Path, path: str) -> None:
    # Before, these functions re-solved the block unchecked: at t = 2 they returned fmi2OK with Newton's last iterate.
    logged: list[tuple[int, str]] = []
    fmu, refs = _ready_after_the_root_ends(no_root_events_fmu, logged)
    unzipped = fmu.unzipDirectory
    try:
        with pytest.raises(FMICallException) as error:
            if path == "event indicators":
                z = (ca_double * 2)()
                fmu.getEventIndicators(z, 2)
            elif path == "discrete update":
                fmu.enterEventMode()
                fmu.newDiscreteStates()
            else:
                fmu.getDirectionalDerivative([refs["der(x)"]], [refs["x"]], [1.0])
        assert error.value.status == 3  # fmi2Error
        errors = [m for s, m in logged if s == 3]
        assert len(errors) == 1, errors
        assert "solving the nonlinear block" in errors[0] and BLOCK_TEXT in errors[0], errors
        assert "did not converge at t = 2," in errors[0] and "scaled residual" in errors[0], errors
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


def test_a_scalar_block_at_round_off_is_not_reported_as_failed() -> None:
    # r = (a + 0.01 z^2) - (a + 0.01) with a = 1e10: the root z = 1 is only determined to about 1e-4, since one unit
    # in the last place of a (2^-19 = 1.9e-6) moves 0.01 z^2 by that much (closed form). At z = 1 + 1e-4 the residual
    # is one or two such units, 1e-16 of its terms; r / r' = 1e-4 / 2 there measured only that, and failed the solve.
    z, a = ca.SX.sym("z"), ca.SX.sym("a")
    r = (a + 0.01 * z * z) - (a + 0.01)
    check = _newton_check(0, z, [a], r, ca.jacobian(r, z))
    residual, step = (float(v) for v in check(1.0 + 1e-4, 1e10).full().ravel())
    assert 0.0 < residual <= 2 * 2.0 ** -19 / 2e10 < BACKWARD_ERROR
    assert step == 0.0
    # An iterate above round-off is measured as before: at z = 1.5, r = 0.0125, r' = 0.03, step = (0.0125/0.03) / 2.5.
    residual, step = (float(v) for v in check(1.5, 1e10).full().ravel())
    assert residual > BACKWARD_ERROR
    assert step == pytest.approx(0.0125 / 0.03 / 2.5, rel=1e-3)
