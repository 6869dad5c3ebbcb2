"""Stiff Co-Simulation (RODAS3 with the exact Jacobian) and fmi2GetDirectionalDerivative.

The stiff model tests/models/StiffServoReservoir.mo is linear with a sinusoidal
input, so its reference is the closed form x(t) = e^{At}(x0 - xp(0)) + xp(t),
xp(t) = Im[(i w I - A)^-1 B e^{i w t}] (matrix exponential by scipy), independent
of the FMU code; rumoca's native simulator is a second reference.  Directional
derivatives are checked against central differences through the FMU's own
fmi2GetDerivatives / fmi2GetReal (fmpy's low-level API).
"""
from __future__ import annotations

import ctypes
import re
import shutil
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Any

import fmpy
import numpy as np
import pytest
import rumoca
import scipy.linalg
from fmpy import extract, read_model_description
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.validation import validate_fmu

from fmu_support import BuiltFmus, EXAMPLES, built_fmus
from kaplantools.fmu.build import build_fmu_from_dae
from kaplantools.fmu.dae import load_dae_source

MODEL_FILE = Path(__file__).resolve().parent / "models" / "StiffServoReservoir.mo"
T_SERVO, T_RES, PERIOD, H_START, STOP = 0.1, 36000.0, 21600.0, 0.5, 86400.0
TOLERANCE = 1e-8  # experiment(Tolerance=1e-8) of the model: the FMU's default relative tolerance
INTERVAL = 432.0
AUTO, EXPLICIT, IMPLICIT = 0, 1, 2


@pytest.fixture(scope="module")
def stiff_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    dae = load_dae_source(MODEL_FILE.read_text(), "StiffServoReservoir")
    return build_fmu_from_dae(dae, tmp_path_factory.mktemp("stiff"), experiment={"StopTime": STOP, "Tolerance": TOLERANCE})


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


def linear_closed_form(a: np.ndarray, b: np.ndarray, x_start: np.ndarray, t: np.ndarray) -> np.ndarray:
    """x' = a x + b sin(w t), x(0) = x_start, with w = 2 pi / PERIOD; one row per time."""
    w = 2 * np.pi / PERIOD
    amp = np.linalg.solve(1j * w * np.eye(len(b)) - a, b)
    xp = lambda s: np.imag(amp * np.exp(1j * w * s))  # noqa: E731
    x0 = x_start - xp(0.0)
    return np.array([scipy.linalg.expm(a * s) @ x0 + xp(s) for s in t])


def closed_form(t: np.ndarray) -> dict[str, np.ndarray]:
    a = np.array([[-1 / T_SERVO, 0.0], [1 / T_RES, -1 / T_RES]])
    x = linear_closed_form(a, np.array([1 / T_SERVO, 0.0]), np.array([0.0, H_START]), t)
    return {"y": x[:, 0], "h": x[:, 1]}


def cosimulate(path: Path, integrator: int, stop_time: float = STOP) -> tuple[Any, dict[str, int]]:
    messages: list[tuple[str, str]] = []
    res = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=stop_time, output_interval=INTERVAL,
                            output=["y", "h"], start_values={"_cs_integrator": integrator}, debug_logging=True,
                            logger=lambda env, inst, status, cat, msg: messages.append((cat.decode(), msg.decode())))
    stats = [m for c, m in messages if c == "logStatistics" and m.startswith("integrator statistics")]
    assert len(stats) == 1, messages
    counts = {k: int(v) for k, v in re.findall(r"(\w+)=(\d+)", stats[0])}
    counts["switched_to_implicit"] = sum(m.startswith("switched to the implicit") for c, m in messages if c == "logStatistics")
    return res, counts


def range_error(got: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(got - ref)) / np.ptp(ref))


@pytest.mark.parametrize("integrator", [AUTO, EXPLICIT, IMPLICIT], ids=["auto", "explicit", "implicit"])
def test_stiff_model_matches_the_closed_form_with_each_integrator(stiff_fmu: Path, integrator: int) -> None:
    res, counts = cosimulate(stiff_fmu, integrator)
    ref = closed_form(np.asarray(res["time"]))
    for name in ("y", "h"):
        assert range_error(np.asarray(res[name]), ref[name]) < 1e-6, (name, counts)
    if integrator == IMPLICIT:
        assert counts["jacobians"] >= counts["steps"] > 0 and counts["switches"] == 0
    if integrator == EXPLICIT:
        assert counts["jacobians"] == 0 and counts["switches"] == 0


def test_explicit_and_implicit_cosimulation_agree(stiff_fmu: Path) -> None:
    explicit, _ = cosimulate(stiff_fmu, EXPLICIT)
    implicit, _ = cosimulate(stiff_fmu, IMPLICIT)
    for name in ("y", "h"):
        assert range_error(np.asarray(implicit[name]), np.asarray(explicit[name])) < 1e-6


def test_automatic_choice_detects_the_stiff_servo(stiff_fmu: Path) -> None:
    # The servo's eigenvalue -1/T_servo bounds Dormand-Prince to h < ~3.3 T_servo over the
    # whole day, RODAS3 is not bounded: the switch must come early and save most steps.
    _, explicit = cosimulate(stiff_fmu, EXPLICIT)
    _, auto = cosimulate(stiff_fmu, AUTO)
    assert auto["switched_to_implicit"] == 1
    assert explicit["steps"] > STOP / (3.3 * T_SERVO) * 0.9
    assert auto["steps"] < explicit["steps"] / 10
    assert auto["rhs"] < explicit["rhs"] / 10


def test_stiff_model_matches_native_simulation(stiff_fmu: Path) -> None:
    native = rumoca.Session().loads(MODEL_FILE.read_text(), model="StiffServoReservoir").simulate(t=(0.0, STOP), dt=INTERVAL)
    res, _ = cosimulate(stiff_fmu, AUTO)
    t = np.asarray(native.time)
    for name in ("y", "h"):
        got = np.interp(t, np.asarray(res["time"]), np.asarray(res[name]))
        # rumoca's own default tolerance bounds this comparison, not the FMU's.
        assert range_error(got, np.asarray(native[name])) < 1e-4, name


def test_invalid_integrator_choice_is_refused(stiff_fmu: Path) -> None:
    messages: list[str] = []
    with pytest.raises(Exception):
        fmpy.simulate_fmu(str(stiff_fmu), fmi_type="CoSimulation", stop_time=10.0, start_values={"_cs_integrator": 4},
                          logger=lambda env, inst, status, cat, msg: messages.append(msg.decode()))
    # 3 is RODAS3 with dense linear algebra (tests/test_fmu_cosim_band.py); the message lists the choices.
    assert any("_cs_integrator = 4: use 0 (automatic), 1 (explicit), 2 (implicit) or 3 (implicit, dense)" in m
               for m in messages), messages


# ---------------------------------------------------------------- directional derivatives


def _structure(path: Path) -> tuple[dict[int, str], dict[str, list[str] | None]]:
    """Variable names by index, and the declared dependencies of each output and derivative."""
    with zipfile.ZipFile(path) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    names = {i: v.get("name") for i, v in enumerate(root.find("ModelVariables"), start=1)}
    deps: dict[str, list[str] | None] = {}
    for section in ("Outputs", "Derivatives"):
        el = root.find(f"ModelStructure/{section}")
        for unknown in [] if el is None else el:
            d = unknown.get("dependencies")
            deps[names[int(unknown.get("index"))]] = None if d is None else [names[int(k)] for k in d.split()]
    return names, deps


def _instantiate(path: Path, unzipped: Path, kind: str) -> Any:
    md = read_model_description(str(path))
    if kind == "ModelExchange":
        fmu = FMU2Model(guid=md.guid, unzipDirectory=str(unzipped), modelIdentifier=md.modelExchange.modelIdentifier,
                        instanceName="dd")
    else:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped), modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName="dd")
    # Own callbacks: fmpy's default ones forward to the logger of its last simulate_fmu call.
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: None)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    fmu.instantiate(callbacks=callbacks)
    fmu._test_callbacks = callbacks  # kept alive as long as the instance
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return md, fmu


@pytest.mark.parametrize("kind", ["ModelExchange", "CoSimulation"])
@pytest.mark.parametrize("model", EXAMPLES)
def test_directional_derivatives_match_central_differences(fmus: BuiltFmus, tmp_path: Path, model: str, kind: str) -> None:
    path = fmus.path(model)
    md = read_model_description(str(path))
    assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    _, deps = _structure(path)
    states = [d.variable.derivative for d in md.derivatives]
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    unknowns = [d.variable for d in md.derivatives] + [o.variable for o in md.outputs]
    unzipped = Path(extract(str(path), unzipdir=str(tmp_path / "fmu")))
    md, fmu = _instantiate(path, unzipped, kind)
    try:
        if kind == "CoSimulation":
            fmu.doStep(0.0, 100.0)  # away from the start point, at a state the integrator reached
        else:
            fmu.newDiscreteStates()
            fmu.enterContinuousTimeMode()
        knowns = states + inputs
        nx = len(states)
        x = np.array(fmu.getReal([v.valueReference for v in knowns]))
        unknown_vrs = [v.valueReference for v in unknowns]
        output_vrs = unknown_vrs[nx:]

        def evaluate(values: np.ndarray) -> np.ndarray:
            # Model Exchange: states through fmi2SetContinuousStates, derivatives through
            # fmi2GetDerivatives.  Co-Simulation has neither; its fmi2SetReal accepts states.
            if kind == "ModelExchange":
                fmu.setContinuousStates((ctypes.c_double * nx)(*values[:nx]), nx)
                if len(knowns) > nx:
                    fmu.setReal([v.valueReference for v in knowns[nx:]], list(values[nx:]))
                dx = (ctypes.c_double * nx)()
                fmu.getDerivatives(dx, nx)
                return np.concatenate([np.array(dx), np.array(fmu.getReal(output_vrs)) if output_vrs else []])
            fmu.setReal([v.valueReference for v in knowns], list(values))
            return np.array(fmu.getReal(unknown_vrs))

        def compare(point: np.ndarray, j: int) -> tuple[np.ndarray, dict[int, str]]:
            """The product d unknowns / d knowns[j] at ``point``; the entries where central differences disagree."""
            known = knowns[j]
            evaluate(point)
            exact = np.array(fmu.getDirectionalDerivative(unknown_vrs, [known.valueReference], [1.0]))
            step = 1e-5 * max(abs(point[j]), 1.0)
            up, down = point.copy(), point.copy()
            up[j] += step
            down[j] -= step
            f_up, f_down = evaluate(up), evaluate(down)
            central = (f_up - f_down) / (2 * step)
            evaluate(point)
            # 1e-6 of the entry itself or of the column's largest entry, whichever is larger: the
            # product runs through the numerical solution of the model's linear blocks, so an entry
            # that is zero in exact arithmetic can come out at round-off size relative to the column
            # (seen: 2e-8 of it, where the difference quotient is exactly 0). Central differences
            # themselves resolve nothing below about eps |f| / step (times 100 for safety).
            floor = 1e-6 * np.max(np.abs(exact))
            # The evaluation itself is not a function of the point alone: Newton in the nonlinear
            # blocks starts from the last solution and stops within the solve tolerance, so the same
            # point can give values that differ far above round-off (LoadRejectionGoverned after 100 s
            # of Co-Simulation: der(penstock.p_elastic[10]) jumps by 1.4e-10 of 0.16 for any change of
            # generator.phi from 1e-8 to 1 rad, which it does not depend on). Central differences
            # resolve nothing below that noise over the step: it is sampled where the true change is
            # negligible, at +-1e-7 of the step (1e-7 of an entry, below the relative bound of 1e-6).
            tiny = 1e-7 * step
            f_point = evaluate(point)
            nudged = [point.copy(), point.copy()]
            nudged[0][j] += tiny
            nudged[1][j] -= tiny
            noise = np.maximum(*(np.abs(evaluate(p) - f_point) for p in nudged))
            evaluate(point)

            def noise_floor(h: float) -> np.ndarray:
                # four times the sample: one value of each side may be off by the noise, the sample
                # is not its bound
                return 4 * noise / h

            resolution = np.maximum(100 * np.finfo(float).eps * np.maximum(np.abs(f_up), np.abs(f_down)) / step,
                                    noise_floor(step))

            def disagree(central: np.ndarray, resolution: np.ndarray) -> set[int]:
                return {i for i in range(len(unknowns))
                        if abs(exact[i] - central[i]) > max(1e-6 * abs(exact[i]), floor, resolution[i])}

            off = disagree(central, resolution)
            # A smooth saturation narrower than the step (PondLevelController's set-point and outflow
            # ramps: e/sqrt(e^2 + (r T)^2) with r T of about a millimetre) leaves central differences
            # a truncation error of order (step / width)^2: a correct product is approached as the
            # step shrinks, a wrong one is not. Up to four tenfold smaller steps, each judged at its own
            # resolution; a kink keeps its disagreement at every step (the average of both sides). The
            # width that counts is the one the perturbation reaches through the model's gains:
            # RunOfRiverPlant's set-point z_set drives the outflow command with A_pond/T_ramp = 3.3e4 m2/s
            # into an outflow ramp 6 m3/s wide, so 1e-6 of d der(Q_out) / d z_set needs steps of 1e-7 m.
            for fraction in (0.1, 0.01, 1e-3, 1e-4):
                if not off:
                    break
                small = step * fraction
                up, down = point.copy(), point.copy()
                up[j] += small
                down[j] -= small
                f_up, f_down = evaluate(up), evaluate(down)
                evaluate(point)
                resolution = np.maximum(100 * np.finfo(float).eps * np.maximum(np.abs(f_up), np.abs(f_down)) / small,
                                        noise_floor(small))
                refined = (f_up - f_down) / (2 * small)
                off &= disagree(refined, resolution)
                central = np.where([i in off for i in range(len(unknowns))], central, refined)
            bad = {i: f"{model} d {unknowns[i].name} / d {known.name}: {exact[i]!r} vs central {central[i]!r}"
                   for i in sorted(off)}
            return exact, bad

        for j, known in enumerate(knowns):
            exact, bad = compare(x, j)
            if bad:
                # The examples start (and their steps end) exactly at table nodes (DoubleRegulationStep:
                # gate 0.6 and 0.7 are nodes of the cam and of the hill chart). There piecewise-linear
                # interpolation has a kink: the product takes one interval's slope per table, the
                # central quotient averages both sides, and the derivative itself is undefined. Such a
                # column passes only if it is a kink (the one-sided quotients at the point differ
                # by far more than the tolerance) and the product agrees with central differences on
                # both adjoining intervals, 6e-5 (relative) either side: farther than the 1e-5
                # difference step, short of any neighbouring node. Not everywhere: off the consistent
                # start point the algebraic solves add noise that swamps tiny entries.
                offset = 6e-5 * max(abs(x[j]), 1.0)
                step = 1e-5 * max(abs(x[j]), 1.0)
                up, down = x.copy(), x.copy()
                up[j] += step
                down[j] -= step
                f0, f_up, f_down = evaluate(x), evaluate(up), evaluate(down)
                evaluate(x)
                right, left = (f_up - f0) / step, (f0 - f_down) / step
                kink = np.abs(right - left) > 1e-3 * np.maximum(np.abs(right), np.abs(left))
                assert all(kink[i] for i in bad), (
                    f"not a kink (one-sided quotients agree): {[bad[i] for i in bad if not kink[i]]}")
                for side in (offset, -offset):
                    shifted = x.copy()
                    shifted[j] += side
                    off_bad = compare(shifted, j)[1]
                    assert not off_bad, f"{known.name} {side:+g} off the point: {list(off_bad.values())}"
                evaluate(x)
                exact = np.array(fmu.getDirectionalDerivative(unknown_vrs, [known.valueReference], [1.0]))
            for i, unknown in enumerate(unknowns):
                # ModelStructure is consistent: a non-zero derivative is a declared dependency.
                declared = deps[unknown.name]
                if exact[i] != 0.0 and declared is not None:
                    assert known.name in declared, f"{model}: {unknown.name} depends on {known.name}"
        # Linearity of the product in the seed, two knowns at once.
        if len(knowns) >= 2:
            both = fmu.getDirectionalDerivative(unknown_vrs, [knowns[0].valueReference, knowns[1].valueReference], [2.0, -3.0])
            one = np.array(fmu.getDirectionalDerivative(unknown_vrs, [knowns[0].valueReference], [1.0]))
            two = np.array(fmu.getDirectionalDerivative(unknown_vrs, [knowns[1].valueReference], [1.0]))
            # Each product runs through the blocks' solution at the point, which Newton's warm start from
            # the previous call's solution leaves different within the solve tolerance (GateStepElastic
            # after 100 s of Co-Simulation: 1.1e-12 relative between the calls); a seed combined wrongly
            # is off by the order of the entries themselves.
            np.testing.assert_allclose(both, 2 * one - 3 * two, rtol=1e-10, atol=1e-300)
        # A parameter is no known of fmi2GetDirectionalDerivative here: refused, not answered wrongly.
        parameter = next(v for v in md.modelVariables if v.causality == "parameter")
        with pytest.raises(Exception):
            fmu.getDirectionalDerivative(unknown_vrs, [parameter.valueReference], [1.0])
    finally:
        fmu.terminate()
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


@pytest.mark.parametrize("model", EXAMPLES)
def test_fmus_with_directional_derivatives_pass_fmpy_validation(fmus: BuiltFmus, model: str) -> None:
    assert validate_fmu(str(fmus.path(model))) == []
    _, deps = _structure(fmus.path(model))
    assert deps and all(d is not None for d in deps.values())


def test_automatic_choice_returns_to_the_explicit_method_when_the_stiffness_ends(tmp_path: Path) -> None:
    # tests/models/StiffThenSlow.mo: servo time constant 0.1 s before t = 2000 s, 2000 s after.
    source = (MODEL_FILE.parent / "StiffThenSlow.mo").read_text()
    path = build_fmu_from_dae(load_dae_source(source, "StiffThenSlow"), tmp_path,
                              experiment={"StopTime": 20000.0, "Tolerance": 1e-8})
    runs = {}
    for integrator in (AUTO, EXPLICIT, IMPLICIT):
        messages: list[tuple[str, str]] = []
        res = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=20000.0, output_interval=100.0,
                                output=["y", "h"], start_values={"_cs_integrator": integrator}, debug_logging=True,
                                logger=lambda env, inst, status, cat, msg: messages.append((cat.decode(), msg.decode())))
        runs[integrator] = (res, [m for c, m in messages if c == "logStatistics"])
    switches = [m for m in runs[AUTO][1] if m.startswith("switched")]
    assert len(switches) == 2, runs[AUTO][1]
    to_implicit, to_explicit = (float(m.rsplit("=", 1)[1]) for m in switches)
    assert switches[0].startswith("switched to the implicit") and to_implicit < 100.0
    assert switches[1].startswith("switched to the explicit") and to_explicit > 2000.0
    for integrator in (AUTO, IMPLICIT):
        for name in ("y", "h"):
            assert range_error(np.asarray(runs[integrator][0][name]), np.asarray(runs[EXPLICIT][0][name])) < 1e-6


CS_EXAMPLES = ["KaplanHydro.Examples.OpenLoopPlant", "KaplanHydro.Examples.DamLevelControl",
               "KaplanHydro.Examples.GateStepResponse"]


@pytest.mark.parametrize("integrator", [EXPLICIT, IMPLICIT], ids=["explicit", "implicit"])
@pytest.mark.parametrize("model", CS_EXAMPLES)
def test_each_integrator_matches_model_exchange_on_the_examples(fmus: BuiltFmus, model: str, integrator: int) -> None:
    # The tolerance of test_fmu_cosim.py (1e-4 relative, floor 1e-6 of the magnitude) for each
    # integrator forced, against the same FMU as Model Exchange with CVode at rtol 1e-6.
    from kaplantools.fmu.simulate import simulate_fmu

    from fmu_support import experiment_stop_time

    names = ["dam.h", "penstock.Q", "turbine.M_in"]
    stop_time = experiment_stop_time(model)
    path = fmus.path(model)
    cs = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=stop_time, output_interval=100.0,
                           output=names, start_values={"_cs_integrator": integrator})
    me = simulate_fmu(path, stop_time, output_interval=100.0, outputs=names, rtol=1e-6)
    t = np.asarray(cs["time"])
    # At an event both limits are recorded; compare at the regular points only.
    keep = np.isclose(t[:, None], me.time[None, :], rtol=0, atol=1e-6 * stop_time).sum(axis=1) == 1
    assert keep.sum() >= len(t) - 2
    for name in names:
        ref = np.interp(t[keep], me.time, me[name])
        err = np.abs(np.asarray(cs[name])[keep] - ref)
        assert np.all(err <= 1e-4 * np.abs(ref) + 1e-6 * np.max(np.abs(ref))), (model, name, float(np.max(err / np.abs(ref))))


@pytest.mark.parametrize("integrator", [EXPLICIT, IMPLICIT], ids=["explicit", "implicit"])
def test_each_integrator_lands_on_time_events_and_stops_in_the_step_of_the_assert(fmus: BuiltFmus, integrator: int) -> None:
    # GateStepResponse.mo: the gate steps at startTime = 50000 s, a time event; communication
    # points at multiples of 333 s never coincide with it.
    messages: list[tuple[int, str, str]] = []

    def logger(env: Any, inst: Any, status: int, cat: bytes, msg: bytes) -> None:
        messages.append((int(status), cat.decode(), msg.decode()))

    fmpy.simulate_fmu(str(fmus.path("KaplanHydro.Examples.GateStepResponse")), fmi_type="CoSimulation",
                      stop_time=100000.0, output_interval=333.0, output=["dam.h"], debug_logging=True, logger=logger,
                      start_values={"_cs_integrator": integrator})
    assert [m for s, c, m in messages if c == "logAll" and s == 0] == ["time event at t = 50000"]
    # Without inflow the reservoir of OpenLoopPlant drains; Dam.mo asserts h > 0, checked after every
    # accepted internal step: the run stops within the 100 s communication step in which h crosses 0,
    # the level below 0 by at most 100 s of outflow, which stays below its start Q = 200 m3/s
    # (A = 190 000 m2, OpenLoopPlant.mo).
    messages.clear()
    with pytest.raises(Exception):
        fmpy.simulate_fmu(str(fmus.path("KaplanHydro.Examples.OpenLoopPlant")), fmi_type="CoSimulation",
                          stop_time=200000.0, output_interval=100.0, output=["dam.h"], logger=logger,
                          start_values={"source.Q_fixed": 0.0, "_cs_integrator": integrator})
    asserts = [m for s, c, m in messages if c == "logAssert" and s == 3]
    assert len(asserts) == 1
    match = re.fullmatch(r"Dam: the reservoir has run dry \(level h = (\S+) m\)", asserts[0])
    assert match, asserts[0]
    assert -100.0 * 200.0 / 190000.0 < float(match.group(1)) <= 0.0


@pytest.mark.parametrize("integrator", [AUTO, EXPLICIT, IMPLICIT], ids=["auto", "explicit", "implicit"])
def test_fast_oscillation_next_to_a_slow_reservoir_matches_the_closed_form(tmp_path: Path, integrator: int) -> None:
    # tests/models/StiffOscillatorReservoir.mo: q'' = w^2 (sin(2 pi t / P) - q) - 2 zeta w q',
    # w = 2 pi 2 Hz, zeta = 0.2; T_res h' = q - h.
    w, zeta = 2 * np.pi * 2.0, 0.2
    source = (MODEL_FILE.parent / "StiffOscillatorReservoir.mo").read_text()
    path = build_fmu_from_dae(load_dae_source(source, "StiffOscillatorReservoir"), tmp_path,
                              experiment={"StopTime": STOP, "Tolerance": TOLERANCE})
    messages: list[tuple[str, str]] = []
    res = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=STOP, output_interval=INTERVAL,
                            output=["q", "h"], start_values={"_cs_integrator": integrator}, debug_logging=True,
                            logger=lambda env, inst, status, cat, msg: messages.append((cat.decode(), msg.decode())))
    a = np.array([[0.0, 1.0, 0.0], [-w * w, -2 * zeta * w, 0.0], [1 / T_RES, 0.0, -1 / T_RES]])
    x = linear_closed_form(a, np.array([0.0, w * w, 0.0]), np.array([0.0, 0.0, H_START]), np.asarray(res["time"]))
    assert range_error(np.asarray(res["q"]), x[:, 0]) < 1e-6
    assert range_error(np.asarray(res["h"]), x[:, 2]) < 1e-6
    stats = [m for c, m in messages if c == "logStatistics"]
    assert any(m.startswith("switched to the implicit") for m in stats) == (integrator == AUTO), stats
