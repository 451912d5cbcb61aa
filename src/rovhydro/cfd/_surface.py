"""Surfaces for a case: the vehicle built by ``rovhydro.geometry`` or the SUBOFF hull, as
ASCII STL with one ``solid <kind>`` per component kind (snappy patches ``body_<kind>``)."""

from __future__ import annotations

from pathlib import Path

from rovhydro.spec import Vehicle


def _write_stl(surface, path: str | Path) -> Path:
    kinds = surface.face_kind
    lines = []
    for kind in sorted(set(kinds.tolist())):
        lines.append(f"solid {kind}")
        for n, tri in zip(
            surface.mesh.face_normals[kinds == kind],
            surface.mesh.triangles[kinds == kind],
            strict=True,
        ):
            lines += [f"  facet normal {n[0]:.6e} {n[1]:.6e} {n[2]:.6e}", "    outer loop"]
            lines += [f"      vertex {p[0]:.9e} {p[1]:.9e} {p[2]:.9e}" for p in tri]
            lines += ["    endloop", "  endfacet"]
        lines.append(f"endsolid {kind}")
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
    :func:`rovhydro.geometry.remove_components`) as STL, one ``solid <kind>`` per kind."""
    from rovhydro.geometry import build_surface

    return _write_stl(build_surface(components), path)


def write_suboff_stl(path: str | Path) -> Path:
    """The SUBOFF AFF-1 hull centred on the origin (nose at +L_OA/2, forward +x) as STL."""
    from rovhydro.geometry import L_OA, Pose, SuboffHull, build_surface

    hull = SuboffHull(name="hull", kind="hull", pose=Pose((0.5 * L_OA, 0.0, 0.0)))
    return _write_stl(build_surface([hull], segments=64), path)
