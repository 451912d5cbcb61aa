"""One added_mass.json schema: the CLI's and characterize's symmetry policies write the same
record, the solve cache returns the stored matrix, the reader refuses a malformed file."""

import json

import numpy as np
import pytest

from rovhydro.addedmass import (
    added_mass_bem,
    describe_symmetry,
    mesh_hash,
    read_added_mass_file,
    solve_added_mass_file,
    write_added_mass_file,
)
from rovhydro.geometry import Box, Cylinder, Pose, build_surface, remesh_for_bem
from rovhydro.spec import Fluid

PANELS = 400
KEYS = {
    "matrix",
    "reference_point_m",
    "rho",
    "panels",
    "order",
    "asymmetry",
    "vehicle",
    "fluid",
    "case",
    "mesh_hash",
    "min_triangle_quality",
    "source",
    "uncertainty",  # the panel-doubling check (test_addedmass_uncertainty.py)
}
EVEN_ODD = np.array([0, 1, 0, 1, 0, 1], dtype=bool)  # v, p, r change sign under y → −y


def _box():
    return [Box("hull", "frame", size_m=(1.0, 0.6, 0.4))]


def test_both_symmetry_policies_write_one_schema(tmp_path):
    water = Fluid.fresh(15.0)
    auto = solve_added_mass_file(_box(), water, panels=PANELS, vehicle="box", symmetry="auto")
    asked = solve_added_mass_file(_box(), water, panels=PANELS, vehicle="box", symmetry="requested")
    for solved in (auto, asked):
        record = solved.record
        assert KEYS | {"symmetry"} == set(record)
        assert set(record["symmetry"]) == {"imposed", "largest_removed_coupling", "reason"}
        assert 0.0 <= record["symmetry"]["largest_removed_coupling"] < 0.02
        coupled = EVEN_ODD[:, None] != EVEN_ODD[None, :]
        assert np.all(solved.matrix[coupled] == 0.0)
        # the untouched terms are those of a direct solve on the same mesh
        raw = added_mass_bem(solved.bem.mesh.vertices, solved.bem.mesh.faces, water.rho)
        assert np.allclose(solved.matrix[~coupled], raw.matrix[~coupled], rtol=1e-12)
        assert "symmetry imposed" in describe_symmetry(record)
    assert auto.record["matrix"] == asked.record["matrix"]
    # written and read back unchanged
    path = write_added_mass_file(tmp_path / "added_mass.json", auto.record)
    assert read_added_mass_file(path) == json.loads(json.dumps(auto.record))


def test_an_off_centre_body_is_left_alone_by_auto_and_refused_when_requested():
    water = Fluid.fresh(15.0)
    parts = [
        Box("hull", "frame", size_m=(1.0, 0.6, 0.4)),
        Cylinder("pod", "thruster", Pose((0.0, 0.35, 0.0)), radius_m=0.08, length_m=0.6),
    ]
    auto = solve_added_mass_file(parts, water, panels=PANELS, vehicle="pod", symmetry="auto")
    assert "symmetry" not in auto.record and describe_symmetry(auto.record) == ""
    with pytest.raises(ValueError, match="port/starboard symmetry"):
        solve_added_mass_file(parts, water, panels=PANELS, vehicle="pod", symmetry="requested")


def test_cache_is_keyed_by_mesh_density_and_point(tmp_path):
    water = Fluid.fresh(15.0)
    first = solve_added_mass_file(
        _box(), water, panels=PANELS, vehicle="box", cache_dir=tmp_path / "cache"
    )
    assert first.from_cache is None and len(list((tmp_path / "cache").glob("*.json"))) == 2
    again = solve_added_mass_file(
        _box(), water, panels=PANELS, vehicle="box", cache_dir=tmp_path / "cache"
    )
    assert again.from_cache is not None and again.from_cache.stem == first.record["mesh_hash"]
    assert again.record == first.record
    bem = remesh_for_bem(build_surface(_box(), 16), PANELS)
    v, f = bem.mesh.vertices, bem.mesh.faces
    assert mesh_hash(v, f, water.rho, (0, 0, 0)) == first.record["mesh_hash"]
    assert mesh_hash(v, f, water.rho + 1.0, (0, 0, 0)) != first.record["mesh_hash"]
    assert mesh_hash(v, f, water.rho, (0, 0, 0.1)) != first.record["mesh_hash"]


def test_reader_names_the_bad_field(tmp_path):
    bad = tmp_path / "added_mass.json"
    bad.write_text(json.dumps({"matrix": [[1.0] * 5] * 5}))
    with pytest.raises(ValueError, match="'matrix' must be a finite 6x6"):
        read_added_mass_file(bad)
    with pytest.raises(FileNotFoundError, match="rovhydro added-mass"):
        read_added_mass_file(tmp_path / "missing.json")
    # a file of an older characterize run holds the symmetry as a sentence
    assert describe_symmetry({"symmetry": "port/starboard symmetric surface"}) == (
        "port/starboard symmetric surface"
    )
