"""The icon and diagram renderer: placement geometry against the Modelica definition, and the images."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kaplantools.omc.render import _apply, placement_transform
from kaplantools.omc.values import parse_value


def test_placement_maps_the_icon_extent_onto_the_placement_extent() -> None:
    # Placement(transformation(extent={{-40,4},{-20,24}})) of OpenLoopPlant.penstock, as omc reports it.
    placement = parse_value("Placement(true,-,-,-40.0,4.0,-20.0,24.0,-,-,-,-,-,-,-,)")
    m = placement_transform(placement, (-100.0, -100.0, 100.0, 100.0))
    assert np.allclose(_apply(m, [(-100, -100), (100, 100), (0, 0)]), [(-40, 4), (-20, 24), (-30, 14)])


def test_rotation_and_origin_follow_the_modelica_transformation() -> None:
    # extent={{-10,-10},{10,10}}, rotation=270, origin={0,80} (OpenLoopPlantIO.delta): the icon's right
    # side (+x, where an input's tip points) turns to -y, i.e. down towards the gate.
    placement = parse_value("Placement(true,0.0,80.0,-10.0,-10.0,10.0,10.0,270.0,-,-,-,-,-,-,)")
    m = placement_transform(placement, (-100.0, -100.0, 100.0, 100.0))
    assert np.allclose(_apply(m, [(100, 0), (0, 0)]), [(0, 70), (0, 80)], atol=1e-9)


def test_gallery_renders_every_component_and_example(omc_class_views, tmp_path: Path) -> None:
    from kaplantools.library import example_models
    from kaplantools.omc.gallery import render_gallery

    # omc's views of the gallery's classes from the session's one query (tests/conftest.py: omc_class_views,
    # which asks omc for exactly kaplantools.omc.gallery.gallery_classes, as render_gallery does without them).
    paths = render_gallery(tmp_path, views=omc_class_views)
    names = {p.name for p in paths}
    assert {f"diagram_{m.rsplit('.', 1)[1]}.png" for m in example_models()} <= names
    assert {"icon_KaplanTurbine.png", "icon_Dam.png", "icon_LimitedPI.png"} <= names
    import matplotlib.image as mpimg

    image = mpimg.imread(tmp_path / "diagram_OpenLoopPlant.png")
    # Not a blank page: the turbine's and the water's colours cover a visible part of it.
    assert image.shape[0] > 200 and (image[..., :3].std(axis=2) > 0.1).mean() > 0.02
