"""Closed dam-level loop (KaplanHydro.Examples.DamLevelControl) with the PI designed on the identified model.

Every test runs twice: with FMUs (kaplantools.fmu, fmpy CVode) and with the native
rumoca simulator; one test checks that both give the same trajectories. The design follows thesis section 4.2.3: identify k, tau from the
0.1 rad gate step (Figs 4.3-4.4), then loop shaping with wc = 0.001 rad/s and
phi_m = 60 deg. Requirements: level within +-1 cm of the 6 m setpoint, gate angle within
the thesis limits [0.43, 1.4] rad, smaller overshoot after saturation with anti-windup.
"""
from __future__ import annotations

import numpy as np
import pytest

from kaplantools.control.design import design_pi_loop_shaping
from kaplantools.control.simulation import Backend
from kaplantools.control.experiments import (
    AntiWindup,
    ClosedLoopRun,
    identify_gate_step,
    overshoot,
    run_dam_level_control,
    settling_time,
)

H_SET = 6.0  # thesis section 4.2.3
LIMITS = (0.43, 1.4)  # thesis section 4.2.3, below Fig. 4.7
BAND = 0.01  # +-1 cm
STOP = 400000.0


def designed_pi(backend: Backend):
    identified = identify_gate_step(delta_step=0.1, backend=backend).identified
    return design_pi_loop_shaping(identified.transfer_function(), 0.001, 60.0).pi


def closed_loop_runs(backend: Backend) -> dict[AntiWindup, ClosedLoopRun]:
    pi = designed_pi(backend)
    return {
        scheme: run_dam_level_control(pi.K, pi.Ti, scheme, stop_time=STOP, limits=LIMITS, backend=backend)
        for scheme in AntiWindup
    }


@pytest.fixture(scope="module")
def all_runs() -> dict[Backend, dict[AntiWindup, ClosedLoopRun]]:
    return {backend: closed_loop_runs(backend) for backend in Backend}


@pytest.fixture(scope="module", params=list(Backend), ids=lambda b: b.value)
def runs(request, all_runs) -> dict[AntiWindup, ClosedLoopRun]:
    return all_runs[request.param]


@pytest.mark.parametrize("scheme", list(AntiWindup))
def test_level_settles_within_one_centimetre(runs, scheme: AntiWindup) -> None:
    run = runs[scheme]
    after = run.time >= run.metrics.settling_time
    assert run.metrics.settling_time < 0.75 * STOP
    assert np.all(np.abs(run.level[after] - H_SET) <= BAND)
    assert abs(run.metrics.final_error) < 1e-3


@pytest.mark.parametrize("scheme", list(AntiWindup))
def test_gate_angle_stays_within_the_thesis_limits(runs, scheme: AntiWindup) -> None:
    run = runs[scheme]
    for signal in (run.command, run.gate_angle):
        assert np.min(signal) >= LIMITS[0] - 1e-9
        assert np.max(signal) <= LIMITS[1] + 1e-9
    # The start below the setpoint drives the controller into its upper limit (the situation of thesis Fig. 4.7).
    assert run.metrics.saturated_time > 10000.0


@pytest.mark.parametrize("scheme", [AntiWindup.BACK_CALCULATION, AntiWindup.CONDITIONAL_INTEGRATION])
def test_anti_windup_reduces_overshoot_after_saturation(runs, scheme: AntiWindup) -> None:
    windup = runs[AntiWindup.NONE].metrics
    protected = runs[scheme].metrics
    assert protected.overshoot < 0.5 * windup.overshoot
    assert protected.settling_time < windup.settling_time
    # Without anti-windup the wound-up integrator swings the gate to the opposite limit (thesis Fig. 4.6 peak).
    assert windup.delta_min == pytest.approx(LIMITS[0], abs=1e-9)
    assert protected.delta_min > LIMITS[0] + 0.1


@pytest.mark.parametrize("scheme", list(AntiWindup))
def test_fmu_and_native_runs_agree(all_runs, scheme: AntiWindup) -> None:
    fmu, native = all_runs[Backend.FMU][scheme], all_runs[Backend.NATIVE][scheme]
    assert fmu.K == pytest.approx(native.K, rel=1e-4)
    level = np.interp(native.time, fmu.time, fmu.level)
    assert np.max(np.abs(level - native.level)) < 1e-3
    assert fmu.metrics.overshoot == pytest.approx(native.metrics.overshoot, abs=1e-3)


def test_metrics_helpers() -> None:
    t = np.arange(6.0)
    y = np.array([5.0, 5.8, 6.05, 6.02, 6.005, 6.0])
    assert settling_time(t, y, 6.0, 0.01) == 4.0
    assert settling_time(t, y[:-2], 6.0, 0.01) == float("inf")
    assert overshoot(y, 6.0, 5.0) == pytest.approx(0.05)
    assert overshoot(12.0 - y, 6.0, 7.0) == pytest.approx(0.05)
    assert overshoot(np.array([5.0, 5.5]), 6.0, 5.0) == 0.0
    with pytest.raises(ValueError):
        settling_time(t, y, 6.0, 0.0)
