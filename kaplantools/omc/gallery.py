"""Icons of every component and diagrams of every example, as OMEdit draws them, rendered to PNG."""
from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Mapping

from ..library import ModelicaClass, example_models, library_classes
from ..paths import LIBRARY_DIR
from .annotations import ClassView, query_classes
from .render import render_library


def gallery_classes(package_dir: Path = LIBRARY_DIR) -> list[ModelicaClass]:
    """The classes whose views the gallery reads: every model, block, connector and record."""
    return [c for c in library_classes(package_dir) if c.restriction in ("model", "block", "connector", "record")]


def render_gallery(out_dir: Path, omc: Path | None = None, package_dir: Path = LIBRARY_DIR,
                   views: Mapping[str, ClassView] | None = None) -> list[Path]:
    """icon_<Class>.png per component, diagram_<Example>.png per example, into ``out_dir``.

    ``views``: omc's views of :func:`gallery_classes` when the caller has them already (else omc is asked)."""
    classes = gallery_classes(package_dir)
    if views is None:
        with tempfile.TemporaryDirectory(prefix="omc_gallery_") as tmp:
            views = query_classes([c.name for c in classes], Path(tmp), omc=omc)
    missing = [c.name for c in classes if c.name not in views]
    if missing:
        raise ValueError(f"render_gallery: no view of {missing}")
    icons = [c.name for c in classes if not c.partial and c.restriction in ("model", "block", "connector")
             and ".Examples." not in c.name and ".Icons." not in c.name]
    return render_library(views, out_dir, icons, example_models(package_dir))
