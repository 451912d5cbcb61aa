"""Mesh audit: did snappyHexMesh keep the body's geometry? Areas, silhouettes, member cells.

After every meshing, each wall patch ``body_<kind>`` of the polyMesh is compared with the
``solid <kind>`` of the STL it was snapped to: its wetted area and its silhouette (projected
frontal) area along x, y and z. A thin member that is one cell wide is often lost or
shrunk by the castellation (issue 12: 75 % of the 40 mm frame bars' area kept at level 2), and
the drag of what is gone is missing from every force. The other way round, a gap between two
parts narrower than a cell is filled and its faces join a part's patch: a thin plate beside a
block is *inflated* (issue 24: 180–365 % of a panel's edge-on silhouette at level 0), and the
drag of the filled gap is added. The audit checks both ways: a kind below the threshold
(``RunSpec.audit_min_ratio``, default :data:`LOST_GEOMETRY_FRACTION`) of its STL area or of
any silhouette, or above its inverse, makes the mesh ``mesh-lost-geometry``. A silhouette is
judged inflated by its part outside the whole body's STL silhouette (``added_ratio``): a
neighbour's face that joined the kind's patch at a junction is not a change of shape (the
example's skids at level 1: 113 % of their bottom silhouette meshed — a 10 mm ledge of the
frame bar above them — and 100 % outside the body). Loss is judged by the kind's STL surface
*present* in the meshed body, whatever patch its faces were given (``kept_ratio``: a piece of
the surface is present where a body wall face lies within :data:`PRESENT_CELLS` surface cells
of it): snappy gives a face at a junction to the nearer surface's patch, which is not a loss
(``kept_own_patch``: the kind's own patch over its STL, as ``area_ratio`` and
``frontal_ratio``). It also gives the
thinnest member's thickness in local surface cells, and advice that names the settings to
change (``--refine-kind KIND=LEVEL``, ``--member-cells N``, ``--audit-min-ratio R``: options
of every verb that runs the audit), never one already in force.

A perforated plate meshed as a porous zone (``rovhydro.cfd._porous``) has no wall faces to
compare: it is audited by its cellZone instead (``porous_zones``): the zone's cell volume
(checkMesh) over the plate's volume, judged like an area (below the threshold lost, above its
inverse inflated; a zone with no cells is lost whatever the threshold, as its resistance
coefficient needs its thickness), with advice to refine its region.

The result, written as ``mesh_audit.json`` beside the case record::

    {"kinds": {KIND: {"stl_area_m2", "mesh_area_m2", "area_ratio",
                      "frontal_ratio": {"x", "y", "z"},
                      "inflation_ratio": {"area", "x", "y", "z", "max"},
                      "added_ratio": {"x", "y", "z"},
                      "kept_ratio": {"area", "x", "y", "z"},
                      "kept_own_patch": {"area", "x", "y", "z"},
                      "lost": [...], "inflated": [...], "member_thickness_m",
                      "surface_cell_m", "member_cells", "surface_level"}},
     "porous_zones": {ZONE: {"region", "cells", "zone_volume_m3", "plate_volume_m3",
                             "volume_ratio", "zone_thickness_m", "thickness_m",
                             "surface_level", "surface_cell_m", "lost", "inflated"}},
     "thinnest_member_cells", "thinnest_member_kind", "threshold", "max_ratio",
     "accepted", "advice": [{"option", "value", "setting", "why"}], "status", "message"}

and, added by the runner: ``cells``, ``surface_levels`` (the levels meshed), and its automatic
refinement of a refused mesh (``RunSpec.auto_refine``, :func:`auto_refine_levels`)::

    "audit_refinement": [{"kind", "round", "from_level", "to_level", "ratios_before",
                          "ratios_after", "verdict_before", "verdict_after"}],
    "audit_refinement_stopped": null | "why a refused mesh was not refined (further)"

``ratios_*``: meshed / STL ``area``, ``x``, ``y``, ``z``, ``added_x`` … (the kind's
silhouette outside the body's) and ``kept_area``, ``kept_x`` … (present in the body); ``verdict_*``: ``ok``, ``lost x``, ``inflated z``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import manifold3d as m3
import numpy as np
from pydantic import BaseModel, ConfigDict

from ._spec import AUDIT_MIN_RATIO, MAX_REFINE_LEVEL, MAX_SURFACE_LEVEL
from ._spec import SURFACE_LEVEL as _SURFACE_LEVEL

AUDIT_JSON = "mesh_audit.json"
LOST_GEOMETRY_FRACTION = AUDIT_MIN_RATIO  # of the STL's area and of each silhouette, per kind
# the options the advice names, by RunSpec field: the same flags on cfd run, campaign run,
# characterize and the studies (rovhydro.cli._common's mesh options)
AUDIT_OPTIONS = {
    "refine_kind": "--refine-kind",
    "member_cells": "--member-cells",
    "audit_min_ratio": "--audit-min-ratio",
}
ADVISED_MEMBER_CELLS = 2.0  # a refined kind's thinnest member: at least this many cells
# the automatic refinement of a refused mesh (RunSpec.auto_refine; rovhydro.cfd._runner): at
# most this many more meshings of a run, each raising every flagged kind one snappy level, so
# at most this many levels above the written one on a kind. (Rounds are counted too: raising
# one kind moves its neighbours' junction faces, and the small ROV at level 0 flagged new
# kinds in each of three rounds.) Each level halves the kind's surface cell (about 4× its
# surface faces): one level was what ROV-1000's quick needed by hand (the 100 × 120 mm skid at
# 87 % of its x silhouette, passed with --refine-kind skid=5 at mesh level 2), two cover a kind
# one cell short at a coarse grid level (skid=6 at level 1); a kind still refused after two
# levels is lost by more than a resolution (a gap, a thin plate) and the user decides
AUTO_REFINE_LEVELS = 2
AUTO_REFINE_MAX_LEVEL = MAX_REFINE_LEVEL  # as far as --refine-kind may go (member-aware stops at 6)

_AXES = {"x": (1, 2), "y": (0, 2), "z": (0, 1)}  # projected coordinates seen along an axis
# the thinnest member of a kind: this area-weighted percentile of the local wall thickness
THICKNESS_PERCENTILE = 10.0
MAX_THICKNESS_RAYS = 4000  # per kind


def stl_solids(stl_path: str | Path) -> dict[str, np.ndarray]:
    """Triangles (n, 3, 3) [m] of each ``solid <name>`` of an ASCII STL; a binary STL (one
    region) is one solid ``body``."""
    raw = Path(stl_path).read_bytes()
    if not raw.lstrip().startswith(b"solid") or b"facet" not in raw[:2000]:
        import trimesh

        mesh = trimesh.load(stl_path, force="mesh", file_type="stl")
        if not isinstance(mesh, trimesh.Trimesh) or not len(mesh.faces):
            return {}
        return {"body": np.asarray(mesh.triangles, dtype=float)}
    solids: dict[str, list] = {}
    name: str | None = None
    verts: list = []
    for line in raw.decode("utf-8", errors="replace").splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "solid":
            name, verts = (words[1] if len(words) > 1 else "body"), []
        elif words[0] == "vertex":
            verts.append([float(w) for w in words[1:4]])
        elif words[0] == "endsolid" and name is not None:
            solids.setdefault(name, []).extend(verts)
            name = None
    return {k: np.asarray(v, dtype=float).reshape(-1, 3, 3) for k, v in solids.items() if v}


def _areas(tris: np.ndarray) -> np.ndarray:
    return 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)


def projected_section(tris: np.ndarray, axis: str) -> m3.CrossSection:
    """The union of the triangles' projections seen along ``axis`` (manifold3d)."""
    i, j = _AXES[axis]
    flat = tris[:, :, [i, j]]
    signed = (flat[:, 1, 0] - flat[:, 0, 0]) * (flat[:, 2, 1] - flat[:, 0, 1]) - (
        flat[:, 2, 0] - flat[:, 0, 0]
    ) * (flat[:, 1, 1] - flat[:, 0, 1])
    keep = np.abs(signed) > 1e-14
    flat, signed = flat[keep], signed[keep]
    flat[signed < 0] = flat[signed < 0][:, ::-1]  # every triangle counter-clockwise
    if not len(flat):
        return m3.CrossSection()
    return m3.CrossSection([t for t in flat], m3.FillRule.NonZero)


def projected_area(tris: np.ndarray, axis: str) -> float:
    """Area [m²] of the union of the triangles' projections seen along ``axis`` (manifold3d)."""
    return float(projected_section(tris, axis).area())


def wall_thickness_m(tris: np.ndarray, targets: np.ndarray | None = None) -> np.ndarray:
    """Local wall thickness [m] at each triangle of ``targets`` (default: ``tris``).

    A ray from the triangle's centroid along its inward normal (the surface is outward
    oriented) to the first other triangle of the closed surface ``tris`` it meets
    (Möller–Trumbore, vectorised). Rays that meet nothing give ``inf``.
    """
    targets = tris if targets is None else targets
    origin = targets.mean(axis=1)
    normal = np.cross(targets[:, 1] - targets[:, 0], targets[:, 2] - targets[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    direction = -normal
    v0, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    scale = float(np.ptp(tris.reshape(-1, 3), axis=0).max())
    out = np.full(len(targets), np.inf)
    chunk = max(1, 2_000_000 // len(tris))  # rays per batch: ~50 MB of temporaries
    for start in range(0, len(targets), chunk):
        d = direction[start : start + chunk, None, :]
        o = origin[start : start + chunk, None, :]
        p = np.cross(d, e2[None])
        det = np.einsum("ijk,jk->ij", p, e1)
        ok = np.abs(det) > 1e-14
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        s = o - v0[None]
        u = np.einsum("ijk,ijk->ij", s, p) * inv
        q = np.cross(s, e1[None])
        v = np.einsum("ijk,ijk->ij", np.broadcast_to(d, q.shape), q) * inv
        t = np.einsum("ijk,jk->ij", q, e2) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6 * scale)
        out[start : start + chunk] = np.where(hit, t, np.inf).min(axis=1)
    return out


def member_thickness_m(tris: np.ndarray, kind_tris: np.ndarray) -> float:
    """Thickness [m] of the thinnest member of a kind: the :data:`THICKNESS_PERCENTILE`
    area-weighted percentile of the wall thickness over its triangles (``tris``: the whole
    closed surface the rays may hit)."""
    if len(kind_tris) > MAX_THICKNESS_RAYS:  # a large CAD surface: an even sample of rays
        kind_tris = kind_tris[np.linspace(0, len(kind_tris) - 1, MAX_THICKNESS_RAYS).astype(int)]
    t = wall_thickness_m(tris, kind_tris)
    w = _areas(kind_tris)
    good = np.isfinite(t) & (w > 0)
    if not good.any():
        return float("nan")
    order = np.argsort(t[good])
    cum = np.cumsum(w[good][order])
    k = int(np.searchsorted(cum, THICKNESS_PERCENTILE / 100.0 * cum[-1]))
    return float(t[good][order][min(k, len(order) - 1)])


# the loss side: a kind's STL surface is *present* in the mesh where a meshed wall face of any
# body patch lies within this many of the kind's surface cells of it. snappy's patch of a face
# at a junction is the nearer surface's, so a tube's faces where it meets a block join the
# block's patch (the small ROV at mesh level 1: 13 % of its tubes' z silhouette outside their
# own patch, 0.01 % outside the meshed body): judged by its own patch it was "lost" at every
# level. Half a cell: a snapped face lies on the surface to within its chord's sagitta
# (c²/8R, 0.1 c on a tube of R = 1.25 c) and snappy's snap tolerance; a member the
# castellation dropped (less than about a cell thick) has no face within half a cell but in a
# band ≤ c/2 wide along the lines where it met another part, and a face of a neighbour a gap
# away (the 12 mm gap of test_cfd_audit_inflation, 0.6 c) is farther than that. The cost: a
# band c/2 wide along the edges of a lost face that meets a kept one counts as present
PRESENT_CELLS = 0.5
PRESENT_NEIGHBOURS = 8  # wall faces whose distance is measured, per piece


def _subdivided(tris: np.ndarray, edge_m: float) -> np.ndarray:
    """The triangles cut in two at the midpoint of their longest edge until no edge exceeds
    ``edge_m`` [m]: the same surface, in pieces of at most that size."""
    done = []
    tris = np.asarray(tris, dtype=float)
    while len(tris):
        edges = np.linalg.norm(tris - np.roll(tris, -1, axis=1), axis=2)  # edge k: k → k+1
        big = edges.max(axis=1) > edge_m
        done.append(tris[~big])
        tris, k = tris[big], edges[big].argmax(axis=1)
        rows = np.arange(len(tris))
        a, b, c = tris[rows, k], tris[rows, (k + 1) % 3], tris[rows, (k + 2) % 3]
        m = (a + b) / 2
        tris = np.concatenate([np.stack((a, m, c), axis=1), np.stack((m, b, c), axis=1)])
    return np.concatenate(done) if done else np.zeros((0, 3, 3))


def present_pieces(
    tris: np.ndarray, walls: np.ndarray, cell_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(pieces, present)``: a kind's STL triangles ``tris`` cut into pieces of at most one
    surface cell ``cell_m`` [m], and which of them are in the meshed body — a face of
    ``walls`` (every body patch's triangles, whatever their patch) within
    d = :data:`PRESENT_CELLS` × ``cell_m`` of the piece's centroid (the exact point–triangle
    distance to the :data:`PRESENT_NEIGHBOURS` faces of nearest centroid: a nearer face
    missed among them can only make a piece lost, never kept)."""
    import trimesh
    from scipy.spatial import cKDTree

    pieces = _subdivided(tris, cell_m)
    present = np.zeros(len(pieces), dtype=bool)
    if not len(walls) or not len(pieces):
        return pieces, present
    walls = np.asarray(walls, dtype=float)
    at = pieces.mean(axis=1)
    k = min(PRESENT_NEIGHBOURS, len(walls))
    _, near = cKDTree(walls.mean(axis=1)).query(at, k=k)
    near = near.reshape(len(at), k)
    points = np.repeat(at, k, axis=0)
    closest = trimesh.triangles.closest_point(walls[near.ravel()], points)
    distance = np.linalg.norm(closest - points, axis=1).reshape(len(at), k).min(axis=1)
    return pieces, distance <= PRESENT_CELLS * cell_m


def kept_ratios(tris: np.ndarray, walls: np.ndarray, cell_m: float) -> dict[str, float]:
    """A kind's surface present in the meshed body over its STL surface [-]: ``area`` and the
    silhouettes ``x``, ``y``, ``z`` of its present pieces (:func:`present_pieces`) over the
    kind's; 1 for a silhouette of no area (nothing to lose)."""
    pieces, present = present_pieces(tris, walls, cell_m)
    area = _areas(pieces)
    out = {"area": float(area[present].sum() / area.sum()) if area.sum() > 0 else 1.0}
    for axis in "xyz":
        ref = projected_area(tris, axis)
        out[axis] = projected_area(pieces[present], axis) / ref if ref > 0 else 1.0
    return out


def patch_triangles(case_dir: str | Path) -> dict[str, np.ndarray]:
    """Fan-triangulated faces (n, 3, 3) [m] of every wall patch of ``constant/polyMesh``."""
    from foamlib import FoamFile

    mesh = Path(case_dir) / "constant" / "polyMesh"
    binary = _binary_lists(mesh / "points")
    points = (
        np.asarray(FoamFile(mesh / "points")[None], dtype=float)
        if binary is None
        else binary[0].reshape(-1, 3)
    )
    binary = _binary_lists(mesh / "faces")
    faces = FoamFile(mesh / "faces")[None] if binary is None else tuple(binary)
    if isinstance(faces, tuple) and len(faces) == 2:  # faceCompactList: offsets, indices
        offsets, flat = (np.asarray(a, dtype=np.int64) for a in faces)
    else:
        sizes = np.array([len(f) for f in faces])
        offsets = np.concatenate([[0], np.cumsum(sizes)])
        flat = np.concatenate([np.asarray(f, dtype=np.int64) for f in faces])
    out = {}
    for name, entry in FoamFile(mesh / "boundary")[None]:
        if entry.get("type") != "wall":
            continue
        start, n = int(entry["startFace"]), int(entry["nFaces"])
        tris: list = []
        for f in range(start, start + n):
            idx = flat[offsets[f] : offsets[f + 1]]
            tris.extend((idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1))
        out[str(name)] = points[np.array(tris, dtype=np.int64).reshape(-1, 3)]
    return out


def _binary_lists(path: Path) -> list[np.ndarray] | None:
    """The lists of a ``format binary`` polyMesh file (``points``: one list of 3n scalars;
    ``faces``, a faceCompactList: the offsets and the flat point labels), read as OpenFOAM
    writes them (``N`` then ``(`` then N raw items then ``)``, sizes from the header's
    ``arch``); None for an ASCII file. foamlib 1.7.10 fails to parse some binary
    faceCompactLists snappyHexMesh writes (``FoamFileDecodeError`` on ROV-1000's quick mesh,
    2026-12-24), and a mesh the audit cannot read is not a mesh it can pass."""
    import re

    raw = path.read_bytes()
    head = re.search(rb"FoamFile\s*\{(.*?)\}", raw, re.S)
    if head is None or re.search(rb"\bformat\s+binary\s*;", head.group(1)) is None:
        return None
    arch = re.search(rb'arch\s+"([^"]*)"', head.group(1))
    sizes = dict(re.findall(rb"(label|scalar)=(\d+)", arch.group(1))) if arch else {}
    label = np.dtype(f"<i{int(sizes.get(b'label', 32)) // 8}")
    scalar = np.dtype(f"<f{int(sizes.get(b'scalar', 64)) // 8}")
    item = label if re.search(rb"class\s+faceCompactList", head.group(1)) else scalar
    width = 1 if item is label else 3
    out: list[np.ndarray] = []
    count = re.compile(rb"(?:\s|//[^\n]*\n)*(\d+)\s*\(")
    pos = head.end()
    while (m := count.match(raw, pos)) is not None:
        n = int(m.group(1)) * width
        start, end = m.end(), m.end() + n * item.itemsize
        if raw[end : end + 1] != b")":
            raise ValueError(f"{path}: binary list of {m.group(1).decode()} items not closed")
        out.append(
            np.frombuffer(raw[start:end], dtype=item).astype(np.int64 if item is label else float)
        )
        pos = end + 1
    if not out:
        raise ValueError(f"{path}: format binary but no list found")
    return out


def _kept_ratios(entry: dict) -> dict[str, float]:
    """A kind's ratios judged for loss, by name: ``area``, silhouettes x, y, z of its surface
    present in the meshed body (``kept_ratio``), or its own patch's meshed / STL ratios in an
    audit written before it."""
    return entry.get("kept_ratio") or {"area": entry["area_ratio"], **entry["frontal_ratio"]}


def _inflation_ratios(entry: dict) -> dict[str, float]:
    """A kind's ratios judged for inflation: the area, and per silhouette ``added_ratio`` (its
    meshed silhouette outside the whole body's STL silhouette, over its own: what a filled gap
    adds), or the raw silhouette ratio in an audit written before it."""
    return {"area": entry["area_ratio"], **(entry.get("added_ratio") or entry["frontal_ratio"])}


def _label(name: str) -> str:
    return "area" if name == "area" else f"{name} silhouette"


def max_ratio(threshold: float) -> float:
    """The largest meshed / STL ratio a kind may have [-]: 1 / threshold (inf for 0)."""
    return math.inf if threshold <= 0 else 1.0 / threshold


def kind_verdict(entry: dict, threshold: float) -> tuple[list[str], list[str]]:
    """(lost, inflated): the ratios of one kind's audit entry below ``threshold`` and above
    :func:`max_ratio` of it, by name (``area``, ``x``, ``y``, ``z``)."""
    top = max_ratio(threshold)
    return (
        [n for n, r in _kept_ratios(entry).items() if r < threshold],
        [n for n, r in _inflation_ratios(entry).items() if r > top],
    )


def zone_verdict(entry: dict, threshold: float) -> tuple[list[str], list[str]]:
    """(lost, inflated) of one porous zone's audit entry: ``["volume"]`` when its meshed
    volume ratio is below ``threshold`` (or it has no cells) / above :func:`max_ratio`."""
    ratio = float(entry["volume_ratio"])
    lost = ["volume"] if entry["cells"] == 0 or ratio < threshold else []
    return lost, (["volume"] if ratio > max_ratio(threshold) else [])


def audit_passes(audit: dict, threshold: float) -> bool:
    """Whether a written audit (``mesh_audit.json``) passes at ``threshold``: the same mesh
    judged again (a campaign reruns a run the audit refused when a lower threshold accepts
    it)."""
    return all(
        not any(kind_verdict(e, threshold)) for e in audit.get("kinds", {}).values()
    ) and all(not any(zone_verdict(e, threshold)) for e in audit.get("porous_zones", {}).values())


def porous_zone_audit(
    zones: list[dict],
    cell_zones: dict[str, dict],
    threshold: float,
    levels: dict[str, int] | None = None,
    cell_m: dict[str, float] | None = None,
) -> dict[str, dict]:
    """Per porous zone (the case record's ``porous_zones``) its meshed cellZone (``cells``,
    ``volume_m3`` of checkMesh, ``cell_zones``) against the plate: volume ratio, the zone's
    thickness V_zone / A (what its resistance coefficient uses) and the verdict."""
    out = {}
    for z in zones:
        meshed = cell_zones.get(z["zone"], {"cells": 0, "volume_m3": 0.0})
        # the plate's part outside the walls (its edge in a frame bar is no fluid)
        plate = float(z.get("fluid_volume_m3", z["volume_m3"]))
        area = float(z.get("fluid_area_m2", z["area_m2"]))
        entry: dict[str, Any] = {
            "region": z["region"],
            "cells": int(meshed["cells"]),
            "zone_volume_m3": float(meshed["volume_m3"]),
            "plate_volume_m3": plate,
            "volume_ratio": float(meshed["volume_m3"]) / plate if plate > 0 else 0.0,
            "zone_thickness_m": float(meshed["volume_m3"]) / area if area > 0 else 0.0,
            "thickness_m": float(z["thickness_m"]),
            "surface_level": int((levels or {}).get(z["zone"], _SURFACE_LEVEL)),
            "surface_cell_m": (cell_m or {}).get(z["zone"]),
        }
        entry["lost"], entry["inflated"] = zone_verdict(entry, threshold)
        out[z["zone"]] = entry
    return out


def _zone_advice_entries(zones: dict[str, dict], flagged: list[str]) -> dict[str, dict]:
    """Flagged porous zones as entries of :func:`audit_advice`, one per CFD region (its
    finest level, thinnest plate, worst ratio): the advice refines the region."""
    out: dict[str, dict] = {}
    for name in flagged:
        e = zones[name]
        entry = {
            "surface_level": e["surface_level"],
            "member_thickness_m": e["thickness_m"],
            "surface_cell_m": e["surface_cell_m"],
            "member_cells": None,  # member-aware refinement does not set a zone's level
            "area_ratio": e["volume_ratio"],
            "frontal_ratio": {},
        }
        old = out.get(e["region"])
        if old is None or _acceptable_ratio(entry) < _acceptable_ratio(old):
            out[e["region"]] = entry
    return out


def _acceptable_ratio(entry: dict) -> float:
    """The largest threshold at which a kind passes: the smallest kept ratio and the inverse
    of the largest inflation ratio (each at most 1)."""
    low = min(1.0, *_kept_ratios(entry).values())
    high = max(1.0, *_inflation_ratios(entry).values())
    return min(low, 1.0 / high)


def audit_advice(
    kinds: dict[str, dict],
    flagged: list[str],
    threshold: float,
    member_cells: float | None = None,
    refine_kind: dict[str, int] | None = None,
) -> list[dict]:
    """What to change so the flagged kinds pass, never a setting already in force.

    Per flagged kind with its surface at snappy level L (``surface_level``): ``--refine-kind
    KIND=L'`` with L' the larger of L + 1 and the level that makes its thinnest member
    :data:`ADVISED_MEMBER_CELLS` cells across (at most :data:`MAX_REFINE_LEVEL`; none for a
    kind already there); ``--member-cells 1.5`` when member-aware refinement is off and it
    would refine a flagged kind; and the threshold that accepts the mesh as it is,
    ``--audit-min-ratio R`` (R < the threshold in force, rounded down to 0.01). Each item:
    ``{"option", "value", "setting", "why"}``, ``setting`` the ``RunSpec`` field.
    """
    refine_kind = dict(refine_kind or {})
    advice: list[dict] = []
    targets = {}
    for kind in flagged:
        e = kinds[kind]
        level = int(e.get("surface_level", _SURFACE_LEVEL))
        target = level + 1
        t, cell = e.get("member_thickness_m"), e.get("surface_cell_m")
        if t and cell and t > 0:
            background = cell * 2**level
            need = math.ceil(math.log2(ADVISED_MEMBER_CELLS * background / t) - 1e-9)
            target = max(target, need)
        target = min(target, MAX_REFINE_LEVEL)
        if target > level:  # finer than in force (a kind set by hand is at its level)
            targets[kind] = target
    if targets:
        value = " ".join(f"{AUDIT_OPTIONS['refine_kind']} {k}={v}" for k, v in targets.items())
        advice.append(
            {
                "option": AUDIT_OPTIONS["refine_kind"],
                "value": ",".join(f"{k}={v}" for k, v in targets.items()),
                "setting": "refine_kind",
                "why": "refine "
                + ", ".join(
                    f"{k} from snappy level {kinds[k].get('surface_level', _SURFACE_LEVEL)} to {v}"
                    for k, v in targets.items()
                )
                + f" ({value})",
            }
        )
    if member_cells is None:
        thin = [
            k
            for k in flagged
            if k not in refine_kind
            and (kinds[k].get("member_cells") or math.inf) < 1.5
            and int(kinds[k].get("surface_level", _SURFACE_LEVEL)) < MAX_SURFACE_LEVEL
        ]
        if thin:
            advice.append(
                {
                    "option": AUDIT_OPTIONS["member_cells"],
                    "value": "1.5",
                    "setting": "member_cells",
                    "why": "member-aware refinement of every kind, so its thinnest member is "
                    f"≥ 1.5 surface cells across ({', '.join(thin)} now below) "
                    f"({AUDIT_OPTIONS['member_cells']} 1.5)",
                }
            )
    if flagged:
        worst = min(_acceptable_ratio(kinds[k]) for k in flagged)
        accept = math.floor(100 * worst) / 100
        if 0 <= accept < threshold:
            advice.append(
                {
                    "option": AUDIT_OPTIONS["audit_min_ratio"],
                    "value": f"{accept:.2f}",
                    "setting": "audit_min_ratio",
                    "why": "accept the mesh as it is, its forces then missing or adding "
                    f"that geometry ({AUDIT_OPTIONS['audit_min_ratio']} {accept:.2f})",
                }
            )
    return advice


def auto_refine_levels(
    audit: dict, refine_kind: dict[str, int] | None, written: dict[str, int], meshed: int = 0
) -> tuple[dict[str, int], str | None]:
    """The automatic refinement of a refused audit: ``({kind: new level}, None)`` raising
    every flagged kind one snappy level, or ``({}, why not)`` when the run has had its
    :data:`AUTO_REFINE_LEVELS` more meshings (``meshed``: those so far) or one of the flagged
    kinds cannot be raised — a kind set by hand (``refine_kind``: its level is the user's), a
    kind already :data:`AUTO_REFINE_LEVELS` above its ``written`` level (the case as written)
    or at :data:`AUTO_REFINE_MAX_LEVEL` — or a porous zone is flagged (not refined
    automatically: its level is already chosen from the plate's thickness,
    ``porous_levels``): the run is refused as it stands, since a kind left as it is would
    refuse it again."""
    if meshed >= AUTO_REFINE_LEVELS:
        return {}, f"meshed {meshed} more times already (at most {AUTO_REFINE_LEVELS})"
    refine_kind = dict(refine_kind or {})
    zones = [
        z
        for z, e in (audit.get("porous_zones") or {}).items()
        if e.get("lost") or e.get("inflated")
    ]
    if zones:
        return {}, f"porous zone {', '.join(zones)} is not refined automatically"
    raised: dict[str, int] = {}
    for kind, e in audit.get("kinds", {}).items():
        if not (e.get("lost") or e.get("inflated")):
            continue
        level = int(e.get("surface_level", _SURFACE_LEVEL))
        if kind in refine_kind:
            option = AUDIT_OPTIONS["refine_kind"]
            return {}, f"{kind} is at the level set by {option} {kind}={refine_kind[kind]}"
        if level >= written.get(kind, level) + AUTO_REFINE_LEVELS:
            return {}, f"{kind} is {AUTO_REFINE_LEVELS} levels above its written level already"
        if level >= AUTO_REFINE_MAX_LEVEL:
            return {}, f"{kind} is at snappy level {level}, the finest the refinement takes"
        raised[kind] = level + 1
    return raised, None if raised else "no kind flagged"


def audit_mesh(
    case_dir: str | Path,
    stl_path: str | Path | None,
    surface_cell_m: dict[str, float] | float,
    threshold: float = LOST_GEOMETRY_FRACTION,
    patch_prefix: str = "body_",
    *,
    surface_levels: dict[str, int] | None = None,
    member_cells: float | None = None,
    refine_kind: dict[str, int] | None = None,
    porous_zones: list[dict] | None = None,
    cell_zones: dict[str, dict] | None = None,
    porous_levels: dict[str, int] | None = None,
    porous_cell_m: dict[str, float] | None = None,
    porous_triangles: list[np.ndarray] | None = None,
) -> dict:
    """Compare the meshed wall patches of ``case_dir`` with the STL's solids (see module doc).

    Parameters
    ----------
    case_dir : a meshed case (``constant/polyMesh``).
    stl_path : the STL the case was snapped to, one ``solid <kind>`` per kind.
    surface_cell_m : the surface cell size [m] per kind (or one for every kind).
    threshold : the fraction of a kind's STL area and silhouettes it must keep [-]; none may
        exceed 1 / threshold (0: every mesh passes, the ratios are still reported).
    surface_levels, member_cells, refine_kind : the settings the case was meshed with (its
        record's ``surface_levels`` and the ``RunSpec`` fields), so the advice never repeats
        one of them.
    porous_zones, cell_zones, porous_levels, porous_cell_m : the case record's porous zones
        (perforated plates), checkMesh's cellZones (``cells``, ``volume_m3``) and the zones'
        snappy levels and cells: audited by volume (:func:`porous_zone_audit`). ``stl_path``
        may be None for a case of porous zones only; porous solids of the STL are skipped
        (they have no wall patch). ``porous_triangles``: the plates' outlines (n, 3, 3) [m],
        part of the vehicle's silhouettes that ``added_ratio`` is judged against.
    """
    from ._porous import parse_porous_solid

    raw = stl_solids(stl_path) if stl_path is not None else {}
    solids = {k: v for k, v in raw.items() if parse_porous_solid(k) is None}
    patches = patch_triangles(case_dir) if solids else {}
    every = np.concatenate(list(solids.values())) if solids else np.zeros((0, 3, 3))
    # the whole vehicle's silhouettes, its porous plates included (they are of its shape: a
    # frame face at a plate's edge is not geometry the mesh added), from the case's plates
    shape = [every] + [np.asarray(t) for t in porous_triangles or []]
    body = {axis: projected_section(np.concatenate(shape), axis) for axis in "xyz"}
    # every body wall face, whatever its patch: what the loss side looks for (kept_ratios)
    walls = [t for n, t in patches.items() if n.startswith(patch_prefix.rstrip("_"))]
    body_walls = np.concatenate(walls) if walls else np.zeros((0, 3, 3))
    kinds: dict[str, dict] = {}
    for kind, tris in sorted(solids.items()):
        name = f"{patch_prefix}{kind}"
        if len(solids) == 1 and name not in patches:  # one solid: snappy names it the surface
            name = patch_prefix.rstrip("_")
        meshed = patches.get(name, np.zeros((0, 3, 3)))
        stl_area, mesh_area = float(_areas(tris).sum()), float(_areas(meshed).sum())
        frontal, added = {}, {}
        for axis in "xyz":
            ref = projected_area(tris, axis)
            section = projected_section(meshed, axis)
            frontal[axis] = section.area() / ref if ref > 0 else 1.0
            # what the kind's patch shows outside the whole body's silhouette is geometry the
            # mesh added (a filled gap); a face of a neighbour's that joined this patch at a
            # junction is inside it (a patch attribution, not a change of shape)
            outside = (section - body[axis]).area()
            added[axis] = 1.0 + outside / ref if ref > 0 else 1.0
        cell = surface_cell_m[kind] if isinstance(surface_cell_m, dict) else surface_cell_m
        thickness = member_thickness_m(every, tris)
        finite = math.isfinite(thickness)
        area_ratio = mesh_area / stl_area if stl_area > 0 else 1.0
        inflation = {"area": area_ratio, **frontal}
        entry: dict[str, Any] = {
            "stl_area_m2": stl_area,
            "mesh_area_m2": mesh_area,
            "area_ratio": area_ratio,
            "frontal_ratio": frontal,
            # meshed / surface of the area and the silhouettes, and the largest of them
            "inflation_ratio": inflation | {"max": max(inflation.values())},
            # per silhouette: 1 + (its part outside the whole body's STL silhouette) / its
            # STL silhouette; above 1 / threshold the kind is inflated
            "added_ratio": added,
            # judged for loss: the kind's STL surface present in the meshed body, in any
            # patch (kept_ratios); its own patch's meshed / STL ratios beside it
            "kept_ratio": kept_ratios(tris, body_walls, float(cell)),
            "kept_own_patch": {"area": area_ratio, **frontal},
            "member_thickness_m": thickness if finite else None,  # None: no ray met a wall
            "surface_cell_m": float(cell),
            "member_cells": thickness / float(cell) if finite else None,
            "surface_level": int((surface_levels or {}).get(kind, _SURFACE_LEVEL)),
        }
        entry["lost"], entry["inflated"] = kind_verdict(entry, threshold)
        kinds[kind] = entry
    flagged = [k for k, e in kinds.items() if e["lost"] or e["inflated"]]
    zones = porous_zone_audit(
        porous_zones or [], cell_zones or {}, threshold, porous_levels, porous_cell_m
    )
    flagged_zones = [z for z, e in zones.items() if e["lost"] or e["inflated"]]
    problems = []
    for k in flagged:
        e = kinds[k]
        parts = [
            f"{verb} " + ", ".join(f"{ratios[n]:.0%} of its {_label(n)}" for n in names)
            for verb, names, ratios in (
                ("keeps", e["lost"], _kept_ratios(e)),
                ("is inflated to", e["inflated"], _inflation_ratios(e)),
            )
            if names
        ]
        problems.append(f"{k} " + " and ".join(parts))
    for z in flagged_zones:
        e = zones[z]
        verb = "keeps" if e["lost"] else "is inflated to"
        problems.append(
            f"porous zone {z} ({e['region']}) {verb} {e['volume_ratio']:.0%} of its plate's "
            f"volume ({e['cells']} cells)"
        )
    accepted = []
    if threshold < LOST_GEOMETRY_FRACTION:  # an override: say what the default would refuse
        for k, e in kinds.items():
            lost, inflated = kind_verdict(e, LOST_GEOMETRY_FRACTION)
            accepted += [
                f"{k} {_label(n)} at {ratios[n]:.0%}"
                for names, ratios in ((lost, _kept_ratios(e)), (inflated, _inflation_ratios(e)))
                for n in names
                if n not in e["lost"] and n not in e["inflated"]
            ]
    measured = [k for k in kinds if kinds[k]["member_cells"] is not None]
    thinnest = min(measured, key=lambda k: kinds[k]["member_cells"]) if measured else None
    advice_kinds = dict(kinds)
    zone_entries = _zone_advice_entries(zones, flagged_zones)
    for region, entry in zone_entries.items():  # a region both wall and zone: the worse
        if region not in advice_kinds or _acceptable_ratio(entry) < _acceptable_ratio(
            advice_kinds[region]
        ):
            advice_kinds[region] = entry
    advice = audit_advice(
        advice_kinds,
        sorted(set(flagged) | set(zone_entries)),
        threshold,
        member_cells,
        refine_kind,
    )
    top = max_ratio(threshold)
    bounds = f"≥ {threshold:.0%}" + ("" if math.isinf(top) else f" and ≤ {top:.0%}")
    if flagged or flagged_zones:
        message = (
            f"the mesh lost or inflated geometry (each kind {bounds} of its STL area and "
            "silhouettes): "
            + "; ".join(problems)
            + (
                "; " + ", or ".join(a["why"] for a in advice)
                if advice
                else "; no refinement left to advise: give a higher mesh level"
            )
        )
    else:
        message = f"every kind {bounds} of its area and silhouettes" + (
            f"; accepted by --audit-min-ratio {threshold:g} below the default "
            f"{LOST_GEOMETRY_FRACTION:.0%}: " + ", ".join(accepted)
            if accepted
            else ""
        )
    if zones and not (flagged or flagged_zones):
        message += "; porous zones " + ", ".join(
            f"{z} {e['volume_ratio']:.0%} of its plate's volume" for z, e in zones.items()
        )
    return {
        "kinds": kinds,
        **({"porous_zones": zones} if zones else {}),
        "thinnest_member_cells": kinds[thinnest]["member_cells"] if thinnest else None,
        "thinnest_member_kind": thinnest,
        "threshold": threshold,
        "max_ratio": None if math.isinf(top) else top,
        "accepted": accepted,
        "advice": advice,
        "status": "mesh-lost-geometry" if flagged or flagged_zones else "ok",
        "message": message,
    }


class MeshAudit(BaseModel):
    """``mesh_audit.json`` (the module docstring lists its keys): ``kinds`` (surface kind →
    its ratios, lost / inflated, member cells, surface level), the thinnest member, the
    threshold, ``accepted``, ``advice``, ``status`` and ``message``; further keys the runner
    adds (``cells``, ``surface_levels``) are kept as written."""

    model_config = ConfigDict(extra="allow", frozen=True)

    kinds: dict[str, dict[str, Any]]
    porous_zones: dict[str, dict[str, Any]] = {}
    thinnest_member_cells: int | float | None
    thinnest_member_kind: str | None = None
    threshold: float | None = None
    max_ratio: float | None = None
    accepted: list[str] = []
    advice: list[dict[str, Any]] = []
    status: str
    message: str = ""


def write_audit(folder: str | Path, audit: dict) -> Path:
    """Write ``folder/mesh_audit.json`` (the one writer; ``audit`` as :func:`audit_mesh`
    makes it)."""
    from rovhydro._jsonio import write_record

    return write_record(Path(folder) / AUDIT_JSON, MeshAudit.model_validate(audit))


def read_mesh_audit(path: str | Path) -> MeshAudit:
    """The one reader of ``mesh_audit.json`` (ValueError naming the file and a bad key)."""
    from rovhydro._jsonio import read_record

    return read_record(path, MeshAudit)


def audit_summary(audit: dict) -> str:
    """Lines for a terminal: per kind its area and silhouettes present in the meshed body
    (``kept_ratio``, or its own patch's in an older audit; a ratio that
    fails the audit marked ``lost`` or ``inflated``), surface level, member cells; status."""
    lines = [f"mesh audit: {audit['status']} — {audit['message']}"]
    for kind, e in audit["kinds"].items():
        f = _kept_ratios(e)  # what loss is judged by: present in the meshed body
        marks = [f"lost {', '.join(e['lost'])}"] if e.get("lost") else []
        marks += [f"inflated {', '.join(e['inflated'])}"] if e.get("inflated") else []
        level = f"  level {e['surface_level']}" if "surface_level" in e else ""
        lines.append(
            f"  {kind:10s} area {f['area']:6.1%}  silhouette x {f['x']:6.1%} "
            f"y {f['y']:6.1%} z {f['z']:6.1%}{level}  thinnest member "
            + (
                "not measured"
                if e["member_cells"] is None
                else f"{1000 * e['member_thickness_m']:.0f} mm = {e['member_cells']:.1f} cells"
            )
            + (f"  [{'; '.join(marks)}]" if marks else "")
        )
    for zone, e in (audit.get("porous_zones") or {}).items():
        marks = [f"lost {', '.join(e['lost'])}"] if e.get("lost") else []
        marks += [f"inflated {', '.join(e['inflated'])}"] if e.get("inflated") else []
        lines.append(
            f"  {zone:10s} porous ({e['region']}) volume {e['volume_ratio']:6.1%}  "
            f"{e['cells']} cells  level {e['surface_level']}  zone "
            f"{1000 * e['zone_thickness_m']:.1f} mm thick for {1000 * e['thickness_m']:.1f} mm"
            + (f"  [{'; '.join(marks)}]" if marks else "")
        )
    for step in audit.get("audit_refinement") or []:
        lines.append(
            f"  refined automatically: {step['kind']} snappy level {step['from_level']} → "
            f"{step['to_level']} ({step['verdict_before']} → {step['verdict_after']})"
        )
    if audit.get("audit_refinement_stopped"):
        lines.append(f"  not refined further: {audit['audit_refinement_stopped']}")
    return "\n".join(lines)
