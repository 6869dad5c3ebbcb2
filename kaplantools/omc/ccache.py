"""omc's FMU export through ccache, so that the simulation runtime is compiled once instead of once per FMU.

omc's ``buildModelFMU`` copies about 110 C files of its simulation runtime into every FMU's ``sources/``
folder and compiles them with CMake next to the model's own 20-odd files. The runtime files are the same
for every model: through ccache (CMake's ``CMAKE_C_COMPILER_LAUNCHER``) every export after the first
compiles only the model's files and takes the runtime's object files from ccache's store. ccache hashes
each file's preprocessed text, the compiler and its arguments, so an object is reused only for the same
input. The export runs in a new temporary folder every time, whose path would enter every command line and
line marker; ``CCACHE_BASEDIR`` set to the temporary folder's parent makes those paths relative to the
build folder and so equal across exports. The one visible difference in the FMU is that the source paths
the runtime's assertion messages name are relative to the FMU's ``sources/`` folder (``../util/...``)
instead of naming the deleted temporary folder.
"""
from __future__ import annotations

import shutil
from pathlib import Path
from typing import Mapping

#: Set to off (or 0, no, false) to export without ccache although it is installed.
SWITCH_ENV = "KAPLANHYDRO_OMC_CCACHE"
#: CMake (3.17 and later) reads the compiler launcher from this environment variable.
LAUNCHER_ENV = "CMAKE_C_COMPILER_LAUNCHER"
_OFF = ("0", "off", "no", "false")


def ccache_env(environ: Mapping[str, str], base_dir: Path) -> dict[str, str]:
    """The variables to add to ``environ`` so that an omc export whose work folder lies under ``base_dir``
    compiles through ccache; empty when ccache is not on ``environ``'s PATH, when ``$KAPLANHYDRO_OMC_CCACHE``
    switches it off, or when the user already chose a compiler launcher."""
    switch = environ.get(SWITCH_ENV, "").strip().lower()
    if switch in _OFF or environ.get(LAUNCHER_ENV):
        return {}
    if switch and switch not in ("1", "on", "yes", "true"):
        raise ValueError(f"${SWITCH_ENV} = {environ[SWITCH_ENV]!r}: use on or off")
    found = shutil.which("ccache", path=environ.get("PATH"))
    if found is None:
        return {}
    return {LAUNCHER_ENV: found, "CCACHE_BASEDIR": str(Path(base_dir).resolve())}
