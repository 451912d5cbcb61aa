"""The mesh audit's automatic refinement (issue 24 item 3: "no fidelity's default fails on a
vehicle of the corpus"): a mesh the audit refuses is meshed again with each flagged kind one
snappy level up, at most ``AUTO_REFINE_LEVELS``; a kind set by ``--refine-kind`` is never
raised; ``--no-auto-refine`` turns it off; everything is recorded.

The real meshes are those of ``test_cfd_audit.py``: a 0.3 m cube (kind ``cuboid``) with a
20 mm square bar (kind ``frame``) through it, 0.75 m tall (z from −0.15 to 0.6 m), at mesh
level 0, where the background cell is 0.266 × 0.75 m × √2 = 0.2821 m and the surface cell at
snappy level 3 is 0.2821 / 8 = 35.3 mm: the bar is 0.57 of a cell wide and snappy drops it.
At level 4 the cell is 17.6 mm, the bar 1.13 cells wide: kept. Mesh only
(``run_case(solve=False)``), one rank: three snappy meshings of ~5 s in all.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cfd_box import mesh_only_spec
from test_cfd_audit_advice import AUDITED_VERBS  # the verbs whose runs are audited

from rovhydro.cfd import (
    AUDIT_MIN_RATIO,
    AUTO_REFINE_LEVELS,
    AUTO_REFINE_MAX_LEVEL,
    MAX_REFINE_LEVEL,
    RunSpec,
    RunStatus,
    StoppingRule,
    auto_refine_levels,
    mesh_key,
    mesh_settings,
    raise_surface_levels,
    run_case,
    write_body_case,
)
from rovhydro.cfd._spec import SURFACE_LEVEL
from rovhydro.geometry import Box, Pose, build_surface, stl_ascii
from rovhydro.spec import Fluid

BAR_M, CUBE_M = 0.02, 0.3
# mesh level 0 of a 0.75 m body: 0.266 × 0.75 m (LEVEL1_BACKGROUND_FRACTION) × √2 (level 1 → 0)
BACKGROUND_M = 0.266 * 0.75 * 2**0.5


@pytest.fixture(scope="module")
def thin_stl(tmp_path_factory) -> Path:
    comps = [
        Box("block", "cuboid", Pose((0.0, 0.0, 0.0)), size_m=(CUBE_M, CUBE_M, CUBE_M)),
        Box("bar", "frame", Pose((0.0, 0.0, 0.3)), size_m=(BAR_M, BAR_M, 0.6)),
    ]
    path = tmp_path_factory.mktemp("thin") / "thin.stl"
    path.write_text(stl_ascii(build_surface(comps)), encoding="utf-8")
    return path


_spec = mesh_only_spec


_MESHING = ("system/snappyHexMeshDict", "system/surfaceFeatureExtractDict")


def _texts(case: Path) -> dict[str, str]:
    return {rel: (case / rel).read_text(encoding="utf-8") for rel in _MESHING}


# --- no OpenFOAM ------------------------------------------------------------------------------
def test_raising_a_kind_rewrites_the_case_as_if_written_at_that_level(tmp_path, thin_stl):
    case = tmp_path / "auto"
    record = write_body_case(case, _spec(), thin_stl)
    assert record["surface_levels"] == {"cuboid": SURFACE_LEVEL, "frame": SURFACE_LEVEL}
    written, key = _texts(case), mesh_key(case)
    raise_surface_levels(case, {})  # nothing raised: the same bytes, the same mesh key
    assert _texts(case) == written and mesh_key(case) == key
    record = raise_surface_levels(case, {"frame": 4})
    # the case a user writes with --refine-kind frame=4: the same meshing dictionaries and
    # surfaces, so the same mesh key (a mesh store holds the refined mesh under it)
    by_hand = tmp_path / "by-hand"
    write_body_case(by_hand, _spec(refine_kind={"frame": 4}), thin_stl)
    assert _texts(case) == _texts(by_hand)
    assert mesh_key(case) == mesh_key(by_hand) != key
    assert (case / "constant" / "triSurface" / "region_frame.stl").is_file()
    on_disk = json.loads((case / "rovhydro-case.json").read_text())
    assert on_disk["surface_levels"] == record["surface_levels"] == {"cuboid": 3, "frame": 4}
    cell = on_disk["surface_cell_m"]
    assert cell["frame"] == pytest.approx(BACKGROUND_M / 16, rel=1e-6)  # 2⁴
    assert cell["cuboid"] == pytest.approx(BACKGROUND_M / 8, rel=1e-6)
    with pytest.raises(ValueError, match="no wall kind skid; its kinds are cuboid, frame"):
        raise_surface_levels(case, {"skid": 4})
    with pytest.raises(ValueError, match=f"0…{MAX_REFINE_LEVEL}"):
        raise_surface_levels(case, {"frame": MAX_REFINE_LEVEL + 1})


def _kind(level: int, lost=(), inflated=()) -> dict:
    return {"surface_level": level, "lost": list(lost), "inflated": list(inflated)}


def test_which_kinds_the_automatic_refinement_raises():
    audit = {"kinds": {"skid": _kind(4, lost=["x"]), "frame": _kind(5), "plate": _kind(3)}}
    written = {"skid": 4, "frame": 5, "plate": 3}
    assert auto_refine_levels(audit, {}, written) == ({"skid": 5}, None)
    audit["kinds"]["plate"] = _kind(3, inflated=["x", "z"])  # both ways: every flagged kind
    assert auto_refine_levels(audit, {}, written) == ({"skid": 5, "plate": 4}, None)
    # a kind set by hand is the user's: nothing raised, and the reason names the setting
    raised, why = auto_refine_levels(audit, {"skid": 4}, written)
    assert raised == {} and why == "skid is at the level set by --refine-kind skid=4"
    # at most AUTO_REFINE_LEVELS above the level written, and never past the cap
    top = {"kinds": {"skid": _kind(4 + AUTO_REFINE_LEVELS, lost=["x"])}}
    assert auto_refine_levels(top, {}, written)[0] == {}
    capped = {"kinds": {"skid": _kind(AUTO_REFINE_MAX_LEVEL, lost=["x"])}}
    raised, why = auto_refine_levels(capped, {}, {"skid": AUTO_REFINE_MAX_LEVEL})
    assert raised == {} and f"snappy level {AUTO_REFINE_MAX_LEVEL}" in (why or "")
    # at most AUTO_REFINE_LEVELS more meshings of a run, whichever kinds they raised
    raised, why = auto_refine_levels(audit, {}, written, meshed=AUTO_REFINE_LEVELS)
    assert raised == {} and why == f"meshed 2 more times already (at most {AUTO_REFINE_LEVELS})"
    assert auto_refine_levels(audit, {}, written, meshed=AUTO_REFINE_LEVELS - 1)[0]
    # a porous zone refused: not refined automatically (docs/cfd.md)
    porous = {"kinds": {}, "porous_zones": {"porous_0": {"lost": ["volume"], "inflated": []}}}
    assert auto_refine_levels(porous, {}, {})[0] == {}
    assert auto_refine_levels({"kinds": {"frame": _kind(3)}}, {}, {"frame": 3})[0] == {}


def test_the_option_and_the_spec_field():
    from rovhydro.campaign._identity import case_settings

    base = _spec()
    assert base.auto_refine and "auto_refine" not in base.as_dict()  # earlier ids stay
    off = _spec(auto_refine=False)
    assert off.as_dict()["auto_refine"] is False
    assert case_settings(off) != case_settings(base)  # it can change the mesh: the id too
    assert mesh_settings(None, None, None, False) == {"auto_refine": False}
    assert mesh_settings(None, None, None) == {}
    import typer

    from rovhydro.cli import app

    for verb in AUDITED_VERBS:
        command = typer.main.get_command(app)
        for name in verb:
            command = command.commands[name]  # type: ignore[attr-defined]
        options = {opt for p in command.params for opt in getattr(p, "opts", [])}
        assert "--no-auto-refine" in options, verb
    from rovhydro.characterize import fidelity, with_mesh_options

    quick = fidelity("quick")
    assert quick.auto_refine and not with_mesh_options(quick, auto_refine=False).auto_refine
    with pytest.raises(ValueError, match="--no-auto-refine: options of the CFD mesh"):
        with_mesh_options(fidelity("estimate"), auto_refine=False)


def test_a_campaign_reruns_a_run_refused_before_the_refinement_existed():
    from rovhydro.campaign._driver import _needs_run

    lost = RunStatus.MESH_LOST_GEOMETRY
    old = {"kinds": {"skid": {"area_ratio": 1.0, "frontal_ratio": {"x": 0.87, "y": 1, "z": 1}}}}
    assert _needs_run(lost, False, old, AUDIT_MIN_RATIO, auto_refine=True)
    assert not _needs_run(lost, False, old, AUDIT_MIN_RATIO, auto_refine=False)
    new = old | {"audit_refinement": []}  # refused by a runner that had it: final
    assert not _needs_run(lost, False, new, AUDIT_MIN_RATIO, auto_refine=True)


def test_the_grid_study_and_the_report_name_a_raised_kind():
    from types import SimpleNamespace

    from rovhydro.campaign import grid_study_solutions
    from rovhydro.cfd import RunStatus as S
    from rovhydro.characterize._audit_table import audit_table_rows

    def run(rid, level):
        return SimpleNamespace(
            id=rid,
            kind="grid",
            nu=(1.0, 0, 0, 0, 0, 0),
            has_forces=True,
            mesh_level=level,
            label=f"+x 1 m/s level {level}",
            cells=1000 * (level + 1),
            forces=(-10.0 - level, 0, 0, 0, 0, 0),
            forces_std=(0.1,) * 6,
            status=S.CONVERGED,
        )

    steps = [{"kind": "skid", "from_level": 4, "to_level": 5, "verdict_before": "lost x"}]
    text = grid_study_solutions([run("a", 2), run("b", 1), run("c", 0)], "X", {"c": steps})
    # grid 3 is the coarsest (level 0): named, the others not
    assert "# grid 3: kind levels raised by the mesh audit: skid 4 → 5" in text
    assert text.count("raised by the mesh audit") == 1
    entry = {
        "area_ratio": 1.0,
        "frontal_ratio": {"x": 0.95, "y": 1.0, "z": 1.0},
        "surface_level": 5,
        "lost": [],
        "inflated": [],
    }
    audit = {"status": "ok", "kinds": {"skid": entry, "frame": entry}, "audit_refinement": steps}
    rows = {r["kind"]: r for r in audit_table_rows({"+x": audit})}
    assert rows["skid"]["raised_from"] == 4 and rows["frame"]["raised_from"] is None
    assert rows["skid"]["verdict"] == "refined from level 4 (lost x): ok"
    assert rows["frame"]["verdict"] == "ok"


# --- real snappyHexMesh -----------------------------------------------------------------------
@pytest.mark.slow
def test_a_lost_kind_passes_after_the_automatic_refinement_and_it_is_recorded(
    tmp_path, thin_stl, openfoam
):
    store = tmp_path / "meshes"
    case = tmp_path / "auto"
    write_body_case(case, _spec(), thin_stl)
    first_key = mesh_key(case)
    result = run_case(case, mesh_store=store, solve=False)
    assert result.status is RunStatus.MESHING, result.message  # not refused
    (step,) = result.audit_refinement
    assert (step["kind"], step["from_level"], step["to_level"]) == ("frame", 3, 4)
    assert step["round"] == 1
    # 0.57 of a cell wide at level 3: dropped; 1.13 cells at level 4: kept
    assert step["ratios_before"]["area"] < AUDIT_MIN_RATIO and step["verdict_before"] != "ok"
    assert step["ratios_before"]["kept_area"] < AUDIT_MIN_RATIO  # not in the body either
    assert step["ratios_after"]["kept_area"] >= AUDIT_MIN_RATIO
    after = step["ratios_after"]
    assert min(after["area"], after["x"], after["y"], after["z"]) >= AUDIT_MIN_RATIO
    assert step["verdict_after"] == "ok"
    assert "refined frame from snappy level 3 to 4" in result.message
    assert result.as_dict()["audit_refinement"] == [step]  # what cfd run writes as result.json
    audit = json.loads((case / "mesh_audit.json").read_text())
    assert audit["status"] == "ok" and audit["audit_refinement"] == [step]
    assert audit["kinds"]["frame"]["surface_level"] == 4 and audit["surface_levels"]["frame"] == 4
    record = json.loads((case / "rovhydro-case.json").read_text())
    assert record["surface_levels"] == {"cuboid": 3, "frame": 4}
    # the store holds each mesh under the key of the dictionaries that made it: the refused
    # one under the case's first key, the refined one under that of --refine-kind frame=4
    by_hand = tmp_path / "by-hand"
    write_body_case(by_hand, _spec(refine_kind={"frame": 4}), thin_stl)
    assert result.mesh["store_key"] == mesh_key(case) == mesh_key(by_hand) != first_key
    assert {p.name for p in store.iterdir() if p.is_dir()} == {first_key, mesh_key(case)}

    # the same case again (a resumed campaign, the next run of a shared mesh): both meshes
    # copied from the store, none made, and the same refinement recorded
    again = tmp_path / "again"
    write_body_case(again, _spec(), thin_stl)
    repeat = run_case(again, mesh_store=store, solve=False)
    assert repeat.status is RunStatus.MESHING and repeat.mesh["reused"] is True
    assert [s["to_level"] for s in repeat.audit_refinement] == [4]
    assert not (again / "log.snappyHexMesh").exists()
    log = (again / "log.meshStore").read_text().splitlines()
    assert [line.split()[1] for line in log] == [first_key, mesh_key(case)]
    assert all("copied" in line for line in log)


@pytest.mark.slow
def test_a_kind_set_by_hand_is_not_raised(tmp_path, thin_stl, openfoam):
    case = tmp_path / "by-hand"
    write_body_case(case, _spec(refine_kind={"frame": 3}), thin_stl)  # its default, by hand
    result = run_case(case, solve=False)
    assert result.status is RunStatus.MESH_LOST_GEOMETRY
    assert result.audit_refinement == []
    assert "not refined automatically: frame is at the level set by --refine-kind frame=3" in (
        result.message
    )
    audit = json.loads((case / "mesh_audit.json").read_text())
    assert audit["surface_levels"]["frame"] == 3  # the user's level stayed in force
    assert audit["audit_refinement_stopped"].startswith("frame is at the level set by")
    # the advice never repeats the setting in force: a finer level for the frame
    (refine,) = [a for a in audit["advice"] if a["setting"] == "refine_kind"]
    assert refine["value"] == "frame=5"  # 2 cells across 20 mm: 2 · 0.2821 / 0.02 = 28 → 2⁵
    assert "--refine-kind frame=3" not in result.message.replace("set by --refine-kind", "")


def test_the_message_gives_each_raised_kind_its_final_verdict():
    """The small ROV at level 0 (docs/cfd.md): the cylinder passed after its raise in round
    1 and failed again in round 2's audit, when the buoyancy next to it was raised; the run's
    message must say "lost z" for it, not the "ok" of its last raise."""
    from rovhydro.cfd._runner import _refinement_note

    steps = [
        {"kind": "buoyancy", "round": 1, "from_level": 3, "to_level": 4},
        {"kind": "cylinder", "round": 1, "from_level": 3, "to_level": 4},
        {"kind": "buoyancy", "round": 2, "from_level": 4, "to_level": 5},
    ]
    for s, before, after in zip(
        steps, ("lost area, y", "lost y", "lost area"), ("lost area", "ok", "ok"), strict=True
    ):
        s |= {"verdict_before": before, "verdict_after": after}
    final = {"kinds": {"buoyancy": _kind(5), "cylinder": _kind(4, lost=["z"])}}
    note = _refinement_note(steps, final)
    assert "buoyancy from snappy level 3 to 5 (lost area, y → ok)" in note
    assert "cylinder from snappy level 3 to 4 (lost y → lost z)" in note
    assert "cylinder from snappy level 3 to 4 (lost y → ok)" in _refinement_note(steps)


def _checkmesh_refuses(monkeypatch, at_call: int) -> list:
    """Make the runner's checkMesh verdict refuse the ``at_call``-th mesh of a run for
    negative cells (the fault injected; the meshes stay real); returns the calls' cell counts."""
    from rovhydro.cfd import _runner

    real = _runner._check_mesh_usable
    calls: list = []

    def refusing(mesh, record, log):
        calls.append(mesh.get("cells"))
        if len(calls) == at_call:
            raise _runner._Failure(RunStatus.MESH_FAILED, "checkMesh: negative cell volumes", log)
        real(mesh, record, log)

    monkeypatch.setattr(_runner, "_check_mesh_usable", refusing)
    return calls


@pytest.mark.slow
def test_a_refined_mesh_that_checkmesh_refuses_names_the_refinement_and_the_first_refusal(
    tmp_path, thin_stl, openfoam, monkeypatch
):
    """ROV-1000's level-1 grid runs in ±y, +z (2026-12-24): the skid, inflated to 120 % at
    level 4, was raised to 5, and snappy's level-5 mesh had 202 negative cells. The run must
    not end with a bare "checkMesh: negative cell volumes": it names the refinement that made
    the mesh, why the mesh before it was refused, and options the verbs have. The broken
    second mesh is injected (the meshes are real: the bar case meshed twice)."""
    calls = _checkmesh_refuses(monkeypatch, at_call=2)
    case = tmp_path / "broken"
    write_body_case(case, _spec(), thin_stl)
    result = run_case(case, solve=False)
    assert len(calls) == 2 and result.status is RunStatus.MESH_FAILED
    assert result.message.startswith("checkMesh: negative cell volumes")
    assert "the mesh audit refined frame from snappy level 3 to 4" in result.message
    assert "the mesh before it was refused: the mesh lost or inflated geometry" in result.message
    for option in ("--refine-kind", "--audit-min-ratio", "--no-auto-refine"):
        assert option in result.message


@pytest.mark.slow
def test_a_layered_mesh_with_negative_cells_is_meshed_again_without_layers(
    tmp_path, thin_stl, openfoam, monkeypatch
):
    """snappy's layer addition can leave negative cells (ROV-1000's level-1 grid runs in ±y,
    ±z, 2026-12-24: 202 of them, 1 458 illegal faces; the same case meshed with
    ``addLayers false`` passed checkMesh). Such a mesh is meshed once more without layers,
    and the run says so. The first checkMesh refusal is injected (both meshings real)."""
    calls = _checkmesh_refuses(monkeypatch, at_call=1)
    spec = RunSpec.along(
        "+x", 1.0, Fluid(998.2, 1.0e-6), mesh_level=0, n_layers=1, refine_kind={"frame": 4},
        stopping=StoppingRule(0.01, 5, 10),
    )  # fmt: skip
    case = tmp_path / "layers"
    write_body_case(case, spec, thin_stl)
    snappy = case / "system" / "snappyHexMeshDict"
    assert "addLayers true;" in snappy.read_text()
    result = run_case(case, solve=False)
    assert len(calls) == 2 and result.status is RunStatus.MESHING, result.message
    assert "addLayers false;" in snappy.read_text()
    assert result.layers_dropped.startswith("the mesh with wall layers was refused (checkMesh")
    assert result.as_dict()["layers_dropped"] == result.layers_dropped
    # a mesh without layers that checkMesh refuses is not retried: the failure stands
    calls.clear()
    again = tmp_path / "no-layers"
    write_body_case(again, _spec(refine_kind={"frame": 4}), thin_stl)
    refused = run_case(again, solve=False)
    assert len(calls) == 1 and refused.status is RunStatus.MESH_FAILED
    assert refused.layers_dropped is None
