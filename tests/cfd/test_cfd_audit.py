"""Mesh audit and member-aware refinement on a real snappyHexMesh of a thin member.

A 0.3 m cube (kind ``cuboid``) with a 20 mm square bar (kind ``frame``) through it. On mesh
level 0 the background cell is 0.266 × 0.9 m = 0.24 m and the surface cell 30 mm: the bar is
two thirds of a cell wide and snappy drops it. The audit must say so (status
``mesh-lost-geometry``, no solve, no forces); with member-aware refinement (2 cells across)
the same level keeps the bar.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from cfd_box import mesh_only_spec

from rovhydro.cfd import (
    RunStatus,
    projected_area,
    read_forces,
    run_case,
    stl_solids,
    surface_levels,
    wall_thickness_m,
    write_body_case,
)
from rovhydro.geometry import Box, Pose, build_surface, stl_ascii

BAR_M = 0.02
CUBE_M = 0.3
OUTSIDE_M = 0.45  # length of the bar outside the cube


@pytest.fixture(scope="module")
def thin_stl(tmp_path_factory):
    comps = [
        Box("block", "cuboid", Pose((0.0, 0.0, 0.0)), size_m=(CUBE_M, CUBE_M, CUBE_M)),
        Box("bar", "frame", Pose((0.0, 0.0, 0.3)), size_m=(BAR_M, BAR_M, 0.6)),
    ]
    path = tmp_path_factory.mktemp("thin") / "thin.stl"
    path.write_text(stl_ascii(build_surface(comps)), encoding="utf-8")
    return path


def _spec(member_cells=None, **more):
    return mesh_only_spec(member_cells=member_cells, **more)


def test_stl_geometry_of_the_audit_against_hand_values(thin_stl):
    solids = stl_solids(thin_stl)
    assert set(solids) == {"cuboid", "frame"}
    # the cube seen along x: 0.3 × 0.3 m; the bar (z from 0 to 0.6 m) sticks out of the cube
    # (z ≤ 0.15 m) by 0.45 m: seen along x, 20 mm × 0.45 m
    assert projected_area(solids["cuboid"], "x") == pytest.approx(CUBE_M**2, rel=1e-6)
    assert projected_area(solids["frame"], "x") == pytest.approx(BAR_M * OUTSIDE_M, rel=1e-6)
    import numpy as np

    every = np.concatenate(list(solids.values()))
    t = wall_thickness_m(every, solids["frame"])
    assert np.nanmin(t) == pytest.approx(BAR_M, rel=1e-6)  # across the bar
    # levels for 2 cells across 20 mm on a 0.24 m background: 0.24·2/0.02 = 24 → 2^5 = 32
    assert surface_levels({"frame": BAR_M}, 0.24, 2.0) == {"frame": 5}
    assert surface_levels({"frame": BAR_M}, 0.24, None) == {"frame": 3}


def test_audit_flags_a_too_coarse_mesh_of_a_thin_member(tmp_path, thin_stl, openfoam):
    case = tmp_path / "coarse"
    # the audit's automatic refinement off (--no-auto-refine): refused at the levels written
    write_body_case(case, _spec(auto_refine=False), thin_stl)
    result = run_case(case)
    assert result.status is RunStatus.MESH_LOST_GEOMETRY
    assert result.audit_refinement == [] and "refined" not in result.message
    assert result.statistics is None and not result.status.has_forces
    audit = json.loads((case / "mesh_audit.json").read_text())
    frame, cube = audit["kinds"]["frame"], audit["kinds"]["cuboid"]
    assert frame["area_ratio"] < 0.9 and audit["status"] == "mesh-lost-geometry"
    # judged by presence in the meshed body (any patch) the dropped bar is lost as well: no
    # wall face within half a surface cell (15 mm) of it but near the cube, a band ≤ 15 mm of
    # its 450 mm outside the cube (≤ 3.3 % of its sides' area, plus its end face if kept)
    kept = frame["kept_ratio"]
    assert kept["area"] < 0.1 and "area" in frame["lost"]
    assert frame["kept_own_patch"] == {"area": frame["area_ratio"], **frame["frontal_ratio"]}
    assert frame["stl_area_m2"] == pytest.approx(4 * BAR_M * OUTSIDE_M + BAR_M**2, rel=1e-3)
    assert cube["area_ratio"] == pytest.approx(1.0, abs=0.03)  # the cube is kept
    assert audit["thinnest_member_cells"] < 1.0
    assert "frame" in result.message
    assert audit["audit_refinement"] == [] and audit["surface_levels"]["frame"] == 3


def test_member_aware_refinement_keeps_the_thin_member(tmp_path, thin_stl, openfoam):
    case = tmp_path / "aware"
    record = write_body_case(case, _spec(member_cells=2.0), thin_stl)
    assert record["surface_levels"]["frame"] > record["surface_levels"]["cuboid"]
    result = run_case(case)
    assert result.status.has_forces, result.message
    audit = result.mesh_audit
    assert audit["status"] == "ok"
    frame = audit["kinds"]["frame"]
    assert frame["area_ratio"] > 0.9 and min(frame["frontal_ratio"].values()) > 0.9
    assert min(frame["kept_ratio"].values()) > 0.9  # present in the body: every ratio kept
    assert audit["thinnest_member_cells"] >= 2.0
    # the load of each part, from its own forces object: they sum to the run's forces, and
    # the 0.3 m cube face-on takes more drag than the 20 mm bar beside it (frontal 0.09 m²
    # against 0.009 m²)
    parts = result.forces_by_part
    assert set(parts) == {"cuboid", "frame"}
    assert parts["cuboid"]["X"] < parts["frame"]["X"] < 0.0
    # sampled every few iterations: at each sample the parts sum to the total, pressure too
    histories = [read_forces(case, f"forces_body_{kind}") for kind in ("cuboid", "frame")]
    assert 1 < len(histories[0]) < len(result.history)
    at = np.isin(result.history.iteration, histories[0].iteration)
    assert np.allclose(sum(h.total for h in histories), result.history.total[at], rtol=1e-6)
    assert np.allclose(
        sum(h.pressure for h in histories), result.history.pressure[at], rtol=1e-6, atol=1e-12
    )


def test_grid_study_levels_keep_the_member_regions_snappy_levels():
    """The campaign scales member cells by √2 per level: every level refines a region to the
    same snappy level, so the cell size near the members follows the background ratio."""
    from rovhydro.campaign._cfd_adapter import grid_member_cells
    from rovhydro.cfd._case import background_cell_m

    template = _spec(member_cells=1.5).with_mesh_level(2)
    thickness = {"frame": 0.04, "skid": 0.07, "buoyancy": 0.4}
    expected = surface_levels(thickness, background_cell_m(1.88, 2), 1.5)
    assert expected["frame"] == 4  # 1.5 · 0.354 m / 0.04 m = 13.3 → 2⁴
    for level in (0, 1, 2):
        n = grid_member_cells(template, level)
        assert n == pytest.approx(1.5 * 2 ** ((level - 2) / 2))
        assert surface_levels(thickness, background_cell_m(1.88, level), n) == expected
