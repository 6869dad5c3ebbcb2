"""Co-Simulation's RODAS3 in band form (kaplantools/fmu/rosenbrock.inc) against its dense form.

The model is the WaterHammer example with N = 4 cells of the elastic pipe (10 states; the staggered
grid interleaved has bandwidth 2, so the band of width 5 is taken). The reference is the same FMU's
own C sources compiled again with -DROS_DENSE_ONLY, which keeps the dense LU of the exact Jacobian:
both are RODAS3 solutions at the same tolerance and must agree within 10 tol of each signal's range.
"""
from __future__ import annotations

import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from time_limit import time_limit

TOL = 1e-9
OUTPUTS = ["valve.Q", "penstock.p_elastic[4]", "penstock.p_elastic[1]", "penstock.Q_segment[2]"]


@pytest.fixture(scope="module")
def band_and_dense(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    from kaplantools.fmu.user_model import build_user_fmu
    from kaplantools.scale_benchmark import model_name, model_source

    folder = tmp_path_factory.mktemp("cosim_band")
    source = folder / f"{model_name(4)}.mo"
    source.write_text(model_source(4))
    with time_limit(600):
        band = build_user_fmu(source, model_name(4), folder / "band")
    unzipped = folder / "dense"
    with zipfile.ZipFile(band) as archive:
        archive.extractall(unzipped)
    sources = sorted((unzipped / "sources").glob("*.c"))
    binary = next((unzipped / "binaries").glob("*/*.so"))
    compiler = shutil.which("cc") or shutil.which("gcc")
    assert compiler is not None
    done = subprocess.run([compiler, "-shared", "-fPIC", "-O2", "-DROS_DENSE_ONLY", "-o", str(binary),
                           *map(str, sources), f"-I{unzipped / 'sources'}", "-lm"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return band, unzipped


def _cs(fmu: Path, stop: float) -> tuple[dict[str, np.ndarray], list[str]]:
    import fmpy

    messages: list[tuple[str, str]] = []
    result = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=stop, output_interval=0.01,
                               relative_tolerance=TOL, start_values={"_cs_integrator": 2}, output=OUTPUTS,
                               debug_logging=True,
                               logger=lambda _e, _i, _s, cat, msg: messages.append((cat.decode(), msg.decode())))
    return {n: np.asarray(result[n]) for n in OUTPUTS}, [m for c, m in messages if c == "logStatistics"]


def test_band_and_dense_rodas3_agree_within_10_tol(band_and_dense):
    band_fmu, dense_folder = band_and_dense
    with time_limit(120):
        band, band_log = _cs(band_fmu, 2.0)
        dense, dense_log = _cs(dense_folder, 2.0)
    assert "RODAS3 linear algebra: band (lower 2, upper 2, reverse Cuthill-McKee order) of 10 states" in band_log
    assert not any(m.startswith("RODAS3 linear algebra") for m in dense_log), dense_log
    for name in OUTPUTS:
        deviation = float(np.max(np.abs(band[name] - dense[name]))) / float(np.ptp(dense[name]))
        assert deviation <= 10 * TOL, f"{name}: band and dense RODAS3 differ by {deviation:.3g} of the range"
