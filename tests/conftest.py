"""Fixtures shared by the test modules, built once per test run, and the order in which files run."""
from __future__ import annotations

from pathlib import Path

import pytest

from omc_support import OmcFmus, shared_omc_fmus, shared_once
from tool_gate import tool_or_skip

#: The files that take longest (docs/test-suite.md, measured with --durations), longest first. They are
#: run first so that under pytest-xdist (README's command: -n 2 --dist loadfile) the other worker fills the
#: time with the many short files, instead of one long file starting last and running alone at the end.
SLOW_FIRST = (
    "test_fcr_prequalification.py",  # one test of 1014 s at load 25 (test_fcrn_step_activation_on_the_fmu_...)
    "test_omedit_gui.py",
    "test_omc_simulate.py",
    "test_fmu_build.py",
    "test_omc_fmu.py",
    "test_dask_sweep.py",
    "test_fmu_arrays.py",
    "test_fmu_stiff.py",
    "test_governor_design.py",
    "test_library.py",
)


def pytest_configure(config: pytest.Config) -> None:
    # xdist's loadfile scheduler would sort the files by their number of tests; keep the order above.
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    rank = {name: i for i, name in enumerate(SLOW_FIRST)}
    # sorted() is stable: the files not listed, and the tests inside every file, keep their order.
    items[:] = sorted(items, key=lambda item: rank.get(item.path.name, len(rank)))


@pytest.fixture(scope="session")
def omc_path() -> Path:
    """The OpenModelica compiler; skips (or fails under $KAPLANHYDRO_REQUIRE_OMC) without one."""
    from kaplantools.omc.runner import find_omc

    return tool_or_skip(find_omc, "OpenModelica (omc)",
                        "install OpenModelica from https://openmodelica.org/download/ and put omc on PATH "
                        "(or set $KAPLANHYDRO_OMC to it)")


@pytest.fixture(scope="session")
def fmucheck_path() -> Path:
    """The FMI Compliance Checker; skips (or fails under $KAPLANHYDRO_REQUIRE_OMC) without one."""
    from kaplantools.fmu.compliance import find_fmucheck

    return tool_or_skip(find_fmucheck, "the FMI Compliance Checker (fmuCheck)",
                        "install it from https://github.com/modelica-tools/FMUComplianceChecker/releases and "
                        "put fmuCheck on PATH (or set $KAPLANHYDRO_FMUCHECK to it)")


@pytest.fixture(scope="session")
def omc_fmus(omc_path: Path, tmp_path_factory: pytest.TempPathFactory) -> OmcFmus:
    return shared_omc_fmus(tmp_path_factory, omc_path)


@pytest.fixture(scope="session")
def omc_class_views(omc_path: Path, tmp_path_factory: pytest.TempPathFactory) -> dict:
    """omc's view (kaplantools.omc.annotations.ClassView) of every class the gallery draws, the classes
    tests/test_omc_omedit.py checks and tests/test_omc_render.py renders: queried once per test run."""
    from kaplantools.omc.annotations import query_classes
    from kaplantools.omc.gallery import gallery_classes

    return shared_once(tmp_path_factory, "omc_class_views",
                       lambda work: query_classes([c.name for c in gallery_classes()], work, omc=omc_path))
