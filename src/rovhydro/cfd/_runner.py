"""Running a written case: meshing, solving (serial or MPI), monitoring, and its final status.

One code path for every case: the steps in ``rovhydro-case.json`` (blockMesh, snappy …), then
``checkMesh``, ``decomposePar`` for N > 1 ranks (``hierarchical``), and the solver, serial or
``mpirun --allow-run-as-root -np N <solver> -parallel``. The solver stops itself the
iteration the stopping rule holds: the case's ``runTimeControl`` objects
(:func:`rovhydro.cfd._dicts.stopping_functions`) compute the rule's change of the moving
average of every load, and the runner writes in the one thing they cannot compute, the rule's
scale (the run's largest load), each time it moves out of a band :data:`STOP_MARGIN` below the
current one. While the solver runs, the force history is read every ``poll_s``: NaN or
exploding forces end it as ``diverged``; the rule is judged on the history (the status and
the iteration it first held, ``rule_held_at``), and if the solver has not stopped
:data:`STOP_FALLBACK_ITERATIONS` after that (a threshold written too late), ``stopAt writeNow``
is written to the controlDict as before. Every tool's output goes to ``log.<tool>`` in the
case; a failure keeps its tail.

After ``checkMesh`` a snapped body case is audited (``rovhydro.cfd._audit``); a mesh the
audit refuses is meshed again with each flagged kind one snappy level up, at most
``AUTO_REFINE_LEVELS`` (:func:`_mesh_audited`; ``RunSpec.auto_refine``), before the run is
refused as ``mesh-lost-geometry``.

With a mesh store (``run_case(..., mesh_store=DIR)``) the meshing steps run once per set of
identical meshing inputs (:func:`mesh_key`: the meshing dictionaries and surfaces): the first
run meshes under a file lock and keeps ``constant/polyMesh`` in ``DIR/<key>/``; every later run
with the same key copies it (the oblique runs of one plane, whose cases are written with
``shared_directions``). An interrupted meshing leaves no entry, so a resumed campaign meshes
again. A run on a stored mesh also starts warm: from the fields of the finished run on that
mesh whose freestream is nearest its own, if within :data:`WARM_START_MAX_DEG`
(``mapFields -consistent``, the velocity turned by the angle between the two streams), and a
converged run registers its solution there.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._case_record import CaseRecord, read_case_record
from ._dicts import STOP_RULE
from ._forces import (
    ForceHistory,
    ForceStatistics,
    first_settled,
    force_scales,
    is_converged,
    is_diverging,
    read_force_breakdown,
    read_forces,
    window_statistics,
)
from ._openfoam import openfoam_environment
from ._spec import StoppingRule
from ._status import RunStatus

LOG_TAIL_LINES = 40
# a trapped floating-point exception (its stack trace), or a NaN residual in the time loop
_FPE_TRACE = "sigFpe::sigHandler"
_NAN_RESIDUAL = re.compile(r"residual\s*=\s*-?nan\b", re.I)


@dataclass
class RunResult:
    """What a run produced: status, message, mesh counts, forces and timings."""

    case_dir: str
    status: RunStatus
    message: str = ""
    mesh: dict = field(default_factory=dict)
    iterations: int = 0
    statistics: ForceStatistics | None = None
    y_plus: dict | None = None
    log_tail: str = ""
    timings_s: dict = field(default_factory=dict)
    history: ForceHistory | None = field(default=None, repr=False)
    mesh_audit: dict | None = None
    warm_start_from: str | None = None  # the case whose solution started this run
    forces_by_part: dict[str, dict[str, float]] = field(default_factory=dict)
    # the iteration at which the stopping rule first held (None: never), and what ended the
    # solver: STOPPED_BY_RULE (itself, on the rule), STOPPED_BY_RESIDUALS, STOPPED_BY_REQUEST
    # (the runner's stopAt writeNow) or STOPPED_AT_END (its iteration limit)
    rule_held_at: int | None = None
    stopped_by: str | None = None
    # the mesh audit's automatic refinement (RunSpec.auto_refine): one entry per kind raised,
    # {"kind", "round", "from_level", "to_level", "ratios_before", "ratios_after",
    # "verdict_before", "verdict_after"} (docs/cfd.md "Automatic refinement"); [] when none
    audit_refinement: list[dict] = field(default_factory=list)
    # why the case was meshed again without wall layers (None: its layers were kept): a
    # layered mesh checkMesh refused for negative cells (snappy's layer addition leaves them
    # where it cannot fix its illegal faces), meshed once more with ``addLayers false``
    layers_dropped: str | None = None

    @property
    def cells(self) -> int | None:
        return self.mesh.get("cells")

    def as_dict(self) -> dict:
        return {
            "case_dir": self.case_dir,
            "status": self.status.value,
            "message": self.message,
            "mesh": self.mesh,
            "iterations": self.iterations,
            "forces": None if self.statistics is None else self.statistics.as_dict(),
            "y_plus": self.y_plus,
            "timings_s": self.timings_s,
            "log_tail": self.log_tail,
            "mesh_audit": self.mesh_audit,
            "warm_start_from": self.warm_start_from,
            "forces_by_part": self.forces_by_part,
            "rule_held_at": self.rule_held_at,
            "stopped_by": self.stopped_by,
            "audit_refinement": self.audit_refinement,
            "layers_dropped": self.layers_dropped,
        }


class _Failure(Exception):
    def __init__(self, status: RunStatus, message: str, log: Path | None):
        super().__init__(message)
        self.status, self.message = status, message
        self.tail = log_tail(log) if log is not None and log.exists() else ""


def log_tail(log: Path, lines: int = LOG_TAIL_LINES) -> str:
    """The last ``lines`` lines of a log file."""
    text = log.read_text(encoding="utf-8", errors="replace").splitlines()
    return "\n".join(text[-lines:])


def _kill(process: subprocess.Popen) -> None:
    try:
        os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=5)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait()


def _tool(
    case: Path,
    args: list[str],
    log_name: str,
    env: dict,
    deadline: float,
    poll_s: float,
    monitor: Callable[[], bool] | None = None,
) -> tuple[int, Path]:
    """Run one tool in ``case`` with output to ``log.<log_name>``; return (exit code, log)."""
    log = case / f"log.{log_name}"
    env = env | {"PWD": str(case.resolve())}
    with log.open("w", encoding="utf-8") as out:
        process = subprocess.Popen(
            args, cwd=case, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True
        )
        try:
            while process.poll() is None:
                if time.monotonic() > deadline:
                    _kill(process)
                    raise _Failure(
                        RunStatus.TIMED_OUT, f"{log_name}: wall-clock limit reached", log
                    )
                if monitor is not None and monitor():
                    _kill(process)
                    raise _Failure(
                        RunStatus.DIVERGED, f"{log_name}: forces diverged (NaN or exploding)", log
                    )
                time.sleep(poll_s)
        except BaseException:
            if process.poll() is None:
                _kill(process)
            raise
    return process.returncode, log


_COUNT = re.compile(r"^\s{4}([a-z][a-z ]*?):\s+(\d+)\s*$", re.M)
_PATCH = re.compile(r"^\s+(\S+)\s+(\d+)\s+(\d+)\s+(ok|multiply|\S+)", re.M)


def parse_check_mesh(text: str) -> dict:
    """Counts and checks from a ``checkMesh`` log: cells, faces, points, cell types, patches."""
    counts = {k.replace(" ", "_"): int(v) for k, v in _COUNT.findall(text)}
    out: dict = {k: counts[k] for k in counts}
    patches = {}
    if "Checking patch topology" in text:
        block = text.split("Checking patch topology", 1)[1].split("Checking geometry", 1)[0]
        patches = {m[0]: int(m[1]) for m in _PATCH.findall(block) if m[0] != "Patch"}
    out["patch_faces"] = patches
    if m := re.search(r"Max non-orthogonality = ([\d.eE+-]+)", text):
        out["max_non_orthogonality"] = float(m[1])
    if m := re.search(r"Max skewness = ([\d.eE+-]+)", text):
        out["max_skewness"] = float(m[1])
    out["cell_zones"] = _cell_zones(text)
    m = re.search(r"Failed (\d+) mesh checks", text)
    out["failed_checks"] = int(m[1]) if m else 0
    out["negative_volumes"] = bool(re.search(r"negative (cell )?volume", text, re.I))
    return out


_ZONE_ROW = re.compile(r"^\s+(\S+)\s+(\d+)\s+(\d+)\s+([-+\d.eE]+)\s+\(", re.M)


def _cell_zones(text: str) -> dict[str, dict[str, float]]:
    """Cells and volume [m³] of each cellZone from checkMesh's "Checking basic cellZone
    addressing" table (v1912: ``CellZone Cells Points Volume BoundingBox``)."""
    if "Checking basic cellZone addressing" not in text:
        return {}
    block = text.split("Checking basic cellZone addressing", 1)[1].split("\n\n", 1)[0]
    return {
        m[0]: {"cells": int(m[1]), "volume_m3": float(m[3])}
        for m in _ZONE_ROW.findall(block)
        if m[0] != "CellZone"
    }


def read_y_plus(case: Path, wall_faces: dict[str, int]) -> dict | None:
    """min / mean / max y+ over the wall patches at the last time written by ``yPlus``."""
    files = sorted((case / "postProcessing" / "yPlus").glob("*/yPlus.dat"))
    rows: list[tuple[float, str, float, float, float]] = []
    for f in files:
        for line in f.read_text(encoding="utf-8").splitlines():
            parts = line.split()
            if parts and not line.startswith("#") and parts[1] in wall_faces:
                lo, mean, hi = (float(v) for v in parts[2:5])
                rows.append((float(parts[0]), parts[1], lo, mean, hi))
    if not rows:
        return None
    last = max(r[0] for r in rows)
    rows = [r for r in rows if r[0] == last]
    weights = [max(wall_faces[r[1]], 1) for r in rows]
    mean = sum(w * r[4] for w, r in zip(weights, rows, strict=True)) / sum(weights)
    return {"min": min(r[2] for r in rows), "mean": mean, "max": max(r[3] for r in rows)}


# OpenFOAM takes a file as modified only when its time stamp moved by more than
# ``fileModificationSkew`` (10 s in v1912's etc/controlDict) past the stamp it last read, so a
# change written within 10 s of the last would go unnoticed: every rewrite of the controlDict
# stamps it this much later than the one before, from a stamp dated back before the solver
# starts (a fast run would otherwise see none of them)
_SKEW_STEP_S = 11.0
_DATED_BACK_S = 600.0
# the scale written into the solver's rule: between 2·STOP_MARGIN and STOP_MARGIN/2 below the
# run's current one at the runner's last look, so that the solver's test is not looser than
# the rule's (it would stop before the rule holds) unless S fell by more than that since, and
# at most a few per cent stricter
STOP_MARGIN = 0.02
# iterations the solver may run on after the rule held before the runner asks it to stop
STOP_FALLBACK_ITERATIONS = 10
STOPPED_BY_RULE = "solver: stopping rule"
STOPPED_BY_RESIDUALS = "solver: residuals"
STOPPED_BY_REQUEST = "runner: stopAt writeNow"
STOPPED_AT_END = "iteration limit"


class _ControlDict:
    """The case's controlDict, rewritten while the solver runs (see _SKEW_STEP_S)."""

    def __init__(self, case: Path):
        self.path = case / "system" / "controlDict"
        self.stamp = time.time() - _DATED_BACK_S
        os.utime(self.path, (self.stamp, self.stamp))

    def rewrite(self, change: Callable[[str], str]) -> None:
        text = change(self.path.read_text(encoding="utf-8"))
        tmp = self.path.with_name(".controlDict.tmp")
        tmp.write_text(text, encoding="utf-8")
        self.stamp += _SKEW_STEP_S
        os.utime(tmp, (self.stamp, self.stamp))
        tmp.replace(self.path)  # whole: the solver never reads half a file

    def request_stop(self) -> None:
        self.rewrite(lambda text: re.sub(r"^stopAt\s+\w+;", "stopAt writeNow;", text, flags=re.M))

    def set_stop_tolerance(self, tolerance: float) -> None:
        """The absolute tolerance of the solver's stopping condition (``STOP_RULE``)."""
        pattern = re.compile(rf"(^\s*{STOP_RULE}\s*\{{.*?\btolerance\s+)[^;]+;", re.S | re.M)

        def change(text: str) -> str:
            new, n = pattern.subn(lambda m: f"{m[1]}{tolerance:.9g};", text, count=1)
            if n != 1:
                raise ValueError(f"{self.path}: no {STOP_RULE} tolerance to set")
            return new

        self.rewrite(change)


def stop_tolerance(history: ForceHistory, rule: StoppingRule, reference_length_m: float) -> float:
    """The solver's stopping tolerance for the rule's scale S of ``history`` (its last window):
    its condition holds when every |change of the moving average| / (2W) ≤ this."""
    scale = float(force_scales(history.total[-rule.window :].mean(axis=0), reference_length_m)[0])
    return rule.tolerance * scale / (2 * rule.window)


def _stopped_by(log_text: str, requested: bool) -> str:
    if "settled condition satisfied" in log_text:
        return STOPPED_BY_RULE
    if requested:
        return STOPPED_BY_REQUEST
    if "Converged condition satisfied" in log_text:
        return STOPPED_BY_RESIDUALS
    return STOPPED_AT_END


def _mesh(case: Path, record: CaseRecord, env: dict, deadline: float, poll_s: float) -> None:
    """Run the case's meshing steps (blockMesh, snappy …); a failure is ``mesh-failed``."""
    for step in record.steps:
        args = step.split()
        code, log = _tool(case, args, args[0], env, deadline, poll_s)
        text = log.read_text(encoding="utf-8", errors="replace")
        if code != 0 or "FOAM FATAL" in text:
            raise _Failure(RunStatus.MESH_FAILED, f"{args[0]} failed (exit {code})", log)


# the files that make the mesh: two cases with the same bytes here get the same mesh
_MESH_INPUTS = (
    "system/blockMeshDict",
    "system/surfaceFeatureExtractDict",
    "system/snappyHexMeshDict",
    "system/topoSetDict",
)


def mesh_key(case_dir: str | Path) -> str:
    """SHA-256 (16 hex digits) of a written case's meshing inputs: its meshing steps, the
    dictionaries they read and the surfaces in ``constant/triSurface``."""
    case = Path(case_dir)
    digest = hashlib.sha256(json.dumps(read_case_record(case).steps).encode())
    files = [case / rel for rel in _MESH_INPUTS]
    files += sorted((case / "constant" / "triSurface").glob("*.stl"))  # not the .eMesh made
    for f in files:
        if f.is_file():
            digest.update(f.relative_to(case).as_posix().encode() + b"\0" + f.read_bytes())
    return digest.hexdigest()[:16]


def _log_store(case: Path, line: str) -> None:
    """A line of ``log.meshStore`` (appended: an automatic refinement meshes again)."""
    with (case / "log.meshStore").open("a", encoding="utf-8") as log:
        log.write(line + "\n")


def _mesh_with_store(
    case: Path, record: CaseRecord, store: Path, env: dict, deadline: float, poll_s: float
) -> tuple[str, bool]:
    """Mesh the case, or copy its mesh from ``store``; returns (key, reused)."""
    key = mesh_key(case)
    store.mkdir(parents=True, exist_ok=True)
    entry = store / key
    with (store / f"{key}.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # a second run of the group waits for the first
        if (entry / "polyMesh").is_dir():
            shutil.rmtree(case / "constant" / "polyMesh", ignore_errors=True)
            shutil.copytree(entry / "polyMesh", case / "constant" / "polyMesh")
            _log_store(case, f"mesh {key} copied from {entry}")
            return key, True
        _mesh(case, record, env, deadline, poll_s)
        staging = store / f"{key}.partial-{os.getpid()}"
        shutil.rmtree(staging, ignore_errors=True)
        shutil.copytree(case / "constant" / "polyMesh", staging / "polyMesh")
        for log in case.glob("log.*"):
            shutil.copyfile(log, staging / log.name)
        try:
            staging.rename(entry)  # complete entries only: a killed run leaves a partial one
        except OSError:  # another host made the same mesh meanwhile (no shared lock there)
            shutil.rmtree(staging, ignore_errors=True)
        _log_store(case, f"mesh {key} made here and stored in {entry}")
        return key, False


SOLVED = "solved"  # in a mesh store entry: one JSON per finished run on that mesh
# a warm start from a stream turned further than this costs iterations instead of saving
# them (the seed-001 box at level 0: 10° apart 67 against 75 iterations cold, 40° apart
# 100 against 75; docs/campaign.md "Warm starts")
WARM_START_MAX_DEG = 15.0
# an arm run (u with r or q) on its group's shared mesh starts cold: started from the
# neighbouring rate (same stream −V, no turn), the 0.2 m cube at r′ = 0.2 took 111 iterations
# against 91 cold and settled in another state (X −29.4 against −28.3 N, Y 4.60 against
# 3.92 N; its own mesh: −28.0, 3.95 N) — tests/cfd/test_cfd_arm_shared_mesh.py


def _latest_time(case: Path) -> str | None:
    """The latest written time folder after 0 of a (serial) case, or None."""
    times = []
    for d in case.iterdir() if case.is_dir() else ():
        try:
            value = float(d.name)
        except ValueError:
            continue
        if d.is_dir() and value > 0 and (d / "U").is_file():
            times.append((value, d.name))
    return max(times)[1] if times else None


def _turn(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation matrix that turns unit vector ``a`` onto unit vector ``b`` (Rodrigues)."""
    axis, c = np.cross(a, b), float(a @ b)
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        if c > 0:
            return np.eye(3)
        # opposite: half a turn about any axis normal to a
        normal = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        normal /= np.linalg.norm(normal)
        return 2.0 * np.outer(normal, normal) - np.eye(3)
    k = axis / s
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * cross + (1 - c) * cross @ cross


def _warm_start(
    case: Path, record: CaseRecord, entry: Path, env: dict, deadline: float, poll_s: float
) -> str | None:
    """Start ``case`` from the nearest finished solution on its mesh within
    :data:`WARM_START_MAX_DEG` of its stream; that case, or None."""
    if record.rotation is not None:
        return None  # a rotating run: no warm start (measured above)
    own = np.asarray(record.spec["freestream"], dtype=float)
    own /= np.linalg.norm(own)
    best: tuple[float, Path, np.ndarray] | None = None
    for f in sorted((entry / SOLVED).glob("*.json")):
        info = json.loads(f.read_text(encoding="utf-8"))
        source = Path(info["case"])
        if source.resolve() == case.resolve() or _latest_time(source) is None:
            continue
        stream = np.asarray(info["freestream"], dtype=float)
        stream /= np.linalg.norm(stream)
        angle = float(np.arccos(np.clip(stream @ own, -1.0, 1.0)))
        if angle > np.radians(WARM_START_MAX_DEG):
            continue
        if best is None or angle < best[0]:
            best = (angle, source, stream)
    if best is None:
        return None
    _, source, stream = best
    backup = case / "0.cold"
    shutil.rmtree(backup, ignore_errors=True)
    shutil.copytree(case / "0", backup)
    args = ["mapFields", str(source.resolve()), "-consistent", "-sourceTime", "latestTime"]
    code, log = _tool(case, args, "mapFields", env, deadline, poll_s)
    text = log.read_text(encoding="utf-8", errors="replace")
    try:
        if code != 0 or "FOAM FATAL" in text:
            raise RuntimeError(f"mapFields exit {code}")
        from foamlib import FoamFieldFile

        velocity = FoamFieldFile(case / "0" / "U")
        values = np.asarray(velocity.internal_field, dtype=float)
        velocity.internal_field = values @ _turn(stream, own).T
    except Exception:  # noqa: BLE001 — a failed warm start is a cold start, never a failure
        shutil.rmtree(case / "0")
        backup.rename(case / "0")
        return None
    shutil.rmtree(backup)
    return str(source)


def _register_solution(case: Path, record: CaseRecord, entry: Path) -> None:
    """Tell later runs on this mesh that ``case`` holds a finished solution."""
    folder = entry / SOLVED
    folder.mkdir(exist_ok=True)
    name = hashlib.sha256(str(case.resolve()).encode()).hexdigest()[:16]
    info = {"case": str(case.resolve()), "freestream": record.spec["freestream"]}
    tmp = folder / f".{name}.tmp"
    tmp.write_text(json.dumps(info), encoding="utf-8")
    tmp.rename(folder / f"{name}.json")


def run_case(
    case_dir: str | Path,
    n_procs: int = 1,
    timeout_s: float | None = None,
    poll_s: float = 1.0,
    mesh_store: str | Path | None = None,
    warm_start: bool = True,
    stop_in_solver: bool = True,
    solve: bool = True,
) -> RunResult:
    """Mesh and solve the case in ``case_dir`` (written by a ``write_*_case`` function).

    ``mesh_store``: a folder of meshes shared by cases with the same meshing inputs
    (:func:`mesh_key`); None: the case meshes itself. ``warm_start`` (with a mesh store and
    one rank): start from the nearest finished solution on the same mesh.
    ``stop_in_solver``: the solver stops itself when the stopping rule holds (False: the path
    before it, a ``stopAt writeNow`` request once the runner sees the rule hold — kept to
    measure the overshoot against). ``solve`` False: stop after the mesh, its audit and the
    audit's automatic refinement (status ``meshing`` when the mesh passed; check a mesh's
    settings without the solve).

    A snapped body case the mesh audit refuses is refined and meshed again
    (:func:`_mesh_audited`) unless its spec has ``auto_refine`` False.

    Returns a :class:`RunResult` whatever happens: its ``status`` is one of
    :class:`RunStatus` and failures keep the log tail of the tool that failed.
    """
    case = Path(case_dir)
    record = read_case_record(case)
    rule = StoppingRule(**record.spec["stopping"])
    length = record.reference_length_m
    scale = record.force_scale
    solver = record.spec["solver"]
    deadline = time.monotonic() + (timeout_s if timeout_s is not None else float("inf"))
    result = RunResult(str(case), RunStatus.MESHING)
    env = openfoam_environment()
    try:
        start = time.monotonic()
        store = None if mesh_store is None else Path(mesh_store)
        record, reused, log = _mesh_audited(case, record, store, env, deadline, poll_s, result)
        result.timings_s["meshing"] = time.monotonic() - start
        _porous_coefficients(case, record, result.mesh_audit)
        if not solve:
            result.message = "meshed, not solved" + _meshing_notes(result)
            return result
        entry = None if reused is None or mesh_store is None else Path(mesh_store) / reused[0]
        if entry is not None and warm_start and n_procs == 1:
            result.warm_start_from = _warm_start(case, record, entry, env, deadline, poll_s)
        if n_procs > 1:
            code, log = _tool(
                case, ["decomposePar", "-force"], "decomposePar", env, deadline, poll_s
            )
            if code != 0:
                raise _Failure(RunStatus.FAILED, f"decomposePar failed (exit {code})", log)
            args = ["mpirun", "--allow-run-as-root", "-np", str(n_procs), solver, "-parallel"]
        else:
            args = [solver]
        result.status = RunStatus.RUNNING
        control = _ControlDict(case)
        # a transient case has no stopping condition inside the solver (_dicts.control_dict)
        in_solver = stop_in_solver and re.search(
            rf"^\s*{STOP_RULE}\s*$", control.path.read_text(encoding="utf-8"), re.M
        )
        start = time.monotonic()
        held: list[int] = []  # the iteration at which the rule first held, once known
        armed: list[float] = []  # the scale last written into the solver's condition
        requested = False

        def monitor() -> bool:
            nonlocal requested
            try:
                history = read_forces(case)  # unscaled: the solver's own numbers
            except (FileNotFoundError, ValueError):
                return False
            if is_diverging(history):
                return True
            if not len(history):
                return False
            tolerance = stop_tolerance(history, rule, length)
            band = (1.0 - 2.0 * STOP_MARGIN, 1.0 - 0.5 * STOP_MARGIN)
            if in_solver and (
                not armed or not band[0] * tolerance <= armed[-1] <= band[1] * tolerance
            ):
                armed.append((1.0 - STOP_MARGIN) * tolerance)
                control.set_stop_tolerance(armed[-1])
            if not held and is_converged(history, rule, length):
                held.append(len(history))
            grace = STOP_FALLBACK_ITERATIONS if in_solver else 0
            if held and not requested and len(history) >= held[0] + grace:
                control.request_stop()  # the solver's own test has not held: stop it
                requested = True
            return False

        code, log = _tool(case, args, solver, env, deadline, poll_s, monitor)
        result.timings_s["solve"] = time.monotonic() - start
        if code != 0:
            text = log.read_text(encoding="utf-8", errors="replace")
            diverged = (
                code == -signal.SIGFPE
                or _FPE_TRACE in text
                or _NAN_RESIDUAL.search(text) is not None
            )
            status = RunStatus.DIVERGED if diverged else RunStatus.FAILED
            raise _Failure(status, f"{solver} stopped with exit {code}", log)
        history = read_forces(case).scaled(scale)
        result.history = history
        result.iterations = len(history)
        if is_diverging(history):
            raise _Failure(RunStatus.DIVERGED, f"{solver}: forces diverged", log)
        result.statistics = window_statistics(history, rule.window)
        since = float(history.iteration[-result.statistics.window])  # the window's first
        result.forces_by_part = read_force_breakdown(case, since, scale)
        if result.iterations:
            result.timings_s["per_iteration"] = result.timings_s["solve"] / result.iterations
        result.y_plus = read_y_plus(case, _wall_faces(result.mesh, record))
        # the rule judged on the whole history: the iteration it first held
        converged_at = result.rule_held_at = first_settled(history, rule, length)
        result.stopped_by = _stopped_by(
            log.read_text(encoding="utf-8", errors="replace"), requested
        )
        if converged_at is not None:
            result.status = RunStatus.CONVERGED
            result.message = (
                f"forces settled within {rule.tolerance:.1%} after {converged_at} iterations"
            )
            if entry is not None and n_procs == 1:
                _register_solution(case, record, entry)
        else:
            result.status = RunStatus.NOT_CONVERGED
            result.message = (
                f"stopping rule not met in {result.iterations} iterations; mean ± "
                f"std over the last {result.statistics.window} reported"
            )
        if result.warm_start_from is not None:
            result.message += f"; started from the solution of {result.warm_start_from}"
        result.message += _meshing_notes(result)
        result.log_tail = log_tail(log, 10)
    except _Failure as failure:
        result.status, result.message, result.log_tail = (
            failure.status,
            failure.message,
            failure.tail,
        )
    return result


def _mesh_checked(
    case: Path, record: CaseRecord, store: Path | None, env: dict, deadline: float, poll_s: float
) -> tuple[dict, tuple[str, bool] | None, Path]:
    """Mesh the case (or copy its mesh from ``store``) and check it: (checkMesh's counts,
    (store key, reused) or None, the checkMesh log)."""
    if store is None:
        _mesh(case, record, env, deadline, poll_s)
        reused = None
    else:
        reused = _mesh_with_store(case, record, store, env, deadline, poll_s)
    _code, log = _tool(case, ["checkMesh"], "checkMesh", env, deadline, poll_s)
    mesh = parse_check_mesh(log.read_text(encoding="utf-8", errors="replace"))
    if reused is not None:
        mesh["store_key"], mesh["reused"] = reused
    _check_mesh_usable(mesh, record, log)
    return mesh, reused, log


def _mesh_audited(
    case: Path,
    record: CaseRecord,
    store: Path | None,
    env: dict,
    deadline: float,
    poll_s: float,
    result: RunResult,
) -> tuple[CaseRecord, tuple[str, bool] | None, Path]:
    """Mesh, check and audit the case; a mesh the audit refuses is refined automatically.

    While the audit refuses a snapped body case and ``rovhydro.cfd.auto_refine_levels`` gives
    kinds to raise (every flagged kind one snappy level, none set by ``--refine-kind``, at most
    ``AUTO_REFINE_LEVELS`` more meshings), the case's meshing dictionaries and
    record are rewritten at the raised levels (``raise_surface_levels``) and it is meshed and
    audited again; else ``mesh-lost-geometry`` with the audit's message. Each raise is an
    entry of ``result.audit_refinement`` (and of ``mesh_audit.json``'s). With a mesh store
    every mesh is stored under the key of the dictionaries that made it (:func:`mesh_key`): a
    refused first mesh under the first key, the refined one under its own, so a run of the
    same case later copies both instead of meshing, and warm starts are looked for among the
    solutions on the final mesh only. A uniform bluff-body mesh (``cells_across``) and a spec
    with ``auto_refine`` False are not refined. Returns (the final record, the final mesh's
    (key, reused), its checkMesh log)."""
    from ._audit import auto_refine_levels, write_audit
    from ._case import raise_surface_levels

    written = dict(record.surface_levels or {})
    auto = bool(record.spec.get("auto_refine", True)) and record.cells_across_requested is None
    steps = result.audit_refinement
    refused = ""  # the audit's message of the mesh the last refinement replaced
    while True:
        try:
            result.mesh, reused, log = _mesh_checked(case, record, store, env, deadline, poll_s)
        except _Failure as failure:
            if result.layers_dropped is None and _negative_cells_in_layers(case, failure):
                result.layers_dropped = _drop_layers(case, failure.message)
                shutil.rmtree(case / "constant" / "polyMesh", ignore_errors=True)
                continue
            if not steps:
                raise
            # the refined mesh is broken (e.g. negative cells where snappy met a finer
            # level): say which refinement made it and what the mesh before it lacked
            failure.message += (
                _refinement_note(steps) + f"; the mesh before it was refused: {refused}; "
                "refine by hand instead (--refine-kind KIND=LEVEL) or accept the coarser "
                "mesh (--audit-min-ratio R with --no-auto-refine)"
            )
            raise
        audit = result.mesh_audit = _audit(case, record, result.mesh)
        if audit is None:
            return record, reused, log
        for step in steps:  # the kinds raised last as the new mesh has them
            if step["ratios_after"] is None:
                entry = audit["kinds"][step["kind"]]
                step["ratios_after"], step["verdict_after"] = _ratios(entry), _verdict(entry)
        audit["audit_refinement"] = steps
        if audit["status"] == "ok":
            write_audit(case, audit)
            return record, reused, log
        if not auto:
            write_audit(case, audit)
            raise _Failure(RunStatus.MESH_LOST_GEOMETRY, audit["message"], log)
        refused = audit["message"]
        meshed = max((step["round"] for step in steps), default=0)
        raised, why = auto_refine_levels(audit, record.spec.get("refine_kind"), written, meshed)
        if not raised:
            audit["audit_refinement_stopped"] = why
            write_audit(case, audit)
            further = "further" if steps else "automatically"
            note = _refinement_note(steps, audit)
            message = audit["message"] + note + f"; not refined {further}: {why}"
            raise _Failure(RunStatus.MESH_LOST_GEOMETRY, message, log)
        for kind, level in raised.items():
            entry = audit["kinds"][kind]
            steps.append(
                {
                    "kind": kind,
                    "round": meshed + 1,  # the how-manieth more meshing raised it
                    "from_level": int(entry["surface_level"]),
                    "to_level": level,
                    "ratios_before": _ratios(entry),
                    "verdict_before": _verdict(entry),
                    "ratios_after": None,
                    "verdict_after": None,
                }
            )
        try:
            raise_surface_levels(case, raised)
        except (OSError, ValueError) as err:  # the case cannot be rewritten: refused as is
            message = audit["message"] + f"; not refined automatically: {err}"
            raise _Failure(RunStatus.MESH_LOST_GEOMETRY, message, log) from err
        record = read_case_record(case)
        shutil.rmtree(case / "constant" / "polyMesh", ignore_errors=True)  # no cell zone left


def _negative_cells_in_layers(case: Path, failure: _Failure) -> bool:
    """Whether checkMesh refused the mesh for negative cells and snappy added wall layers."""
    if (
        failure.status is not RunStatus.MESH_FAILED
        or "negative cell volumes" not in failure.message
    ):
        return False
    snappy = case / "system" / "snappyHexMeshDict"
    return (
        snappy.is_file() and re.search(r"^addLayers\s+true;", snappy.read_text(), re.M) is not None
    )


def _drop_layers(case: Path, why: str) -> str:
    """Switch snappy's wall layers off in the case (``addLayers false``, every other setting
    kept, so the mesh key is that of the same case written without layers) and say why: the
    first cell is then the snapped surface cell, its y+ as the run reports it (the wall
    functions of the steady method hold it; a layer-resolved y+ target does not)."""
    snappy = case / "system" / "snappyHexMeshDict"
    text = snappy.read_text(encoding="utf-8")
    snappy.write_text(re.sub(r"^addLayers\s+true;", "addLayers false;", text, flags=re.M), "utf-8")
    return (
        f"the mesh with wall layers was refused ({why}): meshed again without layers, the "
        "first cell the snapped surface cell (y+ as reported)"
    )


def _ratios(entry: dict) -> dict[str, float]:
    """A kind's ratios of an audit, as an automatic refinement records them: meshed / STL of
    its area and silhouettes (``area``, ``x``, ``y``, ``z``) and, per silhouette, the part
    outside the body's (``added_x`` …, what inflation is judged by) and the part present in the
    meshed body (``kept_area``, ``kept_x`` …, what loss is judged by)."""
    added = entry.get("added_ratio") or {}
    kept = entry.get("kept_ratio") or {}  # present in the meshed body: what loss is judged by
    return {
        "area": entry["area_ratio"],
        **entry["frontal_ratio"],
        **{f"added_{axis}": value for axis, value in added.items()},
        **{f"kept_{name}": value for name, value in kept.items()},
    }


def _verdict(entry: dict) -> str:
    """``ok``, ``lost x, y``, ``inflated z`` or both, of a kind's audit entry."""
    parts = [f"lost {', '.join(entry['lost'])}"] if entry.get("lost") else []
    parts += [f"inflated {', '.join(entry['inflated'])}"] if entry.get("inflated") else []
    return "; ".join(parts) or "ok"


def _meshing_notes(result: RunResult) -> str:
    """What the meshing did beyond the case as written, for a run's message: the audit's
    automatic refinement (:func:`_refinement_note`) and the wall layers dropped."""
    note = _refinement_note(result.audit_refinement, result.mesh_audit)
    return note + ("" if result.layers_dropped is None else f"; {result.layers_dropped}")


def _refinement_note(steps: list[dict], audit: dict | None = None) -> str:
    """``; the mesh audit refined skid from snappy level 4 to 5 (lost x → ok)`` of a run's
    automatic refinement ("" when there was none): a kind raised twice, from the first level
    to the last, and its verdict in the final ``audit`` (a kind that passed after its raise
    can fail again when a neighbour is raised next), or after its last raise."""
    if not steps:
        return ""
    final = {k: _verdict(e) for k, e in (audit or {}).get("kinds", {}).items()}
    first: dict[str, dict] = {}
    last: dict[str, dict] = {}
    for step in steps:
        first.setdefault(step["kind"], step)
        last[step["kind"]] = step
    parts = [
        f"{kind} from snappy level {first[kind]['from_level']} to {last[kind]['to_level']} "
        f"({first[kind]['verdict_before']} → "
        f"{final.get(kind) or last[kind]['verdict_after'] or 'not meshed'})"
        for kind in first
    ]
    return "; the mesh audit refined " + ", ".join(parts) + " (off: --no-auto-refine)"


def _audit(case: Path, record: CaseRecord, mesh: dict) -> dict | None:
    """The mesh audit of a snapped body case (written as ``mesh_audit.json``, its automatic
    refinement empty: ``_mesh_audited`` writes it again with it); None for other cases."""
    if record.surface_cell_m is None or (record.audit_stl is None and not record.porous_zones):
        return None
    stl = record.audit_stl
    from ._audit import audit_mesh, stl_solids, write_audit
    from ._spec import AUDIT_MIN_RATIO

    spec = record.spec
    audit = audit_mesh(
        case,
        None if stl is None else case / stl,
        record.surface_cell_m,
        float(spec.get("audit_min_ratio", AUDIT_MIN_RATIO)),
        surface_levels=record.surface_levels,
        member_cells=spec.get("member_cells"),
        refine_kind=spec.get("refine_kind"),
        porous_zones=record.porous_zones,
        cell_zones=mesh.get("cell_zones"),
        porous_levels=record.porous_levels,
        porous_cell_m=record.porous_cell_m,
        porous_triangles=[
            t for z in record.porous_zones or [] for t in stl_solids(case / z["stl"]).values()
        ],
    )
    audit["cells"] = mesh.get("cells")
    audit["surface_levels"] = record.surface_levels
    audit["audit_refinement"] = []
    audit["audit_refinement_stopped"] = None
    write_audit(case, audit)
    return audit


def _porous_coefficients(case: Path, record: CaseRecord, audit: dict | None) -> None:
    """Rewrite ``system/fvOptions`` with each porous zone's meshed thickness t_zone, the
    audit's ``zone_thickness_m`` (V_zone over the plate's area outside the walls): f_n =
    K / t_zone (``rovhydro.cfd._porous``). The audit has already refused a zone with no cells
    (``zone_verdict``: lost whatever the threshold)."""
    if not record.porous_zones:
        return
    from ._porous import write_fv_options

    zones = (audit or {}).get("porous_zones", {})
    thickness = {
        z["zone"]: float(zones[z["zone"]]["zone_thickness_m"]) for z in record.porous_zones
    }
    write_fv_options(case, record.porous_zones, thickness)


def _wall_faces(mesh: dict, record: CaseRecord) -> dict[str, int]:
    """Face counts of the wall patches (names matching the record's ``wall_patch_regex``)."""
    return {
        p: n
        for p, n in mesh.get("patch_faces", {}).items()
        if re.fullmatch(record.wall_patch_regex, p)
    }


def _check_mesh_usable(mesh: dict, record: CaseRecord, log: Path) -> None:
    """A mesh fails only on negative volumes, no cells, or a body that got no faces."""
    if mesh.get("negative_volumes"):
        raise _Failure(RunStatus.MESH_FAILED, "checkMesh: negative cell volumes", log)
    if not mesh.get("cells"):
        raise _Failure(RunStatus.MESH_FAILED, "checkMesh: the mesh has no cells", log)
    if sum(_wall_faces(mesh, record).values()) == 0 and (record.walls is None or record.walls):
        raise _Failure(
            RunStatus.MESH_FAILED,
            "checkMesh: the body has no faces (was the "
            "locationInMesh inside the body, or the body outside the domain?)",
            log,
        )
