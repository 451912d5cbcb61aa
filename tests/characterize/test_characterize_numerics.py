"""numerics.json of the forces stage: each direction's grid study and the second-speed check,
from campaign records (plain stand-ins here; the grid algebra is checked in tests/identify)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from rovhydro.cfd import RunStatus
from rovhydro.characterize import fidelity
from rovhydro.characterize._forces import cfd_numerics


def _record(label, nu, level, x, status=RunStatus.CONVERGED):
    ok = status.has_forces
    return SimpleNamespace(
        id=label,
        label=label,
        nu=(*nu, 0.0, 0.0, 0.0),
        mesh_level=level,
        status=status,
        has_forces=ok,
        forces=(x, 0.0, 0.0, 0.0, 0.0, 0.0) if ok else (None,) * 6,
        cells=1000,
    )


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
    from rovhydro.cfd import write_audit

    fid = fidelity("quick").with_overrides(directions=("+x", "-x"))
    records = [
        _record("+x", (1.0, 0.0, 0.0), 2, -100.0),
        _record("+x L1", (1.0, 0.0, 0.0), 1, -104.0),
        _record("+x L0", (1.0, 0.0, 0.0), 0, -112.0),
        _record("-x", (-1.0, 0.0, 0.0), 2, 90.0),
    ]
    steps = [{"kind": "skid", "from_level": 4, "to_level": 5, "verdict_before": "lost x"}]
    for r in records:
        audit = {"kinds": {}, "thinnest_member_cells": None, "status": "ok"}
        audit["audit_refinement"] = steps if r.label == "+x L1" else []
        (tmp_path / "runs" / r.id).mkdir(parents=True)
        write_audit(tmp_path / "runs" / r.id, audit)
    out = cfd_numerics(records, fid, tmp_path)
    assert out.grid["+x"]["audit_refined"] == ["+x L1: skid 4 → 5"]
    assert "audit_refined" not in out.grid["-x"]  # absent when none (as identify reads it)
    assert out.audits["+x L1"]["audit_refinement"] == steps
