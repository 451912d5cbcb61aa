"""Surfaces for a case: the vehicle built by ``rovhydro.geometry`` or the SUBOFF hull, as
ASCII STL with one ``solid <kind>`` per component kind (snappy patches ``body_<kind>``), and
one ``solid porous:<region>:<index>:beta=<β>`` per porous perforated plate (its closed
outline, not fused with the walls: a cellZone in the case, ``rovhydro.cfd._porous``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rovhydro.spec import Vehicle


def _solid_lines(name: str, normals, triangles) -> list[str]:
    lines = [f"solid {name}"]
    for n, tri in zip(normals, triangles, strict=True):
        lines += [f"  facet normal {n[0]:.6e} {n[1]:.6e} {n[2]:.6e}", "    outer loop"]
        lines += [f"      vertex {p[0]:.9e} {p[1]:.9e} {p[2]:.9e}" for p in tri]
        lines += ["    endloop", "  endfacet"]
    lines.append(f"endsolid {name}")
    return lines


def _write_stl(surface, path: str | Path, porous: list | None = None) -> Path:
    kinds = surface.face_kind if surface is not None else np.array([], dtype=str)
    lines = []
    for kind in sorted(set(kinds.tolist())):
        pick = kinds == kind
        lines += _solid_lines(kind, surface.mesh.face_normals[pick], surface.mesh.triangles[pick])
    for name, mesh in porous or []:
        lines += _solid_lines(name, mesh.face_normals, mesh.triangles)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_vehicle_stl(vehicle: Vehicle, path: str | Path) -> Path:
    """Write the vehicle's surface (body frame, FRD) as STL.

    Raises ValueError when the vehicle has no ``[geometry]`` section (give ``--stl`` then).
    """
    if vehicle.geometry is None:
        raise ValueError(
            f"vehicle {vehicle.name!r}: no [geometry] section to build a surface from; add one "
            "(see docs/geometry-and-added-mass.md) or give --stl PATH"
        )
    from rovhydro.geometry import components_from_spec

    return write_components_stl(components_from_spec(vehicle.geometry), path)


def write_components_stl(components: list, path: str | Path) -> Path:
    """Write the fused surface of geometry ``components`` (e.g. a vehicle with some removed,
    :func:`rovhydro.geometry.remove_components`) as STL, one ``solid <kind>`` per kind.

    A perforated plate of open-area ratio above ``_porous.MIN_OPEN_AREA_RATIO`` is not fused:
    its own closed outline follows as ``solid porous:<region>:<index>:beta=<β>`` (a porous
    zone in the CFD, not a wall); a denser one is fused as a solid plate."""
    from rovhydro.geometry import PerforatedPlate, component_manifold
    from rovhydro.geometry._surface import manifold_to_trimesh

    from ._porous import is_porous, porous_solid_name

    porous = [
        c for c in components if isinstance(c, PerforatedPlate) and is_porous(c.open_area_ratio)
    ]
    walls = [c for c in components if not any(c is p for p in porous)]
    solids = [
        (
            porous_solid_name(c.region, i, c.open_area_ratio),
            manifold_to_trimesh(component_manifold(c))[0],
        )
        for i, c in enumerate(porous)
    ]
    return _write_stl(_walls_surface(walls, porous) if walls else None, path, solids)


def _walls_surface(walls: list, porous: list):
    """The fused surface of the ``walls`` components; a geometry warning about a component
    held only by a porous plate (it "touches no other component" once the plate is out of
    the walls' union) is not repeated — the vehicle's own surface has the plate."""
    import warnings

    from rovhydro.geometry import GeometryWarning, build_surface, component_manifold

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        surface = build_surface(walls)
    held: set[str] = set()
    if porous and caught:
        plates = [component_manifold(c) for c in porous]
        for c in walls:
            shape = component_manifold(c)
            if any(shape.min_gap(plate, 1e-3) <= 1e-6 for plate in plates):
                held.add(c.name)
    for w in caught:
        if issubclass(w.category, GeometryWarning) and any(
            f"'{n}'" in str(w.message) for n in held
        ):
            continue
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return surface


def write_suboff_stl(path: str | Path) -> Path:
    """The SUBOFF AFF-1 hull centred on the origin (nose at +L_OA/2, forward +x) as STL."""
    from rovhydro.geometry import L_OA, Pose, SuboffHull, build_surface

    hull = SuboffHull(name="hull", kind="hull", pose=Pose((0.5 * L_OA, 0.0, 0.0)))
    return _write_stl(build_surface([hull], segments=64), path)


def has_porous_plates(stl_path: str | Path) -> bool:
    """Whether the STL at ``stl_path`` carries perforated plates meshed as porous zones (its
    ``porous:…`` solids, :func:`rovhydro.cfd._porous.parse_porous_solid`)."""
    from ._audit import stl_solids
    from ._porous import parse_porous_solid

    return any(parse_porous_solid(name) is not None for name in stl_solids(stl_path))


def porous_as_walls(stl_path: str | Path, out_path: str | Path) -> Path:
    """``stl_path`` with its porous plates (``solid porous:…``) fused into the walls as solid
    plates of their region, written to ``out_path``; ``stl_path`` itself when it has none.

    For the rotating cases (MRF, SRF, the turning mesh): v1912's DarcyForchheimer resists the
    velocity the solver solves for, which in the MRF and moving-mesh cases is the absolute
    one, not the velocity relative to the turning plate, so those cases keep a perforated
    plate as the solid wall it was before it became a porous zone (docs/cfd.md). The union is
    manifold3d's, each output triangle traced to its kind by the ``face_id`` it keeps."""
    import manifold3d as m3

    from ._audit import stl_solids
    from ._porous import closed_manifold, split_porous

    walls, plates = split_porous(stl_solids(stl_path))
    if not plates:
        return Path(stl_path)
    kinds = sorted(set(walls) | {p.region for p in plates})
    shells = (
        [(np.concatenate(list(walls.values())), [kinds.index(k) for k in walls for _ in walls[k]])]
        if walls
        else []
    )
    shells += [(p.triangles, [kinds.index(p.region)] * len(p.triangles)) for p in plates]
    shapes = [closed_manifold(tris, ids) for tris, ids in shells]
    union = m3.Manifold.batch_boolean(shapes, m3.OpType.Add).to_mesh()
    verts = np.asarray(union.vert_properties, dtype=float)[:, :3]
    tris = verts[np.asarray(union.tri_verts, dtype=np.int64)]
    face_kind = np.asarray(union.face_id, dtype=np.int64)
    lines = []
    for i, kind in enumerate(kinds):
        pick = face_kind == i
        if pick.any():
            normals = np.cross(tris[pick, 1] - tris[pick, 0], tris[pick, 2] - tris[pick, 0])
            normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
            lines += _solid_lines(kind, normals, tris[pick])
    path = Path(out_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
