"""Forces stage: straight-line (and, at standard fidelity, oblique / rotation / grid) runs as a
ForceTable — from the empirical drag build-up or from an OpenFOAM campaign."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
from pydantic import ConfigDict, RootModel

from rovhydro._jsonio import read_record, write_record
from rovhydro.identify import CfdNumerics, ForceTable, write_force_table, write_numerics
from rovhydro.spec import Vehicle, direction_vector

from ._fidelity import Fidelity
from ._stages import StageOutput

FORCES_CSV = "forces.csv"
FORCES_NC = "forces.nc"
CAMPAIGN_DIR = "campaign"


def straight_line_velocities(speeds_m_s, directions) -> tuple[list[str], np.ndarray]:
    """Run labels and body velocities ν (n, 6) of straight-line runs, direction × speed."""
    labels, rows = [], []
    for direction in directions:
        vector = direction_vector(direction)
        for speed in speeds_m_s:
            labels.append(f"{direction} {speed:g} m/s")
            rows.append([speed * c for c in vector] + [0.0, 0.0, 0.0])
    return labels, np.array(rows, dtype=float)


def buildup_force_table(vehicle: Vehicle, speeds_m_s, directions) -> ForceTable:
    """The drag build-up's straight-line forces (source ``empirical``, seed-free estimate).

    Each row is ``rovhydro.empirical.drag_force`` of the vehicle's members at one body
    velocity: X Y Z [N] and K M N [N·m] about the body origin.
    """
    from rovhydro.empirical import drag_force, members_from_geometry

    if vehicle.geometry is None:
        raise ValueError(f"vehicle {vehicle.name!r}: no [geometry] section for the drag build-up")
    members = members_from_geometry(vehicle.geometry)
    fluid = vehicle.fluid_properties
    labels, nu = straight_line_velocities(speeds_m_s, directions)
    forces = np.array([drag_force(members, row, fluid) for row in nu])
    n = len(labels)
    return ForceTable(
        nu=nu,
        forces=forces,
        source="empirical",
        run_id=tuple(f"buildup {label}" for label in labels),
        rho=np.full(n, fluid.rho),
        kinematic_viscosity=np.full(n, fluid.nu),
        reference_point_m=(0.0, 0.0, 0.0),  # drag_force: moments about the body origin
        notes=(
            "rovhydro characterize --fidelity estimate: component drag build-up "
            "(rovhydro.empirical.drag_force, Σ C_D·A with wake shielding) of the vehicle's "
            f"{len(members)} members in {fluid.description}; moments about the body origin",
        ),
    )


def write_buildup_forces(vehicle: Vehicle, out_dir: Path, fid: Fidelity) -> StageOutput:
    table = buildup_force_table(vehicle, fid.speeds_m_s, fid.directions)
    return StageOutput(_write_forces(table, out_dir), {"runs": len(table), "source": "empirical"})


def campaign_runs(fid: Fidelity, length_m: float | None = None) -> list:
    """The CFD test matrix of a fidelity level (``rovhydro.campaign`` runs).

    ``length_m``: the vehicle's length L [m], which turns the fidelity's arm rates r′ = rL/U
    into rates; required when the fidelity has arm runs (quick, standard)."""
    from rovhydro.campaign import (
        arm_matrix_prime,
        grid_study_matrix,
        oblique_horizontal_matrix,
        oblique_vertical_matrix,
        rotation_matrix,
        straight_line_matrix,
    )

    runs = straight_line_matrix(fid.speeds_m_s, fid.directions, fid.mesh_level)
    if fid.check_speeds_m_s:
        runs += straight_line_matrix(fid.check_speeds_m_s, fid.check_directions, fid.mesh_level)
    if fid.drift_deg:
        runs += oblique_horizontal_matrix([fid.oblique_speed_m_s], fid.drift_deg, fid.mesh_level)
    if fid.aoa_deg:
        runs += oblique_vertical_matrix([fid.oblique_speed_m_s], fid.aoa_deg, fid.mesh_level)
    if fid.rates_deg_s:
        runs += rotation_matrix(fid.rates_deg_s, mesh_level=fid.mesh_level)
    arms = (("z", fid.arm_rates_prime), ("y", fid.pitch_arm_rates_prime))
    if any(rates for _, rates in arms) and length_m is None:
        raise ValueError(
            f"fidelity {fid.name}: its rotating-arm runs are at r′ = rL/U; give "
            "campaign_runs(fid, length_m=<the vehicle's length_m>)"
        )
    for axis, rates in arms:
        if rates and length_m is not None:
            runs += arm_matrix_prime(fid.oblique_speed_m_s, rates, length_m, axis, fid.mesh_level)
    if fid.grid_levels:
        runs += grid_study_matrix(runs[0], fid.grid_levels)
    for level in (lvl for lvl in fid.direction_grid_levels if lvl < fid.mesh_level):
        runs += [
            replace(r, kind="grid", label=f"{r.label} level {level}", mesh_level=level)
            for r in straight_line_matrix(fid.speeds_m_s[:1], fid.directions, level)
        ]
    unique, seen = [], set()
    for run in runs:  # a straight run can reappear as an oblique one at β = 0 or ±90°
        key = (run.nu, run.mesh_level)
        if key not in seen:
            seen.add(key)
            unique.append(run)
    return unique


def cfd_template(vehicle: Vehicle, fid: Fidelity, n_procs: int):
    """Settings shared by every run: the vehicle's fluid, moments about the body origin."""
    from rovhydro.cfd import AUDIT_MIN_RATIO, RunSpec, StoppingRule

    return RunSpec(
        (1.0, 0.0, 0.0),
        vehicle.fluid_properties,
        reference_point_m=(0.0, 0.0, 0.0),
        mesh_level=fid.mesh_level,
        n_procs=n_procs,
        stopping=StoppingRule(0.01, fid.window, fid.max_iterations),
        member_cells=fid.member_cells,
        refine_kind=fid.refine_kind,
        audit_min_ratio=AUDIT_MIN_RATIO if fid.audit_min_ratio is None else fid.audit_min_ratio,
        auto_refine=fid.auto_refine,
    )


def write_cfd_forces(
    vehicle: Vehicle,
    out_dir: Path,
    fid: Fidelity,
    stl_path: Path,
    executor,
    on_progress: Callable | None = None,
    retry_failed: bool = False,
) -> StageOutput:
    """Run (or resume) the fidelity's campaign on ``stl_path`` → ``forces.csv``.

    ``executor`` is a ``rovhydro.campaign`` LocalExecutor or DaskExecutor; ``on_progress``
    receives its ``CampaignProgress`` after every event; ``retry_failed``: the stored runs
    that failed (any failure status) are run again, as ``campaign run --retry-failed``.
    """
    from rovhydro.campaign import (
        openfoam_version,
        records_force_table,
        run_session,
        superseded_notes,
    )

    template = cfd_template(vehicle, fid, executor.n_procs)
    session = run_session(
        out_dir / CAMPAIGN_DIR,
        stl_path,
        campaign_runs(fid, vehicle.length_m),
        template,
        executor,
        mirror=True,
        retry_failed=retry_failed,
        on_progress=on_progress,
    )
    plan, final = session.plan, session.counts
    with session.store() as store:
        every = store.records([p.id for p in plan.runs])
        # the runs an earlier code computed that this code's runs replace: named, not used
        superseded = superseded_notes(store.records())
        # the load of each kind of part of the computed runs at the fidelity's level
        parts_of = {
            r.id: parts
            for r in every
            if r.mesh_level == fid.mesh_level and r.mirror_of is None and r.has_forces
            if (parts := (store.result_of(r.id) or {}).get("forces_by_part"))
        }
    by_part = {r.label: parts_of[r.id] for r in every if r.kind == "straight" and r.id in parts_of}
    write_part_loads(PartLoads.model_validate(by_part), out_dir / FORCES_BY_PART_JSON)
    # the identification rows: the fidelity's level; the other levels feed the grid studies
    records = [r for r in every if r.mesh_level == fid.mesh_level]
    lost_runs = [r for r in records if r.status.value == "mesh-lost-geometry"]
    if lost_runs and not any(r.has_forces for r in records):  # the audit's advice, verbatim
        raise ValueError(
            f"every CFD run of the campaign at mesh level {fid.mesh_level} has no forces, "
            f"{len(lost_runs)} of them refused by the mesh audit; {lost_runs[0].label}: "
            f"{lost_runs[0].message}"
        )
    write_numerics(cfd_numerics(every, fid, out_dir / CAMPAIGN_DIR), out_dir / NUMERICS_JSON)
    table = records_force_table(
        records,
        "rovhydro characterize: OpenFOAM campaign "
        "(DIR/campaign); forces about the body origin, body frame; the "
        "ideal-fluid load −C_A(ν)ν is included",
        superseded,
    )
    table = corrected_if_asked(fid, table, records, parts_of, vehicle.geometry)
    outputs = _write_forces(table, out_dir)
    lost = [r.label for r in every if r.status.value == "mesh-lost-geometry"]
    summary = {
        "lost_geometry": lost,
        "cell_budget": fid.cell_budget,
        "over_budget": [
            r.label for r in every if fid.cell_budget and (r.cells or 0) > fid.cell_budget
        ],
        "runs": len(plan.runs),
        "done": final.done,
        "failed": final.failed,
        "mirrored": sum(p.mirror_of is not None for p in plan.runs),
        "cells": [r.cells for r in records if r.cells],
        "run_wall_s": [r.wall_s for r in records if r.wall_s and r.mirror_of is None],
        "statuses": {r.label: r.status.value for r in records},
        "source": "cfd",
    }
    return StageOutput(
        [*outputs, NUMERICS_JSON, FORCES_BY_PART_JSON], summary, {"openfoam": openfoam_version()}
    )


def corrected_if_asked(fid: Fidelity, table, records, parts_of: dict, geometry) -> ForceTable:
    """The campaign's table corrected (:func:`_bluff_corrected`) when the fidelity asks for it;
    ``Fidelity.bluff_correction = False`` turns every correction off (the loads as computed,
    no ``*_uncorrected`` or ``correction`` column)."""
    if not fid.bluff_correction:
        return table
    return _bluff_corrected(table, records, parts_of, geometry)


def _bluff_corrected(table, records, parts_of: dict[str, dict], geometry=None) -> ForceTable:
    """The campaign's table corrected by ``rovhydro.identify.cross_flow_correct`` (the
    policy's home, issue 25): each computed run's load by part on the cross-flow drag of the
    members of ``geometry`` (the vehicle's ``[geometry]``; None: no members, nothing
    corrected), each mirror row the mirror of its source's."""
    from rovhydro.identify import cross_flow_correct, kind_members

    mirrors = {r.id: r.mirror_of for r in records if r.mirror_of is not None}
    members = kind_members(geometry) if geometry is not None else []
    return cross_flow_correct(table, parts_of, members, mirrors)


NUMERICS_JSON = "numerics.json"
# {run label: {part kind: {"X": …, "N": …}}} [N, N·m]: each kind's share of a straight run's load
FORCES_BY_PART_JSON = "forces_by_part.json"


class PartLoads(RootModel[dict[str, dict[str, dict[str, float]]]]):
    """``forces_by_part.json``: per straight CFD run (its label) the load of each kind of
    part, ``{"X": …, …, "N": …}`` [N, N·m]."""

    model_config = ConfigDict(frozen=True)


def write_part_loads(loads: PartLoads, path: Path) -> Path:
    """The one writer of ``forces_by_part.json``."""
    return write_record(path, loads)


def read_part_loads(path: Path) -> PartLoads:
    """The one reader of ``forces_by_part.json`` (ValueError naming the file and a bad key)."""
    return read_record(path, PartLoads)


def runs_table(records) -> ForceTable:
    """Every campaign record as a row (a run without forces blank), with its ``mesh_level``
    and ``status``: what ``rovhydro.identify.cfd_numerics`` reads the grid studies from."""
    return ForceTable(
        nu=np.array([r.nu for r in records], dtype=float).reshape(len(records), 6),
        forces=np.array(
            [[np.nan if f is None else f for f in r.forces] for r in records], dtype=float
        ).reshape(len(records), 6),
        source="cfd",
        run_id=tuple(str(r.id) for r in records),
        extra={
            "mesh_level": tuple(str(r.mesh_level) for r in records),
            "status": tuple(r.status.value for r in records),
        },
    )


def cfd_numerics(records, fid: Fidelity, campaign_dir: Path) -> CfdNumerics:
    """The numerical side of the CFD forces: per direction its grid study and the
    second-speed check of the F = C·U² scaling (``rovhydro.identify.cfd_numerics``, the
    policy's reading of the runs, at the fidelity's speed, directions and level), and the mesh
    audits (each run's ``mesh_audit.json``, ``rovhydro.cfd.read_mesh_audit``). The record of
    ``numerics.json``; the identification reads it."""
    from rovhydro.cfd import AUDIT_JSON, read_mesh_audit
    from rovhydro.identify import cfd_numerics as numerics_of_runs

    check = (fid.check_directions[0], fid.check_speeds_m_s[0]) if fid.check_speeds_m_s else None
    out = numerics_of_runs(
        runs_table(records), fid.directions, fid.speeds_m_s[0], fid.mesh_level, check
    )
    out["audits"] = {}
    label_of = {r.id: r.label for r in records}
    for r in records:
        # a mirrored run has no mesh of its own: the audit of the run it mirrors
        audit = campaign_dir / "runs" / (r.mirror_of or r.id) / AUDIT_JSON
        if audit.is_file():
            data = read_mesh_audit(audit)
            kept = (
                "area_ratio",
                "frontal_ratio",
                "kept_ratio",  # present in the meshed body: what "lost" is judged by
                "inflation_ratio",
                "lost",
                "inflated",
                "surface_level",
                "member_cells",
            )
            out["audits"][r.label] = {
                "status": data.status,
                "thinnest_member_cells": data.thinnest_member_cells,
                "cells": r.cells,
                "threshold": data.threshold,
                "accepted": data.accepted,
                "message": data.message,
                # the kinds the audit's automatic refinement raised (from / to level, ratios)
                "audit_refinement": getattr(data, "audit_refinement", None) or [],
                "kinds": {
                    k: {key: v[key] for key in kept if key in v} for k, v in data.kinds.items()
                },
            }
            if r.mirror_of is not None:
                out["audits"][r.label]["mirror_of"] = label_of.get(r.mirror_of, r.mirror_of)
    # a grid study whose level had a kind raised by the audit's automatic refinement is not
    # one refinement ratio at that kind: named in the study (docs/cfd.md); absent when none,
    # so the record equals the one `identify --numerics-from-runs` reads off an export
    for d, entry in out["grid"].items():
        target = fid.speeds_m_s[0] * np.asarray(direction_vector(d), dtype=float)
        refined = [
            f"{r.label}: "
            + ", ".join(
                f"{s['kind']} {s['from_level']} → {s['to_level']}"
                for s in out["audits"][r.label]["audit_refinement"]
            )
            for r in records
            if r.label in out["audits"]
            and out["audits"][r.label]["audit_refinement"]
            and np.allclose(np.asarray(r.nu[:3], dtype=float), target)
            and not any(r.nu[3:])
        ]
        if refined:
            entry["audit_refined"] = refined
    return CfdNumerics.model_validate(out)


def write_measured_forces(forces_csv: Path, out_dir: Path, source: str | None) -> StageOutput:
    """Measured forces in place of a fidelity's runs: the chosen rows of ``forces_csv``
    (``rovhydro.identify.select_source``: the experiment rows of a mixed table by default)
    → ``forces.csv``."""
    from dataclasses import replace

    from rovhydro.identify import read_force_table, select_source

    table, chosen = select_source(read_force_table(forces_csv), source)
    note = f"rovhydro characterize --forces {Path(forces_csv).name}: {chosen}"
    outputs = _write_forces(replace(table, notes=(*table.notes, note)), out_dir)
    sources = sorted(set(table.source))
    return StageOutput(outputs, {"runs": len(table), "source": "+".join(sources), "chosen": chosen})


def _write_forces(table, out_dir: Path) -> list[str]:
    """``forces.csv`` and its labelled twin ``forces.nc`` (the stage's outputs)."""
    from rovhydro.identify import write_force_table_netcdf

    write_force_table(table, out_dir / FORCES_CSV)
    write_force_table_netcdf(table, out_dir / FORCES_NC)
    return [FORCES_CSV, FORCES_NC]
