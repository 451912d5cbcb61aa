"""Shared fixtures of the CFD tests: a box STL (the seed 001 vehicle's L × B × H)."""

from __future__ import annotations

import shutil

import pytest
from cfd_box import BOX_EXTENTS_M


@pytest.fixture(scope="session")
def box_stl(tmp_path_factory):
    """A watertight 1.88 × 1.13 × 1.06 m box centred on the origin, one ``solid frame``."""
    import trimesh

    path = tmp_path_factory.mktemp("surface") / "box.stl"
    mesh = trimesh.creation.box(extents=BOX_EXTENTS_M)
    text = trimesh.exchange.stl.export_stl_ascii(mesh).strip()
    text = "solid frame" + text.removeprefix("solid").removesuffix("endsolid") + "endsolid frame\n"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="session")
def openfoam():
    """Skip unless OpenFOAM's simpleFoam is installed."""
    if shutil.which("simpleFoam") is None:
        pytest.skip("OpenFOAM not installed (apt-get install -y openfoam)")
