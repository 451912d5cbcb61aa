"""The one place the campaign calls ``rovhydro.cfd``: write, mesh and run one case.

:func:`run_task` is the "run one case" callable every executor ends in; it returns plain
data (JSON-able) so a Dask worker can ship it back to the driver.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from rovhydro.cfd import (
    REFINEMENT_RATIO,
    RunSpec,
    RunStatus,
    run_case,
    write_audit,
    write_body_case,
)

from ._matrix import CampaignRun


@dataclass(frozen=True)
class RunTask:
    """Everything a worker needs for one run (picklable)."""

    run_id: str
    run: CampaignRun
    template: RunSpec
    stl_path: str
    run_dir: str
    timeout_s: float | None = None
    poll_s: float = 1.0
    # the flow directions of the runs sharing this run's mesh (an arm run: their nominal
    # velocities, rovhydro.campaign._rotation.arm_mesh_groups), and where that mesh is kept
    shared_directions: tuple | None = None
    mesh_store: str | None = None

    @property
    def case_dir(self) -> Path:
        return Path(self.run_dir) / "case"


def case_spec(template: RunSpec, run: CampaignRun) -> RunSpec:
    """The cfd run specification of a towed (translation-only) run."""
    if run.rotates:
        raise ValueError(f"run {run.label}: a rotating run has no towed RunSpec")
    return replace(
        template,
        velocity=run.velocity,
        mesh_level=run.mesh_level,
        member_cells=grid_member_cells(template, run.mesh_level),
    )


def grid_member_cells(template: RunSpec, level: int) -> float | None:
    """Member cells of a run at ``level`` when the template is at another level: scaled by
    √2 per level so that snappy refines each region to the same level, and the cell size
    near the members scales with the background like everywhere else (a grid study with one
    refinement ratio)."""
    if template.member_cells is None or level == template.mesh_level:
        return template.member_cells
    return template.member_cells * REFINEMENT_RATIO ** (level - template.mesh_level)


def _log_path(case: Path, status: RunStatus, solver: str) -> str | None:
    if status.has_forces and (case / f"log.{solver}").exists():
        return str(case / f"log.{solver}")
    logs = sorted(case.glob("log.*"), key=lambda p: p.stat().st_mtime)
    return str(logs[-1]) if logs else None


def run_message(message: str, record: dict | None) -> str:
    """The run's message, with the sentence of a rotating case (``record``) whose perforated
    plates were meshed as walls (``porous_as_walls``, ``rovhydro.cfd.PLATE_AS_WALL``): the
    store, ``campaign status`` and the forces.csv notes then name the substitution."""
    note = ((record or {}).get("porous_as_walls") or {}).get("note")
    return "; ".join(m for m in (message, note) if m)


def write_task_case(task: RunTask) -> dict:
    """Write the case of ``task`` in ``task.case_dir``; returns its case record.

    A towed run is a body case (:func:`rovhydro.cfd.write_body_case`, on its group's shared
    mesh when ``task.shared_directions``); a rotating run is an MRF or SRF case
    (:func:`rovhydro.campaign._rotation.write_rotating_case`). The one writer of a campaign
    run: :func:`run_task` and the code fingerprint of the run ids
    (``rovhydro.campaign._fingerprint``) both call it."""
    if task.run.rotates:
        from ._rotation import write_rotating_case

        return write_rotating_case(
            task.case_dir,
            task.template,
            task.run,
            task.stl_path,
            shared_streams=task.shared_directions,
        )
    shared = None if not task.shared_directions else np.array(task.shared_directions)
    return write_body_case(
        task.case_dir,
        case_spec(task.template, task.run),
        task.stl_path,
        shared_directions=shared,
    )


def run_task(task: RunTask) -> dict:
    """Generate, mesh and run the case of ``task`` in ``task.case_dir``; a plain result.

    Any exception becomes a ``failed`` result with the traceback's tail (a batch never stops
    on one bad case).
    """
    start = time.monotonic()
    case = task.case_dir
    solver = task.template.solver
    try:
        record = write_task_case(task)
        if task.run.rotates:
            solver = record["spec"]["solver"]
        result = run_case(
            case,
            n_procs=task.template.n_procs,
            timeout_s=task.timeout_s,
            poll_s=task.poll_s,
            mesh_store=task.mesh_store if task.shared_directions else None,
        )
    except Exception as err:  # noqa: BLE001 — any tool or writer error is a failed run
        return {
            "status": RunStatus.FAILED.value,
            "message": f"{type(err).__name__}: {err}",
            "log_tail": traceback.format_exc(limit=4),
            "case_dir": str(case),
            "wall_s": time.monotonic() - start,
        }
    stats = result.statistics
    message = run_message(result.message, record if task.run.rotates else None)
    if result.mesh_audit is not None:  # the run folder keeps the audit beside result.json
        write_audit(task.run_dir, result.mesh_audit)
    return {
        "status": result.status.value,
        "message": message,
        "forces": None if stats is None else [float(x) for x in stats.mean],
        "forces_std": None if stats is None else [float(x) for x in stats.std],
        "window": None if stats is None else stats.window,
        "iterations": result.iterations,
        "cells": result.cells,
        "y_plus": result.y_plus,
        "wall_s": time.monotonic() - start,
        "timings_s": result.timings_s,
        "case_dir": str(case),
        "log_path": _log_path(case, result.status, solver),
        "log_tail": result.log_tail,
        "mesh_audit": result.mesh_audit,
        "warm_start_from": result.warm_start_from,
        # the load of each kind of part, about the same point (sums to "forces")
        "forces_by_part": result.forces_by_part,
        # a plane's shared mesh: its key in DIR/meshes and whether this run copied it
        "mesh_store_key": result.mesh.get("store_key"),
        "mesh_reused": result.mesh.get("reused"),
        # the stopping rule (issue 23 item 6): where it first held and what ended the solver
        "rule_held_at": result.rule_held_at,
        "stopped_by": result.stopped_by,
        # the mesh audit's automatic refinement: the kinds raised, from / to level, ratios
        "audit_refinement": result.audit_refinement,
    }
