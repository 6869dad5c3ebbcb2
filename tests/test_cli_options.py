"""``--out`` means one kind of thing per script: a file where one file is written, a folder where several are.

Each script is run as a user runs it; a folder given for a file (or the reverse) must end with a usage
error (exit status 2) that says what was expected, before any work is done and without a traceback.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parent.parent / "scripts"


def run(script: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(SCRIPTS / script), *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("script, suffix", [("benchmark.py", ".json"), ("sweep.py", ".csv")])
def test_file_option_refuses_a_folder(tmp_path: Path, script: str, suffix: str) -> None:
    proc = run(script, "--out", str(tmp_path))
    assert proc.returncode == 2
    assert "is a folder" in proc.stderr and suffix in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize("script, suffix", [("benchmark.py", ".json"), ("sweep.py", ".csv")])
def test_file_option_refuses_a_wrong_suffix(tmp_path: Path, script: str, suffix: str) -> None:
    proc = run(script, "--out", str(tmp_path / "figures"))
    assert proc.returncode == 2
    assert f"does not end in {suffix}" in proc.stderr


@pytest.mark.parametrize("script", ["reproduce.py", "build_fmus.py", "design_pi.py", "design_governor.py"])
def test_folder_option_refuses_a_file(tmp_path: Path, script: str) -> None:
    existing = tmp_path / "notes"
    existing.write_text("not a folder\n")
    for out in (str(existing), str(tmp_path / "results.json")):
        proc = run(script, "--out", out)
        assert proc.returncode == 2, proc.stderr
        assert "is a file name" in proc.stderr and "folder" in proc.stderr
        assert "Traceback" not in proc.stderr
    # Nothing was written next to the refused name.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes"]
