"""Removing components by name or kind (``remove_components``), the general form of seed
001's simplification cases, on the ROV-1000 example (seed 002's vehicle with its payload)."""

from __future__ import annotations

from pathlib import Path

import pytest

from rovhydro.geometry import components_from_spec, remove_components, simplify
from rovhydro.spec import load_vehicle

ROV1000 = Path(__file__).parents[2] / "examples" / "rov1000.toml"


@pytest.fixture(scope="module")
def components():
    return components_from_spec(load_vehicle(ROV1000).geometry)


def test_removing_the_payload_bay_by_name_keeps_everything_else(components):
    kept = remove_components(components, ["payload-bay"])
    assert {c.name for c in components} - {c.name for c in kept} == {"payload-bay"}
    assert "electronics-pod" in {c.name for c in kept}


def test_a_name_removes_its_mirror_copy_too(components):
    kept = {c.name for c in remove_components(components, ["skid"])}
    assert "skid" not in kept and "skid-port" not in kept
    # a component whose own name ends in -port is not taken for a mirror of another
    kept = {c.name for c in remove_components(components, ["thruster-bow-starboard"])}
    assert "thruster-bow-port" in kept


def test_removing_a_kind_is_simplification_case_1(components):
    by_kind = remove_components(components, ["cuboid"])
    assert [c.name for c in by_kind] == [c.name for c in simplify(components, 1)]
    assert {"payload-bay", "electronics-pod"}.isdisjoint(c.name for c in by_kind)


def test_unknown_entries_and_removing_everything_are_refused(components):
    with pytest.raises(ValueError, match="remove 'cargo'.*payload-bay.*kinds: "):
        remove_components(components, ["cargo"])
    kinds = sorted({c.kind for c in components})
    with pytest.raises(ValueError, match="no component would be left"):
        remove_components(components, kinds)
