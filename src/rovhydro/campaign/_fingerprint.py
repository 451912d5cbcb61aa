"""The code that makes a run's answer, fingerprinted: a stored result is reused only when the
code that would compute it again is the code that computed it.

Two parts, both hashed into every run id (:func:`rovhydro.campaign.identity_record`):

- :func:`case_writer_fingerprint`: what rovhydro writes for OpenFOAM. Reference cases — a towed
  run, two oblique runs on their shared mesh, a pure rotation (MRF) and two rotating-arm runs
  on their shared mesh of a two-kind surface, and a towed run and a pure rotation (SRF) of a
  surface with a porous perforated plate — are written in a temporary directory by the
  campaign's one case writer (``write_task_case``, which ``run_task`` calls), and every file
  they hold (dictionaries, fields, the surface, helper scripts) is hashed, with the temporary
  directory and the Python interpreter replaced by placeholders. A change to a dictionary, a default, a
  mesh plan or a boundary condition changes it; a refactor that writes the same files does not.
- :func:`rovhydro.cfd.runner_fingerprint`: what ``run_case`` does with a case once written (the
  audit's automatic refinement, the layer fallback, the retries, the force statistics), as the
  hash of those modules' code without docstrings and comments.

The package version is not enough: it stays the same across every change between releases,
so a code change that moved the answer (e.g. the distance shells of the snappy refinement)
would bring back a store's old results under the new code.
"""

from __future__ import annotations

import functools
import hashlib
import sys
import tempfile
from pathlib import Path

from rovhydro.cfd import RunSpec
from rovhydro.spec import Fluid

FINGERPRINT_LENGTH = 16  # hex digits of the SHA-256 kept
_CASE_RECORD = "rovhydro-case.json"  # the case record restates the spec and paths: not hashed
_POROUS_SOLID = "porous:frame:0:beta=0.4"  # rovhydro.cfd._porous solid name, β = 0.4


def _solid(name: str, size, centre) -> list[str]:
    """An axis-aligned box as one named ASCII STL solid (the case surface's own format)."""
    import trimesh

    from rovhydro.cfd._surface import _solid_lines

    box = trimesh.creation.box(size, trimesh.transformations.translation_matrix(centre))
    return _solid_lines(name, box.face_normals, box.triangles)


def _reference_surface(path: Path, porous: bool) -> Path:
    """A 0.6 m bar (kind ``frame``) with a 0.2 m cube (kind ``cuboid``) below it; with ``porous``, a
    perforated plate ahead of them (a porous zone of the frame region)."""
    lines = _solid("frame", (0.6, 0.04, 0.04), (0.0, 0.0, 0.0))
    lines += _solid("cuboid", (0.2, 0.2, 0.2), (0.0, 0.0, 0.2))
    if porous:
        lines += _solid(_POROUS_SOLID, (0.01, 0.3, 0.2), (0.35, 0.0, 0.1))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _reference_tasks(root: Path) -> list:
    """The reference runs as the campaign's tasks, named by their case folder: on the two-kind
    surface a towed run, two oblique runs on their plane's shared mesh, a pure rotation (MRF)
    and two arm runs on their shared mesh; on the surface with a porous plate a towed run and
    a pure rotation (SRF)."""
    from rovhydro.geometry import read_stl

    from ._cfd_adapter import RunTask
    from ._matrix import (
        oblique_horizontal_matrix,
        rotating_arm_matrix,
        rotation_matrix,
        shared_mesh_groups,
        straight_line_matrix,
    )
    from ._rotation import arm_mesh_groups

    walls = _reference_surface(root / "walls.stl", porous=False)
    plates = _reference_surface(root / "plates.stl", porous=True)
    template = RunSpec(
        (1.0, 0.0, 0.0), Fluid.fresh(15.0), reference_point_m=(0.0, 0.0, 0.05), member_cells=1.5
    )
    towed = straight_line_matrix([1.0], ["+x"])
    oblique = oblique_horizontal_matrix([1.0], [-30.0, 30.0])
    rotation = rotation_matrix([30.0], ["z"])
    arm = rotating_arm_matrix([1.0], [15.0, 30.0])
    runs = towed + oblique + rotation + arm
    vertices = read_stl(walls).vertices  # as the campaign's plan reads them
    shared = shared_mesh_groups(runs, range(len(runs)))
    shared |= arm_mesh_groups(runs, range(len(runs)), template.reference_point_m, vertices)
    names = ["towed", "oblique-a", "oblique-b", "rotation", "arm-a", "arm-b"]
    tasks = [
        RunTask("", run, template, str(walls), str(root / name), shared_directions=shared.get(i))
        for i, (name, run) in enumerate(zip(names, runs, strict=True))
    ]
    tasks += [
        RunTask("", run, template, str(plates), str(root / name))
        for name, run in (("towed-porous", towed[0]), ("rotation-porous", rotation[0]))
    ]
    return tasks


def _write_reference_cases(root: Path) -> None:
    from ._cfd_adapter import write_task_case

    for task in _reference_tasks(root):
        write_task_case(task)


def _hash_cases(root: Path) -> str:
    digest = hashlib.sha256()
    placeholders = [(str(root.resolve()), "<case>"), (str(root), "<case>")]
    placeholders.append((sys.executable, "<python>"))
    # every file of every case but its record; the input surfaces (in ``root``) are not the
    # writer's output
    files = sorted(p for p in root.rglob("*") if p.is_file() and p.parent != root)
    for path in files:
        if path.name == _CASE_RECORD:
            continue
        text = path.read_bytes()
        for value, placeholder in placeholders:
            text = text.replace(value.encode(), placeholder.encode())
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(text + b"\0")
    return digest.hexdigest()[:FINGERPRINT_LENGTH]


@functools.cache
def case_writer_fingerprint() -> str:
    """SHA-256 (first :data:`FINGERPRINT_LENGTH` hex digits) of the reference cases written
    by this code (module docstring); the same code gives the same value on any machine and in
    any directory. Computed once a process (~0.2 s)."""
    with tempfile.TemporaryDirectory(prefix="rovhydro-fingerprint-") as tmp:
        root = Path(tmp)
        _write_reference_cases(root)
        return _hash_cases(root)


def code_fingerprint() -> dict[str, str]:
    """The code part of a run's identity: ``case_writer`` (:func:`case_writer_fingerprint`)
    and ``runner`` (:func:`rovhydro.cfd.runner_fingerprint`)."""
    from rovhydro.cfd import runner_fingerprint

    return {"case_writer": case_writer_fingerprint(), "runner": runner_fingerprint()}
