"""Typed geometry components: a primitive, its sizes and a pose in the body frame.

TOML syntax (section ``[geometry]`` of a vehicle file; all lengths in m, angles in degrees,
the body frame is FRD: x forward, y starboard, z down)::

    [[geometry.component]]
    name = "buoyancy"
    shape = "buoyancy_block"       # box | cylinder | box_frame | buoyancy_block | suboff_hull
    kind = "buoyancy"              # optional; default from the shape (see DEFAULT_KIND)
    position_m = [0.0, 0.0, -0.30] # centre of the primitive in the body frame
    rotation_deg = [0, 0, 0]       # roll, pitch, yaw of the primitive (z-y-x, Fossen Eq. 2.18)
    size_m = [1.88, 1.13, 0.46]    # box, box_frame, buoyancy_block: extents along local x, y, z
    head = { variant = "convex", chamfer_deg = 27.5, arc_straight_m = 0.29 }

    [[geometry.component]]
    name = "thruster-duct"
    shape = "cylinder"
    radius_m = 0.08
    length_m = 0.25
    axis = "x"                     # cylinder axis in the local frame
    mirror_y = true                # adds a port copy "<name>-port" at −y
    flooded = true                 # shape for the flow, but displaces no water

Other fields: ``edge = "round" | "chamfer"`` with ``edge_m`` (boxes), ``member_m`` (square bar
width of a ``box_frame``: 12 bars along the edges of ``size_m``). Kinds: ``buoyancy``,
``frame`` (frame members, vertical posts), ``skid``, ``cuboid`` (payload and equipment boxes),
``cylinder`` (cylindrical members: thrusters, housings), ``hull``, ``body`` (the default of a
``mesh``: a whole vehicle or assembly from CAD). Seed 001 §5.2's
simplification cases remove ``cuboid`` (case 1), ``cylinder`` (case 2) or both (case 3);
buoyancy, frame, skids, hulls and bodies are never removed.

A CAD file is a component too (read, repaired and decimated by :mod:`._mesh_import`)::

    [[geometry.component]]
    name = "vehicle"
    shape = "mesh"
    file = "rov.step"              # STL, OBJ, PLY, GLB, STEP, IGES; relative to the TOML
    units = "mm"                   # m | mm | in (STEP/IGES state their own)
    axes = "x-forward,y-left,z-up" # the CAD frame in body terms (any right-handed one)
    kind = "frame"                 # optional (default "body"); position_m, rotation_deg,
                                   # flooded and mirror_y as for any component
    wrap_m = 0.01                  # opt-in: voxel-wrap a non-solid assembly at 10 mm
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from rovhydro.spec import rotation_matrix_deg
from rovhydro.spec._geometry import (
    BODY_AXES,
    DEFAULT_KIND,
    ComponentSpec,
    GeometrySpec,
    HeadSpec,
    Vector3,
    vector3,
)

NEVER_REMOVED = ("buoyancy", "frame", "skid", "hull", "body")
CASE_REMOVES = {0: (), 1: ("cuboid",), 2: ("cylinder",), 3: ("cuboid", "cylinder")}


@dataclass(frozen=True)
class Pose:
    """Position [m] of the primitive's centre and its roll/pitch/yaw [deg] in the body frame."""

    position_m: Vector3 = (0.0, 0.0, 0.0)
    rotation_deg: Vector3 = (0.0, 0.0, 0.0)

    def rotation_matrix(self) -> np.ndarray:
        """R(Θ) from the local to the body frame, z-y-x convention (Fossen 2021, Eq. 2.18)."""
        return rotation_matrix_deg(self.rotation_deg)

    def matrix(self) -> np.ndarray:
        """4x4 homogeneous transform local → body."""
        out = np.eye(4)
        out[:3, :3] = self.rotation_matrix()
        out[:3, 3] = self.position_m
        return out

    def mirrored_y(self) -> Pose:
        x, y, z = self.position_m
        roll, pitch, yaw = self.rotation_deg
        return Pose((x, -y, z), (-roll, pitch, -yaw))


@dataclass(frozen=True)
class Component:
    """Common data: ``name``, ``kind`` tag, ``pose`` and whether it is ``flooded``."""

    name: str
    kind: str
    pose: Pose = field(default_factory=Pose)
    flooded: bool = False

    def members(self) -> list[Component]:
        """The elementary boxes and cylinders this component is made of (itself by default)."""
        return [self]


@dataclass(frozen=True)
class Box(Component):
    """Rectangular prism ``size_m`` = (lx, ly, lz) along local axes; optional edge rounding."""

    size_m: Vector3 = (1.0, 1.0, 1.0)
    edge: str = "sharp"
    edge_m: float = 0.0


@dataclass(frozen=True)
class Cylinder(Component):
    """Closed circular cylinder of ``radius_m`` and ``length_m`` along local ``axis``."""

    radius_m: float = 0.1
    length_m: float = 1.0
    axis: str = "x"

    def axis_vector(self) -> np.ndarray:
        """Unit axis in the body frame."""
        local = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}[self.axis]
        return self.pose.rotation_matrix() @ np.array(local)


@dataclass(frozen=True)
class BoxFrame(Component):
    """Twelve square bars of width ``member_m`` along the edges of a box ``size_m``."""

    size_m: Vector3 = (1.0, 1.0, 1.0)
    member_m: float = 0.05

    def members(self) -> list[Component]:
        lx, ly, lz = self.size_m
        w = self.member_m
        half = np.array([lx, ly, lz]) / 2 - w / 2
        bars: list[Component] = []
        for axis in range(3):
            length = (lx, ly, lz)[axis]
            others = [a for a in range(3) if a != axis]
            for s1 in (-1, 1):
                for s2 in (-1, 1):
                    local = np.zeros(3)
                    local[others[0]] = s1 * half[others[0]]
                    local[others[1]] = s2 * half[others[1]]
                    size = [w, w, w]
                    size[axis] = length
                    centre = self.pose.matrix() @ np.append(local, 1.0)
                    bars.append(
                        Box(
                            f"{self.name}/bar{len(bars)}",
                            self.kind,
                            Pose(vector3(centre[:3]), self.pose.rotation_deg),
                            self.flooded,
                            vector3(size),
                        )
                    )
        return bars


@dataclass(frozen=True)
class BuoyancyHead:
    """Head of a buoyancy block after seed 002 §4 (reading and drawing in docs/).

    ``chamfer_deg``: parameter 1, angle of the upper front chamfer from the vertical front face
    (0° = baseline, 0–30°), over ``chamfer_height_m`` of the front face (default half the
    height). Convex variant: ``arc_straight_m``, parameter 2 (0–0.332 m at ROV-1000 scale), the
    setback of the lower arc plus straight segment. Concave variant: a concave quarter-ellipse
    cove at the lower front edge, ``concave_depth_m`` (parameter 2, 0.1–0.2 m) into the block
    and ``concave_height_m`` (parameter 3, 0.15–0.25 m) up the front face.
    """

    variant: str = "baseline"
    chamfer_deg: float = 0.0
    chamfer_height_m: float | None = None
    arc_straight_m: float = 0.0
    concave_depth_m: float = 0.0
    concave_height_m: float = 0.0


@dataclass(frozen=True)
class BuoyancyBlock(Component):
    """Buoyancy block ``size_m`` with a shaped head at its +x (forward) end."""

    size_m: Vector3 = (1.0, 1.0, 0.5)
    head: BuoyancyHead = field(default_factory=BuoyancyHead)


@dataclass(frozen=True)
class SuboffHull(Component):
    """DARPA SUBOFF bare hull (AFF-1); nose at ``pose`` position, axis along +x aft → −x.

    The hull runs from the nose at local x = 0 to the tail at x = −L_OA (forward is +x), scaled
    to ``length_m`` overall (default the model's L_OA = 14.291667 ft = 4.3561 m).
    """

    length_m: float = 4.3561  # L_OA = 14.291667 ft


@dataclass(frozen=True)
class MeshComponent(Component):
    """A solid read from a CAD ``file`` (absolute path), scaled by ``units`` and turned from
    its CAD frame ``axes`` to FRD, then placed by ``pose`` (the CAD origin at ``position_m``);
    ``mirrored`` reflects the placed solid in the x-z plane (the port copy of ``mirror_y``)."""

    file: str = ""
    units: str | None = None
    axes: str = BODY_AXES
    chordal_tolerance_m: float | None = None
    wrap_m: float | None = None
    max_triangles: int | None = None
    mirrored: bool = False


def _head(h: HeadSpec | None) -> BuoyancyHead:
    if h is None:
        return BuoyancyHead()
    return BuoyancyHead(
        h.variant,
        h.chamfer_deg,
        h.chamfer_height_m,
        h.arc_straight_m,
        h.concave_depth_m,
        h.concave_height_m,
    )


def component_from_spec(c: ComponentSpec, base_dir: str | Path = ".") -> Component:
    """One validated :class:`ComponentSpec` → its typed component (mesh files relative to
    ``base_dir``)."""
    kind = c.kind or DEFAULT_KIND[c.shape]
    common = (c.name, kind, Pose(vector3(c.position_m), vector3(c.rotation_deg)), c.flooded)
    size = vector3(c.size_m or (0.0, 0.0, 0.0))  # given for the shapes that use it (validated)
    if c.shape == "box":
        return Box(*common, size_m=size, edge=c.edge, edge_m=c.edge_m)
    if c.shape == "cylinder":
        return Cylinder(
            *common, radius_m=float(c.radius_m or 0), length_m=float(c.length_m or 0), axis=c.axis
        )
    if c.shape == "box_frame":
        return BoxFrame(*common, size_m=size, member_m=float(c.member_m or 0))
    if c.shape == "buoyancy_block":
        return BuoyancyBlock(*common, size_m=size, head=_head(c.head))
    if c.shape == "mesh":
        return MeshComponent(
            *common,
            file=str((Path(base_dir) / str(c.file)).resolve()),
            units=c.units,
            axes=str(c.axes),
            chordal_tolerance_m=c.chordal_tolerance_m,
            wrap_m=c.wrap_m,
            max_triangles=c.max_triangles,
        )
    return SuboffHull(*common, length_m=c.length_m or SuboffHull.length_m)


def components_from_spec(spec: GeometrySpec | dict) -> list[Component]:
    """The ``[geometry]`` section (validated model or raw mapping) → typed components.

    ``mirror_y = true`` adds a port copy named ``<name>-port`` at −y.
    """
    if isinstance(spec, dict):
        spec = GeometrySpec.model_validate(spec)
    out: list[Component] = []
    for c in spec.component:
        comp = component_from_spec(c, spec._base_dir)
        out.append(comp)
        if c.mirror_y and isinstance(comp, MeshComponent):  # a true reflection of the solid
            out.append(replace(comp, name=f"{comp.name}-port", mirrored=True))
        elif c.mirror_y:
            out.append(replace(comp, name=f"{comp.name}-port", pose=comp.pose.mirrored_y()))
    return out


def simplify(components: list[Component], case: int) -> list[Component]:
    """Seed 001 §5.2: case 1 drops all ``cuboid``, case 2 all ``cylinder``, case 3 both kinds.

    Case 0 returns the components unchanged. Buoyancy, frame, skids and hulls stay.
    """
    if case not in CASE_REMOVES:
        raise ValueError(f"case = {case}: give 0 (none), 1 (no cuboids), 2 (no cylinders) or 3")
    return [c for c in components if c.kind not in CASE_REMOVES[case]]
