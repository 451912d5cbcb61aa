"""Test matrices, mirroring rules and run identity (no OpenFOAM)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import trimesh

from rovhydro.campaign import (
    CampaignRun,
    build_matrix,
    grid_study_matrix,
    identity_record,
    matrix_from_mapping,
    mirror_forces,
    mirror_pairs,
    oblique_horizontal_matrix,
    oblique_vertical_matrix,
    rotating_arm_matrix,
    rotation_matrix,
    run_id,
    straight_line_matrix,
)
from rovhydro.cfd import RunSpec
from rovhydro.geometry import surface_is_symmetric
from rovhydro.spec import Fluid


def test_straight_line_matrix_covers_six_directions_at_every_speed():
    runs = straight_line_matrix([0.2, 0.6, 1.0])
    assert len(runs) == 18
    plus_x = [r for r in runs if r.label.startswith("+x")]
    assert [r.nu[0] for r in plus_x] == [0.2, 0.6, 1.0]
    minus_z = next(r for r in runs if r.label == "-z 1 m/s")
    assert minus_z.nu == (0.0, 0.0, -1.0, 0.0, 0.0, 0.0)


def test_oblique_runs_follow_the_drift_and_attack_angle_conventions():
    (run,) = oblique_horizontal_matrix([1.0], [30.0])
    assert math.degrees(math.atan2(-run.nu[1], run.nu[0])) == pytest.approx(30.0)
    assert run.nu[1] < 0  # β = atan2(−v, u): positive drift means v < 0 (seed 000 §2.1)
    runs = oblique_horizontal_matrix([1.0], np.arange(-180.0, 181.0, 30.0))
    assert len(runs) == 13 and all(math.hypot(*r.velocity) == pytest.approx(1.0) for r in runs)
    assert runs[0].nu == runs[-1].nu == (-1.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # β = ±180° is one run
    assert len(build_matrix(["oblique-h"], angles_deg=np.arange(-180.0, 181.0, 30.0))) == 12
    (run,) = oblique_vertical_matrix([0.5], [16.0])
    assert math.degrees(math.atan2(run.nu[2], run.nu[0])) == pytest.approx(16.0)
    with pytest.raises(ValueError, match="outside"):
        oblique_horizontal_matrix([1.0], [200.0])


def test_rotation_runs_spin_about_the_cg_with_zero_velocity():
    runs = rotation_matrix([10.0, 20.0, 40.0])
    assert len(runs) == 9
    for run in runs:
        assert run.velocity == (0.0, 0.0, 0.0) and run.rotates
        assert np.allclose(run.rotation_centre((0.1, 0.0, 0.25)), (0.1, 0.0, 0.25))
    yaw = [r for r in runs if r.nu[5]]
    assert [r.nu[5] for r in yaw] == pytest.approx(np.radians([10.0, 20.0, 40.0]))


def test_rotating_arm_radius_is_speed_over_rate_to_starboard():
    (run,) = rotating_arm_matrix([1.0], [20.0])
    r = math.radians(20.0)
    centre = run.rotation_centre((0.0, 0.0, 0.0))
    assert centre == pytest.approx((0.0, 1.0 / r, 0.0))  # r > 0 turns to starboard (+y)
    # the body point at the CG moves with (u, v, w) = ω × (CG − centre)
    assert np.cross(run.rate, -centre) == pytest.approx(run.velocity)
    with pytest.raises(ValueError, match="screw"):
        CampaignRun("arm", "bad", (1.0, 0.0, 0.0, 0.1, 0.0, 0.0)).rotation_centre((0, 0, 0))


def test_grid_study_needs_three_levels_and_build_matrix_removes_duplicates():
    base = straight_line_matrix([1.0], ["+x"])[0]
    assert [r.mesh_level for r in grid_study_matrix(base, [3, 1, 2])] == [1, 2, 3]
    with pytest.raises(ValueError, match="three or more"):
        grid_study_matrix(base, [1, 2])
    runs = build_matrix(["all"], speeds=[1.0], angles_deg=[0.0, 30.0], rates_deg_s=[10, 20, 40])
    keys = [(r.nu, r.mesh_level) for r in runs]
    assert len(keys) == len(set(keys))
    kinds = {r.kind for r in runs}
    assert kinds == {"straight", "oblique-h", "oblique-v", "rotation", "arm", "grid"}
    with pytest.raises(ValueError, match="--matrix"):
        build_matrix(["spiral"])


def test_matrix_from_a_toml_section_and_its_errors():
    runs = matrix_from_mapping(
        {"matrix": ["oblique-h"], "speeds": [1.0], "angles": [-30, 0, 30], "mesh": "coarse"}
    )
    assert [r.mesh_level for r in runs] == [1, 1, 1] and len(runs) == 3
    with pytest.raises(ValueError, match=r"\[campaign\]\.speed"):
        matrix_from_mapping({"speed": [1.0]})


def test_mirroring_needs_a_symmetric_surface_and_the_reference_point_on_the_plane():
    runs = oblique_horizontal_matrix([1.0], [-60.0, -30.0, 0.0, 30.0, 60.0])
    pairs = mirror_pairs(runs, True, (0.0, 0.0, 0.25))
    assert pairs == {3: 1, 4: 0}  # β = 30° mirrors −30°, 60° mirrors −60°; 0° is computed
    assert mirror_pairs(runs, False, (0.0, 0.0, 0.0)) == {}
    assert mirror_pairs(runs, True, (0.0, 0.05, 0.0)) == {}  # CG off the plane: K, N differ
    assert mirror_forces([1, 2, 3, 4, 5, 6]) == pytest.approx([1, -2, 3, -4, 5, -6])
    yaw = rotation_matrix([-10.0, 10.0], ["z"])
    assert mirror_pairs(yaw, True, (0, 0, 0)) == {1: 0}  # r → −r under the reflection


def test_symmetry_check_of_a_surface():
    box = trimesh.creation.box((1.0, 0.6, 0.4))
    assert surface_is_symmetric(box.vertices)
    shifted = box.vertices + np.array([0.0, 0.05, 0.0])
    assert not surface_is_symmetric(shifted, box.faces)
    # a symmetric shape triangulated differently on its two sides (as a boolean union does):
    # split the starboard faces at their centroids
    starboard = np.flatnonzero(box.triangles_center[:, 1] > 0.29)
    split = box.subdivide(face_index=starboard)
    assert len(split.vertices) > len(box.vertices)
    assert not surface_is_symmetric(split.vertices)  # vertices alone do not match
    assert surface_is_symmetric(split.vertices, split.faces)  # but every point is on the surface


def _code(**changed) -> dict:
    from rovhydro.campaign import code_fingerprint

    return {**code_fingerprint(), **changed}


def test_run_id_changes_with_everything_that_changes_the_answer():
    fluid = Fluid.fresh(16)
    template = RunSpec((1.0, 0.0, 0.0), fluid, reference_point_m=(0.0, 0.0, 0.25))
    run = straight_line_matrix([1.0], ["+x"])[0]
    base = run_id(identity_record("a" * 64, run, template, "OpenFOAM 1912"))
    assert base == run_id(identity_record("a" * 64, run, template, "OpenFOAM 1912"))
    assert base == run_id(identity_record("a" * 64, run, template, "OpenFOAM 1912", code=_code()))
    assert len(base) == 16
    variants = [
        identity_record("b" * 64, run, template, "OpenFOAM 1912"),
        identity_record("a" * 64, replace(run, mesh_level=2), template, "OpenFOAM 1912"),
        identity_record(
            "a" * 64, straight_line_matrix([0.5], ["+x"])[0], template, "OpenFOAM 1912"
        ),
        identity_record("a" * 64, run, replace(template, n_procs=2), "OpenFOAM 1912"),
        identity_record("a" * 64, run, replace(template, fluid=Fluid.sea(15, 35)), "OpenFOAM 1912"),
        identity_record(
            "a" * 64, run, replace(template, turbulence_model="kEpsilon"), "OpenFOAM 1912"
        ),
        identity_record("a" * 64, run, replace(template, n_layers=3), "OpenFOAM 1912"),
        identity_record("a" * 64, run, template, "OpenFOAM 2306"),
        # the code that writes the case, and the code that runs it (a stale store's results
        # are not brought back under new code: rovhydro.campaign._fingerprint)
        identity_record("a" * 64, run, template, "OpenFOAM 1912", code=_code(case_writer="0")),
        identity_record("a" * 64, run, template, "OpenFOAM 1912", code=_code(runner="0")),
    ]
    ids = {run_id(v) for v in variants}
    assert base not in ids and len(ids) == len(variants)
    # the label and the kind of matrix a run came from do not change its answer
    assert (
        run_id(
            identity_record(
                "a" * 64, replace(run, kind="grid", label="x"), template, "OpenFOAM 1912"
            )
        )
        == base
    )


def test_oblique_runs_of_a_plane_share_one_mesh_and_their_mirrors_its_record(cube_stl):
    """Drift ±30°, ±60° and α ±20° at one level: the computed β runs form one group (their
    mirrors carry the same directions), the α runs another; straight runs mesh alone."""
    from rovhydro.campaign import (
        oblique_horizontal_matrix,
        oblique_vertical_matrix,
        plan_campaign,
        straight_line_matrix,
    )
    from rovhydro.cfd import RunSpec
    from rovhydro.spec import Fluid

    runs = (
        straight_line_matrix([1.0], ["+x"], 0)
        + oblique_horizontal_matrix([1.0], [-60.0, -30.0, 30.0, 60.0], 0)
        + oblique_vertical_matrix([1.0], [-20.0, 20.0], 0)
    )
    template = RunSpec((1.0, 0.0, 0.0), Fluid.fresh(16))
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        plan = plan_campaign(Path(tmp), cube_stl, runs, template, openfoam="OpenFOAM test")
        alone = plan_campaign(
            Path(tmp) / "alone",
            cube_stl,
            runs,
            template,
            openfoam="OpenFOAM test",
            share_meshes=False,
        )
    by_label = {p.run.label: p for p in plan.runs}
    assert by_label["+x 1 m/s"].shared_directions is None
    h = [p for p in plan.runs if p.run.kind == "oblique-h"]
    computed = [p for p in h if p.mirror_of is None]
    assert len(computed) == 2 and all(p.shared_directions == h[0].shared_directions for p in h)
    assert len(h[0].shared_directions) == 2  # the two computed drift angles
    v = [p for p in plan.runs if p.run.kind == "oblique-v"]
    assert v[0].shared_directions == v[1].shared_directions != h[0].shared_directions
    assert len(v[0].shared_directions) == 2  # no top/bottom symmetry: both α computed
    # the shared mesh is part of what a run is: other ids than the one-mesh-a-run plan
    ids = {p.run.label: p.id for p in alone.runs}
    assert ids["+x 1 m/s"] == by_label["+x 1 m/s"].id
    assert all(ids[p.run.label] != p.id for p in h + v)
    task = plan.task(computed[0])
    assert task.mesh_store == str(plan.directory / "meshes") and task.shared_directions


def test_quick_starts_each_plane_mesh_first_and_ends_on_the_coarse_runs(cube_stl, tmp_path):
    """The start order of the quick matrix: one run of each plane first (its mesh is made
    while the rest run), the finest level with the rotations first, the planes' other runs,
    then the coarser grid-study levels."""
    from rovhydro.campaign import plan_campaign
    from rovhydro.campaign._driver import _mesh_order
    from rovhydro.cfd import RunSpec
    from rovhydro.characterize import campaign_runs, fidelity
    from rovhydro.spec import Fluid

    fid = fidelity("quick")
    runs = campaign_runs(fid, 1.88)
    template = RunSpec((1.0, 0.0, 0.0), Fluid.fresh(16))
    plan = plan_campaign(tmp_path, cube_stl, runs, template, openfoam="OpenFOAM test")
    order = _mesh_order([p for p in plan.runs if p.mirror_of is None])
    kinds = [p.run.kind for p in order]
    # the arm runs of the design speed share one mesh too (issue 23 item 6)
    assert sorted(kinds[:3]) == ["arm", "oblique-h", "oblique-v"]
    levels = [p.run.mesh_level for p in order]
    finest = fid.mesh_level
    last_fine = max(i for i, lvl in enumerate(levels) if lvl == finest)
    assert all(lvl < finest for lvl in levels[last_fine + 1 :])
    assert levels[last_fine + 1 :] and levels[: last_fine + 1] == [finest] * (last_fine + 1)
    assert kinds[3] == "rotation" and kinds[last_fine] in ("arm", "oblique-h", "oblique-v")
    assert len(order) == len({p.id for p in order})  # every run once
