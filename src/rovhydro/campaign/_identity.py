"""Run identity: a content hash of everything that changes the answer of a CFD run.

The hash covers the surface (SHA-256 of the STL bytes), the run (kind, ν, mesh level), the
case settings of the run specification (mesh settings, domain, layers, y+ target, wall
treatment, solver, turbulence model and inlet turbulence, stopping rule, fluid, reference
point), the OpenFOAM version, the code that makes the answer (``code``: the case writer's
output on reference cases and the runner's code, :mod:`rovhydro.campaign._fingerprint`; the
package version alone stays the same between releases) and the decomposition (the number of
ranks and the method change results at round-off). The same inputs give the same id on any
machine; a code change that writes other dictionaries or runs a case otherwise gives new ids,
so a resumed store computes those runs again rather than reuse the old code's results.
"""

from __future__ import annotations

import functools
import hashlib
import json
import re
import subprocess
from pathlib import Path

from rovhydro import __version__
from rovhydro.cfd import RunSpec, openfoam_environment

from ._fingerprint import code_fingerprint
from ._matrix import CampaignRun

ID_LENGTH = 16  # hex digits of the SHA-256 kept as the run id
DECOMPOSITION_METHOD = "hierarchical"  # rovhydro.cfd's only method on Debian (scotch is a stub)
# RunSpec entries that follow from ν, which the run itself states
_DERIVED = ("velocity", "freestream", "speed", "drift_deg", "aoa_deg", "mesh_level")


def surface_hash(stl_path: str | Path) -> str:
    """SHA-256 of the STL file's bytes (hex)."""
    path = Path(stl_path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such STL surface")
    return hashlib.sha256(path.read_bytes()).hexdigest()


@functools.cache
def openfoam_version() -> str:
    """``OpenFOAM <api> patch=<patch>`` of the installation rovhydro.cfd runs (e.g. 1912)."""
    out = subprocess.run(
        ["foamDictionary", "-show-api"],
        env=openfoam_environment(),
        capture_output=True,
        text=True,
        timeout=30,
    ).stdout
    api = re.search(r"\((\d+)\)", out)
    patch = re.search(r"patch=(\w+)", out)
    if api is None:
        raise RuntimeError(
            f"could not read the OpenFOAM version from `foamDictionary -show-api`:"
            f" {out.strip()[:200]!r}"
        )
    return f"OpenFOAM {api[1]} patch={patch[1] if patch else '?'}"


def _rotation_method(run: CampaignRun, porous: bool) -> str:
    from ._rotation import rotation_method

    return rotation_method(run, porous)


def _arm_frame() -> str:
    from rovhydro.cfd import ARM_FRAME

    return ARM_FRAME


def case_settings(template: RunSpec) -> dict:
    """The run specification's settings without what follows from the run's ν, and without
    the mesh audit's threshold (the mesh and the solution do not depend on it: a run it
    refused is run again when a lower one accepts it, see ``run_campaign``)."""
    data = template.as_dict()
    for key in (*_DERIVED, "audit_min_ratio"):
        data.pop(key, None)
    return data


def identity_record(
    surface_sha256: str,
    run: CampaignRun,
    template: RunSpec,
    openfoam: str,
    shared_directions: tuple | None = None,
    porous: bool = False,
    code: dict | None = None,
) -> dict:
    """Everything the run id is a hash of, as plain JSON-able data.

    ``shared_directions``: the flow directions of the runs whose shared mesh this run uses
    (:func:`shared_mesh_groups`); that mesh differs from the run's own, so does the id.
    ``porous``: the surface has perforated plates meshed as porous zones, which makes a pure
    rotation an SRF case (``rotation_method``; a surface without them: the ids as before).
    ``code``: the code fingerprint (None: this code's, :func:`code_fingerprint`).
    """
    return {
        "surface_sha256": surface_sha256,
        "run": {
            "kind": "rotating" if run.rotates else "towed",
            "nu": list(run.nu),
            "mesh_level": run.mesh_level,
            **({"rotation_method": _rotation_method(run, porous)} if run.rotates else {}),
            **({"arm_frame": _arm_frame()} if run.rotates and any(run.velocity) else {}),
            **({"shared_mesh": [list(d) for d in shared_directions]} if shared_directions else {}),
        },
        "settings": case_settings(template),
        "openfoam": openfoam,
        "rovhydro": __version__,
        "code": dict(code) if code is not None else code_fingerprint(),
        "decomposition": {"n_procs": template.n_procs, "method": DECOMPOSITION_METHOD},
    }


def without_ranks(record: dict) -> str:
    """The identity record less its decomposition (``decomposition`` and the settings'
    ``n_procs``), as canonical JSON: two runs with the same key are the same case on another
    number of ranks, whose answers differ at round-off only."""
    settings = {k: v for k, v in record.get("settings", {}).items() if k != "n_procs"}
    rest = {k: v for k, v in record.items() if k not in ("decomposition", "settings")}
    return json.dumps(rest | {"settings": settings}, sort_keys=True, separators=(",", ":"))


def ranks_of(record: dict) -> int | None:
    """The MPI ranks an identity record's run was decomposed into (None: not recorded)."""
    return record.get("decomposition", {}).get("n_procs")


def run_id(record: dict) -> str:
    """The content hash (first :data:`ID_LENGTH` hex digits of SHA-256 of canonical JSON)."""
    text = json.dumps(record, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:ID_LENGTH]
