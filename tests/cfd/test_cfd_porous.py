"""Perforated plates in the CFD (issue 24 item 6): a porous cellZone with v1912's
DarcyForchheimer resistance instead of a wall — the coefficient by hand, what the case
writer and the audit make of it, and (slow) the drag of a plate on the real engine."""

from __future__ import annotations

import math

import numpy as np
import pytest
from foamlib import FoamFile

from rovhydro.cfd import (
    PLATE_AS_WALL,
    Domain,
    RunSpec,
    StoppingRule,
    audit_passes,
    read_case_record,
    run_case,
    stl_solids,
    write_body_case,
    write_mrf_case,
    write_rotating_mesh_case,
    write_srf_case,
)
from rovhydro.cfd._audit import porous_zone_audit
from rovhydro.cfd._porous import (
    IN_PLANE_FACTOR,
    MIN_OPEN_AREA_RATIO,
    forchheimer_coefficients,
    fv_options,
    parse_porous_solid,
    split_porous,
)
from rovhydro.cfd._runner import _porous_coefficients, parse_check_mesh
from rovhydro.cfd._surface import porous_as_walls, write_components_stl
from rovhydro.empirical import perforated_plate_cd
from rovhydro.geometry import Box, PerforatedPlate, Pose
from rovhydro.spec import Fluid

WATER = Fluid(998.2, 1.0e-6)
SIZE = (0.02, 0.2, 0.2)  # 20 mm thick, 0.2 m square, normal along x
BETA = 0.7
# Idelchik (1986) Diagram 8-1 at f = 0.7, by hand: 0.3^0.375 = 0.636679, × 0.707 = 0.450132,
# + 0.3 = 0.750132, squared 0.562698, / 0.49 = 1.148363
K_HAND = 1.148363

# 50 L up, 100 L down, 80 L across in plate thicknesses L = 0.02 m: 1 m, 2 m, 1.6 m (5 D,
# 10 D, 8 D in the plate's side D = 0.2 m; blockage 1.6 %)
PLATE_DOMAIN = Domain(50.0, 100.0, 80.0, 80.0, "perforated-plate")


def _plate(beta: float, y: float = 0.0, name: str = "plate") -> PerforatedPlate:
    return PerforatedPlate(
        name=name, kind="panel", pose=Pose((0.0, y, 0.0)), size_m=SIZE, open_area_ratio=beta
    )


def test_forchheimer_coefficient_reproduces_the_plates_pressure_loss_by_hand():
    # v1912 DarcyForchheimer: sink ½ ρ |U| f U per unit volume (F = 0.5 f); through a zone
    # t_zone thick at U along the normal, Δp = ½ ρ U² f t_zone; Idelchik's Δp = K ½ ρ U²
    rho, u, t_zone = 998.2, 1.3, 0.025
    f_n, f_t = forchheimer_coefficients(K_HAND, t_zone)
    assert f_n == pytest.approx(1.148363 / 0.025)  # 45.93452 1/m
    dp_zone = 0.5 * rho * u**2 * f_n * t_zone
    assert dp_zone == pytest.approx(1.148363 * 0.5 * 998.2 * 1.69, rel=1e-9)  # 968.6 Pa
    assert f_t == pytest.approx(IN_PLANE_FACTOR * f_n)
    with pytest.raises(ValueError, match="refine-kind"):
        forchheimer_coefficients(K_HAND, 0.0)  # a zone with no cells


def test_fv_options_entry_is_the_v1912_tutorial_form_along_the_plate_normal():
    zone = {"zone": "porous_0", "resistance_k": 2.0, "normal": [0.0, 0.6, 0.8]}
    entry = fv_options([zone], {"porous_0": 0.04})["porous_0"]
    assert entry["type"] == "explicitPorositySource"  # simpleCar's system/fvOptions
    coeffs = entry["explicitPorositySourceCoeffs"]
    assert coeffs["type"] == "DarcyForchheimer" and coeffs["cellZone"] == "porous_0"
    model = coeffs["DarcyForchheimerCoeffs"]
    assert model["f"] == "f [0 -1 0 0 0 0 0] (50 500 500)"  # 2 / 0.04, × 10 in plane
    assert model["d"].endswith("(0 0 0)")
    e1, e2 = np.array(model["coordinateSystem"]["e1"]), np.array(model["coordinateSystem"]["e2"])
    np.testing.assert_allclose(e1, [0.0, 0.6, 0.8])
    assert abs(e1 @ e2) < 1e-12 and np.linalg.norm(e2) == pytest.approx(1.0)


def test_vehicle_stl_carries_a_porous_plate_apart_and_a_dense_one_as_a_wall(tmp_path):
    # a block under the dense plate (touching it: one body of walls)
    block = Box(name="block", kind="cuboid", pose=Pose((0.0, 0.25, 0.15)), size_m=(0.1,) * 3)
    parts = [_plate(BETA, -0.25, "open"), _plate(MIN_OPEN_AREA_RATIO, 0.25, "dense"), block]
    stl = write_components_stl(parts, tmp_path / "v.stl")
    solids = stl_solids(stl)
    porous = [n for n in solids if parse_porous_solid(n)]
    assert porous == ["porous:panel:0:beta=0.7"]
    walls, plates = split_porous(solids)
    assert sorted(walls) == ["cuboid", "panel"]  # β = 0.05: fused as a solid plate
    (p,) = plates
    assert p.zone == "porous_0" and p.region == "panel" and p.open_area_ratio == BETA
    assert p.thickness_m == pytest.approx(0.02) and p.area_m2 == pytest.approx(0.04)
    np.testing.assert_allclose(p.normal, [1.0, 0.0, 0.0], atol=1e-12)
    assert p.resistance == pytest.approx(K_HAND, rel=1e-6)
    # the solid plate's outline in the walls: 2 × 0.04 + 4 × 0.2 × 0.02 m² of panel, less
    # the 0.1 × 0.02 m² the block covers on its bottom edge
    tris = walls["panel"]
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    assert area.sum() == pytest.approx(0.096 - 0.002, rel=1e-6)


def test_case_makes_a_cell_zone_not_a_wall_and_counts_its_force(tmp_path):
    stl = write_components_stl(
        [_plate(BETA, -0.25), _plate(0.0, 0.25, "solid")], tmp_path / "v.stl"
    )
    spec = RunSpec.along("+x", 1.0, WATER, mesh_level=0, n_layers=0)
    record = write_body_case(tmp_path / "case", spec, stl)
    case = tmp_path / "case"
    snappy = FoamFile(case / "system" / "snappyHexMeshDict")
    zone = snappy["castellatedMeshControls"]["refinementSurfaces"]["porous_0"]
    assert zone["faceZone"] == zone["cellZone"] == "porous_0"
    assert zone["cellZoneInside"] == "inside" and zone["faceType"] == "internal"
    assert "patchInfo" not in zone  # not a wall
    assert snappy["geometry"]["porous_0.stl"]["type"] == "triSurfaceMesh"
    features = [str(f["file"]).strip('"') for f in snappy["castellatedMeshControls"]["features"]]
    assert "junctions.eMesh" in features  # where a plate meets a wall (the fused surface)
    assert "junctions.stl" in FoamFile(case / "system" / "surfaceFeatureExtractDict")
    # the porous plate is not in the wall surface; the solid one is
    assert sorted(stl_solids(case / "constant" / "triSurface" / "body.stl")) == ["panel"]
    # 20 mm thick at ≥ 2 cells: background 0.266·0.7 m·√2 = 0.263 m → level 5 (8.2 mm)
    assert record["porous_levels"] == {"porous_0": 5}
    model = FoamFile(case / "system" / "fvOptions")["porous_0"]["explicitPorositySourceCoeffs"]
    f = model["DarcyForchheimerCoeffs"]["f"]  # foamlib: a Dimensioned [1/m]
    np.testing.assert_allclose(f.value, np.array([1, 10, 10]) * K_HAND / 0.02, rtol=1e-6)
    functions = FoamFile(case / "system" / "controlDict")["functions"]
    assert functions["forces"]["porosity"] is True
    assert functions["stopForces"]["porosity"] is True
    # one wall kind (no breakdown of the walls): no porous part either, so the parts, when
    # there are any, sum to forces
    assert "forces_porous" not in functions
    # two wall kinds: each its part, and the porous zones theirs
    block = Box(name="block", kind="cuboid", pose=Pose((0.0, 0.25, 0.15)), size_m=(0.1,) * 3)
    parts = [_plate(BETA, -0.25), _plate(0.0, 0.25, "solid"), block]
    write_body_case(tmp_path / "two", spec, write_components_stl(parts, tmp_path / "two.stl"))
    functions = FoamFile(tmp_path / "two" / "system" / "controlDict")["functions"]
    assert {"forces_body_panel", "forces_body_cuboid", "forces_porous"} <= set(functions)
    assert functions["forces_porous"]["porosity"] is True
    assert "porosity" not in functions["forces_body_panel"]  # a wall part: its patch only
    (entry,) = record["porous_zones"]
    assert entry["resistance_k"] == pytest.approx(K_HAND, rel=1e-6)


def test_a_part_held_by_a_porous_plate_alone_is_not_called_detached(tmp_path):
    import warnings

    from rovhydro.geometry import GeometryWarning

    held = Box(name="held", kind="cuboid", pose=Pose((0.0, 0.0, 0.15)), size_m=(0.1,) * 3)
    loose = Box(name="loose", kind="cuboid", pose=Pose((0.0, 0.0, 1.0)), size_m=(0.1,) * 3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        write_components_stl([_plate(BETA), held, loose], tmp_path / "v.stl")
    said = [str(w.message) for w in caught if issubclass(w.category, GeometryWarning)]
    assert any("'loose'" in m for m in said)  # a real separate body is still named
    assert not any("'held'" in m for m in said)  # the plate holds it in the vehicle


def test_a_plates_edge_inside_a_wall_is_no_zone_volume(tmp_path):
    # the block's top 20 mm hold the plate's bottom edge over 0.1 m of its 0.2 m width:
    # 0.02 × 0.1 × 0.02 = 4e-5 m³ of the plate's 8e-4 are inside the wall
    block = Box(name="block", kind="cuboid", pose=Pose((0.0, 0.0, 0.13)), size_m=(0.1,) * 3)
    stl = write_components_stl([_plate(BETA), block], tmp_path / "v.stl")
    record = write_body_case(tmp_path / "case", RunSpec.along("+x", 1.0, WATER), stl)
    (zone,) = record["porous_zones"]
    assert zone["volume_m3"] == pytest.approx(8e-4, rel=1e-6)
    assert zone["fluid_volume_m3"] == pytest.approx(7.6e-4, rel=1e-5)
    assert zone["fluid_area_m2"] == pytest.approx(0.038, rel=1e-5)  # 7.6e-4 / 0.02
    # the zone meshed exactly that: ratio 1, thickness the plate's
    entry = porous_zone_audit([zone], {"porous_0": {"cells": 9, "volume_m3": 7.6e-4}}, 0.9)
    assert entry["porous_0"]["volume_ratio"] == pytest.approx(1.0, rel=1e-5)
    assert entry["porous_0"]["zone_thickness_m"] == pytest.approx(0.02, rel=1e-5)


def test_a_rotating_case_keeps_a_porous_plate_as_a_solid_wall(tmp_path):
    # v1912's porosity resists the solved (MRF: absolute) velocity, not the velocity relative
    # to the turning plate: a rotating case meshes the plate as the wall it was before
    block = Box(name="block", kind="cuboid", pose=Pose((0.0, 0.25, 0.15)), size_m=(0.1,) * 3)
    parts = [_plate(BETA, 0.25, "open"), block]
    stl = write_components_stl(parts, tmp_path / "v.stl")
    walls = porous_as_walls(stl, tmp_path / "walls.stl")
    solids = stl_solids(walls)
    assert sorted(solids) == ["cuboid", "panel"]
    area = {
        k: 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum()
        for k, t in solids.items()
    }
    # fused: the 0.1 × 0.02 m² where the block meets the plate's edge is on neither
    assert area["panel"] == pytest.approx(0.096 - 0.002, rel=1e-5)
    assert area["cuboid"] == pytest.approx(0.06 - 0.002, rel=1e-5)
    assert porous_as_walls(walls, tmp_path / "again.stl") == walls  # no porous plate: as is
    spec = RunSpec.along("+x", 1.0, WATER, domain=PLATE_DOMAIN)
    record = write_mrf_case(tmp_path / "mrf", spec, stl, (0.0, 0.0, 0.5))
    assert "porous_zones" not in record
    assert not (tmp_path / "mrf" / "system" / "fvOptions").exists()
    assert sorted(stl_solids(tmp_path / "mrf" / "constant" / "triSurface" / "body.stl")) == [
        "cuboid",
        "panel",
    ]
    # and says so: the record names the plate meshed solid, in the sentence the run carries
    fused = record["porous_as_walls"]
    assert fused["plates"] == [{"zone": "porous_0", "region": "panel", "open_area_ratio": BETA}]
    assert fused["note"].startswith(PLATE_AS_WALL) and "porous_0" in fused["note"]
    assert read_case_record(tmp_path / "mrf").porous_as_walls == fused
    turning = write_rotating_mesh_case(tmp_path / "mesh", spec, stl, (0.0, 0.0, 0.5), 1.0, 8)
    assert PLATE_AS_WALL in turning["porous_as_walls"]["note"]
    assert "porous_zones" not in turning


def test_fv_options_of_an_srf_zone_name_the_relative_velocity():
    # v1912 explicitPorositySource::read: UNames from its coefficients, default (U)
    zone = {"zone": "porous_0", "resistance_k": 2.0, "normal": [1.0, 0.0, 0.0]}
    towed = fv_options([zone], {"porous_0": 0.04})["porous_0"]["explicitPorositySourceCoeffs"]
    assert "UNames" not in towed  # a towed case's bytes as before: the default U
    srf = fv_options([zone | {"velocity": "Urel"}], {"porous_0": 0.04})["porous_0"]
    assert srf["explicitPorositySourceCoeffs"]["UNames"] == ("Urel",)


def test_an_srf_case_keeps_the_perforated_plate_a_zone_resisting_urel(tmp_path):
    # SRFSimpleFoam solves Urel, the water's velocity relative to the turning body: the zone
    # stays, its resistance on Urel, and every load object counts it on Urel
    block = Box(name="block", kind="cuboid", pose=Pose((0.0, 0.25, 0.15)), size_m=(0.1,) * 3)
    stl = write_components_stl([_plate(BETA, 0.25, "open"), block], tmp_path / "v.stl")
    spec = RunSpec.along("+x", 1.0, WATER, domain=PLATE_DOMAIN)
    record = write_srf_case(tmp_path / "srf", spec, stl, (0.0, 0.0, 0.5), (0.0, 0.0, 0.0))
    case = tmp_path / "srf"
    assert "porous_as_walls" not in record
    (zone,) = record["porous_zones"]
    assert zone["velocity"] == "Urel" and read_case_record(case).porous_zones == [zone]
    assert sorted(stl_solids(case / "constant" / "triSurface" / "body.stl")) == ["cuboid"]
    coeffs = FoamFile(case / "system" / "fvOptions")["porous_0"]["explicitPorositySourceCoeffs"]
    assert list(coeffs["UNames"]) == ["Urel"]
    f = coeffs["DarcyForchheimerCoeffs"]["f"]
    np.testing.assert_allclose(f.value, np.array([1, 10, 10]) * K_HAND / 0.02, rtol=1e-6)
    functions = FoamFile(case / "system" / "controlDict")["functions"]
    loads = [functions[k] for k in functions if functions[k]["type"] in ("forces", "forceCoeffs")]
    assert loads and all(v["porosity"] is True and v["U"] == "Urel" for v in loads)
    # the runner's rewrite with the meshed thickness keeps Urel: t_zone is the audit's
    _porous_coefficients(
        case,
        read_case_record(case),
        {"porous_zones": {"porous_0": {"zone_thickness_m": 0.025}}},
    )
    coeffs = FoamFile(case / "system" / "fvOptions")["porous_0"]["explicitPorositySourceCoeffs"]
    assert list(coeffs["UNames"]) == ["Urel"]
    assert coeffs["DarcyForchheimerCoeffs"]["f"].value[0] == pytest.approx(K_HAND / 0.025)


def test_a_case_without_perforated_plates_keeps_its_bytes(tmp_path, box_stl):
    record = write_body_case(tmp_path, RunSpec.along("+x", 1.0, WATER), box_stl)
    assert "porous_zones" not in record and not (tmp_path / "system" / "fvOptions").exists()
    assert (tmp_path / "constant" / "triSurface" / "body.stl").read_bytes() == box_stl.read_bytes()
    assert "porosity" not in FoamFile(tmp_path / "system" / "controlDict")["functions"]["forces"]


# checkMesh of v1912 on the porous plate of the slow test below (copied from its log)
CHECK_MESH = """
Checking basic cellZone addressing...
                CellZone        Cells       Points       VolumeBoundingBox
               porous_0          968         1587 0.00080000001 (-0.0099999998 -0.1 -0.1) (0.0099999998 0.1 0.1)

Checking geometry...
"""


def test_checkmesh_cell_zones_and_the_zone_audit():
    zones = parse_check_mesh(CHECK_MESH)["cell_zones"]
    assert zones == {"porous_0": {"cells": 968, "volume_m3": pytest.approx(0.0008)}}
    plate = {"zone": "porous_0", "region": "panel", "volume_m3": 0.0008, "area_m2": 0.04}
    plate["thickness_m"] = 0.02
    ok = porous_zone_audit([plate], zones, 0.9)["porous_0"]
    assert ok["volume_ratio"] == pytest.approx(1.0) and ok["zone_thickness_m"] == pytest.approx(
        0.02
    )
    assert not ok["lost"] and not ok["inflated"]
    thin = porous_zone_audit([plate], {"porous_0": {"cells": 10, "volume_m3": 0.0004}}, 0.9)
    assert thin["porous_0"]["lost"] == ["volume"]  # 50 % of the plate's volume
    assert audit_passes({"kinds": {}, "porous_zones": thin}, 0.45)  # accepted below 50 %
    empty = porous_zone_audit([plate], {}, 0.0)["porous_0"]
    assert empty["lost"] == ["volume"]  # no cells: lost whatever the threshold


# Taylor's screen theory C_D = k/(1 + k/4)² (Taylor & Davies 1944, ARC R&M 2237) with k of
# Idelchik (1986) Diagram 8-1 — rovhydro.empirical.perforated_plate_cd, the build-up's law
# (Idelchik's formula checked against the Modelica Standard Library's sharpEdgedOrifice,
# which cites the same handbook, and electronics-cooling.com 1998, which names Diagram 8-1
# for Re > 10⁵) — at β = 0.7: 0.693. The porous zone of a finite square plate lets more flow
# round its edges than the 1-D momentum theory: measured 0.621 at mesh level 0 and 0.624 at
# level 1 (−10 %), so the band is ±15 %; a factor 2 on K moves C_D out of it (K/2: 0.39,
# 2K: 0.83 by the same CFD-to-theory ratio)
CD_TOLERANCE = 0.15


@pytest.mark.slow
def test_perforated_plate_drag_against_taylor_and_idelchik(tmp_path, openfoam):
    stl = write_components_stl([_plate(BETA)], tmp_path / "plate.stl")
    spec = RunSpec.along("+x", 1.0, WATER, mesh_level=0, n_layers=0, domain=PLATE_DOMAIN)
    write_body_case(tmp_path / "case", spec, stl)
    result = run_case(tmp_path / "case", timeout_s=900)
    assert result.status.has_forces, result.message
    zone = result.mesh_audit["porous_zones"]["porous_0"]
    assert zone["cells"] > 0 and zone["volume_ratio"] == pytest.approx(1.0, abs=0.1)
    assert result.mesh["patch_faces"].get("body", 0) == 0  # no wall: a porous zone only
    x = result.statistics.mean[0]
    cd = -x / (0.5 * WATER.rho * 1.0**2 * 0.04)
    literature = perforated_plate_cd(BETA, 1.17)  # the Taylor branch: no solid C_D used
    assert literature == pytest.approx(0.6932, abs=1e-4)
    assert math.isclose(cd, literature, rel_tol=CD_TOLERANCE), f"C_D {cd:.3f}"
    # the load is all porous force, and the part of the breakdown is that force
    assert result.statistics.pressure_mean[0] == 0.0
    assert result.forces_by_part["porous"]["X"] == pytest.approx(x, rel=0.02)
    # the zone's coefficient is K over the meshed thickness (the audit's), written back
    model = FoamFile(tmp_path / "case" / "system" / "fvOptions")["porous_0"]
    f = model["explicitPorositySourceCoeffs"]["DarcyForchheimerCoeffs"]["f"]
    assert f.value[0] == pytest.approx(K_HAND / zone["zone_thickness_m"], rel=1e-6)


# The same plate in pure rotation (SRF), its centre ARM_M from the axis z: its strip at y
# moves at −Ω y along x, so the water meets it at Ω y along its normal, and the translation
# law strip by strip gives by hand, a = 0.1 m its half-width in y, b = 0.2 m its height:
#   X = C_D ½ρΩ²b [(R + a)³ − (R − a)³]/3 = 20.229 C_D N,
#   N = −∫ y dX = −C_D ½ρΩ²b [(R + a)⁴ − (R − a)⁴]/4 = −10.381 C_D N·m
# (R = 0.5 m, Ω = 2 rad/s: 1 m/s at the centre, the speed of the towed test above)
ARM_M, SPIN = 0.5, 2.0


@pytest.mark.slow
def test_a_perforated_plate_in_pure_rotation_resists_its_velocity_relative_to_the_plate(
    tmp_path, openfoam
):
    stl = write_components_stl([_plate(BETA, ARM_M)], tmp_path / "plate.stl")
    spec = RunSpec(
        (1.0, 0.0, 0.0),
        WATER,
        mesh_level=0,
        n_layers=0,
        domain=PLATE_DOMAIN,
        stopping=StoppingRule(tolerance=1e-3, window=20, max_iterations=200),
    )
    write_srf_case(tmp_path / "case", spec, stl, (0.0, 0.0, SPIN), (0.0, 0.0, 0.0))
    result = run_case(tmp_path / "case", timeout_s=900)
    assert result.status.has_forces, result.message
    assert result.mesh_audit["porous_zones"]["porous_0"]["cells"] > 0
    # v1912 fv::option::checkApplied warns "Source porous_0 defined for field U but never
    # used" when the zone names a field the solver does not solve (measured without UNames:
    # N = −14.5 N·m, the undisturbed stream's load on a plate that slows nothing)
    assert "never used" not in (tmp_path / "case" / "log.SRFSimpleFoam").read_text()
    unit = 0.5 * WATER.rho * SPIN**2 * 0.2
    x_unit = unit * ((ARM_M + 0.1) ** 3 - (ARM_M - 0.1) ** 3) / 3
    n_unit = -unit * ((ARM_M + 0.1) ** 4 - (ARM_M - 0.1) ** 4) / 4
    assert x_unit == pytest.approx(20.229, rel=1e-4) and n_unit == pytest.approx(-10.381, rel=1e-4)
    cd = perforated_plate_cd(BETA, 1.17)  # Taylor with Idelchik's K: 0.6932, as towed
    x, n = result.statistics.mean[0], result.statistics.mean[5]
    assert math.isclose(n, cd * n_unit, rel_tol=CD_TOLERANCE), f"N {n:.3f} N·m"
    assert math.isclose(x, cd * x_unit, rel_tol=CD_TOLERANCE), f"X {x:.3f} N"
    # between nothing and the solid square plate (Hoerner's C_D 1.17), and below the load K of
    # a zone that would not slow the flow through it
    assert 0.0 > n > max(1.17, K_HAND) * n_unit
    assert result.statistics.pressure_mean[5] == 0.0  # all of it the zone's
    model = FoamFile(tmp_path / "case" / "system" / "fvOptions")["porous_0"]
    assert list(model["explicitPorositySourceCoeffs"]["UNames"]) == ["Urel"]


@pytest.mark.slow
def test_a_dense_plate_is_still_meshed_as_a_wall_beside_a_porous_one(tmp_path, openfoam):
    stl = write_components_stl(
        [_plate(BETA, -0.25, "open"), _plate(MIN_OPEN_AREA_RATIO, 0.25, "dense")],
        tmp_path / "v.stl",
    )
    spec = RunSpec.along(
        "+x",
        1.0,
        WATER,
        mesh_level=0,
        n_layers=0,
        domain=PLATE_DOMAIN,
        member_cells=2.0,  # the wall plate's 20 mm edges kept (the audit's thin members)
        stopping=StoppingRule(0.01, 2, 4),  # the mesh is the claim: 4 iterations
    )
    write_body_case(tmp_path / "case", spec, stl)
    result = run_case(tmp_path / "case", timeout_s=600)
    assert result.status.has_forces, result.message
    # the β = 0.05 plate: a wall (its one solid: snappy names the patch "body")
    assert result.mesh["patch_faces"]["body"] > 0
    kept = result.mesh_audit["kinds"]["panel"]
    assert kept["area_ratio"] == pytest.approx(1.0, abs=0.1)  # its own outline, alone
    assert result.mesh["cell_zones"]["porous_0"]["cells"] > 0  # the β = 0.7 plate: a zone
    assert result.mesh_audit["status"] == "ok"


@pytest.mark.slow
def test_a_plate_held_in_a_frame_bar_keeps_the_bars_wall_and_its_fluid_zone(tmp_path, openfoam):
    # the plate's bottom edge 10 mm deep in a 40 mm bar: without the junction edges (the
    # fused surface's features) the bar's patch came out 112 % of its area, here ~100 %
    bar = Box(name="bar", kind="frame", pose=Pose((0.0, 0.0, 0.11)), size_m=(0.04, 0.3, 0.04))
    stl = write_components_stl([_plate(BETA), bar], tmp_path / "v.stl")
    spec = RunSpec.along(
        "+x",
        1.0,
        WATER,
        mesh_level=0,
        n_layers=0,
        domain=Domain(25.0, 50.0, 40.0, 40.0, "held-plate"),
        member_cells=2.0,
        background_extent_m=0.3,
        stopping=StoppingRule(0.01, 2, 4),  # the mesh is the claim
    )
    write_body_case(tmp_path / "case", spec, stl)
    result = run_case(tmp_path / "case", timeout_s=600)
    assert result.mesh_audit["status"] == "ok", result.message
    assert result.mesh_audit["kinds"]["frame"]["area_ratio"] == pytest.approx(1.0, abs=0.03)
    zone = result.mesh_audit["porous_zones"]["porous_0"]
    # 8e-4 m³ less the 0.02 × 0.2 × 0.01 m³ inside the bar
    assert zone["plate_volume_m3"] == pytest.approx(7.6e-4, rel=1e-5)
    assert zone["volume_ratio"] == pytest.approx(1.0, abs=0.02)
