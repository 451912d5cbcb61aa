"""Mesh components from CAD files the tests make: the example vehicle's own surface exported in
millimetres with z up and re-imported; axes, units, mirror; repair, its report and its limits;
voxel wrap; quadric decimation."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

from rovhydro.cli import app
from rovhydro.geometry import (
    HOLE_EDGES_MAX,
    Box,
    MeshComponent,
    MeshDefectError,
    Pose,
    build_surface,
    components_from_spec,
    decimate,
    import_mesh,
    surface_properties,
)
from rovhydro.spec import load_vehicle
from rovhydro.spec._geometry import axes_matrix

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "sjtu-4500m-model.toml"
# body (FRD) → the CAD frame of each spelling: the CAD coordinates of a body point
CAD_FRAMES = {
    "x-forward,y-left,z-up": lambda p: p * [1.0, -1.0, -1.0],
    "x-right,y-forward,z-up": lambda p: np.column_stack([p[:, 1], p[:, 0], -p[:, 2]]),
}


@pytest.fixture(scope="module")
def example_surface():
    vehicle = load_vehicle(EXAMPLE)
    return build_surface(components_from_spec(vehicle.geometry), segments=16)


def _export(mesh: trimesh.Trimesh, path: Path, axes: str, scale: float) -> Path:
    cad = trimesh.Trimesh(CAD_FRAMES[axes](mesh.vertices) * scale, mesh.faces, process=False)
    cad.export(path)
    return path


@pytest.mark.parametrize("axes", list(CAD_FRAMES))
def test_round_trip_of_the_example_vehicle_in_mm_z_up(tmp_path, example_surface, axes):
    _export(example_surface.mesh, tmp_path / "rov.stl", axes, 1000.0)
    toml = tmp_path / "v.toml"
    toml.write_text(
        EXAMPLE.read_text(encoding="utf-8")
        .split("\n[geometry]\n")[0]
        .replace('added_mass_file = "sjtu-4500m-model.added_mass.json"', "")
        + f'\n[geometry]\n[[geometry.component]]\nname = "rov"\nshape = "mesh"\n'
        f'file = "rov.stl"\nunits = "mm"\naxes = "{axes}"\n',
        encoding="utf-8",
    )
    vehicle = load_vehicle(toml)
    surface = build_surface(components_from_spec(vehicle.geometry))
    ref, got = surface_properties(example_surface), surface_properties(surface)
    assert got.volume_m3 == pytest.approx(ref.volume_m3, rel=0.01)
    assert got.wetted_area_m2 == pytest.approx(ref.wetted_area_m2, rel=0.01)
    for a in "xyz":  # a swapped or flipped axis would swap these (0.76 / 1.40 / 2.12 m²)
        assert got.frontal_area_m2[a] == pytest.approx(ref.frontal_area_m2[a], rel=0.01)
    # the centroid sits in the lower half (z > 0 down) only if up and down were not swapped
    assert np.allclose(got.centroid_m, ref.centroid_m, atol=1e-3 * vehicle.length_m)
    assert np.allclose(got.bbox_m, ref.bbox_m, atol=1e-4)
    assert surface.mesh.is_watertight
    assert any("merged" in r for r in got.repairs) and all("rov.stl" in r for r in got.repairs)


def test_axes_matrix_right_handed_frames_and_refusals():
    # CAD z-up is body −z; y-left is body −y
    r = axes_matrix("x-forward,y-left,z-up")
    assert np.allclose(r @ [0, 0, 1], [0, 0, -1]) and np.allclose(r @ [0, 1, 0], [0, -1, 0])
    # all 24 proper rotations of the axes are accepted, the 24 mirrors refused
    names = ["forward", "aft", "right", "left", "down", "up"]
    good = bad = 0
    for dx in names:
        for dy in names:
            for dz in names:
                spec = f"x-{dx},y-{dy},z-{dz}"
                try:
                    r = axes_matrix(spec)
                except ValueError as err:
                    bad += "left-handed" in str(err)
                    continue
                assert np.isclose(np.linalg.det(r), 1.0)
                good += 1
    assert (good, bad) == (24, 24)
    with pytest.raises(ValueError, match="left-handed"):
        axes_matrix("x-forward,y-right,z-up")
    with pytest.raises(ValueError, match="names y twice"):
        axes_matrix("x-forward,y-left,y-up")
    with pytest.raises(ValueError, match="cannot read 'z-sky'"):
        axes_matrix("x-forward,y-left,z-sky")


def _box_stl(path: Path, size=(2.0, 1.0, 0.5), scale=1.0, centre=(0.0, 0.0, 0.0)) -> Path:
    box = trimesh.creation.box(extents=size)
    box.apply_translation(centre)
    box.apply_scale(scale)
    box.export(path)
    return path


def test_units_position_rotation_and_mirror(tmp_path):
    stl = _box_stl(tmp_path / "box.stl", (2.0, 1.0, 0.5), 1 / 0.0254, (1.0, 1.5, 0.0))  # inches
    base = MeshComponent(
        "m", "body", Pose((0.0, 0.0, 0.0), (0.0, 0.0, 90.0)), file=str(stl), units="in"
    )
    mesh = build_surface([base]).mesh
    assert mesh.volume == pytest.approx(1.0, rel=1e-6)
    # yaw 90° turns the CAD box centre (1, 1.5, 0) to (−1.5, 1, 0) and its 2 m along y
    assert np.allclose(mesh.bounds, [[-2.0, 0.0, -0.25], [-1.0, 2.0, 0.25]], atol=1e-5)
    port = build_surface([MeshComponent("p", "body", file=str(stl), units="in", mirrored=True)])
    assert np.allclose(port.mesh.bounds, [[0.0, -2.0, -0.25], [2.0, -1.0, 0.25]], atol=1e-5)
    assert port.mesh.volume == pytest.approx(1.0, rel=1e-6)  # reflected, still outward


def test_mesh_and_primitives_in_one_union_and_cases(tmp_path):
    stl = _box_stl(tmp_path / "block.stl", (1.0, 1.0, 0.4))
    spec = {
        "component": [
            {"name": "block", "shape": "mesh", "file": str(stl), "units": "m",
             "axes": "x-forward,y-right,z-down", "kind": "buoyancy"},
            {"name": "pod", "shape": "box", "size_m": [0.2, 0.2, 0.2], "position_m": [0, 0, 0.25]},
            {"name": "cad-pod", "shape": "mesh", "file": str(stl), "units": "m",
             "axes": "x-forward,y-right,z-down", "kind": "cuboid", "position_m": [0, 0.6, 0.0]},
        ]
    }  # fmt: skip
    comps = components_from_spec(spec)
    surface = build_surface(comps)
    # 0.4 + 0.2³ − overlap of the pod (0.2 × 0.2 × 0.05) + the second block sharing 0.4 × 0.4 x-z
    overlap = 0.2 * 0.2 * 0.05
    shared = 1.0 * 0.4 * 0.4
    assert surface.mesh.volume == pytest.approx(0.4 + 0.008 - overlap + 0.4 - shared, rel=1e-6)
    # the CFD surface keeps one solid a kind, mesh components included: snappyHexMesh gets a
    # patch per kind (member-aware refinement, the mesh audit, the load by part)
    from rovhydro.cfd import stl_solids
    from rovhydro.geometry import stl_ascii

    path = tmp_path / "union.stl"
    path.write_text(stl_ascii(surface), encoding="utf-8")
    solids = set(stl_solids(path))
    assert solids == {c.kind for c in comps} and {"buoyancy", "cuboid"} <= solids
    from rovhydro.geometry import simplify

    kept = simplify(comps, 1)  # case 1 drops the cuboids: the box and the cad-pod mesh
    assert [c.name for c in kept] == ["block"]


def _holed_sphere(cut_z: float) -> trimesh.Trimesh:
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.5)
    keep = sphere.triangles_center[:, 2] < cut_z
    return trimesh.Trimesh(sphere.vertices, sphere.faces[keep], process=True)


def test_small_holes_are_filled_and_reported(tmp_path):
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.5)
    faces = np.delete(sphere.faces, [0, 100, 200], axis=0)  # three one-triangle holes
    trimesh.Trimesh(sphere.vertices, faces).export(tmp_path / "s.stl")
    got = import_mesh(tmp_path / "s.stl", "m", "x-forward,y-right,z-down")
    assert got.mesh.is_watertight
    assert got.mesh.volume == pytest.approx(sphere.volume, rel=1e-3)
    assert any("filled 3 small holes (9 open edges" in r for r in got.repairs)


def test_inverted_normals_are_turned_outward(tmp_path):
    box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    trimesh.Trimesh(box.vertices, box.faces[:, ::-1]).export(tmp_path / "inv.stl")
    got = import_mesh(tmp_path / "inv.stl", "m", "x-forward,y-right,z-down")
    assert got.mesh.volume == pytest.approx(6.0, rel=1e-9)
    assert any("reoriented 12 triangles" in r for r in got.repairs)


def test_a_big_hole_is_refused_by_the_cli_with_file_and_open_edges(tmp_path):
    holed = _holed_sphere(0.35)
    path = tmp_path / "holed.stl"
    holed.export(path)
    open_edges = int(np.sum(np.unique(holed.edges_sorted, axis=0, return_counts=True)[1] == 1))
    assert open_edges > HOLE_EDGES_MAX
    result = CliRunner().invoke(app, ["import-cad", str(path), "--units", "m", "--out",
                                      str(tmp_path / "v.toml")])  # fmt: skip
    assert result.exit_code != 0
    text = " ".join(result.output.split())
    assert "holed.stl" in text and f"{open_edges} open edges" in text
    assert "Traceback" not in result.output
    with pytest.raises(MeshDefectError, match=rf"{open_edges} open edges .* in the box \[-0\.3"):
        import_mesh(path, "m", "x-forward,y-right,z-down")
    toml = tmp_path / "holed.toml"
    toml.write_text(
        'name = "holed"\nlength_m = 1\nbreadth_m = 1\nheight_m = 1\nmass_kg = 60\n'
        "cg_m = [0, 0, 0]\ncb_m = [0, 0, 0]\ndisplaced_volume_m3 = 0.06\n"
        "[inertia]\nprincipal_kg_m2 = [2, 2, 2]\n"
        '[geometry]\n[[geometry.component]]\nname = "shell"\nshape = "mesh"\n'
        'file = "holed.stl"\nunits = "m"\naxes = "x-forward,y-right,z-down"\n',
        encoding="utf-8",
    )
    result = CliRunner().invoke(app, ["geometry", str(toml), "--out", str(tmp_path / "g")])
    text = " ".join(result.output.split())
    assert result.exit_code == 2 and "holed.stl" in text and f"{open_edges} open edges" in text


def test_disjoint_shells_are_refused_and_overlapping_ones_united(tmp_path):
    a = trimesh.creation.box(extents=(1, 1, 1))
    far = trimesh.creation.box(extents=(1, 1, 1))
    far.apply_translation((3.0, 0, 0))
    trimesh.util.concatenate([a, far]).export(tmp_path / "two.stl")
    with pytest.raises(MeshDefectError, match="2 disjoint closed shells"):
        import_mesh(tmp_path / "two.stl", "m", "x-forward,y-right,z-down")
    near = trimesh.creation.box(extents=(1, 1, 1))
    near.apply_translation((0.5, 0, 0))
    trimesh.util.concatenate([a, near]).export(tmp_path / "overlap.stl")
    got = import_mesh(tmp_path / "overlap.stl", "m", "x-forward,y-right,z-down")
    assert got.mesh.volume == pytest.approx(1.5, rel=1e-6)
    assert any("united 2 overlapping closed shells" in r for r in got.repairs)


def test_voxel_wrap_makes_a_solid_of_touching_parts_and_reports_the_change(tmp_path):
    a = trimesh.creation.box(extents=(1, 1, 1))
    b = trimesh.creation.box(extents=(1, 1, 1))
    b.apply_translation((1.0, 0, 0))  # face to face: an assembly, not one solid
    path = tmp_path / "assembly.stl"
    trimesh.util.concatenate([a, b]).export(path)
    with pytest.raises(MeshDefectError, match="assembly.stl: 4 edges shared by more than two"):
        import_mesh(path, "m", "x-forward,y-right,z-down")
    got = import_mesh(path, "m", "x-forward,y-right,z-down", wrap_m=0.05)
    assert got.mesh.is_watertight and len(got.mesh.split()) == 1
    assert got.mesh.volume == pytest.approx(2.0, rel=0.03)
    (report,) = [r for r in got.repairs if "voxel wrap at 0.05 m" in r]
    assert f"{got.mesh.volume:.6g} m³" in report and "frontal area change x" in report
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.5)
    sphere.export(tmp_path / "whole.stl")
    whole = import_mesh(tmp_path / "whole.stl", "m", "x-forward,y-right,z-down", wrap_m=0.02)
    assert not any("voxel wrap" in r for r in whole.repairs)  # a solid is not wrapped


def test_decimation_to_a_budget_reports_area_volume_and_frontal_change():
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=1.0)  # 20 480 triangles
    out, change = decimate(sphere, 2000)
    assert out.is_watertight and abs(len(out.faces) - 2000) < 200
    # independent: the relative changes against the analytic sphere stay small
    assert out.volume == pytest.approx(4 / 3 * math.pi, rel=0.02)
    assert change.volume == pytest.approx(out.volume / sphere.volume - 1, abs=1e-12)
    assert change.area == pytest.approx(out.area / sphere.area - 1, abs=1e-12)
    assert set(change.frontal_area) == {"x", "y", "z"}
    assert all(abs(v) < 0.02 for v in change.frontal_area.values())
    assert "decimated 20480 →" in change.describe("test")


def test_geometry_cli_writes_repairs_and_decimates_to_max_triangles(tmp_path):
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=0.3)
    sphere.export(tmp_path / "ball.stl")
    toml = tmp_path / "v.toml"
    toml.write_text(
        'name = "ball"\nlength_m = 0.6\nbreadth_m = 0.6\nheight_m = 0.6\nmass_kg = 100\n'
        "cg_m = [0, 0, 0]\ncb_m = [0, 0, 0]\ndisplaced_volume_m3 = 0.1131\n"
        "[inertia]\nprincipal_kg_m2 = [4, 4, 4]\n"
        '[geometry]\n[[geometry.component]]\nname = "ball"\nshape = "mesh"\nfile = "ball.stl"\n'
        'units = "m"\naxes = "x-forward,y-right,z-down"\nmax_triangles = 5000\n',
        encoding="utf-8",
    )
    result = CliRunner().invoke(app, ["geometry", str(toml), "--out", str(tmp_path / "g"),
                                      "--no-views"])  # fmt: skip
    assert result.exit_code == 0, result.output
    props = json.loads((tmp_path / "g" / "properties.json").read_text())
    assert isinstance(props["repairs"], list)
    assert any("decimated 20480 →" in r for r in props["repairs"])
    assert props["triangles"] <= 5500
    assert props["volume_m3"] == pytest.approx(4 / 3 * math.pi * 0.3**3, rel=0.02)


def test_primitive_only_properties_have_empty_repairs():
    props = surface_properties(build_surface([Box("b", "cuboid", Pose(), size_m=(1, 1, 1))]))
    assert props.repairs == []


def test_mesh_spec_errors_name_the_field_and_the_fix(tmp_path):
    from rovhydro.spec import GeometrySpec

    base = {"name": "m", "shape": "mesh", "file": "x.stl"}
    with pytest.raises(ValueError, match="has no length unit; give units"):
        GeometrySpec.model_validate({"component": [{**base, "axes": "x-forward,y-left,z-up"}]})
    with pytest.raises(ValueError, match="give axes = .* never guessed"):
        GeometrySpec.model_validate({"component": [{**base, "units": "mm"}]})
    with pytest.raises(ValueError, match="unknown format '.dwg'"):
        GeometrySpec.model_validate({"component": [{**base, "file": "x.dwg"}]})
    with pytest.raises(ValueError, match="apply to shape = 'mesh' only"):
        GeometrySpec.model_validate(
            {"component": [{"name": "b", "shape": "box", "size_m": [1, 1, 1], "units": "mm"}]}
        )
    toml = tmp_path / "v.toml"
    toml.write_text(
        'name = "x"\nlength_m = 1\nbreadth_m = 1\nheight_m = 1\nmass_kg = 1\ncg_m = [0, 0, 0]\n'
        "cb_m = [0, 0, 0]\ndisplaced_volume_m3 = 0.001\n[inertia]\nprincipal_kg_m2 = [1, 1, 1]\n"
        '[geometry]\n[[geometry.component]]\nname = "m"\nshape = "mesh"\nfile = "gone.stl"\n'
        'units = "mm"\naxes = "x-forward,y-left,z-up"\n',
        encoding="utf-8",
    )
    with pytest.raises(ValueError, match="component 'm': file = 'gone.stl' not found"):
        load_vehicle(toml)
