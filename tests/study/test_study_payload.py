"""Real OpenFOAM: ``rovhydro study payload`` on a tiny vehicle with a payload box under its
frame (seed 002 §3.1.1's pair of vehicles), mesh level 0 without layers, 30 iterations a run,
at 1 and 3 kn (each speed meshes and runs the pair: a third speed adds ~12 s, no new path).

Checks the files and columns, that the 'without' vehicle is the surface without the named
component (its STL loses exactly the box's volume), that each drag is −X of its store record,
that the change is computed from the two drags and Table 10's column from the printed table.
"""

from __future__ import annotations

import csv
import json

import pytest
import typer
from typer.testing import CliRunner

from rovhydro.campaign import ResultStore
from rovhydro.cli import _study
from rovhydro.geometry import read_stl

pytestmark = pytest.mark.slow

TINY_WITH_PAYLOAD = """
name = "tiny payload test vehicle"
length_m = 0.4
breadth_m = 0.2
height_m = 0.22
mass_kg = 10.0
cg_m = [0.0, 0.0, 0.02]
cb_m = [0.0, 0.0, -0.03]
buoyancy_n = 98.0
fluid = { kind = "fresh", temperature_c = 16 }

[inertia]
principal_kg_m2 = [0.1, 0.2, 0.2]

[geometry]
[[geometry.component]]
name = "block"
shape = "box"
kind = "buoyancy"
size_m = [0.4, 0.2, 0.1]
position_m = [0.0, 0.0, -0.05]

[[geometry.component]]
name = "frame"
shape = "box_frame"
size_m = [0.4, 0.2, 0.12]
member_m = 0.02
position_m = [0.0, 0.0, 0.05]

[[geometry.component]]
name = "cross-member"
shape = "box"
kind = "frame"
size_m = [0.02, 0.2, 0.02]
position_m = [-0.05, 0.0, 0.10]

[[geometry.component]]
name = "payload-bay"
shape = "box"
kind = "cuboid"
size_m = [0.2, 0.12, 0.06]
position_m = [-0.05, 0.0, 0.065]
"""
# seed 002 Table 10, drag [N] without / with payload at 1, 2, 3 kn
TABLE10 = {1.0: (314.025, 299.645), 2.0: (1266.179, 1203.323), 3.0: (2834.825, 2752.384)}


# session scope, not module: under pytest-xdist a worker interleaves other files' tests,
# and a module fixture is torn down and made again between them (it was, twice, in CI)
@pytest.fixture(scope="session")
def payload_run(tmp_path_factory):
    import shutil

    if shutil.which("simpleFoam") is None:
        pytest.skip("OpenFOAM not installed (apt-get install -y openfoam)")
    tmp = tmp_path_factory.mktemp("payload")
    vehicle = tmp / "tiny.toml"
    vehicle.write_text(TINY_WITH_PAYLOAD, encoding="utf-8")
    out = tmp / "study"
    app = typer.Typer()
    _study.register(app)
    args = ["study", "payload", str(vehicle), "--speeds-kn", "1,3", "--out", str(out)]
    args += ["--mesh", "0", "--layers", "0", "--member-cells", "1.5", "--domain", "2,4,3,3"]
    args += ["--no-progress"]
    args += ["--max-iterations", "30", "--window", "10", "--poll-s", "0.2"]
    result = CliRunner().invoke(app, args)
    return result, out, app, args


def test_payload_csv_columns_and_values(payload_run):
    result, out, _, _ = payload_run
    assert result.exit_code == 0, result.output
    with (out / "payload.csv").open() as handle:
        reader = csv.DictReader(handle)
        assert tuple(reader.fieldnames) == (
            "speed_kn",
            "drag_without_n",
            "drag_with_n",
            "change_pct",
            "change_pct_seed002",
        )
        rows = list(reader)
    assert [float(r["speed_kn"]) for r in rows] == [1.0, 3.0]  # 2 kn: the same path
    summary = json.loads((out / "payload.json").read_text())
    assert summary["removed_components"] == ["payload-bay"]
    with ResultStore(out / "campaign" / "campaign.sqlite", create=False) as store:
        records = {r.id: r for r in store.records()}
    assert len(records) == 4 and all(r.has_forces for r in records.values())
    for row, entry in zip(rows, summary["rows"], strict=True):
        without, with_ = float(row["drag_without_n"]), float(row["drag_with_n"])
        # the drag is −X of each run in the store (u > 0 gives X < 0)
        ids = entry["runs"]["without payload"]["id"], entry["runs"]["with payload"]["id"]
        assert without == pytest.approx(-records[ids[0]].forces[0], rel=1e-5)
        assert with_ == pytest.approx(-records[ids[1]].forces[0], rel=1e-5)
        assert without > 0 and with_ > 0
        x_without, x_with = records[ids[0]].forces[0], records[ids[1]].forces[0]
        expected = 100 * (x_with - x_without) / x_without
        assert float(row["change_pct"]) == pytest.approx(expected, abs=1e-3)
        t_without, t_with = TABLE10[float(row["speed_kn"])]
        expected = 100 * (t_with - t_without) / t_without
        assert float(row["change_pct_seed002"]) == pytest.approx(expected, abs=1e-4)
    # drag grows with speed (roughly as U²: 9 × from 1 to 3 kn; a coarse, short run)
    drags = [float(r["drag_with_n"]) for r in rows]
    assert 5.0 < drags[-1] / drags[0] < 13.0


def test_the_pair_differs_by_the_payload_box_only(payload_run):
    result, out, _, _ = payload_run
    assert result.exit_code == 0, result.output
    import trimesh

    def volume(name):
        s = read_stl(out / "surfaces" / f"{name}.stl")
        return trimesh.Trimesh(s.vertices, s.faces).volume

    # the box sits on the cross member (5 mm overlap): the union loses the rest of its volume
    assert volume("with-payload") - volume("without-payload") == pytest.approx(
        0.2 * 0.12 * 0.06 - 0.02 * 0.12 * 0.005, rel=0.01
    )


def test_centre_plane_picture_and_a_rerun_reads_the_store(payload_run):
    result, out, app, args = payload_run
    assert result.exit_code == 0, result.output
    assert (out / "payload.png").stat().st_size > 10_000
    assert (out / "payload-centre-plane.png").stat().st_size > 10_000
    assert "seed 002 Table 10: -4.58 %" in " ".join(result.output.split())  # rich wraps
    before = (out / "payload.csv").read_text()
    again = CliRunner().invoke(app, args + ["--no-picture"])
    assert again.exit_code == 0, again.output
    assert (out / "payload.csv").read_text() == before  # cached runs, nothing recomputed
    with ResultStore(out / "campaign" / "campaign.sqlite", create=False) as store:
        assert all(r.attempts == 1 for r in store.records())


def test_an_unknown_payload_name_is_refused_before_any_run(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_WITH_PAYLOAD, encoding="utf-8")
    app = typer.Typer()
    _study.register(app)
    args = ["study", "payload", str(path), "--remove", "cargo", "--out", str(tmp_path / "o")]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2
    assert "remove 'cargo'" in result.output and "payload-bay" in result.output
    assert not (tmp_path / "o" / "campaign").exists()
