"""Geometry design space of the CFD study: parameters by name, constraints from the geometry,
objective syntax, and seed 002 Table 19 (no OpenFOAM)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rovhydro.geometry import build_surface, components_from_spec, surface_properties
from rovhydro.optimize import (
    DragComparison,
    ForceTerm,
    Parameter,
    apply_parameters,
    bind_parameters,
    block_only,
    geometry_design_space,
    geometry_mapping,
    minimize_sequential,
    parse_objective,
    read_columns,
)
from rovhydro.spec import load_vehicle

REPO = Path(__file__).resolve().parents[2]
ROV1000 = REPO / "examples" / "rov1000.toml"


@pytest.fixture(scope="module")
def geometry() -> dict:
    return geometry_mapping(load_vehicle(ROV1000).geometry)


def _head(geometry: dict) -> dict:
    return next(c for c in geometry["component"] if c["shape"] == "buoyancy_block")["head"]


def test_param_names_and_paths_address_the_head_fields(geometry):
    bound = bind_parameters(geometry, [Parameter("param1", 0, 30), Parameter("param2", 0, 0.3)])
    assert [b.path for b in bound] == [
        "geometry.components.buoyancy-block.head.chamfer_deg",
        "geometry.components.buoyancy-block.head.arc_straight_m",
    ]
    changed = apply_parameters(geometry, bound, {"param1": 27.5, "param2": 0.29})
    assert _head(changed)["variant"] == "convex"  # a baseline head becomes convex for param2
    assert (_head(changed)["chamfer_deg"], _head(changed)["arc_straight_m"]) == (27.5, 0.29)
    assert _head(geometry)["variant"] == "baseline"  # the input is not modified
    by_path = bind_parameters(geometry, [Parameter(bound[0].path, 0, 30)])
    same = apply_parameters(geometry, by_path, {bound[0].path: 27.5})
    assert _head(same)["chamfer_deg"] == 27.5
    size = bind_parameters(
        geometry, [Parameter("geometry.components.buoyancy-block.size_m.2", 0.5, 0.7)]
    )
    taller = apply_parameters(geometry, size, {size[0].parameter.name: 0.6})
    block = next(c for c in taller["component"] if c["name"] == "buoyancy-block")
    assert block["size_m"][2] == 0.6


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("param4", "use param1, param2, param3"),
        ("param3", "needs head.variant = 'concave'"),
        ("geometry.components.nope.size_m.0", "no geometry component 'nope'"),
        ("geometry.components.buoyancy-block.colour", "no field 'colour'"),
        ("geometry.components.buoyancy-block.head.variant", "not a number"),
    ],
)
def test_bad_parameter_names_raise_a_value_error_naming_them(geometry, name, message):
    names = [Parameter(name, 0.1, 0.2)]
    if name == "param3":  # param3 of a convex head
        geometry = apply_parameters(
            geometry, bind_parameters(geometry, [Parameter("param2", 0, 0.3)]), {"param2": 0.1}
        )
    with pytest.raises(ValueError, match=message):
        bind_parameters(geometry, names)


def test_a_bound_outside_seed_002_ranges_is_refused_before_any_run(geometry):
    with pytest.raises(ValueError, match=r"param1=0:40: the bound 40 gives an invalid geometry"):
        bind_parameters(geometry, [Parameter("param1", 0, 40)])


def test_block_only_keeps_the_buoyancy_block_alone(geometry):
    block = block_only(geometry)
    assert [c["name"] for c in block["component"]] == ["buoyancy-block"]
    assert len(geometry["component"]) > 5


def test_volume_loss_and_cb_shift_agree_with_a_full_rebuild(geometry):
    params = {"param1": 27.5, "param2": 0.29}
    space, bound, measures = geometry_design_space(
        geometry,
        [Parameter("param1", 0, 30), Parameter("param2", 0, 0.332)],
        max_buoyancy_loss=0.02,
        max_cb_shift_m=0.03,
    )
    loss, shift = measures.measures(params)
    changed = apply_parameters(geometry, bound, params)
    before = surface_properties(build_surface(components_from_spec(block_only(geometry))))
    after = surface_properties(build_surface(components_from_spec(block_only(changed))))
    expected_loss = 1 - after.displaced_volume_m3 / before.displaced_volume_m3
    assert loss == pytest.approx(expected_loss, rel=1e-6)
    whole_before = surface_properties(build_surface(components_from_spec(geometry)))
    whole_after = surface_properties(build_surface(components_from_spec(changed)))
    expected_shift = np.linalg.norm(
        np.subtract(whole_after.buoyancy_centre_m, whole_before.buoyancy_centre_m)
    )
    # the block overlaps the frame by 22.5 mm at its bottom: the shift is exact to that overlap
    assert shift == pytest.approx(expected_shift, rel=0.05)
    assert 0 < loss < 0.05 and 0 < shift < 0.05
    assert measures.measures({"param1": 0.0, "param2": 0.0}) == (0.0, 0.0)


def test_buoyancy_loss_limit_is_never_violated_by_the_reported_optimum(geometry):
    """An objective that rewards cutting the block most wants the infeasible corner
    (30°, 0.332 m); the optimum must stay within the 1 % buoyancy-loss limit."""
    space, _, measures = geometry_design_space(
        geometry,
        [Parameter("param1", 0, 30), Parameter("param2", 0, 0.332)],
        max_buoyancy_loss=0.01,
    )
    assert not space.is_feasible({"param1": 30.0, "param2": 0.332})

    def drag(p):  # falls with both parameters; never called on an infeasible point
        assert measures.measures(p)[0] <= 0.01 + 1e-12, p
        return 100.0 - p["param1"] - 60.0 * p["param2"]

    result = minimize_sequential(drag, space, budget=16, seed=1)
    loss, _ = measures.measures(result.best_params)
    assert loss <= 0.01
    assert all(measures.measures(e.params)[0] <= 0.01 for e in result.evaluations)
    assert loss > 0.008  # the constrained optimum lies on the limit


def test_objective_syntax():
    assert parse_objective("X") == (ForceTerm(1.0, "X", "+x"),)
    assert parse_objective("X + 0.5*Z") == (ForceTerm(1.0, "X"), ForceTerm(0.5, "Z"))
    assert parse_objective("2|X|+Z@+z+x@-x") == (
        ForceTerm(2.0, "X"),
        ForceTerm(1.0, "Z", "+z"),
        ForceTerm(1.0, "X", "-x"),
    )
    for bad in ("", "Q", "X*2", "X+", "X-Z", "0*X", "X@w"):
        with pytest.raises(ValueError, match="--objective"):
            parse_objective(bad)


def test_seed002_table19_reductions_follow_from_its_forces():
    t = read_columns(REPO / "examples" / "data" / "seed002_table19.csv", ["x_drag_N", "z_drag_N"])
    x, z = t["x_drag_N"], t["z_drag_N"]
    row = DragComparison("whole vehicle", 0.5, x[0], x[1], z[0], z[1])
    # seed 002 Table 19 "Optimized scale": 20.1128 % (X) and 35.6227 % (Z)
    assert row.x_reduction_pct == pytest.approx(x[2], abs=1e-3)
    assert row.z_reduction_pct == pytest.approx(z[2], abs=1e-3)
    assert math.isclose(row.x_reduction_pct, 20.1128, abs_tol=1e-3)


def test_the_journal_fingerprint_changes_with_the_water_and_the_settings_only():
    """The study's journal fingerprint (``objective_fingerprint``): the same inputs give the
    same value; the ROV-1000's fluid changed (sea → fresh, as examples/rov1000.toml was on
    2026-12-24) or a CFD setting changed gives another, so no stale evaluation is reused."""
    from rovhydro.cfd import RunSpec
    from rovhydro.optimize._study import objective_fingerprint

    vehicle = load_vehicle(Path(__file__).parents[2] / "examples" / "rov1000.toml")
    geometry = {"component": [{"name": "block", "shape": "box"}]}
    template = RunSpec.vehicle_template(vehicle)
    base = objective_fingerprint(vehicle, geometry, template, "X", (0.5144,))
    assert base == objective_fingerprint(vehicle, geometry, template, "X", (0.5144,))
    sea = vehicle.model_copy(update={"fluid": {"kind": "sea", "temperature_c": 15.0}})
    assert objective_fingerprint(sea, geometry, template, "X", (0.5144,)) != base
    finer = template.with_mesh_level(template.mesh_level + 1)
    assert objective_fingerprint(vehicle, geometry, finer, "X", (0.5144,)) != base
    assert objective_fingerprint(vehicle, geometry, template, "X", (1.0,)) != base
