"""numerics.json of the forces stage: each direction's grid study and the second-speed check,
from campaign records (plain stand-ins here; the grid algebra is checked in tests/identify)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from rovhydro.cfd import RunStatus
from rovhydro.characterize import fidelity
from rovhydro.characterize._forces import cfd_numerics


def _record(label, nu, level, x, status=RunStatus.CONVERGED, mirror_of=None):
    ok = status.has_forces
    return SimpleNamespace(
        id=label,
        mirror_of=mirror_of,
        label=label,
        nu=(*nu, 0.0, 0.0, 0.0),
        mesh_level=level,
        status=status,
        has_forces=ok,
        forces=(x, 0.0, 0.0, 0.0, 0.0, 0.0) if ok else (None,) * 6,
        cells=1000,
    )


def _write_audits(folder, records, steps, raised_label):
    """An ok audit in each run folder of ``records``, ``steps`` the refinement of the one
    labelled ``raised_label``."""
    from rovhydro.cfd import write_audit

    for r in records:
        audit = {"kinds": {}, "thinnest_member_cells": None, "status": "ok"}
        audit["audit_refinement"] = steps if r.label == raised_label else []
        (folder / "runs" / r.id).mkdir(parents=True)
        write_audit(folder / "runs" / r.id, audit)


def test_grid_study_per_direction_and_the_rescaling_check(tmp_path):
    fid = fidelity("quick").with_overrides(directions=("+x", "-x"))
    records = [
        _record("+x", (1.0, 0.0, 0.0), 2, -100.0),
        _record("+x L1", (1.0, 0.0, 0.0), 1, -104.0),
        _record("+x L0", (1.0, 0.0, 0.0), 0, -112.0),
        _record("+x 0.5", (0.5, 0.0, 0.0), 2, -25.5),
        _record("-x", (-1.0, 0.0, 0.0), 2, 90.0),
        _record("-x L1", (-1.0, 0.0, 0.0), 1, 92.0),
        _record("-x L0", (-1.0, 0.0, 0.0), 0, None, RunStatus.MESH_LOST_GEOMETRY),
    ]
    out = cfd_numerics(records, fid, tmp_path)
    plus, minus = out.grid["+x"], out.grid["-x"]
    assert plus["levels"] == [2, 1, 0] and plus["convergence"] == "monotonic-convergence"
    assert plus["relative"] == pytest.approx(0.044)  # U_G = 1.1·|δ_RE| = 4.4 N of 100 N
    assert minus["relative"] is None and "level 0: mesh-lost-geometry" in minus["note"]
    resc = out.rescaling
    assert resc is not None
    assert resc["direction"] == "+x" and resc["speeds_m_s"] == [1.0, 0.5]
    assert resc["residual"] == pytest.approx(abs(-25.5 / 0.25 + 100.0) / 100.0)


def test_a_grid_level_whose_kind_the_audit_raised_is_named_in_its_study(tmp_path):
    """The audit's automatic refinement (docs/cfd.md): a coarse grid level meshed with the
    skid one snappy level up is not one refinement ratio from the others at the skid; the
    direction's study names it, and only it."""

    fid = fidelity("quick").with_overrides(directions=("+x", "-x"))
    records = [
        _record("+x", (1.0, 0.0, 0.0), 2, -100.0),
        _record("+x L1", (1.0, 0.0, 0.0), 1, -104.0),
        _record("+x L0", (1.0, 0.0, 0.0), 0, -112.0),
        _record("-x", (-1.0, 0.0, 0.0), 2, 90.0),
    ]
    steps = [{"kind": "skid", "from_level": 4, "to_level": 5, "verdict_before": "lost x"}]
    _write_audits(tmp_path, records, steps, "+x L1")
    out = cfd_numerics(records, fid, tmp_path)
    assert out.grid["+x"]["audit_refined"] == ["+x L1: skid 4 → 5"]
    assert "audit_refined" not in out.grid["-x"]  # absent when none (as identify reads it)
    assert out.audits["+x L1"]["audit_refinement"] == steps


def test_a_mirrored_grid_level_carries_the_audit_of_the_run_it_mirrors(tmp_path):
    """A mirrored run (``mirror=True``: −y from +y on a port/starboard-symmetric vehicle) has
    no mesh and no audit of its own; its grid study names the refinement of the mesh it
    mirrors, and its audit entry says whose it is."""

    fid = fidelity("quick").with_overrides(directions=("+y", "-y"))
    records = [
        _record("+y", (0.0, 1.0, 0.0), 2, -100.0),
        _record("+y L1", (0.0, 1.0, 0.0), 1, -104.0),
        _record("-y", (0.0, -1.0, 0.0), 2, 100.0, mirror_of="+y"),
        _record("-y L1", (0.0, -1.0, 0.0), 1, 104.0, mirror_of="+y L1"),
    ]
    steps = [{"kind": "frame", "from_level": 3, "to_level": 4, "verdict_before": "lost y"}]
    _write_audits(tmp_path, records[:2], steps, "+y L1")
    out = cfd_numerics(records, fid, tmp_path)
    assert out.grid["-y"]["audit_refined"] == ["-y L1: frame 3 → 4"]
    assert out.audits["-y L1"]["mirror_of"] == "+y L1"
    assert out.audits["-y L1"]["audit_refinement"] == steps
    assert "mirror_of" not in out.audits["+y L1"]
