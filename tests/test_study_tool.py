"""The thesis study on FMUs built by either tool: reproduce --tool omc|rumoca, and the report says which."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from fmu_support import BuiltFmus, built_fmus
from kaplantools.fmu.provenance import built_with, describe
from kaplantools.fmu.simulate import simulate_fmu
from kaplantools.simulation.simulators import fmu_simulator
from omc_support import OmcFmus
from kaplantools.study.experiments import PLANT_MODEL
from kaplantools.study.governor import HYGOV_MODEL, ISLAND_MODEL, REJECTION_MODEL
from kaplantools.study.kaplan import CURVE_MODEL, STEP_MODEL


@pytest.fixture(scope="session")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> BuiltFmus:
    return built_fmus(tmp_path_factory)


def test_project_fmus_say_who_built_them(fmus: BuiltFmus) -> None:
    fmu = fmus.path("KaplanHydro.Examples.OpenLoopPlant")
    assert built_with(fmu) == "rumoca"
    assert "rumoca 0.10.2" in describe(fmu)


def test_the_simulator_refuses_an_fmu_of_the_other_tool(fmus: BuiltFmus) -> None:
    run = fmu_simulator(fmus.directory, build_missing=False, tool="omc")
    with pytest.raises(FileNotFoundError, match="no FMU built with omc"):
        run("KaplanHydro.Examples.OpenLoopPlant", 1000.0, 100.0, {}, ["dam.h"])


#: Every model reproduce --tool omc simulates through its FMU simulator (kaplantools.study: the experiments'
#: plant, the Kaplan and the governor sections). Without them in the folder it would export each again with omc,
#: one omc process per model, although the session has them already (tests/conftest.py: omc_fmus).
STUDY_OMC_MODELS = (PLANT_MODEL, CURVE_MODEL, STEP_MODEL, ISLAND_MODEL, REJECTION_MODEL, HYGOV_MODEL)


def test_reproduce_runs_the_study_on_omc_fmus(omc_fmus: OmcFmus, fmus: BuiltFmus, tmp_path: Path) -> None:
    from kaplantools.study.run import reproduce

    fmu_dir = tmp_path / "fmus"
    fmu_dir.mkdir()
    for model in STUDY_OMC_MODELS:
        shutil.copy(omc_fmus.path(model), fmu_dir)
    given = {path.name: path.read_bytes() for path in fmu_dir.glob("*.fmu")}
    report = reproduce(tmp_path / "results", fmu_dir, tool="omc")
    # Used as given, neither rebuilt by the other route nor exported again by omc.
    assert {name: (fmu_dir / name).read_bytes() for name in given} == given
    # The only FMUs it built itself are the FCR section's benches, on the project route as before.
    assert {built_with(path) for path in fmu_dir.glob("*.fmu") if path.name not in given} <= {"rumoca"}
    assert built_with(fmu_dir / "OpenLoopPlant.fmu") == "omc"
    text = report.read_text()
    assert "exported by OpenModelica" in text
    data = json.loads((report.parent / "results.json").read_text())
    assert data["fmu_tool"] == "omc"
    # The Fig. 3.12 run on the omc FMU ends where the project's FMU ends.
    h_omc = data["experiments"]["open_loop"]["cases"]["Q_in = 200 m3/s"]["h_end_m"]
    ours = simulate_fmu(fmus.path("KaplanHydro.Examples.OpenLoopPlant"), 200000.0, output_interval=100.0,
                        outputs=["dam.h"])
    assert h_omc == pytest.approx(ours["dam.h"][-1], rel=1e-5)
