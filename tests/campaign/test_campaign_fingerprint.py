"""The code fingerprint of the run ids: the case writer's output on reference cases and the
runner's normalised code (rovhydro.campaign._fingerprint, rovhydro.cfd._fingerprint). No
OpenFOAM run: the reference cases are written, not meshed."""

from __future__ import annotations

from pathlib import Path

from rovhydro.campaign import _fingerprint as fp
from rovhydro.campaign import code_fingerprint
from rovhydro.campaign._fingerprint import case_writer_fingerprint
from rovhydro.cfd import runner_fingerprint
from rovhydro.cfd._fingerprint import normalised_code


def _written(root: Path) -> str:
    root.mkdir()
    fp._write_reference_cases(root)
    return fp._hash_cases(root)


def test_the_case_writer_fingerprint_is_the_same_in_any_directory(tmp_path):
    (tmp_path / "deeper").mkdir()
    first, second = _written(tmp_path / "a"), _written(tmp_path / "deeper" / "b")
    assert first == second == case_writer_fingerprint()
    # the reference cases are the campaign's kinds of case: towed, oblique and arm runs on
    # their shared meshes, an MRF rotation, a porous plate towed and in an SRF rotation
    cases = {p.name for p in (tmp_path / "a").iterdir() if p.is_dir()}
    assert cases == {
        "towed", "oblique-a", "oblique-b", "rotation", "arm-a", "arm-b", "towed-porous",
        "rotation-porous",
    }  # fmt: skip
    assert (tmp_path / "a" / "arm-a" / "case" / "constant" / "MRFProperties").is_file()
    srf = tmp_path / "a" / "rotation-porous" / "case" / "constant" / "SRFProperties"
    assert srf.is_file()
    # the two oblique runs share one mesh: the same meshing dictionary
    snappy = [
        (tmp_path / "a" / name / "case" / "system" / "snappyHexMeshDict").read_text()
        for name in ("oblique-a", "oblique-b", "towed")
    ]
    assert snappy[0] == snappy[1] != snappy[2]
    # the interpreter and the directory are placeholders: no case text names them
    assert len(case_writer_fingerprint()) == fp.FINGERPRINT_LENGTH


def test_the_case_writer_fingerprint_follows_what_is_written(tmp_path, monkeypatch):
    base = _written(tmp_path / "base")
    # one changed line in one dictionary changes it
    schemes = tmp_path / "base" / "towed" / "case" / "system" / "fvSchemes"
    schemes.write_text(schemes.read_text() + "// changed\n")
    assert fp._hash_cases(tmp_path / "base") != base
    # the case record (the spec restated, with paths) does not
    other = _written(tmp_path / "record")
    record = tmp_path / "record" / "towed" / "case" / "rovhydro-case.json"
    record.write_text(record.read_text() + " ")
    assert fp._hash_cases(tmp_path / "record") == other
    # a writer that writes otherwise (the force breakdown sampled four times a window, not
    # twice) changes it
    import rovhydro.cfd._dicts as dicts

    monkeypatch.setattr(dicts, "BREAKDOWN_SAMPLES", 2 * dicts.BREAKDOWN_SAMPLES)
    assert _written(tmp_path / "changed") != base


def test_the_runner_fingerprint_ignores_comments_and_docstrings_not_statements():
    source = "def f(x):\n    return 2 * x\n"
    commented = (
        '"""A module."""\n# a comment\n\ndef f(x):\n    """Twice x."""\n    return 2 * x  # twice\n'
    )
    assert normalised_code(source) == normalised_code(commented)
    assert normalised_code(source) != normalised_code("def f(x):\n    return 3 * x\n")
    # a function whose body is only its docstring keeps a body
    assert normalised_code('def g():\n    """Nothing."""\n') == "def g():\n    pass"
    assert len(runner_fingerprint()) == 16
    assert code_fingerprint() == {
        "case_writer": case_writer_fingerprint(),
        "runner": runner_fingerprint(),
    }


def _record(run, code: dict | None, forces: float):
    from rovhydro.campaign import identity_record, run_id
    from rovhydro.campaign._store import RunRecord
    from rovhydro.cfd import RunSpec, RunStatus
    from rovhydro.spec import Fluid

    template = RunSpec((1.0, 0.0, 0.0), Fluid.fresh(16), reference_point_m=(0.0, 0.0, 0.1))
    identity = identity_record("a" * 64, run, template, "OpenFOAM 1912", code=code or {})
    if code is None:  # a store made before the fingerprint: no code in the identity
        identity.pop("code")
    return RunRecord(
        run_id(identity), 0, run.kind, run.label, run.nu, run.mesh_level, RunStatus.CONVERGED,
        "", (forces, 0.0, 0.0, 0.0, 0.0, 0.0), (0.1,) * 6, 100, 1000, (1.0, 30.0, 60.0),
        1.0, None, None, None, 1, None, None, None, identity,
    )  # fmt: skip


def test_a_folder_resumed_under_new_code_exports_each_run_once():
    """The same run computed by an older code (no fingerprint) and by this code: forces.csv
    gets this code's, and names the other as superseded; a run only the older code computed
    is exported with a note saying whose it is."""
    from rovhydro.campaign import records_force_table, straight_line_matrix
    from rovhydro.campaign._export import EXPORT_NOTE, current_code_records

    plus_x, minus_x = straight_line_matrix([1.0], ["+x", "-x"])
    old_x = _record(plus_x, None, -10.0)
    new_x = _record(plus_x, code_fingerprint(), -12.0)
    old_minus = _record(minus_x, {"case_writer": "0" * 16, "runner": "1" * 16}, 11.0)
    assert len({old_x.id, new_x.id, old_minus.id}) == 3
    kept, notes = current_code_records([old_x, new_x, old_minus])
    assert [r.id for r in kept] == [new_x.id, old_minus.id]
    assert any(old_x.id in n and "superseded" in n for n in notes)
    assert any(old_minus.id in n and "0" * 16 in n and "campaign run" in n for n in notes)
    # characterize's report names the superseded run alone (superseded_notes)
    from rovhydro.campaign import superseded_notes

    (only,) = superseded_notes([old_x, new_x, old_minus])
    assert only.startswith(f"not exported: {old_x.id}") and only in notes
    table = records_force_table(kept, EXPORT_NOTE, notes)
    assert sorted(table.forces[:, 0]) == [-12.0, 11.0]
    assert set(notes) <= set(table.notes)
