"""Perforated plates in the CFD: a porous cellZone with a Darcy–Forchheimer resistance.

A ``perforated_plate`` component of open-area ratio β > :data:`MIN_OPEN_AREA_RATIO` is not a
wall in the CFD: its closed outline (the watertight box of ``rovhydro.geometry``) is handed
to the case as an STL solid of its own, ``solid porous:<region>:<index>:beta=<β>`` (the
vehicle STL carries it, so a campaign's surface hash and copy keep it), snappyHexMesh makes
the cells inside it a cellZone (``cellZoneInside inside``, ``faceType internal``: no patch),
and ``system/fvOptions`` gives that zone an ``explicitPorositySource`` with the
``DarcyForchheimer`` model whose inertial coefficient reproduces the plate's pressure-loss
coefficient K(β) of the build-up (:func:`rovhydro.empirical.perforated_plate_resistance`,
Idelchik 1986 Diagram 8-1; one home of the law). A plate at β ≤ 0.05 stays a solid wall.

The coefficient (:func:`forchheimer_coefficients`). OpenFOAM v1912's DarcyForchheimer
(``src/finiteVolume/cfdTools/general/porosityModel/DarcyForchheimer``) adds to the momentum
equation the sink S = −(μ D + ½ ρ |U| F)·U per unit volume, F the tensor ``f`` of the
dictionary ("the leading 0.5 is from 1/2*rho" in ``calcTransformModelData``). With D = 0 and
the flow along the plate normal through a zone of thickness t_zone, dp/dn = ½ ρ f_n U², so
Δp = ½ ρ U² · f_n · t_zone; Idelchik's Δp = K · ½ ρ U² on the approach velocity U (which is
the superficial velocity OpenFOAM solves for in the zone) gives

    f_n = K / t_zone.

t_zone is the *meshed* zone's thickness, its cell volume over the plate's area
(t_zone = V_zone / A): the force Σ ½ ρ f_n |U| U V over the zone then integrates to
K · ½ ρ U² · A for a uniform U, whatever the castellation made of the thickness. The case is
written with the real thickness t (the design value, a complete case on its own) and the
runner rewrites ``fvOptions`` with t_zone after meshing, from the zone volume checkMesh
reports ("Checking basic cellZone addressing", ``rovhydro.cfd._runner.parse_check_mesh``).
snappy snaps the zone's faces onto the plate's surface, so t_zone comes out close to t (the
0.02 m plate of the test: 0.0008000 m³ meshed for 0.0008 m³).

In the plate's plane the resistance is :data:`IN_PLANE_FACTOR` × f_n: flow cannot run along
the plate inside its holes (the plate straightens the flow through it; Fluent's guide and
v1912's ``simpleCar`` tutorial use 1000 × for such directional media). The factor is 10, not
1000: the model puts tr(Cd) on the diagonal and the rest explicitly, so a large factor slows
SIMPLE without changing the normal load — on the 0.2 m plate of the test at β = 0.7 (mesh
level 0, contended 2-core machine) 10 × took 111 iterations to C_D 0.621, 100 × 288 to 0.619;
isotropic (1 ×) 101 to 0.658, its in-plane resistance too weak to keep the flow through the
plate from spilling sideways within it.

The drag of the plate is the porous force: every ``forces`` / ``forceCoeffs`` object of a case
with porous zones has ``porosity true`` (v1912 ``forces::calcForcesMoment``: the force
``porosityModel::force`` returns on the zone's cells, reaction of the sink: along the flow),
and ``force.dat`` gets the ``(porous_x porous_y porous_z)`` column, its total includes it.

The resistance acts on the velocity of the water relative to the plate. A towed case solves
it (``U``); an SRF case solves ``Urel`` in the frame turning with the body, and its zones name
that field (``UNames (Urel)``, a zone entry's ``velocity``); MRF and turning-mesh cases solve
the absolute velocity, which v1912's porosity would resist as it is, so they mesh the plates
as walls (``rovhydro.cfd._rotating``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._foamdict import write_foam

# a perforated plate at or below this open-area ratio is meshed as a solid wall: DNV-RP-H103
# treats a plate of p ≤ 5 % as solid for its added mass (rovhydro.geometry's
# perforated_added_mass_factor is 1 there) and Idelchik's K(0.05) ≈ 1080: what passes is a
# trickle a porous zone would only make stiff
MIN_OPEN_AREA_RATIO = 0.05
ZONE_CELLS = 2.0  # surface cells across the plate's thickness (at least one full cell layer)
IN_PLANE_FACTOR = 10.0  # in-plane over normal inertial resistance (module docstring)
POROUS_PREFIX = "porous"
FV_OPTIONS = "system/fvOptions"
VELOCITY = "U"  # the field a zone resists by default (a towed case's solved velocity)
SRF_VELOCITY = "Urel"  # an SRF case's: the water's velocity relative to the turning body
_SOLID = re.compile(r"^porous:(?P<region>[^:\s]+):(?P<index>\d+):beta=(?P<beta>[0-9.eE+-]+)$")


def is_porous(open_area_ratio: float) -> bool:
    """Whether a perforated plate of ``open_area_ratio`` β is a porous zone in the CFD (β >
    :data:`MIN_OPEN_AREA_RATIO`; below it is a wall)."""
    return float(open_area_ratio) > MIN_OPEN_AREA_RATIO


def porous_solid_name(region: str, index: int, open_area_ratio: float) -> str:
    """The STL solid name that carries a porous plate: ``porous:<region>:<index>:beta=<β>``."""
    region = re.sub(r"[:\s]", "_", region) or "panel"
    return f"{POROUS_PREFIX}:{region}:{int(index)}:beta={float(open_area_ratio):.12g}"


def parse_porous_solid(name: str) -> tuple[str, int, float] | None:
    """(region, index, β) of a porous solid name, None for a wall kind."""
    m = _SOLID.match(name)
    if m is None:
        return None
    return m["region"], int(m["index"]), float(m["beta"])


@dataclass(frozen=True, eq=False)
class PorousPlate:
    """One porous plate of a case: its cellZone ``zone``, CFD ``region``, β and its closed
    outline (n, 3, 3) [m]; normal, thickness [m] and face area [m²] from that box."""

    zone: str
    region: str
    open_area_ratio: float
    triangles: np.ndarray = field(repr=False)

    def _moments(self) -> tuple[np.ndarray, np.ndarray, float]:
        t = self.triangles
        cross = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        area = 0.5 * np.linalg.norm(cross, axis=1)
        unit = cross / np.maximum(2.0 * area[:, None], 1e-300)
        # Σ A n nᵀ of a box a × b × t: eigenvalues 2ab (along the normal), 2at, 2bt
        values, vectors = np.linalg.eigh(np.einsum("i,ij,ik->jk", area, unit, unit))
        volume = float(np.einsum("ij,ij->", t.mean(axis=1), cross) / 6.0)  # divergence thm
        return values, vectors, volume

    @property
    def normal(self) -> tuple[float, float, float]:
        """Unit normal of the plate's faces (body frame), its largest component positive."""
        _, vectors, _ = self._moments()
        n = vectors[:, -1]
        n = n if n[np.argmax(np.abs(n))] > 0 else -n
        return float(n[0]), float(n[1]), float(n[2])

    @property
    def area_m2(self) -> float:
        """Area of one face of the plate (its frontal area along the normal) [m²]."""
        values, _, _ = self._moments()
        return float(values[-1] / 2.0)

    @property
    def volume_m3(self) -> float:
        """Volume of the outline [m³]."""
        return abs(self._moments()[2])

    @property
    def thickness_m(self) -> float:
        """Thickness t = volume / face area [m] (exact for the box)."""
        return self.volume_m3 / self.area_m2

    @property
    def resistance(self) -> float:
        """K = Δp / (½ρU²) [-] of the plate: the build-up's law (Idelchik 1986, Diagram 8-1),
        :func:`rovhydro.empirical.perforated_plate_resistance`."""
        from rovhydro.empirical import perforated_plate_resistance

        return perforated_plate_resistance(self.open_area_ratio)


def closed_manifold(tris: np.ndarray, face_id=None):
    """A manifold3d solid of a closed triangle soup (n, 3, 3) [m] (vertices merged);
    ``face_id``: a label per triangle, kept through booleans (``MeshGL.face_id``)."""
    import manifold3d as m3
    import trimesh

    mesh = trimesh.Trimesh(
        vertices=tris.reshape(-1, 3), faces=np.arange(3 * len(tris)).reshape(-1, 3), process=False
    )
    mesh.merge_vertices()
    gl = m3.Mesh(
        vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
        tri_verts=np.asarray(mesh.faces, dtype=np.uint32),
        face_id=None if face_id is None else np.asarray(face_id, dtype=np.uint32),
    )
    return m3.Manifold(gl)


def fluid_volumes(plates: list[PorousPlate], walls: np.ndarray) -> dict[str, float]:
    """Volume [m³] of each plate outside the walls (closed triangles (n, 3, 3) [m]): the part
    a zone can mesh — a panel's edge held in a frame bar is inside the bar. A wall surface
    manifold3d cannot take (an imported mesh) leaves the whole volume."""
    out = {p.zone: p.volume_m3 for p in plates}
    if not len(walls):
        return out
    solid = closed_manifold(walls)
    if solid.status().name != "NoError" or solid.is_empty():
        return out
    for p in plates:
        out[p.zone] = float((closed_manifold(p.triangles) - solid).volume())
    return out


def split_porous(
    solids: dict[str, np.ndarray],
) -> tuple[dict[str, np.ndarray], list[PorousPlate]]:
    """The wall solids (kind → triangles) and the porous plates of an STL's solids."""
    walls: dict[str, np.ndarray] = {}
    plates = []
    for name, tris in solids.items():
        parsed = parse_porous_solid(name)
        if parsed is None:
            walls[name] = tris
            continue
        region, index, beta = parsed
        plates.append(PorousPlate(f"{POROUS_PREFIX}_{index}", region, beta, tris))
    return walls, sorted(plates, key=lambda p: p.zone)


def surface_kinds(solids: dict[str, np.ndarray]) -> list[str]:
    """The kinds a user may name (``--refine-kind``) of an STL's solids: its wall kinds and
    the CFD regions of its porous plates, sorted."""
    walls, plates = split_porous(solids)
    return sorted(set(walls) | {p.region for p in plates})


def forchheimer_coefficients(resistance: float, zone_thickness_m: float) -> tuple[float, float]:
    """(f_n, f_in-plane) [1/m] of v1912's DarcyForchheimer for a plate of pressure-loss
    coefficient K = ``resistance`` meshed as a zone ``zone_thickness_m`` thick: f_n = K / t_zone
    (module docstring: Δp = ½ρU²·f_n·t_zone = K·½ρU²), in plane :data:`IN_PLANE_FACTOR` f_n."""
    if not (math.isfinite(resistance) and resistance > 0):
        raise ValueError(f"porous plate: resistance K = {resistance} must be > 0")
    if not (math.isfinite(zone_thickness_m) and zone_thickness_m > 0):
        raise ValueError(
            f"porous plate: zone thickness {zone_thickness_m} m must be > 0 (the zone has no "
            "cells: refine the plate with --refine-kind REGION=LEVEL)"
        )
    f_n = resistance / zone_thickness_m
    return f_n, IN_PLANE_FACTOR * f_n


def _in_plane(normal: np.ndarray) -> np.ndarray:
    helper = np.array([0.0, 0.0, 1.0]) if abs(normal[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e2 = helper - (helper @ normal) * normal
    return e2 / np.linalg.norm(e2)


def fv_options(zones: list[dict], zone_thickness_m: dict[str, float]) -> dict:
    """``system/fvOptions`` entries: one ``explicitPorositySource`` (DarcyForchheimer, D = 0)
    per zone of ``zones`` (the case record's ``porous_zones``, :func:`porous_record`), its
    local e1 the plate normal; ``zone_thickness_m``: t_zone per zone [m].

    A zone's ``velocity`` (default ``U``) names the field the resistance acts on: v1912's
    ``explicitPorositySource::read`` takes ``UNames`` from its coefficients (default ``U``),
    and the sink must act on the velocity of the water relative to the plate — in an SRF
    case the solved ``Urel`` (:data:`SRF_VELOCITY`, ``rovhydro.cfd._rotating``)."""
    out = {}
    for z in zones:
        f_n, f_t = forchheimer_coefficients(z["resistance_k"], zone_thickness_m[z["zone"]])
        n = np.asarray(z["normal"], dtype=float)
        velocity = z.get("velocity", VELOCITY)
        out[z["zone"]] = {
            "type": "explicitPorositySource",
            "active": True,
            "explicitPorositySourceCoeffs": {
                **({} if velocity == VELOCITY else {"UNames": (velocity,)}),
                "type": "DarcyForchheimer",
                "selectionMode": "cellZone",
                "cellZone": z["zone"],
                "DarcyForchheimerCoeffs": {
                    "d": "d [0 -2 0 0 0 0 0] (0 0 0)",
                    "f": f"f [0 -1 0 0 0 0 0] ({f_n:.10g} {f_t:.10g} {f_t:.10g})",
                    "coordinateSystem": {
                        "origin": (0.0, 0.0, 0.0),
                        "e1": tuple(float(c) for c in n),
                        "e2": tuple(float(c) for c in _in_plane(n)),
                    },
                },
            },
        }
    return out


def write_fv_options(case: Path, zones: list[dict], zone_thickness_m: dict[str, float]) -> None:
    """Write ``system/fvOptions`` for ``zones`` (:func:`fv_options`)."""
    write_foam(case / FV_OPTIONS, fv_options(zones, zone_thickness_m))


def porous_record(plates: list[PorousPlate], walls: np.ndarray | None = None) -> list[dict]:
    """The case record's ``porous_zones``: per plate what made its coefficients.

    ``walls``: the wall triangles (n, 3, 3) [m]; a plate's part inside them is no fluid:
    ``fluid_volume_m3`` (:func:`fluid_volumes`) and ``fluid_area_m2`` = that / thickness, the
    volume the zone is audited against and the area its thickness V_zone / A is taken on."""
    fluid = fluid_volumes(plates, np.zeros((0, 3, 3)) if walls is None else walls)
    return [
        {
            "zone": p.zone,
            "region": p.region,
            "open_area_ratio": p.open_area_ratio,
            "resistance_k": p.resistance,
            "normal": list(p.normal),
            "thickness_m": p.thickness_m,
            "area_m2": p.area_m2,
            "volume_m3": p.volume_m3,
            "fluid_volume_m3": fluid[p.zone],
            "fluid_area_m2": fluid[p.zone] / p.thickness_m,
            "stl": f"constant/triSurface/{p.zone}.stl",
        }
        for p in plates
    ]
