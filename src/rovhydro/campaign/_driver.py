"""The campaign driver: plan the runs, resume what did not finish, and store every result.

Layout of a campaign folder ``DIR``::

    DIR/campaign.sqlite        the result store (written only by the driver)
    DIR/driver.lock            host, pid, start time of the running driver
    DIR/surface-<sha>.stl      the surface every run used (its hash is in every run id)
    DIR/runs/<id>/case/        the OpenFOAM case of a run (logs, postProcessing)
    DIR/runs/<id>/lock.json    host, pid, process group, start time of the run's worker
    DIR/runs/<id>/result.json  the worker's result (written atomically)
    DIR/meshes/<key>/polyMesh  a mesh shared by the oblique runs of one plane (complete
                               entries only; kept across resumes)

On start the driver skips finished runs (converged / not-converged; with ``retry_failed``
also the other final statuses are rerun; a ``mesh-lost-geometry`` run whose stored audit
passes the template's ``audit_min_ratio`` — a lower threshold given as an override — is
rerun too, and so is one refused before the audit's automatic refinement existed when it is
on), and for every other run kills its stale process
group and whatever still works in its folder, wipes the folder and runs it again.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from rovhydro.cfd import RunSpec, RunStatus, audit_passes
from rovhydro.spec import FORCES

from ._cfd_adapter import RunTask
from ._executors import LocalExecutor, RunOne
from ._identity import (
    identity_record,
    openfoam_version,
    ranks_of,
    run_id,
    surface_hash,
    without_ranks,
)
from ._lock import acquire_driver_lock, release_driver_lock, wipe_run
from ._matrix import CampaignRun, mirror_forces, mirror_pairs, shared_mesh_groups
from ._store import STORE_NAME, ResultStore
from ._worker import run_in_process_group

MESH_STORE_NAME = "meshes"  # DIR/meshes: the meshes shared by the oblique runs of a plane
WORK_SURFACE = "surface-work.stl"  # a surface written only to be planned (then removed)


@dataclass(frozen=True)
class PlannedRun:
    """A run with its content-hash id; ``mirror_of`` is the id of the run it mirrors."""

    id: str
    run: CampaignRun
    identity: dict
    mirror_of: str | None = None
    shared_directions: tuple | None = None  # the flow directions sharing its mesh


@dataclass(frozen=True)
class CampaignPlan:
    """The runs of one campaign folder and the settings they share."""

    directory: Path
    stl_path: Path
    template: RunSpec
    runs: tuple[PlannedRun, ...]
    symmetric: bool
    timeout_s: float | None = None
    poll_s: float = 1.0

    @property
    def store_path(self) -> Path:
        return self.directory / STORE_NAME

    def run_dir(self, rid: str) -> Path:
        return self.directory / "runs" / rid

    def task(self, planned: PlannedRun) -> RunTask:
        return RunTask(
            planned.id,
            planned.run,
            self.template,
            str(self.stl_path),
            str(self.run_dir(planned.id)),
            self.timeout_s,
            self.poll_s,
            planned.shared_directions,
            str(self.mesh_store) if planned.shared_directions else None,
        )

    @property
    def mesh_store(self) -> Path:
        """The meshes shared by the oblique runs of a plane (``rovhydro.cfd.run_case``)."""
        return self.directory / MESH_STORE_NAME


@contextmanager
def _surface_file(
    directory: Path, surface: str | Path | Callable[[Path], object]
) -> Iterator[str | Path]:
    """The STL to plan on: ``surface`` itself, or the file the callable ``surface`` writes to
    ``directory/surface-work.stl``, removed once read (the plan keeps its own hashed copy)."""
    if not callable(surface):
        yield surface
        return
    directory.mkdir(parents=True, exist_ok=True)
    work = directory / WORK_SURFACE
    surface(work)
    try:
        yield work
    finally:
        work.unlink(missing_ok=True)


def plan_campaign(
    directory: str | Path,
    stl_path: str | Path | Callable[[Path], object],
    runs: Sequence[CampaignRun],
    template: RunSpec,
    *,
    mirror: bool = True,
    timeout_s: float | None = None,
    poll_s: float = 1.0,
    openfoam: str | None = None,
    share_meshes: bool = True,
) -> CampaignPlan:
    """Give every run its id and decide the port/starboard mirror pairs.

    ``stl_path`` is an STL path, or a callable that writes the surface to the path it is
    given (``directory/surface-work.stl``, removed once the plan has its hashed copy).

    With ``share_meshes`` the computed oblique runs of one plane (one mesh level, one speed)
    share one mesh with the inflow turned (:func:`shared_mesh_groups`), and so do the arm
    runs of one speed (:func:`rovhydro.campaign._rotation.arm_mesh_groups`): it is made by
    the first of them and kept in ``DIR/meshes``.

    ``template`` holds the settings shared by every run (fluid, reference point = CG,
    turbulence, walls, domain, stopping rule, ``n_procs``); its velocity is replaced per run.
    Mirroring (``mirror=True``) is used only if the surface is symmetric about its x–z plane
    and the reference point lies on it.
    """
    directory = Path(directory)
    with _surface_file(directory, stl_path) as given:
        if not runs:
            raise ValueError("the matrix holds no runs; give --matrix and its values")
        sha = surface_hash(given)
        directory.mkdir(parents=True, exist_ok=True)
        local_stl = directory / f"surface-{sha[:12]}.stl"
        if not local_stl.exists():
            shutil.copyfile(given, local_stl)
    from rovhydro.geometry import read_stl, surface_is_symmetric

    surface = read_stl(local_stl)
    if template.refine_kind:  # a kind the surface lacks: refused here, not in every run
        from rovhydro.cfd import stl_solids, surface_kinds

        kinds = surface_kinds(stl_solids(local_stl))  # walls and perforated plates' regions
        unknown = sorted(set(dict(template.refine_kind)) - set(kinds))
        if unknown:
            raise ValueError(
                f"--refine-kind {', '.join(unknown)}: the surface has no such kind; its kinds "
                f"are {', '.join(kinds) or '(none)'}"
            )
    symmetric = mirror and surface_is_symmetric(surface.vertices, surface.faces)
    openfoam = openfoam or openfoam_version()
    pairs = mirror_pairs(runs, symmetric, template.reference_point_m)
    computed = [i for i in range(len(runs)) if i not in pairs]
    shared = shared_mesh_groups(runs, computed) if share_meshes else {}
    if share_meshes:  # the arm runs of one speed: one mesh (issue 23 item 6)
        from ._rotation import arm_mesh_groups

        shared |= arm_mesh_groups(runs, computed, template.reference_point_m, surface.vertices)
    shared |= {i: shared[j] for i, j in pairs.items() if j in shared}  # a mirror: its source's
    from rovhydro.cfd import has_porous_plates

    porous = has_porous_plates(local_stl)  # a pure rotation is then an SRF case
    identities = [
        identity_record(sha, run, template, openfoam, shared.get(i), porous)
        for i, run in enumerate(runs)
    ]
    ids = [run_id(identity) for identity in identities]
    planned = tuple(
        PlannedRun(ids[i], run, identities[i], ids[pairs[i]] if i in pairs else None, shared.get(i))
        for i, run in enumerate(runs)
    )
    return CampaignPlan(directory, local_stl, template, planned, symmetric, timeout_s, poll_s)


@dataclass
class CampaignProgress:
    """Counts of a campaign as it runs (for a progress bar)."""

    total: int
    done: int = 0
    failed: int = 0
    running: int = 0
    skipped: int = 0
    log: list[str] = field(default_factory=list)

    @property
    def remaining(self) -> int:
        return self.total - self.done - self.failed


def _needs_run(
    status: RunStatus,
    retry_failed: bool,
    audit: dict | None = None,
    threshold: float = 1.0,
    auto_refine: bool = False,
) -> bool:
    """Whether a stored run is run (again): not finished, or failed and ``retry_failed``, or
    refused by the mesh audit (``audit``, as stored) at a threshold above ``threshold``, the
    one in force now, which accepts the same mesh, or refused by an audit written before the
    automatic refinement (no ``audit_refinement``) when ``auto_refine`` is on now (the same
    id: ``RunSpec.auto_refine`` True is its default, absent from the identity)."""
    if status.has_forces:
        return False
    if status is RunStatus.MESH_LOST_GEOMETRY and audit:
        if audit_passes(audit, threshold):
            return True
        if auto_refine and "audit_refinement" not in audit:
            return True
    return not status.is_final or retry_failed


def _stored_audit(store: ResultStore, rid: str, status: RunStatus) -> dict | None:
    if status is not RunStatus.MESH_LOST_GEOMETRY:
        return None
    return (store.result_of(rid) or {}).get("mesh_audit")


def run_campaign(
    plan: CampaignPlan,
    executor=None,
    *,
    retry_failed: bool = False,
    run_one: RunOne = run_in_process_group,
    on_progress: Callable[[CampaignProgress], None] | None = None,
) -> CampaignProgress:
    """Run (or resume) the campaign of ``plan``; returns the final counts.

    ``executor`` is a :class:`LocalExecutor` (default: one job) or a ``DaskExecutor``;
    ``run_one`` is the callable that executes one :class:`RunTask` and returns its plain
    result (default: in its own process group through ``rovhydro.cfd``).
    """
    executor = executor or LocalExecutor()
    lock = acquire_driver_lock(plan.directory)
    try:
        with ResultStore(plan.store_path) as store:
            store.add_runs([(p.id, p.run, p.identity, p.mirror_of) for p in plan.runs])
            by_id = {p.id: p for p in plan.runs}
            mirrors_of: dict[str, list[str]] = {}
            for p in plan.runs:
                if p.mirror_of is not None:
                    mirrors_of.setdefault(p.mirror_of, []).append(p.id)
            stored = {r.id: r for r in store.records(by_id)}
            reused = _reuse_other_ranks(store, stored, plan.runs)
            _fill_mirrors(store, stored, mirrors_of)
            threshold = plan.template.audit_min_ratio
            todo = [
                p
                for p in plan.runs
                if p.mirror_of is None
                and _needs_run(
                    stored[p.id].status,
                    retry_failed,
                    _stored_audit(store, p.id, stored[p.id].status),
                    threshold,
                    plan.template.auto_refine,
                )
            ]
            todo = _mesh_order(todo)
            progress = CampaignProgress(total=len(plan.runs))
            if reused:
                progress.log.append(
                    f"{reused} finished runs reused from the same cases on another number of "
                    "ranks (a run's identity holds its ranks; the answers differ at round-off)"
                )
            pending = {p.id for p in todo}
            for p in plan.runs:
                if p.id in pending or p.mirror_of in pending:
                    continue  # counted when it (or the run it mirrors) finishes
                status = stored[p.id].status
                progress.done += status.has_forces
                progress.failed += status.is_final and not status.has_forces
                progress.skipped += 1
            for p in todo:
                wipe_run(plan.run_dir(p.id))
                store.mark(p.id, RunStatus.QUEUED)
            if on_progress:
                on_progress(progress)
            for event in executor.map_runs([plan.task(p) for p in todo], run_one):
                rid = event.task.run_id
                if event.kind == "started":
                    store.mark(rid, RunStatus.RUNNING, started=True)
                    progress.running += 1
                else:
                    result = event.result
                    mirrors = [(m, _mirrored_result(result, rid)) for m in mirrors_of.get(rid, [])]
                    store.record_result(rid, result, mirrors)
                    progress.running = max(progress.running - 1, 0)
                    ok = RunStatus(result["status"]).has_forces
                    progress.done += ok * (1 + len(mirrors))
                    progress.failed += (not ok) * (1 + len(mirrors))
                    progress.log.append(
                        f"{by_id[rid].run.label}: {result['status']} "
                        f"{result.get('message', '')}".strip()
                    )
                if on_progress:
                    on_progress(progress)
            return progress
    finally:
        release_driver_lock(lock)


def _mesh_order(todo: list[PlannedRun]) -> list[PlannedRun]:
    """The runs in the order they start: the first run of each shared-mesh group, the runs
    with their own mesh at the finest level (rotations, the longest, first), the rest of the
    groups, then the coarser levels — so that a run of a group rarely waits for the group's
    mesh while another core is busy making it, and the campaign ends on short runs (a long
    last run would leave the other core idle)."""
    first: list[PlannedRun] = []
    own: list[PlannedRun] = []
    rest: list[PlannedRun] = []
    seen: set = set()
    for p in todo:
        if p.shared_directions is None:
            own.append(p)
        elif p.shared_directions in seen:
            rest.append(p)
        else:
            seen.add(p.shared_directions)
            first.append(p)
    own.sort(key=lambda p: (-p.run.mesh_level, not p.run.rotates))  # stable: else as planned
    finest = max((p.run.mesh_level for p in todo), default=0)
    heavy = [p for p in own if p.run.mesh_level == finest]
    light = [p for p in own if p.run.mesh_level != finest]
    return first + heavy + rest + light


def _mirrored_result(result: dict, source_id: str) -> dict:
    """The result of the mirror image of a run: X, Z, M kept; Y, K, N negated."""
    out = dict(result)
    if result.get("forces") is not None:
        out["forces"] = mirror_forces(result["forces"]).tolist()
    if result.get("forces_by_part"):
        out["forces_by_part"] = {
            part: {
                f"{f}{suffix}": value
                for suffix in ("", "_pressure")
                if all(f"{f}{suffix}" in loads for f in FORCES)
                for f, value in zip(
                    FORCES,
                    mirror_forces([loads[f"{f}{suffix}"] for f in FORCES]).tolist(),
                    strict=True,
                )
            }
            for part, loads in result["forces_by_part"].items()
        }
    out["message"] = f"mirror image of run {source_id} (X Z M kept, Y K N negated)"
    return out


def _reuse_other_ranks(store: ResultStore, stored: dict, runs: Sequence[PlannedRun]) -> int:
    """Give each planned run without forces the result of a finished run of the same case on
    another number of ranks (:func:`without_ranks`), so that a campaign resumed with other
    ``--jobs``/``--np`` redoes nothing it finished; its message names the run it came from.
    Returns the number of runs so filled."""
    finished: dict[str, tuple[str, int | None]] = {}  # key → (run id, its ranks)
    for record in store.records():
        if record.has_forces and record.id not in stored:
            key = without_ranks(record.identity)
            finished.setdefault(key, (record.id, ranks_of(record.identity)))
    if not finished:
        return 0
    filled = []
    for p in runs:
        if p.mirror_of is not None or stored[p.id].has_forces:
            continue
        found = finished.get(without_ranks(p.identity))
        if found is None:
            continue
        source, ranks = found
        result = store.result_of(source)
        if result is None:
            continue
        result = result | {"message": f"{result.get('message', '')} (reused from run {source}, "
                                      f"the same case on {ranks} ranks)".strip()}  # fmt: skip
        filled.append((p.id, result))
    if filled:
        store.record_results(filled)
        for rid, _ in filled:
            stored[rid] = store.record(rid)
    return len(filled)


def _fill_mirrors(store: ResultStore, stored: dict, mirrors_of: dict[str, list[str]]) -> None:
    """Mirror rows whose source finished earlier (e.g. mirroring added on a resume)."""
    for source, mirror_ids in mirrors_of.items():
        record = stored[source]
        if not record.status.is_final:
            continue
        missing = [m for m in mirror_ids if not stored[m].status.is_final]
        if missing:
            # the source row was written from this result, so the mirror is exact
            result = store.result_of(source)
            if result is None:  # final rows always hold their result; nothing to mirror
                continue
            mirrored = _mirrored_result(result, source)
            store.record_results([(m, mirrored) for m in missing])
            for m in missing:
                stored[m] = store.record(m)
