"""Fixtures shared by the test modules, built once per test run."""
from __future__ import annotations

from pathlib import Path

import pytest

from omc_support import OmcFmus, build_omc_fmus
from tool_gate import tool_or_skip


@pytest.fixture(scope="session")
def omc_path() -> Path:
    """The OpenModelica compiler; skips (or fails under $KAPLANHYDRO_REQUIRE_OMC) without one."""
    from kaplantools.omc.runner import find_omc

    return tool_or_skip(find_omc, "OpenModelica (omc)")


@pytest.fixture(scope="session")
def fmucheck_path() -> Path:
    """The FMI Compliance Checker; skips (or fails under $KAPLANHYDRO_REQUIRE_OMC) without one."""
    from kaplantools.fmu.compliance import find_fmucheck

    return tool_or_skip(find_fmucheck, "the FMI Compliance Checker (fmuCheck)")


@pytest.fixture(scope="session")
def omc_fmus(omc_path: Path, tmp_path_factory: pytest.TempPathFactory) -> OmcFmus:
    return build_omc_fmus(tmp_path_factory.mktemp("omc_fmus"), omc_path)
