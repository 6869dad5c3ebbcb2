"""omc's FMU export through ccache (kaplantools.omc.ccache): when it is used, and when not. No omc needed."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from kaplantools.omc.ccache import LAUNCHER_ENV, SWITCH_ENV, ccache_env
from kaplantools.paths import REPO_ROOT


@pytest.fixture
def fake_ccache(tmp_path: Path) -> Path:
    folder = tmp_path / "bin"
    folder.mkdir()
    exe = folder / "ccache"
    exe.write_text("#!/bin/sh\nexec \"$@\"\n")
    exe.chmod(0o755)
    return exe


def test_ccache_on_path_becomes_cmakes_launcher_with_the_temporary_folder_as_base(fake_ccache: Path,
                                                                                 tmp_path: Path) -> None:
    env = ccache_env({"PATH": str(fake_ccache.parent)}, tmp_path / "tmp")
    assert env == {LAUNCHER_ENV: str(fake_ccache), "CCACHE_BASEDIR": str((tmp_path / "tmp").resolve())}
    assert ccache_env({"PATH": str(fake_ccache.parent), SWITCH_ENV: "on"}, tmp_path)[LAUNCHER_ENV] == str(fake_ccache)


@pytest.mark.parametrize("extra", [{SWITCH_ENV: "off"}, {SWITCH_ENV: "0"}, {SWITCH_ENV: "False"},
                                   {LAUNCHER_ENV: "/usr/bin/sccache"}])
def test_switched_off_or_another_launcher_chosen_leaves_the_environment_alone(fake_ccache: Path, tmp_path: Path,
                                                                            extra: dict[str, str]) -> None:
    assert ccache_env({"PATH": str(fake_ccache.parent), **extra}, tmp_path) == {}


def test_without_ccache_nothing_changes(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    assert ccache_env({"PATH": str(tmp_path / "empty")}, tmp_path) == {}


def test_a_bad_switch_is_refused_naming_the_variable_before_any_build(fake_ccache: Path, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=f"{SWITCH_ENV} = 'sometimes'"):
        ccache_env({"PATH": str(fake_ccache.parent), SWITCH_ENV: "sometimes"}, tmp_path)
    # The script says so and stops before it looks for omc or builds anything.
    env = {**os.environ, SWITCH_ENV: "sometimes", "PATH": f"{fake_ccache.parent}{os.pathsep}{tmp_path}"}
    fake_omc = tmp_path / "omc"
    fake_omc.write_text("#!/bin/sh\ntouch \"$0.ran\"\n")
    fake_omc.chmod(0o755)
    proc = subprocess.run([sys.executable, str(REPO_ROOT / "scripts" / "build_fmus.py"), "--tool", "omc", "--out",
                           str(tmp_path / "out"), "OpenLoopPlant"], env=env, capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 1 and SWITCH_ENV in proc.stderr
    assert not (tmp_path / "omc.ran").exists()
