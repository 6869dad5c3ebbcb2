"""The linearised unit of an FCR test bench: the FMU's state equations linearised numerically at rest.

The bench's input is the test frequency, which the FMU computes from time (Control.Governors.FCRTestSignal),
not a model input. So the input column B and the feedthrough D are taken from the sine shape itself: with
amplitude ``delta_f`` and a period of 4 s the test frequency is f_n + delta_f at t = 1 s and f_n - delta_f
at t = 3 s, and a central difference of the state derivatives (and of the measured power P_MW) between the
two instants, the states held at the operating point, is the derivative with respect to the frequency.
A and C are central differences in each state (step 1e-6 (1 + |x_i|)). The result is a python-control
state-space system from the test frequency [Hz] to the electrical power [MW]; its frequency response is
the unit's power-per-frequency ratio that the sine tests measure, in the limit of small amplitudes.
"""
from __future__ import annotations

from collections.abc import Mapping
from ctypes import POINTER, c_double
from pathlib import Path

import control
import numpy as np

from kaplantools.fcr.errors import FcrInputError, require_positive


def linearise_bench(fmu_path: Path, start_values: Mapping[str, float] | None = None, delta_f: float = 1e-4,
                    output: str = "P_MW") -> control.StateSpace:
    """State-space model (test frequency [Hz] -> ``output``) of the bench FMU at rest at its start point."""
    from fmpy import extract, read_model_description
    from fmpy.simulation import apply_start_values, instantiate_fmu, settable_in_initialization_mode, \
        settable_in_instantiated

    require_positive("delta_f", delta_f)
    fmu_path = Path(fmu_path)
    if not fmu_path.is_file():
        raise FcrInputError(f"no FMU at {fmu_path}")
    unzipdir = extract(str(fmu_path))
    md = read_model_description(unzipdir)
    refs = {v.name: v.valueReference for v in md.modelVariables}
    if output not in refs:
        raise FcrInputError(f"output = {output!r} is not a variable of {fmu_path.name}")
    values = {**dict(start_values or {}), "signal.shape": 1, "signal.A": delta_f, "signal.T_period": 4.0}
    # The sine centred on the rest frequency: a centre elsewhere (FCR-D: 49.7 Hz) would move the test frequency
    # during the two instants and put its slope into the input column.
    values["signal.f_centre"] = float(values.get("signal.f_n", 50.0))
    fmu = instantiate_fmu(unzipdir, md, "ModelExchange")
    try:
        fmu.setupExperiment(startTime=0.0, stopTime=10.0)
        remaining = apply_start_values(fmu, md, values, settable=settable_in_instantiated)
        fmu.enterInitializationMode()
        remaining = apply_start_values(fmu, md, remaining, settable=settable_in_initialization_mode)
        fmu.exitInitializationMode()
        if remaining:
            raise FcrInputError(f"start values of {sorted(remaining)} could not be set")
        while True:
            needed, terminate, *_ = fmu.newDiscreteStates()
            if terminate or not needed:
                break
        fmu.enterContinuousTimeMode()
        nx = md.numberOfContinuousStates
        x0 = np.zeros(nx)
        fmu.getContinuousStates(x0.ctypes.data_as(POINTER(c_double)), nx)
        vr = [refs[output]]

        def evaluate(x: np.ndarray, t: float) -> tuple[np.ndarray, float]:
            xs = np.ascontiguousarray(x, dtype=float)
            dx = np.zeros(nx)
            fmu.setTime(t)
            fmu.setContinuousStates(xs.ctypes.data_as(POINTER(c_double)), nx)
            fmu.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), nx)
            return dx, float(fmu.getReal(vr)[0])

        A = np.zeros((nx, nx))
        C = np.zeros((1, nx))
        for i in range(nx):
            h = 1e-6 * (1 + abs(x0[i]))
            xp, xm = x0.copy(), x0.copy()
            xp[i] += h
            xm[i] -= h
            dp, pp = evaluate(xp, 0.0)
            dm, pm = evaluate(xm, 0.0)
            A[:, i] = (dp - dm) / (2 * h)
            C[0, i] = (pp - pm) / (2 * h)
        d_up, p_up = evaluate(x0, 1.0)
        d_dn, p_dn = evaluate(x0, 3.0)
        B = ((d_up - d_dn) / (2 * delta_f)).reshape(nx, 1)
        D = np.array([[(p_up - p_dn) / (2 * delta_f)]])
    finally:
        try:
            fmu.terminate()
            fmu.freeInstance()
        except Exception:  # an instance in error state may refuse; it is dropped either way
            pass
    return control.ss(A, B, C, D)


def frequency_ratio(system: control.StateSpace, omega: np.ndarray) -> np.ndarray:
    """The complex ratio of power to frequency of the linearised unit at ``omega`` [rad/s]."""
    return np.array([complex(np.squeeze(system(1j * w))) for w in np.asarray(omega, dtype=float)])
