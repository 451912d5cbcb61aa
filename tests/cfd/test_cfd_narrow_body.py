"""A body narrower than the background cell is meshed (issue 24 item 3, "no fidelity's default
fails on a vehicle of the corpus"): SUBOFF's 0.508 m hull in the 1.16 m cells of its mesh
level 1 was cut by no edge of the background mesh, snappy's surface refinement never started
and the audit refused the mesh (docs/cfd.md, "The corpus at quick's defaults"). The case
writer now adds distance-mode refinement regions along the surface
(:func:`rovhydro.cfd._case.distance_shells`).

The real mesh: the SUBOFF bare hull scaled to 1 m (0.117 m across), smooth, so no feature
edge starts a refinement either, at mesh level 0, where the background cell is
0.266 × 1 m × √2 = 0.376 m. The body's centre is on a cell corner (whole cells each side of
it, ``plan_mesh``), so the lines between cell centres pass 0.188 m off the axis in y and z,
outside the 0.058 m radius: no edge of the background mesh cuts the hull. Mesh only, one
rank: one snappy meshing of a few seconds.
"""

from __future__ import annotations

import json
import math
import re

import pytest
from cfd_box import mesh_only_spec
from foamlib import FoamFile

from rovhydro.cfd import (
    AUDIT_MIN_RATIO,
    RunStatus,
    run_case,
    write_body_case,
)
from rovhydro.cfd._case import distance_shells
from rovhydro.geometry import Pose, SuboffHull, build_surface, stl_ascii

LENGTH_M = 1.0
RADIUS_M = 0.5 * 0.508 / 4.3561 * LENGTH_M  # SUBOFF: D = 0.508 m at L_OA = 4.3561 m
BACKGROUND_M = 0.266 * LENGTH_M * 2**0.5  # LEVEL1_BACKGROUND_FRACTION × L × √2 (level 0)


def test_each_shell_reaches_past_the_half_diagonal_of_the_cells_it_refines():
    h = 1.16
    shells = distance_shells(3, h)
    assert [level for _, level in shells] == [3, 2, 1]  # snappy: distances ascending
    for d, level in shells:
        cell = h / 2 ** (level - 1)  # the cells refined to `level` are of level − 1
        assert d >= math.sqrt(3) / 2 * cell  # any cell the surface passes through
        assert d <= 1.01 * cell  # and not a wide band
    assert distance_shells(0, h) == ()


@pytest.mark.slow
def test_a_body_no_background_edge_cuts_is_meshed_and_passes_the_audit(tmp_path, openfoam):
    stl = tmp_path / "slender.stl"
    hull = SuboffHull("hull", "hull", Pose((LENGTH_M / 2, 0.0, 0.0)), length_m=LENGTH_M)
    stl.write_text(stl_ascii(build_surface([hull])), encoding="utf-8")
    spec = mesh_only_spec()
    case = tmp_path / "case"
    record = write_body_case(case, spec, stl)
    assert record["mesh"]["background_cell_m"] == pytest.approx(BACKGROUND_M, rel=1e-3)
    assert RADIUS_M < BACKGROUND_M / 2  # inside the lines between cell centres

    snappy = FoamFile(case / "system" / "snappyHexMeshDict")
    assert snappy["castellatedMeshControls", "refinementRegions", "body", "mode"] == "distance"

    result = run_case(case, solve=False)
    log = (case / "log.snappyHexMesh").read_text(encoding="utf-8")
    # the scenario: on the background mesh the surface cuts no edge
    first = re.search(r"Number of intersected edges\s*:\s*(\d+)", log)
    assert first is not None and int(first.group(1)) == 0
    assert re.search(r"Marked for refinement due to surface intersection\s*:\s*0 cells", log)
    # and yet the body is meshed, with its area and silhouettes
    assert result.status is RunStatus.MESHING, result.message
    audit = json.loads((case / "mesh_audit.json").read_text(encoding="utf-8"))
    entry = audit["kinds"]["hull"]
    assert entry["area_ratio"] >= AUDIT_MIN_RATIO
    assert min(entry["frontal_ratio"].values()) >= AUDIT_MIN_RATIO
    assert result.audit_refinement == []  # not by the audit's own refinement
