"""A lean FMI 2.0 Model Exchange simulation loop for many short runs of one FMU.

``fmpy.simulate_fmu`` spends about 20 us of Python per output point (its loop,
its recorder and the status-checking wrapper around every FMI call); with the
2001 output points of a 200 000 s OpenLoopPlant run that is most of the run
time, the model itself being cheap. This loop makes the same FMI calls in the
same order with fmpy's own CVode set-up (:class:`fmpy.sundials.CVodeSolver`:
BDF, Newton, abstol = rtol * nominal, at most T/50 per step, 500 steps
per output point; the linear solver dense as fmpy's, or band with the states
reordered where :mod:`.band` finds the Jacobian banded), but calls the raw C functions and writes the outputs
straight into a preallocated array. State and time events are handled as in
fmpy: ``fmi2EnterEventMode``, the ``fmi2NewDiscreteStates`` iteration, and a
solver restart. Outputs are sampled on the regular grid only (fmpy's
``record_events=False``), so every row of the result is one grid point.

Continuous inputs (an inflow series) are set by an optional ``set_inputs(t)`` before every
evaluation of the right-hand side and of the event indicators and at every accepted time,
so that the solver sees the input signal itself; fmpy's ME loop instead holds the inputs
constant between its communication points.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from ctypes import CFUNCTYPE, POINTER, byref, c_double, c_int, c_size_t, c_uint, c_void_p, cast

import numpy as np

from kaplantools.sweep.band import LinearSolver

_FMI2_WARNING = 1
_FMI2_TRUE = 1


_GET_REAL_BY_ADDRESS = CFUNCTYPE(c_int, c_void_p, POINTER(c_uint), c_size_t, c_void_p)


class DriverFailure(Exception):
    """An FMI call or the solver failed; the message names which."""


def output_grid(stop_time: float, interval: float) -> np.ndarray:
    """0, dt, 2 dt, ... and ``stop_time`` last, as fmpy's loop steps (a near-multiple is not repeated)."""
    times = []
    k = 0
    while True:
        t = k * interval
        if t > stop_time or math.isclose(t, stop_time):
            break
        times.append(t)
        k += 1
    times.append(stop_time)
    return np.asarray(times, dtype=float)


def _check(name: str, status: int) -> None:
    if status > _FMI2_WARNING:
        raise DriverFailure(f"{name} failed with status {status}")


def _event_iteration(fmu) -> tuple[bool, float | None]:
    """``fmi2NewDiscreteStates`` until converged; (terminate requested, next time event or None)."""
    while True:
        (needed, terminate, _nominals_changed, _values_changed,
         next_defined, next_time) = fmu.newDiscreteStates()
        if terminate:
            return True, None
        if not needed:
            return False, next_time if next_defined else None


InputSetter = Callable[[float], int]
"""Sets the FMU's inputs at time t; returns the fmi2Status of the set call."""


def _raw_solver(raw, component, set_inputs: InputSetter | None = None, linear_solver: LinearSolver | None = None,
                **solver_args):
    """fmpy's CVodeSolver with its right-hand side and root function calling the FMU's C functions directly.

    A failing FMI call makes the callback return -1, which CVode reports as an unrecoverable
    error instead of fmpy's exception raised (and lost) inside a ctypes callback. With a band
    ``linear_solver`` CVODE integrates the states in its order and factorises band matrices, as the
    compiled loop does (kaplantools/sweep/compiled_loop.c).
    """
    from fmpy.sundials import CVodeSolver
    from fmpy.sundials.nvector_serial import NV_DATA_S

    set_time, set_states = raw["fmi2SetTime"], raw["fmi2SetContinuousStates"]
    get_derivatives, get_indicators = raw["fmi2GetDerivatives"], raw["fmi2GetEventIndicators"]
    band = linear_solver is not None and linear_solver.kind == "band" and solver_args.get("nx", 0) > 0
    order = np.array(linear_solver.order, dtype=np.intp) if band and linear_solver.permuted else None

    if order is None:
        fmu_x = fmu_dx = None
    else:
        nx = len(order)
        # The states and derivatives in the FMU's order, the buffers of every permuted FMI call.
        fmu_x, fmu_dx = np.zeros(nx), np.zeros(nx)
        fmu_x_ptr = fmu_x.ctypes.data_as(POINTER(c_double))
        fmu_dx_ptr = fmu_dx.ctypes.data_as(POINTER(c_double))
        get_x, get_nominals = solver_args["get_x"], solver_args["get_nominals"]

        def permuted_reader(read):  # noqa: ANN001, ANN202 - an fmpy (pointer, n) reader
            def into_solver_order(ptr, n):  # noqa: ANN001, ANN202
                status = read(fmu_x_ptr, n)
                np.ctypeslib.as_array(ptr, (n,))[:] = fmu_x[order]
                return status
            return into_solver_order

        solver_args = {**solver_args, "get_x": permuted_reader(get_x), "get_nominals": permuted_reader(get_nominals)}

    class RawCVodeSolver(CVodeSolver):
        def f(self, t, y, ydot, user_data):
            if self.discrete:
                return super().f(t, y, ydot, user_data)
            nx = self.nx
            if set_inputs is not None and set_inputs(t) > _FMI2_WARNING:
                return -1
            if order is not None:
                fmu_x[order] = np.ctypeslib.as_array(NV_DATA_S(y), (nx,))
                if (set_time(component, t) > _FMI2_WARNING or set_states(component, fmu_x_ptr, nx) > _FMI2_WARNING
                        or get_derivatives(component, fmu_dx_ptr, nx) > _FMI2_WARNING):
                    return -1
                np.ctypeslib.as_array(NV_DATA_S(ydot), (nx,))[:] = fmu_dx[order]
                return 0
            if (set_time(component, t) > _FMI2_WARNING or set_states(component, NV_DATA_S(y), nx) > _FMI2_WARNING
                    or get_derivatives(component, NV_DATA_S(ydot), nx) > _FMI2_WARNING):
                return -1
            return 0

        def g(self, t, y, gout, user_data):
            if set_time(component, t) > _FMI2_WARNING:
                return -1
            if set_inputs is not None and set_inputs(t) > _FMI2_WARNING:
                return -1
            if not self.discrete and self.set_fmu_states(NV_DATA_S(y)) > _FMI2_WARNING:
                return -1
            return -1 if get_indicators(component, gout, self.nz) > _FMI2_WARNING else 0

        def set_fmu_states(self, ptr) -> int:  # noqa: ANN001 - a ctypes pointer to CVODE's states
            """fmi2SetContinuousStates of CVODE's states, in the FMU's order."""
            if order is None:
                return set_states(component, ptr, self.nx)
            fmu_x[order] = np.ctypeslib.as_array(ptr, (self.nx,))
            return set_states(component, fmu_x_ptr, self.nx)

    solver = RawCVodeSolver(**solver_args)
    if band:
        _attach_band_solver(solver, linear_solver)
    return solver


def _attach_band_solver(solver, linear_solver: LinearSolver) -> None:  # noqa: ANN001 - fmpy's CVodeSolver
    """Replaces fmpy's dense linear solver by SUNDIALS' band solver with CVODE's band difference quotients
    (fmpy ships SUNBandMatrix and SUNLinSol_Band inside its CVODE library)."""
    from fmpy.sundials.cvode_ls import CVodeSetLinearSolver
    from fmpy.sundials.libraries import sundials_cvode
    from fmpy.sundials.sundials_linearsolver import SUNLinearSolver
    from fmpy.sundials.sundials_matrix import SUNMatrix
    from fmpy.sundials.sundials_nvector import N_Vector
    from fmpy.sundials.sundials_types import SUNContext, sunindextype

    band_matrix = sundials_cvode.SUNBandMatrix
    band_matrix.argtypes = [sunindextype, sunindextype, sunindextype, SUNContext]
    band_matrix.restype = SUNMatrix
    band_solver = sundials_cvode.SUNLinSol_Band
    band_solver.argtypes = [N_Vector, SUNMatrix, SUNContext]
    band_solver.restype = SUNLinearSolver
    solver.A = band_matrix(solver.nx, linear_solver.upper, linear_solver.lower, solver.sunctx)
    solver.LS = band_solver(solver.x, solver.A, solver.sunctx)
    if not solver.A or not solver.LS or CVodeSetLinearSolver(solver.cvode_mem, solver.LS, solver.A) != 0:
        raise DriverFailure("setting up CVODE's band linear solver failed")


def simulate_me(fmu, model_description, start_values: Mapping[str, float], stop_time: float,
                output_interval: float, relative_tolerance: float | None,
                output_refs: Sequence[int], set_inputs: InputSetter | None = None,
                linear_solver: LinearSolver | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Run an instantiated (or reset) ME FMU from 0 to ``stop_time``; (time, values[point, output]).

    ``set_inputs`` drives the FMU's inputs (see the module docstring); None leaves them at their start values.
    ``linear_solver`` (:func:`kaplantools.sweep.band.choose_linear_solver`): None is fmpy's dense solver.
    """
    from fmpy.simulation import Input, apply_start_values, settable_in_initialization_mode, settable_in_instantiated
    from fmpy.sundials import CV_NORMAL, CV_ROOT_RETURN, CVode

    # fmpy's default when neither the caller nor the FMU's default experiment gives one.
    rtol = relative_tolerance
    if rtol is None:
        experiment = model_description.defaultExperiment
        rtol = float(experiment.tolerance) if experiment is not None and experiment.tolerance else 1e-5

    # The tolerance reaches the FMU too: its block convergence checks derive theirs from it.
    fmu.setupExperiment(tolerance=rtol, startTime=0.0, stopTime=stop_time)
    remaining = apply_start_values(fmu, model_description, dict(start_values), settable=settable_in_instantiated)
    fmu.enterInitializationMode()
    remaining = apply_start_values(fmu, model_description, remaining, settable=settable_in_initialization_mode)
    if set_inputs is not None:
        _check("fmi2SetReal (inputs)", set_inputs(0.0))
    fmu.exitInitializationMode()
    if remaining:
        raise DriverFailure(f"the start values of {', '.join(remaining)} could not be set")
    terminate, next_event = _event_iteration(fmu)
    if terminate:
        raise DriverFailure("the model requested termination during initialization")
    fmu.enterContinuousTimeMode()

    nx = model_description.numberOfContinuousStates
    nz = model_description.numberOfEventIndicators
    raw = fmu._functions  # the C functions with their argtypes, without fmpy's per-call wrapper
    component = fmu.component
    solver = _raw_solver(raw, component, set_inputs, linear_solver, nx=nx, nz=nz, get_x=fmu.getContinuousStates,
                         set_x=fmu.setContinuousStates, get_dx=fmu.getDerivatives, get_z=fmu.getEventIndicators,
                         get_nominals=fmu.getNominalsOfContinuousStates, set_time=fmu.setTime,
                         input=Input(fmu, model_description, None), startTime=0.0,
                         maxStep=stop_time / 50.0, relativeTolerance=rtol)
    set_states, set_time = raw["fmi2SetContinuousStates"], raw["fmi2SetTime"]
    completed = raw["fmi2CompletedIntegratorStep"]
    # fmi2GetReal re-typed to take the output address as an integer: each grid point's outputs
    # go straight into their row of ``values`` without a ctypes pointer object per point.
    get_real = _GET_REAL_BY_ADDRESS(cast(raw["fmi2GetReal"], c_void_p).value)
    states_ptr, solver_x, solver_mem = solver.px, solver.x, solver.cvode_mem
    discrete = nx == 0  # fmpy integrates a dummy state then; the FMU sees none

    grid = output_grid(stop_time, output_interval)
    n_out = len(output_refs)
    values = np.empty((len(grid), n_out), dtype=float)
    refs = (c_uint * n_out)(*output_refs)
    base, stride = values.ctypes.data, n_out * values.itemsize
    enter_event, terminate_flag = c_int(), c_int()
    t_ret = c_double(0.0)

    def sample(k: int) -> None:
        _check("fmi2GetReal", get_real(component, refs, n_out, base + k * stride))

    sample(0)
    t = 0.0
    for k in range(1, len(grid)):
        target = grid[k]
        while True:
            t_next = target
            if next_event is not None and next_event < t_next and not math.isclose(next_event, t_next):
                t_next = next_event
            # fmpy copies the FMU's states into the output vector first; CVode in CV_NORMAL mode
            # only writes that vector, and after an event solver.reset() restarts from the FMU's states.
            flag = CVode(solver_mem, t_next, solver_x, byref(t_ret), CV_NORMAL)
            if flag < 0:
                raise DriverFailure("CVode error (code %s) in module %s, function %s: %s" % solver.error_info
                                    if solver.error_info else f"CVode failed with flag {flag}")
            t = t_ret.value
            if set_inputs is not None:
                _check("fmi2SetReal (inputs)", set_inputs(t))
            if not discrete:
                _check("fmi2SetContinuousStates", solver.set_fmu_states(states_ptr))
            _check("fmi2SetTime", set_time(component, t))
            _check("fmi2CompletedIntegratorStep",
                   completed(component, _FMI2_TRUE, byref(enter_event), byref(terminate_flag)))
            if terminate_flag.value:
                raise DriverFailure(f"the model requested termination at t = {t:.6g} s")
            state_event = flag == CV_ROOT_RETURN
            time_event = next_event is not None and math.isclose(t, next_event)
            if state_event or time_event or enter_event.value:
                fmu.enterEventMode()
                terminate, next_event = _event_iteration(fmu)
                if terminate:
                    raise DriverFailure(f"the model requested termination at t = {t:.6g} s")
                fmu.enterContinuousTimeMode()
                solver.reset(t)
            if math.isclose(t, target) or t >= target:
                break
        sample(k)
    fmu.terminate()
    del solver
    return grid, values

