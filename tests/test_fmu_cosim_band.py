"""Co-Simulation's RODAS3 in band form (kaplantools/fmu/rosenbrock.inc) against its dense form.

The same FMU runs RODAS3 twice, with ``_cs_integrator = 2`` (band linear algebra where the exact
Jacobian is banded once the states are reordered) and ``_cs_integrator = 3`` (the dense LU of the exact
Jacobian on every step, the form before the band). Both are RODAS3 solutions at the same tolerance: on
every example they must agree within 10 tol of each signal's scale (its range or magnitude, the larger:
the issue's bound), and where the FMU chooses the dense form the two runs are the same to the bit.
"""
from __future__ import annotations

import fmpy
import numpy as np
import pytest

from fmu_support import EXAMPLES, built_fmus, compared_variables, experiment_stop_time
from kaplantools.fmu.unzipped import unzipped_fmu
from kaplantools.library import short_name
from time_limit import time_limit

TOL = 1e-8

#: Examples whose exact Jacobian is banded (read off its structure: an elastic pipe's or a river
#: reach's staggered grid, the cascade's chain of reaches and plants): the band form must be taken.
BANDED = {"KaplanHydro.Examples.WaterHammer", "KaplanHydro.Examples.SurgeTankOscillation",
          "KaplanHydro.Examples.GateStepElastic", "KaplanHydro.Examples.LoadRejectionGoverned",
          "KaplanHydro.Examples.FloodWaveReach", "KaplanHydro.Examples.CascadeOfTwoPlants"}


@pytest.fixture(scope="module")
def example_fmus(tmp_path_factory: pytest.TempPathFactory):
    return built_fmus(tmp_path_factory)


def _rodas3(folder, model: str, integrator: int) -> tuple[dict[str, np.ndarray], list[str]]:
    messages: list[tuple[str, str]] = []
    stop = experiment_stop_time(model)
    outputs = compared_variables(model)
    result = fmpy.simulate_fmu(str(folder), fmi_type="CoSimulation", stop_time=stop, output_interval=stop / 200,
                               relative_tolerance=TOL, start_values={"_cs_integrator": integrator}, output=outputs,
                               debug_logging=True,
                               logger=lambda _e, _i, _s, cat, msg: messages.append((cat.decode(), msg.decode())))
    return {n: np.asarray(result[n]) for n in outputs}, [m for c, m in messages if c == "logStatistics"]


@pytest.mark.parametrize("model", EXAMPLES, ids=short_name)
def test_band_and_dense_rodas3_agree_within_10_tol_on_every_example(model, example_fmus):
    folder = unzipped_fmu(example_fmus.path(model))
    with time_limit(60):
        band, band_log = _rodas3(folder, model, 2)
        dense, dense_log = _rodas3(folder, model, 3)
    forms = [m for m in band_log if m.startswith("RODAS3 linear algebra")]
    assert not any(m.startswith("RODAS3 linear algebra") for m in dense_log), dense_log
    if model in BANDED:
        assert forms and forms[0].startswith("RODAS3 linear algebra: band (lower"), forms
    if not any(": band (" in m for m in forms):
        for name in band:
            assert np.array_equal(band[name], dense[name]), f"{name}: the dense form chosen, yet the runs differ"
        return
    for name in band:
        scale = max(float(np.ptp(dense[name])), float(np.max(np.abs(dense[name]))), 1e-12)
        deviation = float(np.max(np.abs(band[name] - dense[name]))) / scale
        assert deviation <= 10 * TOL, f"{name}: band and dense RODAS3 differ by {deviation:.3g} of the scale"

