"""What a campaign hands on: its finished runs as a ForceTable (for ``rovhydro identify``) and a
grid study as SOLUTIONS rows (for ``rovhydro verify``)."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from rovhydro.cfd import PLATE_AS_WALL, REFINEMENT_RATIO
from rovhydro.spec import FORCES, ForceTable, force_table_text, move_loads

from ._lock import write_atomic
from ._store import STORE_NAME, ResultStore, RunRecord

QUANTITIES = tuple(FORCES)


_CODE_KEYS = ("code", "rovhydro")  # the identity's code part (rovhydro.campaign._fingerprint)


def _same_run(identity: dict) -> str:
    """The identity without its code part: what two codes' runs of one case share."""
    return json.dumps({k: v for k, v in identity.items() if k not in _CODE_KEYS}, sort_keys=True)


def _this_code(record: RunRecord) -> bool:
    from ._fingerprint import code_fingerprint

    return record.identity.get("code") == code_fingerprint()


def superseded_records(records: Sequence[RunRecord], identities: Sequence[dict]) -> list:
    """The ``records`` another code computed of the runs whose identities are ``identities``:
    the same run (identity without its code) under a different code fingerprint; a plan of
    this code computes them again."""
    same = {_same_run(i) for i in identities}
    return [r for r in records if not _this_code(r) and _same_run(r.identity) in same]


def _superseded_by_this_code(records: Sequence[RunRecord]) -> list[RunRecord]:
    return superseded_records(records, [r.identity for r in records if _this_code(r)])


def _superseded_note(record: RunRecord) -> str:
    return (
        f"not exported: {record.id} {record.label}: computed by other code "
        f"({code_label(record.identity)}), superseded by the run of this code"
    )


def superseded_notes(records: Sequence[RunRecord]) -> list[str]:
    """The ForceTable note of each of ``records`` another code computed whose run this code
    has computed too (a record of ``records``)."""
    return [_superseded_note(r) for r in _superseded_by_this_code(records)]


def current_code_records(records: Sequence[RunRecord]) -> tuple[list[RunRecord], list[str]]:
    """The records to export, and a note for each record computed by other code.

    A folder resumed after a change to the case writer or the runner holds the same run twice
    (its old id and the new one, :func:`rovhydro.campaign.code_fingerprint`): the run of this
    code is kept and the other is named as superseded (:func:`superseded_notes`); a run only
    the other code computed is kept, with a note that it is that code's (``campaign run``
    computes it with this one)."""
    from ._fingerprint import code_fingerprint

    old = _superseded_by_this_code(records)
    gone = {r.id for r in old}
    kept = [r for r in records if r.id not in gone]
    this = code_label({"code": code_fingerprint()})
    notes = [_superseded_note(r) for r in old] + [
        f"{r.id} {r.label}: computed by other code ({code_label(r.identity)}) than this "
        f"rovhydro's ({this}); `rovhydro campaign run` computes it with this code"
        for r in kept
        if not _this_code(r)
    ]
    return kept, notes


def code_label(identity: dict) -> str:
    """The code a run's identity names, for a message: its two fingerprints, or the package
    version of a run stored before the fingerprint."""
    code = identity.get("code")
    if not code:
        return f"rovhydro {identity.get('rovhydro', '?')}, before the code fingerprint"
    return f"case writer {code.get('case_writer')}, runner {code.get('runner')}"


def records_force_table(
    records: Sequence[RunRecord], note: str, code_notes: Sequence[str] = ()
) -> ForceTable:
    """ForceTable (source ``cfd``) of the runs that finished with forces.

    Forces are about the runs' reference point in the body frame (the table's
    ``reference_point_m``, from each run's settings; runs about different points are restated
    at the body origin) and still contain the ideal-fluid load −C_A(ν)ν. Runs without forces
    are listed in the table's notes. Raises ``ValueError`` when no run has forces yet.
    """
    usable = [r for r in records if r.has_forces]
    if not usable:
        raise ValueError(
            "no finished run with forces in this campaign yet; see "
            "`rovhydro campaign status DIR` and the logs under DIR/runs/"
        )

    def column(values) -> tuple[str, ...]:
        return tuple("" if v is None else str(v) for v in values)

    fluids = [r.identity["settings"]["fluid"] for r in usable]
    points = np.array(
        [r.identity["settings"].get("reference_point_m", (0.0, 0.0, 0.0)) for r in usable],
        dtype=float,
    ).reshape(len(usable), 3)
    nu = np.array([r.nu for r in usable], dtype=float)
    forces = np.array([r.forces for r in usable], dtype=float)
    std = np.array([[math.nan if s is None else s for s in r.forces_std] for r in usable])
    point = points[0]
    moved: tuple[str, ...] = ()
    if np.any(points != point):
        nu, forces, std = move_loads(nu, forces, std, points, np.zeros(3))
        point = np.zeros(3)
        moved = ("the runs are about different points: every row restated at the body origin",)
    return ForceTable(
        nu=nu,
        forces=forces,
        source="cfd",
        run_id=tuple(r.id for r in usable),
        forces_std=std,
        rho=np.array([f.get("rho", math.nan) for f in fluids]),
        kinematic_viscosity=np.array([f.get("nu", math.nan) for f in fluids]),
        extra={
            "kind": column(r.kind for r in usable),
            "label": column(r.label for r in usable),
            "mesh_level": column(r.mesh_level for r in usable),
            "status": column(r.status.value for r in usable),
            "cells": column(r.cells for r in usable),
            "iterations": column(r.iterations for r in usable),
            "wall_s": column(r.wall_s for r in usable),
            "y_plus_max": column(r.y_plus[2] for r in usable),
            "mirror_of": column(r.mirror_of or "" for r in usable),
        },
        reference_point_m=tuple(point),
        notes=(
            note,
            *moved,
            *code_notes,
            # a rotating run whose perforated plates were meshed solid (rovhydro.cfd's
            # porous_as_walls): its forces are those of solid plates
            *(f"{r.id} {r.label}: {r.message}" for r in usable if PLATE_AS_WALL in r.message),
            *(
                f"not exported: {r.id} {r.label} ({r.status.value}) {r.message or ''}".rstrip()
                for r in records
                if not r.has_forces
            ),
        ),
    )


EXPORT_NOTE = (
    "rovhydro campaign export: CFD forces about reference_point_m (the CG of a vehicle's "
    "campaign) in the body frame; the ideal-fluid load −C_A(ν)ν is included (rovhydro identify "
    "--vehicle moves the moments to the origin and subtracts it)"
)


def campaign_status(directory: str | Path, json_out: str | Path | None = None) -> list[dict]:
    """The status entry of every run of a campaign (forces ``None`` unless finished), with
    ``this_code``: whether this code computed it (its identity's code fingerprint is
    :func:`rovhydro.campaign.code_fingerprint`; a run of an older code is computed again by
    ``campaign run``); with ``json_out``, also written there as JSON, atomically."""
    with ResultStore(Path(directory) / STORE_NAME, create=False) as store:
        entries = [r.status_entry() | {"this_code": _this_code(r)} for r in store.records()]
    if json_out is not None:
        Path(json_out).parent.mkdir(parents=True, exist_ok=True)
        write_atomic(json_out, json.dumps(entries, indent=2) + "\n")
    return entries


def export_campaign(
    directory: str | Path,
    out: str | Path,
    grid_study: bool = False,
    quantity: str = "X",
    parts: str | Path | None = None,
) -> Path:
    """Write a campaign's finished runs as a ForceTable CSV, or with ``grid_study`` the
    ``grid,value,h`` SOLUTIONS.csv of ``quantity`` (``rovhydro verify``), atomically.

    ``parts``: also write there, as JSON, the load by part of every run that recorded one
    (run id → ``{kind: {"X": …, "X_pressure": …}}``): what ``rovhydro identify --vehicle
    --parts`` corrects the steady method's bluff-body bias with.
    """
    with ResultStore(Path(directory) / STORE_NAME, create=False) as store:
        records, code_notes = current_code_records(store.records())
        if parts is not None:
            by_part = {
                r.id: loads
                for r in records
                if r.has_forces and r.mirror_of is None
                if (loads := (store.result_of(r.id) or {}).get("forces_by_part"))
            }
            Path(parts).parent.mkdir(parents=True, exist_ok=True)
            write_atomic(parts, json.dumps(by_part, indent=1) + "\n")
        refined = {
            r.id: steps
            for r in records
            if grid_study and r.has_forces
            if (steps := (store.result_of(r.id) or {}).get("audit_refinement"))
        }
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if grid_study:
        text = grid_study_solutions(records, quantity, refined)
    else:
        text = force_table_text(records_force_table(records, EXPORT_NOTE, code_notes))
    write_atomic(out, text)
    return out


def grid_study_solutions(
    records: Sequence[RunRecord], quantity: str, refined: dict[str, list[dict]] | None = None
) -> str:
    """SOLUTIONS.csv text (``grid,value,h``) of the grid-study runs; grid 1 is the finest.

    ``h`` is the background cell size relative to the finest level (ratio √2 per level).
    ``refined``: run id → its ``audit_refinement`` (the kinds the mesh audit raised): such a
    grid is named in a comment line, as its refinement ratio at those kinds is not the
    study's (the values are kept: the audit refused the mesh as written).
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"--quantity {quantity!r}: use one of {', '.join(QUANTITIES)}")
    k = QUANTITIES.index(quantity)
    studied = {r.nu for r in records if r.kind == "grid"}
    if len(studied) != 1:
        raise ValueError(
            f"the campaign holds {len(studied)} grid-study runs; export needs one "
            "run at three or more mesh levels (--matrix grid)"
        )
    # the matrix keeps one row per (ν, level): a level may sit in a straight-line row
    grid = [r for r in records if r.nu in studied]
    usable = sorted((r for r in grid if r.has_forces), key=lambda r: -r.mesh_level)
    if len(usable) < 3:
        raise ValueError(
            f"grid study: {len(usable)} finished level(s) of {len(grid)}; "
            "rovhydro verify needs three or more (run `rovhydro campaign run "
            "--matrix grid` to finish them)"
        )
    finest = usable[0].mesh_level
    lines = [
        f"# grid study of {quantity} for {usable[0].label.rsplit(' level', 1)[0]}; "
        "h relative to the finest level"
    ]
    lines += [
        f"# grid {i}: run {r.id}, mesh level {r.mesh_level}, {r.cells} cells, "
        f"{quantity}_std {r.forces_std[k]}"
        for i, r in enumerate(usable, start=1)
    ]
    lines += [
        f"# grid {i}: kind levels raised by the mesh audit: "
        + ", ".join(f"{s['kind']} {s['from_level']} → {s['to_level']}" for s in steps)
        + " (not the study's refinement ratio at those kinds)"
        for i, r in enumerate(usable, start=1)
        if (steps := (refined or {}).get(r.id))
    ]
    lines.append("grid,value,h")
    lines += [
        f"{i},{r.forces[k]!r},{REFINEMENT_RATIO ** (finest - r.mesh_level)!r}"
        for i, r in enumerate(usable, start=1)
    ]
    return "\n".join(lines) + "\n"
