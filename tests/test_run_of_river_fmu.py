"""The run-of-river plant's dispatcher on the FMU route (tests/models/DispatcherBench.mo).

Three units at a fixed net head of 20 m and a largest unit flow of 180 m3/s; the flow to pass rises from 30 m3/s by
0.2 m3/s per second; the dispatcher decides every 60 s with at least 300 s between changes of the count; unit 2
becomes unavailable at 1500 s. One FMU is built (through the shared FMU cache) and compared with rumoca's native
simulator on the same model; the dispatcher's rules are checked on the FMU's result against the model's parameters.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import rumoca

from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.fmu.user_model import build_user_fmu
from kaplantools.paths import LIBRARY_DIR
from kaplantools.simulation.native import simulate_compiled

from time_limit import time_limit

MODEL = Path(__file__).with_name("models") / "DispatcherBench.mo"
STOP, INTERVAL = 2400.0, 30.0
T_SAMPLE, T_MIN, T_OUT = 60.0, 300.0, 1500.0  # DispatcherBench.mo
Q_MIN = 0.3 * 166.37  # Dispatcher's default Q_min
NAMES = ["d.k", "d.f", *(f"d.run[{i}]" for i in (1, 2, 3)), *(f"d.Q_set[{i}]" for i in (1, 2, 3))]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory):
    with time_limit(900):
        fmu = build_user_fmu(MODEL, "DispatcherBench", tmp_path_factory.mktemp("dispatcher_fmu"))
    with time_limit(300):
        got = simulate_fmu(fmu, STOP, output_interval=INTERVAL, outputs=NAMES, rtol=1e-8)
        compiled = rumoca.Session(roots=[str(LIBRARY_DIR)]).load(str(MODEL), model="DispatcherBench")
        native = simulate_compiled(compiled, "DispatcherBench", STOP, INTERVAL, outputs=NAMES, rtol=1e-8)
    return got, native


def test_dispatcher_fmu_agrees_with_the_native_simulator(runs) -> None:
    """At the output points between sample instants (30 s after each), the count, the split, the run commands and
    the set-points of the FMU equal the native simulator's (the set-points to 1e-9 relative)."""
    got, native = runs
    t = np.asarray(got.time)
    between = np.isclose(np.mod(t, T_SAMPLE), 30.0) & (np.abs(t - T_OUT) > 1.0)
    time, first = np.unique(np.asarray(native.time), return_index=True)
    assert between.sum() >= 35
    for name in NAMES:
        ref = np.interp(t[between], time, np.asarray(native[name])[first])
        np.testing.assert_allclose(np.asarray(got[name])[between], ref, rtol=1e-9, atol=1e-9, err_msg=name)


def test_dispatcher_rules_hold_on_the_fmu_route(runs) -> None:
    """From the model's parameters: no unit while the flow is below one unit's minimum; the count changes at
    least T_min apart; the units in service share the flow exactly; once unit 2 is unavailable it gets no run
    command and unit 3 takes its place at once (no decision needed)."""
    got, _ = runs
    t = np.asarray(got.time)
    k = np.asarray(got["d.k"])
    q = 30.0 + 0.2 * t
    assert np.all(k[q < Q_MIN - 0.2 * T_SAMPLE] == 0)
    assert k.max() >= 2
    changes = t[1:][np.diff(k) != 0]
    assert changes.size >= 2 and np.all(np.diff(changes) >= T_MIN - INTERVAL)
    run = np.array([got[f"d.run[{i}]"] for i in (1, 2, 3)])
    q_set = np.array([got[f"d.Q_set[{i}]"] for i in (1, 2, 3)])
    np.testing.assert_array_equal(run.sum(axis=0), k)
    served = k >= 1
    np.testing.assert_allclose((run * q_set).sum(axis=0)[served], q[served], rtol=1e-9)
    after = (t > T_OUT + 1.0) & (k == 2)
    assert after.any() and np.all(run[1, after] == 0) and np.all(run[0, after] == 1) and np.all(run[2, after] == 1)
