"""Locations inside the repository, resolved from this file (no global state)."""
from __future__ import annotations

from pathlib import Path

REPO_ROOT: Path = Path(__file__).resolve().parent.parent
LIBRARY_DIR: Path = REPO_ROOT / "KaplanHydro"
LIBRARY_PACKAGE: Path = LIBRARY_DIR / "package.mo"
DEFAULT_FMU_DIR: Path = REPO_ROOT / "build" / "fmus"
DEFAULT_RESULTS_DIR: Path = REPO_ROOT / "results"
