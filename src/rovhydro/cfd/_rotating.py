"""Cases of a body turning steadily: MRF (the default), SRF, and a rotating-mesh reference.

A captive rotating run holds the body at ν = (u, v, w, p, q, r): its points move with
V + Ω × (x − x_ref). Three ways to compute the steady load:

- **MRF** (:func:`write_mrf_case`, ``simpleFoam`` + ``constant/MRFProperties``): a spherical
  cell zone around the body, centred on the reference point (the CG), turns with Ω; the outer
  domain is stationary and holds the towing stream −V (nothing for a pure rotation: the water
  at rest, entrained and left freely through ``inletOutlet``/fixed-pressure faces). The zone
  is axisymmetric about the axis, so for a pure rotation the frozen interface is exact; for
  u + r (rotating arm) the body sees the right instantaneous velocity field and a straight
  rather than curved far wake (the arm approximation, good for R = U/r ≫ L).

  **The frame of a rotating arm** (issue 23). The solved velocity U is the water's velocity
  relative to a frame that moves with the body origin O without turning (far field −V). That
  frame is not inertial: O runs on a circle, with the centripetal acceleration
  a_O = Ω × V (yaw: Ω = (0, 0, r), V = (u, 0, 0) → a_O = (0, u·r, 0), towards the arm centre
  R = u/r to starboard for r > 0). In the turning zone the momentum equation of that velocity
  is ∂U/∂t + ∇·(U_r U) + Ω × U + a_O = −∇p/ρ + …; OpenFOAM's MRF term is Ω × U alone (the
  equation of a frame whose origin is at rest). Without a_O the undisturbed stream U = −V
  needs ∇p = ρ Ω × V inside the zone: a false pressure gradient whose buoyancy-like pull on a
  body of volume ∇ is about −ρ∇·u·r in sway. :func:`write_mrf_case` adds the missing term as
  a momentum source in the zone, ``constant/fvOptions`` ``vectorSemiImplicitSource``
  (``volumeMode specific``: S_u = −a_O [m/s²] on the right-hand side), so that U = −V with a
  uniform pressure is again the exact undisturbed solution, as it is in the water at rest
  (``frame_acceleration=False`` writes the uncorrected set-up, for comparison only). Outside
  the zone the frozen stream −V is steady and uniform, where the unsteady term of the turning
  stream and −a_O cancel, so nothing is added there. Pure rotation (V = 0) has a_O = 0.

  An arm case turns **the whole domain** (``zone="domain"``, the default when V ≠ 0): with the
  source, U = −V is then the undisturbed flow everywhere, the outer faces keep it as
  ``nonRotatingPatches`` (the absolute stream of still water at any distance) and the near
  wake curves with the arm. Measured on a 0.2 m cube at r′ = rL/U = 0.3 against the
  rotating-mesh reference (:mod:`rovhydro.cfd._arm`): sway force +2.5 %, yaw moment +1.6 %;
  the sphere zone with the source +71 % in sway, without it (the old set-up) −249 %.
- **SRF** (:func:`write_srf_case`, ``SRFSimpleFoam``): the whole domain turns about the
  centre c; every outer face holds the undisturbed flow ``Urel = −Ω × (x − c)``. The fixed
  outer boundary over-constrains the wake where it leaves the domain: 28 % too much drag on a
  cube on a wide arm (docs/campaign.md). Kept as a comparison, and the case of a pure
  rotation of a vehicle with perforated plates: SRF solves Urel, the velocity relative to the
  body, so its porous zones resist the right velocity (:func:`_porous_on_relative_velocity`);
  MRF and the turning mesh solve the absolute U and mesh the plates solid, saying so
  (:data:`PLATE_AS_WALL`).
- **rotating mesh** (:func:`write_rotating_mesh_case`, ``pimpleFoam`` with a ``solidBody``
  ``rotatingMotion`` of the whole mesh about the reference point): the unsteady reference of
  a pure rotation, time-averaged (bench/rotation.py); forces are in the fixed frame, so only
  the moment about the axis is compared. About the arm centre it is the reference of a
  rotating arm (:func:`rovhydro.cfd.write_arm_reference_case`, loads taken to body axes).

Version note: OpenFOAM.com v1912 dictionaries (``MRFProperties``, ``SRFProperties``,
``dynamicMeshDict`` with ``motionSolver solidBody``); OpenFOAM.org v9+ restructured them.
"""

from __future__ import annotations

import math
import re
import shlex
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from ._case import write_body_case, write_record
from ._foamdict import write_foam
from ._spec import RunSpec

MRF_SOLVER = "simpleFoam"
SRF_SOLVER = "SRFSimpleFoam"
MESH_SOLVER = "pimpleFoam"
ROTATION_METHODS = ("mrf", "srf")
ZONE_NAME = "rotating"
ZONE_MARGIN = 1.15  # zone radius over the body's largest distance from the origin
SRF_INIT_SCRIPT = "initialiseUrel.sh"


def _vector(a) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in a)
    return (x, y, z)


def body_vertices(stl_path: str | Path) -> np.ndarray:
    from rovhydro.geometry import read_stl

    return np.asarray(read_stl(stl_path).vertices)


def fastest_point_velocity(
    omega_rad_s, centre_m, vertices: np.ndarray, translation_m_s=(0.0, 0.0, 0.0)
) -> np.ndarray:
    """Velocity [m/s] of the body's fastest surface point, V + Ω × (x − c): the nominal stream
    that sizes the mesh, the first cell and the inlet turbulence of a rotating run."""
    omega = np.asarray(omega_rad_s, dtype=float)
    velocity = np.asarray(translation_m_s, dtype=float) + np.cross(
        omega, vertices - np.asarray(centre_m, dtype=float)
    )
    return velocity[np.argmax(np.linalg.norm(velocity, axis=1))]


def _zone_radius(vertices: np.ndarray, origin: np.ndarray, record: dict) -> float:
    radius = ZONE_MARGIN * float(np.max(np.linalg.norm(vertices - origin, axis=1)))
    lower, upper = np.array(record["mesh"]["lower"]), np.array(record["mesh"]["upper"])
    room = float(min(np.min(origin - lower), np.min(upper - origin)))
    if radius >= 0.8 * room:
        raise ValueError(
            f"MRF zone radius {radius:.3g} m does not fit the domain (nearest face "
            f"{room:.3g} m from the origin): give a wider domain (e.g. --domain seed002)"
        )
    return radius


def _set_velocity_fields(case: Path, translation: np.ndarray) -> None:
    """The towing stream −V on the outer faces; with V = 0 the water at rest there."""
    from foamlib import FoamFieldFile

    velocity = FoamFieldFile(case / "0" / "U")
    pressure = FoamFieldFile(case / "0" / "p")
    outer = [
        p
        for p in velocity.boundary_field
        if velocity.boundary_field[p]["type"] == "freestreamVelocity"
    ]
    stream = [float(-c) for c in translation]
    velocity.internal_field = stream
    for patch in outer:
        if np.linalg.norm(translation) > 0:
            velocity.boundary_field[patch] = {
                "type": "freestreamVelocity",
                "freestreamValue": stream,
            }
        else:  # pure rotation: entrained water comes in at rest, leaves freely
            velocity.boundary_field[patch] = {
                "type": "inletOutlet",
                "inletValue": [0.0, 0.0, 0.0],
                "value": [0.0, 0.0, 0.0],
            }
            pressure.boundary_field[patch] = {"type": "fixedValue", "value": 0.0}


MRF_ZONES = ("sphere", "domain")
# the frame of an arm case (issue 23), part of an arm run's identity: cases written before it
# (a sphere zone, no frame source) are not reused
ARM_FRAME = "MRF zone = the domain, momentum source −Ω×V of the origin's acceleration"


def _outer_patches(case: Path) -> list[str]:
    from foamlib import FoamFieldFile

    velocity = FoamFieldFile(case / "0" / "U")
    return [
        p
        for p in velocity.boundary_field
        if velocity.boundary_field[p]["type"] == "freestreamVelocity"
    ]


def _zone_steps(
    case: Path, origin: np.ndarray, radius: float, box: tuple | None = None
) -> list[str]:
    """topoSet of the turning zone: a sphere about ``origin``, or every cell (``box``: the
    domain's (lower, upper) corners, widened)."""
    select = (
        {"source": "sphereToCell", "origin": tuple(float(c) for c in origin), "radius": radius}
        if box is None
        else {
            "source": "boxToCell",
            "boxes": (
                tuple(float(c) - 1.0 for c in box[0]),
                tuple(float(c) + 1.0 for c in box[1]),
            ),
        }
    )
    write_foam(
        case / "system" / "topoSetDict",
        {
            "actions": [
                {
                    "name": ZONE_NAME,
                    "type": "cellSet",
                    "action": "new",
                    **select,
                },
                {
                    "name": ZONE_NAME,
                    "type": "cellZoneSet",
                    "action": "new",
                    "source": "setToCellZone",
                    "set": ZONE_NAME,
                },
            ]
        },
    )
    return ["topoSet"]


def write_mrf_case(
    case_dir: str | Path,
    spec: RunSpec,
    stl_path: str | Path,
    omega_rad_s,
    translation_m_s=(0.0, 0.0, 0.0),
    *,
    frame_acceleration: bool = True,
    zone: str | None = None,
    shared_streams=None,
) -> dict:
    """The MRF case of a body at ν = (V, Ω) about ``spec.reference_point_m``; its record.

    The zone carries the momentum source −a_O = −Ω × V of the frame's own acceleration
    (module docstring) when V ≠ 0; ``frame_acceleration=False`` leaves it out (the set-up
    before issue 23, kept to measure the artefact).

    Parameters
    ----------
    zone : ``sphere`` (a sphere about the origin, 1.15 × the body's reach) or ``domain``
        (every cell turns; the outer faces are ``nonRotatingPatches`` holding the absolute
        stream −V, which is the undisturbed flow of the water at rest at any distance);
        None: ``domain`` for an arm (V ≠ 0, :data:`ARM_FRAME`), ``sphere`` for a pure rotation.
    spec : the run settings; its ``velocity`` is replaced by the nominal stream (fastest
        surface point) for sizing; forces are about ``reference_point_m`` in the body frame.
    omega_rad_s : Ω = (p, q, r) [rad/s], non-zero.
    translation_m_s : V = (u, v, w) [m/s] of the reference point (0 for a pure rotation).
    shared_streams : (m, 3) nominal velocities [m/s] (:func:`fastest_point_velocity`) of the
        runs that share this case's mesh — the arm runs of one speed (issue 23 item 6): the
        mesh is planned for all their directions (``write_body_case(shared_directions=…)``)
        and its first cell for the fastest, so their cases have the same meshing inputs
        (:func:`rovhydro.cfd.mesh_key`) whatever their rate; None: the run's own mesh.
    """
    case = Path(case_dir)
    omega = np.asarray(omega_rad_s, dtype=float)
    speed = float(np.linalg.norm(omega))
    if speed == 0.0:
        raise ValueError("omega_rad_s: an MRF case needs a non-zero rotation rate")
    translation = np.asarray(translation_m_s, dtype=float)
    origin = np.asarray(spec.reference_point_m, dtype=float)
    vertices = body_vertices(stl_path)
    nominal = fastest_point_velocity(omega, origin, vertices, translation)
    sizing, directions = nominal, None
    if shared_streams is not None:
        streams = np.atleast_2d(np.asarray(shared_streams, dtype=float))
        speeds = np.linalg.norm(streams, axis=1)
        if streams.shape[1] != 3 or not np.all(speeds > 0):
            raise ValueError("shared_streams: give an (m, 3) array of non-zero velocities [m/s]")
        directions = -streams / speeds[:, None]  # freestream directions, as write_body_case
        sizing = nominal / np.linalg.norm(nominal) * float(np.max(speeds))
    walls, fused = _walls_only(case, stl_path)
    record = write_body_case(
        case,
        replace(spec, velocity=_vector(sizing), solver=MRF_SOLVER),
        walls,
        shared_directions=directions,
    )
    if zone is None:
        zone = "domain" if np.any(translation) else "sphere"
    if zone not in MRF_ZONES:
        raise ValueError(f"zone {zone!r}: use one of {', '.join(MRF_ZONES)}")
    outer = _outer_patches(case)
    _set_velocity_fields(case, translation)
    if zone == "sphere":
        radius = _zone_radius(vertices, origin, record)
        steps = _zone_steps(case, origin, radius)
    else:
        lower, upper = np.array(record["mesh"]["lower"]), np.array(record["mesh"]["upper"])
        corners = np.array([[(lower, upper)[b >> i & 1][i] for i in range(3)] for b in range(8)])
        # the zone holds every cell: its radius is the farthest domain corner from the origin
        radius = float(np.max(np.linalg.norm(corners - origin, axis=1)))
        steps = _zone_steps(case, origin, radius, (lower.tolist(), upper.tolist()))
    write_foam(
        case / "constant" / "MRFProperties",
        {
            "MRF1": {
                "cellZone": ZONE_NAME,
                "active": True,
                "nonRotatingPatches": tuple(outer) if zone == "domain" else (),
                "origin": tuple(float(c) for c in origin),
                "axis": tuple(float(c) for c in omega / speed),
                "omega": speed,
            }
        },
    )
    acceleration = origin_acceleration(omega, translation)
    source = None
    if frame_acceleration and np.any(acceleration):
        source = [float(-a) for a in acceleration]
        write_foam(case / "constant" / "fvOptions", frame_source_dict(source))
    record["kind"] = "mrf"
    record["steps"] = [*record["steps"], *steps]
    record["rotation"] = {
        "method": "mrf",
        "omega_rad_s": omega.tolist(),
        "origin_m": origin.tolist(),
        "translation_m_s": translation.tolist(),
        "zone": zone,
        "zone_radius_m": radius,
        "nominal_velocity_m_s": nominal.tolist(),
        # the arm runs whose mesh this case shares (their nominal velocities), or None
        "shared_streams_m_s": None
        if shared_streams is None
        else np.atleast_2d(np.asarray(shared_streams, dtype=float)).tolist(),
        # the frame (issue 23): O's centripetal acceleration a_O = Ω × V [m/s²] and the
        # momentum source −a_O of the zone (None: not added)
        "origin_acceleration_m_s2": acceleration.tolist(),
        "frame_source_m_s2": source,
    }
    if fused:
        record["porous_as_walls"] = {"plates": fused, "note": plate_as_wall_note(fused, "MRF")}
    return write_record(case, record)


ROTATING_WALLS = "surface-walls.stl"  # the surface of a rotating case, porous plates solid
# what an MRF or turning-mesh run says of its perforated plates (the case record's
# ``porous_as_walls``, the run's message, the campaign's forces.csv notes)
PLATE_AS_WALL = "perforated plate treated as wall in rotating run"


def _walls_only(case: Path, stl_path: str | Path) -> tuple[Path, list[dict]]:
    """The surface an MRF or turning-mesh case meshes, in ``case``: its perforated plates as
    solid walls (:func:`rovhydro.cfd._surface.porous_as_walls`), and the plates so fused
    (zone, region, β; the case record's ``porous_as_walls``).

    Both solve the absolute velocity U (MRF: simpleFoam with the Ω × U term in the zone; the
    turning mesh: pimpleFoam, U in the fixed frame), and v1912's porosity has no frame
    handling: ``porosityModel::addResistance`` sinks F·U of the matrix's own field
    (``explicitPorositySource``: ``UEqn.psi()``), with no MRF correction, so a zone would
    resist U instead of the velocity relative to the turning plate, U − Ω × r. An SRF case
    solves that relative velocity and keeps the zones (:func:`write_srf_case`)."""
    from ._audit import stl_solids
    from ._porous import split_porous
    from ._surface import porous_as_walls

    _, plates = split_porous(stl_solids(stl_path))
    fused = [
        {"zone": p.zone, "region": p.region, "open_area_ratio": p.open_area_ratio} for p in plates
    ]
    return porous_as_walls(stl_path, Path(case) / ROTATING_WALLS), fused


def plate_as_wall_note(fused: list[dict], method: str) -> str:
    """The sentence a run with perforated plates meshed as walls carries (the case record's
    ``porous_as_walls["note"]``): :data:`PLATE_AS_WALL`, the plates and why."""
    plates = ", ".join(f"{p['zone']} ({p['region']}, β = {p['open_area_ratio']:g})" for p in fused)
    return (
        f"{PLATE_AS_WALL}: {plates} meshed solid ({method} solves the absolute velocity; "
        "v1912's porosity would resist it, not the velocity relative to the plate; a pure "
        "rotation as an SRF case keeps the holes)"
    )


FRAME_SOURCE = "originAcceleration"


def origin_acceleration(omega_rad_s, translation_m_s) -> np.ndarray:
    """a_O = Ω × V [m/s²]: the acceleration of a body origin that moves at V (body axes) while
    the body turns at Ω — the centripetal acceleration of the arm, |a_O| = V²/R."""
    return np.cross(np.asarray(omega_rad_s, dtype=float), np.asarray(translation_m_s, dtype=float))


def frame_source_dict(source_m_s2) -> dict:
    """``constant/fvOptions`` of the frame source: S_u = ``source_m_s2`` [m/s²] on U in the
    rotating zone (v1912 ``vectorSemiImplicitSource``, ``volumeMode specific``: per unit
    volume of the kinematic momentum equation, i.e. an acceleration)."""
    return {
        FRAME_SOURCE: {
            "type": "vectorSemiImplicitSource",
            "active": True,
            "timeStart": 0.0,
            "duration": 1.0e9,
            "selectionMode": "cellZone",
            "cellZone": ZONE_NAME,
            "volumeMode": "specific",
            "injectionRateSuSp": {"U": (tuple(float(c) for c in source_m_s2), 0.0)},
        }
    }


def write_rotating_mesh_case(
    case_dir: str | Path,
    spec: RunSpec,
    stl_path: str | Path,
    omega_rad_s,
    revolutions: float = 3.0,
    steps_per_revolution: int = 360,
) -> dict:
    """The unsteady reference of a pure rotation: ``pimpleFoam``, the whole mesh turning.

    The mesh turns as a solid body about ``spec.reference_point_m`` (``solidBody``
    ``rotatingMotion``), the body wall moves with it (``movingWallVelocity``), the outer faces
    hold the water at rest. Runs ``revolutions`` turns at ``steps_per_revolution`` time steps;
    average the moment about the axis over the last turn(s).
    """
    case = Path(case_dir)
    omega = np.asarray(omega_rad_s, dtype=float)
    speed = float(np.linalg.norm(omega))
    if speed == 0.0:
        raise ValueError("omega_rad_s: a rotating-mesh case needs a non-zero rotation rate")
    origin = np.asarray(spec.reference_point_m, dtype=float)
    vertices = body_vertices(stl_path)
    nominal = fastest_point_velocity(omega, origin, vertices)
    period = 2.0 * math.pi / speed
    dt = period / steps_per_revolution
    steps = int(round(revolutions * steps_per_revolution))
    run_spec = replace(
        spec,
        velocity=_vector(nominal),
        solver=MESH_SOLVER,
        stopping=replace(
            spec.stopping, max_iterations=steps, tolerance=1e-12, window=max(2, steps // 4)
        ),
    )
    walls, fused = _walls_only(case, stl_path)
    record = write_body_case(case, run_spec, walls)
    _set_velocity_fields(case, np.zeros(3))
    from foamlib import FoamFieldFile, FoamFile

    velocity = FoamFieldFile(case / "0" / "U")
    for patch in list(velocity.boundary_field):
        if velocity.boundary_field[patch]["type"] == "noSlip":
            velocity.boundary_field[patch] = {"type": "movingWallVelocity", "value": [0.0] * 3}
    # the snappy wall patches are named body_<solid>: a regex entry covers them all
    control = FoamFile(case / "system" / "controlDict")
    control["deltaT"] = dt
    control["endTime"] = steps * dt
    control["writeInterval"] = steps * dt
    write_foam(
        case / "constant" / "dynamicMeshDict",
        {
            "dynamicFvMesh": "dynamicMotionSolverFvMesh",
            "motionSolver": "solidBody",
            "solidBodyMotionFunction": "rotatingMotion",
            "origin": tuple(float(c) for c in origin),
            "axis": tuple(float(c) for c in omega / speed),
            "omega": speed,
        },
    )
    solution = FoamFile(case / "system" / "fvSolution")
    solution["solvers"]['"pcorr.*"'] = {
        "solver": "GAMG",
        "smoother": "GaussSeidel",
        "tolerance": 1e-5,
        "relTol": 0.0,
    }
    solution["PIMPLE"]["correctPhi"] = False
    solution["PIMPLE"]["moveMeshOuterCorrectors"] = False
    record["kind"] = "rotating-mesh"
    record["rotation"] = {
        "method": "rotating-mesh",
        "omega_rad_s": omega.tolist(),
        "origin_m": origin.tolist(),
        "time_step_s": dt,
        "revolutions": revolutions,
    }
    if fused:
        record["porous_as_walls"] = {
            "plates": fused,
            "note": plate_as_wall_note(fused, "the turning mesh"),
        }
    return write_record(case, record)


# --- SRF (moved from rovhydro.campaign._rotation, issue 16 item 3) -------------------------


def _srf_velocity(case: Path) -> None:
    """``0/U`` → ``0/Urel``: ``SRFVelocity`` (relative no, absolute velocity 0) on every outer
    face, no slip on the body; zero-gradient pressure (its level set by ``pRefCell``).

    Measured on the 0.2 m cube: the inflow/outflow variant (``SRFFreestreamVelocity`` with
    fixed or ``outletInlet`` pressure) diverged within 100 iterations on v1912, so every
    outer face holds the undisturbed flow.
    """
    from foamlib import FoamFieldFile

    source = case / "0" / "U"
    target = case / "0" / "Urel"
    source.rename(target)
    field = FoamFieldFile(target)
    field["FoamFile"]["object"] = "Urel"
    field.internal_field = [0.0, 0.0, 0.0]  # replaced after meshing by _srf_init
    rest = [0.0, 0.0, 0.0]
    outer = [
        p for p in field.boundary_field if field.boundary_field[p]["type"] == "freestreamVelocity"
    ]
    for patch in outer:
        field.boundary_field[patch] = {
            "type": "SRFVelocity",
            "inletValue": rest,
            "relative": False,
            "value": rest,
        }
    pressure = FoamFieldFile(case / "0" / "p")
    for patch in outer:
        pressure.boundary_field[patch] = {"type": "zeroGradient"}


def _swap_velocity_name(value):
    if isinstance(value, str):
        return value.replace("(U|", "(Urel|U|") if value != "U" else "Urel"
    if isinstance(value, list | tuple):
        return [_swap_velocity_name(v) for v in value]
    return value


def _srf_dictionaries(case: Path, centre: np.ndarray, omega: np.ndarray) -> None:
    from foamlib import FoamFile

    control = FoamFile(case / "system" / "controlDict")
    control["application"] = SRF_SOLVER
    for name in list(control["functions"]):
        function = control["functions"][name]
        kind = function["type"]
        if kind in ("forces", "forceCoeffs"):
            function["U"] = "Urel"
        elif kind == "solverInfo":
            function["fields"] = _swap_velocity_name(list(function["fields"]))
        elif kind == "runTimeControl":
            for condition in list(function["conditions"]):
                entry = function["conditions"][condition]
                if "fields" in entry:
                    entry["fields"] = _swap_velocity_name(list(entry["fields"]))
    # the scheme and solver names of the velocity (keys like div(phi,U) and "(U|k|…)")
    schemes = case / "system" / "fvSchemes"
    text = schemes.read_text(encoding="utf-8")
    text = text.replace("grad(U)", "grad(Urel)").replace("(phi,U)", "(phi,Urel)")
    schemes.write_text(text, encoding="utf-8")
    solution_path = case / "system" / "fvSolution"
    text = solution_path.read_text(encoding="utf-8").replace('"(U|', '"(Urel|U|')
    text = re.sub(r"^(\s*)U(\s+[0-9.eE+-]+;)", r"\1U\2\n\1Urel\2", text, flags=re.M)
    solution_path.write_text(text, encoding="utf-8")
    solution = FoamFile(solution_path)
    solution["SIMPLE"]["pRefCell"] = 0
    solution["SIMPLE"]["pRefValue"] = 0.0
    speed = float(np.linalg.norm(omega))
    path = case / "constant" / "SRFProperties"
    path.touch()
    srf = FoamFile(path)
    srf["SRFModel"] = "rpm"
    srf["origin"] = [float(c) for c in centre]
    srf["axis"] = [float(c) for c in omega / speed]
    srf["rpmCoeffs"] = {"rpm": speed * 60.0 / (2.0 * math.pi)}


def _porous_on_relative_velocity(case: Path, record: dict) -> None:
    """Point an SRF case's porous zones at ``Urel``: SRFSimpleFoam solves the velocity
    relative to the rotating frame, in which the body is at rest, and its ``UrelEqn`` takes
    ``fvOptions(Urel)`` (v1912 ``SRFSimpleFoam/UrelEqn.H``), so the resistance sinks exactly
    the water's velocity relative to the plate; the load objects already read ``U Urel``
    (``porosityModel::force`` of that field). The runner rewrites ``fvOptions`` with the
    meshed thickness from the same zone entries, ``velocity`` kept."""
    zones = record.get("porous_zones")
    if not zones:
        return
    from ._porous import SRF_VELOCITY, write_fv_options

    for z in zones:
        z["velocity"] = SRF_VELOCITY
    write_fv_options(case, zones, {z["zone"]: float(z["thickness_m"]) for z in zones})


def write_srf_case(
    case_dir: str | Path,
    spec: RunSpec,
    stl_path: str | Path,
    omega_rad_s,
    centre_m,
    nu: tuple[float, ...] | None = None,
) -> dict:
    """The ``SRFSimpleFoam`` case of a body turning about the point ``centre_m`` [m].

    ``spec.velocity`` is replaced by the nominal stream (the fastest surface point); the
    initial field Urel = −Ω × (x − c) is set after meshing (``python -m
    rovhydro.cfd._srf_init``). ``nu`` is the run's body velocity, kept in the record.
    """
    case = Path(case_dir)
    omega = np.asarray(omega_rad_s, dtype=float)
    centre = np.asarray(centre_m, dtype=float)
    vertices = body_vertices(stl_path)
    nominal = fastest_point_velocity(omega, centre, vertices)
    nominal_spec = replace(spec, velocity=_vector(nominal))
    record = write_body_case(case, nominal_spec, stl_path)  # perforated plates: porous zones
    _srf_velocity(case)
    _srf_dictionaries(case, centre, omega)
    _porous_on_relative_velocity(case, record)
    record["kind"] = "srf"
    # the runner runs each step as `tool args` in the case (log.<tool>): a script for Python
    (case / SRF_INIT_SCRIPT).write_text(
        f"exec {shlex.quote(sys.executable)} -m rovhydro.cfd._srf_init\n", encoding="utf-8"
    )
    record["steps"] = [
        *record["steps"],
        "postProcess -func writeCellCentres -time 0",
        f"sh {SRF_INIT_SCRIPT}",
    ]
    record["spec"]["solver"] = SRF_SOLVER
    record["rotation"] = {
        "method": "srf",
        "nu": list(nu) if nu is not None else None,
        "centre_m": centre.tolist(),
        "omega_rad_s": omega.tolist(),
        "nominal_velocity_m_s": nominal.tolist(),
    }
    return write_record(case, record)
