"""Icons of every component and diagrams of every example, as OMEdit draws them, rendered to PNG."""
from __future__ import annotations

import tempfile
from pathlib import Path

from ..library import example_models, library_classes
from ..paths import LIBRARY_DIR
from .annotations import query_classes
from .render import render_library


def render_gallery(out_dir: Path, omc: Path | None = None, package_dir: Path = LIBRARY_DIR) -> list[Path]:
    """icon_<Class>.png per component, diagram_<Example>.png per example, into ``out_dir``."""
    classes = [c for c in library_classes(package_dir) if c.restriction in ("model", "block", "connector", "record")]
    with tempfile.TemporaryDirectory(prefix="omc_gallery_") as tmp:
        views = query_classes([c.name for c in classes], Path(tmp), omc=omc)
    icons = [c.name for c in classes if not c.partial and c.restriction in ("model", "block", "connector")
             and ".Examples." not in c.name and ".Icons." not in c.name]
    return render_library(views, out_dir, icons, example_models(package_dir))
