"""Rotating runs of a vehicle with perforated plates (issue 24 item 6): a pure rotation is an
SRF case whose porous zones resist the velocity relative to the plate (SRFSimpleFoam's Urel);
an arm run stays MRF, its plates solid, and every output names that (no OpenFOAM)."""

from __future__ import annotations

import pytest
from campaign_helpers import fake_result

from rovhydro.campaign import (
    STORE_NAME,
    ResultStore,
    identity_record,
    records_force_table,
    rotating_arm_matrix,
    rotation_matrix,
    run_id,
)
from rovhydro.campaign._cfd_adapter import run_message
from rovhydro.campaign._rotation import rotation_method, write_rotating_case
from rovhydro.cfd import PLATE_AS_WALL, Domain, RunSpec, has_porous_plates
from rovhydro.cfd._surface import write_components_stl
from rovhydro.geometry import Box, PerforatedPlate, Pose
from rovhydro.spec import Fluid

WATER = Fluid(998.2, 1.0e-6)
TEMPLATE = RunSpec((1.0, 0.0, 0.0), WATER, domain=Domain(8.0, 16.0, 12.0, 12.0))


@pytest.fixture
def vehicle(tmp_path):
    """A 0.3 m block with a perforated plate (β = 0.7) on its side, and the block alone."""
    block = Box(name="block", kind="cuboid", pose=Pose((0.0, 0.0, 0.0)), size_m=(0.3, 0.3, 0.3))
    plate = PerforatedPlate(
        name="plate",
        kind="panel",
        pose=Pose((0.0, 0.16, 0.0)),
        size_m=(0.2, 0.02, 0.2),
        open_area_ratio=0.7,
    )
    porous = write_components_stl([block, plate], tmp_path / "porous.stl")
    solid = write_components_stl([block], tmp_path / "solid.stl")
    return porous, solid


def test_a_pure_rotation_with_perforated_plates_is_srf_an_arm_run_mrf(vehicle):
    porous, solid = vehicle
    assert has_porous_plates(porous) and not has_porous_plates(solid)
    (spin,) = rotation_matrix([20.0], ["z"])
    (arm,) = rotating_arm_matrix([1.0], [10.0])
    assert rotation_method(spin, True) == "srf"
    assert rotation_method(spin, False) == rotation_method(arm, True) == "mrf"
    # the id of a run without perforated plates, or of an arm run, is as before
    for run in (spin, arm):
        before = identity_record("a" * 64, run, TEMPLATE, "OpenFOAM 1912")
        assert identity_record("a" * 64, run, TEMPLATE, "OpenFOAM 1912", None, False) == before
        assert before["run"]["rotation_method"] == "mrf"
    srf = identity_record("a" * 64, spin, TEMPLATE, "OpenFOAM 1912", None, True)
    assert srf["run"]["rotation_method"] == "srf"
    assert run_id(srf) != run_id(identity_record("a" * 64, spin, TEMPLATE, "OpenFOAM 1912"))
    assert run_id(identity_record("a" * 64, arm, TEMPLATE, "OpenFOAM 1912", None, True)) == (
        run_id(identity_record("a" * 64, arm, TEMPLATE, "OpenFOAM 1912"))
    )


def test_the_cases_the_campaign_writes_for_each(vehicle, tmp_path):
    porous, _ = vehicle
    (spin,) = rotation_matrix([20.0], ["z"], mesh_level=0)
    (arm,) = rotating_arm_matrix([1.0], [10.0], mesh_level=0)
    record = write_rotating_case(tmp_path / "spin", TEMPLATE, spin, porous)
    assert record["kind"] == "srf" and record["spec"]["solver"] == "SRFSimpleFoam"
    assert [z["velocity"] for z in record["porous_zones"]] == ["Urel"]
    assert "porous_as_walls" not in record
    assert run_message("forces settled", record) == "forces settled"
    record = write_rotating_case(tmp_path / "arm", TEMPLATE, arm, porous)
    assert record["kind"] == "mrf" and "porous_zones" not in record
    note = record["porous_as_walls"]["note"]
    assert note.startswith(PLATE_AS_WALL)
    assert run_message("forces settled", record) == f"forces settled; {note}"
    assert run_message("", record) == note


def test_forces_csv_names_a_run_whose_plates_were_meshed_solid(tmp_path):
    (arm,) = rotating_arm_matrix([1.0], [10.0])
    (spin,) = rotation_matrix([20.0], ["z"])
    settings = {"settings": {"fluid": {"rho": 998.2, "nu": 1e-6}}}
    with ResultStore(tmp_path / STORE_NAME) as store:
        store.add_runs([("arm0", arm, settings, None), ("spin0", spin, settings, None)])
        walls = fake_result(arm.nu) | {"message": f"forces settled; {PLATE_AS_WALL}: porous_0"}
        store.record_result("arm0", walls)
        store.record_result("spin0", fake_result(spin.nu))
        records = store.records()
    table = records_force_table(records, "test")
    assert len(table) == 2  # its forces are kept: those of solid plates, said so
    named = [n for n in table.notes if PLATE_AS_WALL in n]
    assert len(named) == 1 and named[0].startswith("arm0 ")
    # and characterize's report warns of it
    from rovhydro.characterize._report import report_warnings

    warned = [w for w in report_warnings([], table) if PLATE_AS_WALL in w]
    assert warned == [f"CFD run {named[0]}"]
