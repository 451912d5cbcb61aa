"""The mesh audit the other way: a thin plate inflated by a real snappyHexMesh is flagged, and
the run it refuses proceeds with the override the advice names (issue 24, item 3).

A 10 mm plate (kind ``frame``, 0.6 × 0.6 m, normal to y) stands 12 mm beside the end of a
0.1 × 0.5 × 0.1 m block (kind ``cuboid``). On mesh level 0 the surface cell is
0.266 × 0.6 m / 8 = 20 mm, so the 12 mm gap is narrower than a cell: snappy fills it, and the
faces that close it join the plate's patch. Seen along x the plate is its edge, T × H =
0.01 × 0.6 m = 0.006 m²; the filled gap adds GAP × (block height) = 0.012 × 0.1 = 0.0012 m²:
the plate's x and z silhouettes are inflated to ≈ 1 + 0.0012 / 0.006 = 120 %, while every
ratio the audit checked before (area, silhouettes kept) stays above 90 % — the mesh passed
without comment. One rank, the smallest case that shows it: two meshings (~5 s each) and
one short solve.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from rovhydro.cfd import AUDIT_MIN_RATIO, audit_passes
from rovhydro.geometry import Box, Pose, build_surface, stl_ascii

VEHICLE = Path(__file__).resolve().parents[2] / "examples" / "sjtu-4500m-model.toml"
T_M, PLATE_M, GAP_M = 0.01, 0.6, 0.012
BLOCK_M = (0.1, 0.5, 0.1)
# the filled gap over the plate's edge-on silhouette (module docstring)
EXPECTED_X_INFLATION = 1.0 + GAP_M * BLOCK_M[2] / (T_M * PLATE_M)
RUN = ["--speed", "1", "--direction", "+x", "--mesh", "0", "--layers", "0"]
RUN += ["--max-iterations", "100"]

pytestmark = pytest.mark.slow


# session scope, not module: under pytest-xdist a worker interleaves other files' tests,
# and a module fixture is torn down and made again between them (it was, twice, in CI)
@pytest.fixture(scope="session")
def plate_stl(tmp_path_factory) -> Path:
    comps = [
        Box("block", "cuboid", Pose((0.0, 0.0, 0.0)), size_m=BLOCK_M),
        Box(
            "plate",
            "frame",
            Pose((0.0, BLOCK_M[1] / 2 + GAP_M + T_M / 2, 0.0)),
            size_m=(PLATE_M, T_M, PLATE_M),
        ),
    ]
    path = tmp_path_factory.mktemp("plate") / "plate.stl"
    import warnings

    with warnings.catch_warnings():  # the two parts do not touch: that is the case
        warnings.simplefilter("ignore")
        path.write_text(stl_ascii(build_surface(comps)), encoding="utf-8")
    return path


def _cfd_run(stl: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "rovhydro.cli", "cfd", "run", str(VEHICLE), "--stl"]
    command += [str(stl), *RUN, "--out", str(out), *extra]
    return subprocess.run(command, capture_output=True, text=True, timeout=600)


# session scope, not module: under pytest-xdist a worker interleaves other files' tests,
# and a module fixture is torn down and made again between them (it was, twice, in CI)
@pytest.fixture(scope="session")
def refused(plate_stl, tmp_path_factory, openfoam):
    out = tmp_path_factory.mktemp("refused")
    # the audit's automatic refinement off: the mesh as written is what is checked here
    done = _cfd_run(plate_stl, out, "--no-auto-refine")
    return out, done


def test_an_inflated_thin_plate_is_flagged(refused):
    out, done = refused
    assert done.returncode == 1, done.stdout + done.stderr
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "mesh-lost-geometry" and result["forces"] is None
    audit = json.loads((out / "mesh_audit.json").read_text())
    frame, block = audit["kinds"]["frame"], audit["kinds"]["cuboid"]
    # what the audit checked before: every ratio kept ≥ 90 % — the plate is not lost
    assert frame["area_ratio"] >= AUDIT_MIN_RATIO
    assert min(frame["frontal_ratio"].values()) >= AUDIT_MIN_RATIO
    assert frame["lost"] == []
    # but its edge-on silhouettes are inflated by the filled gap (hand value above): meshed /
    # STL, and the part of the plate's patch outside the whole body's STL silhouette
    inflation, added = frame["inflation_ratio"], frame["added_ratio"]
    assert set(inflation) == {"area", "x", "y", "z", "max"}
    for axis in "xz":
        assert inflation[axis] == pytest.approx(EXPECTED_X_INFLATION, abs=0.06)
        assert added[axis] == pytest.approx(EXPECTED_X_INFLATION, abs=0.06)
    assert added["y"] == pytest.approx(1.0, abs=0.01)  # face-on: nothing outside the body
    assert added["x"] > 1 / AUDIT_MIN_RATIO and frame["inflated"] == ["x", "z"]
    assert inflation["max"] == max(inflation["area"], inflation["x"], inflation["y"])
    assert block["lost"] == [] and block["inflated"] == []
    assert audit["status"] == "mesh-lost-geometry"
    assert f"frame is inflated to {added['x']:.0%} of its x silhouette" in audit["message"]
    # the terminal shows the table with the inflated kind marked
    assert "inflated x, z" in done.stderr


def test_the_refused_run_proceeds_with_the_advised_override_and_the_report_shows_it(
    refused, plate_stl, tmp_path
):
    out, _ = refused
    audit = json.loads((out / "mesh_audit.json").read_text())
    advice = {a["option"]: a["value"] for a in audit["advice"]}
    # refine the plate's region (snappy level 3 now) or accept the mesh as it is
    assert int(advice["--refine-kind"].split("=")[1]) > audit["kinds"]["frame"]["surface_level"]
    accept = float(advice["--audit-min-ratio"])
    assert accept < AUDIT_MIN_RATIO and audit_passes(audit, accept)
    assert not audit_passes(audit, AUDIT_MIN_RATIO)
    done = _cfd_run(
        plate_stl, tmp_path, "--audit-min-ratio", advice["--audit-min-ratio"], "--no-auto-refine"
    )
    assert done.returncode == 0, done.stdout + done.stderr
    passed = json.loads((tmp_path / "mesh_audit.json").read_text())
    assert passed["status"] == "ok" and passed["threshold"] == accept
    assert any(a.startswith("frame x silhouette") for a in passed["accepted"])
    table = (tmp_path / "forces.csv").read_text().splitlines()
    assert any(line.startswith("cfd-u+1.000") for line in table)
    # the same mesh, the same ratios: only the verdict changed
    assert passed["kinds"]["frame"]["inflation_ratio"]["x"] == pytest.approx(
        audit["kinds"]["frame"]["inflation_ratio"]["x"], rel=1e-9
    )
    from rovhydro.characterize._audit_table import audit_table_rows
    from rovhydro.report import ReportData, render_report

    rows = audit_table_rows({"+x 1 m/s": passed, "+x refused": audit})
    data = ReportData("plate", "test", "now", mesh_audits=rows)
    html = render_report(data)
    assert 'id="mesh-audit"' in html
    frame_rows = [r for r in rows if r["kind"] == "frame"]
    assert frame_rows[0]["verdict"].startswith("accepted: frame x silhouette")
    assert frame_rows[1]["verdict"] == "inflated x, z"
    assert f"{frame_rows[0]['inflation_ratio']:.3g}" in html and "inflated x, z" in html
