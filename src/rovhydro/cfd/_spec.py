"""The typed specification of one CFD run: velocity, fluid, turbulence, walls, mesh, domain.

A run is described by the vehicle's velocity (u, v, w) in the body frame (x forward,
y starboard, z down); the freestream of the case is U∞ = −(u, v, w), so ``--direction +x``
(u = +speed) gives X < 0. Moments are taken about ``reference_point_m`` (the CG).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, field, replace
from enum import StrEnum
from typing import TYPE_CHECKING, Any

import numpy as np

from rovhydro.spec import DIRECTION_VECTORS, Fluid, direction_vector, vector3

if TYPE_CHECKING:
    from rovhydro.spec import Vehicle

TURBULENCE_MODELS = ("kOmegaSST", "kEpsilon", "RNGkEpsilon")
SOLVERS = ("simpleFoam", "pimpleFoam")
MESH_LEVELS = range(0, 6)
MESH_LEVEL_ALIASES = {"coarse": 1, "medium": 2, "fine": 3}
REFINEMENT_RATIO = math.sqrt(2.0)  # between consecutive mesh levels (background cell size)
DIRECTIONS = DIRECTION_VECTORS  # ±x, ±y, ±z → unit body-frame vectors (rovhydro.spec)
C_MU = 0.09
MAX_LAYERS = 15
# the mesh audit (rovhydro.cfd.audit_mesh): a surface kind must keep at least this fraction
# of its STL area and of each silhouette, and inflate none of them beyond its inverse
AUDIT_MIN_RATIO = 0.90
SURFACE_LEVEL = 3  # snappy level on the body and its feature edges (cell = background / 8)
MAX_SURFACE_LEVEL = 6  # member-aware refinement stops here (cell = background / 64)
MAX_REFINE_LEVEL = 7  # the finest snappy level --refine-kind may ask for (cell = background/128)


class WallTreatment(StrEnum):
    """Near-wall modelling: wall functions (y+ 30–100) or a low-Re mesh (y+ ≈ 1, seed 002)."""

    WALL_FUNCTIONS = "wall-functions"
    LOW_RE = "low-re"

    @property
    def default_y_plus(self) -> float:
        return 50.0 if self is WallTreatment.WALL_FUNCTIONS else 1.0


def mesh_level(value: int | str) -> int:
    """A mesh level 0…5 from an integer or an alias (``coarse`` 1, ``medium`` 2, ``fine`` 3)."""
    if isinstance(value, str):
        key = value.strip().lower()
        if key in MESH_LEVEL_ALIASES:
            return MESH_LEVEL_ALIASES[key]
        try:
            value = int(key)
        except ValueError:
            raise ValueError(
                f"mesh level {value!r}: use an integer 0…5 or coarse / medium / fine"
            ) from None
    if value not in MESH_LEVELS:
        raise ValueError(f"mesh level {value}: use an integer 0…5 (coarse=1, medium=2, fine=3)")
    return int(value)


@dataclass(frozen=True)
class Domain:
    """Background domain in lengths L of the body along the flow.

    ``upstream`` / ``downstream``: from the body to the inlet / outlet; ``width`` / ``height``:
    the total cross-flow size of the domain.
    """

    upstream: float
    downstream: float
    width: float
    height: float
    name: str = ""

    def __post_init__(self) -> None:
        for key in ("upstream", "downstream", "width", "height"):
            if getattr(self, key) <= 0:
                raise ValueError(f"domain.{key} = {getattr(self, key)}: must be > 0 body lengths")


# seed 001 §3.1: 3.5 L to the inlet, 7.5 L to the outlet, height and width 3.5 L.
SEED001_DOMAIN = Domain(3.5, 7.5, 3.5, 3.5, "seed001")
# seed 002 §2.6: 12 L long (split as seed 001: 3.5 L + L + 7.5 L), 8 L wide and high.
SEED002_DOMAIN = Domain(3.5, 7.5, 8.0, 8.0, "seed002")
DOMAINS = {"seed001": SEED001_DOMAIN, "seed002": SEED002_DOMAIN}


def domain_from_text(text: str) -> Domain:
    """A named domain (``seed001``, ``seed002``) or four lengths ``UP,DOWN,WIDTH,HEIGHT`` [L]."""
    if text in DOMAINS:
        return DOMAINS[text]
    try:
        sizes = [float(x) for x in text.split(",")]
    except ValueError:
        sizes = []
    if len(sizes) != 4:
        raise ValueError(
            f"--domain {text!r}: use {', '.join(DOMAINS)} or four lengths "
            "UP,DOWN,WIDTH,HEIGHT (in body lengths)"
        )
    upstream, downstream, width, height = sizes
    return Domain(upstream, downstream, width, height, name="custom")


@dataclass(frozen=True)
class InletTurbulence:
    """Freestream turbulence: intensity I [-] and eddy-viscosity ratio ν_t/ν [-]."""

    intensity: float = 0.01
    viscosity_ratio: float = 10.0

    def __post_init__(self) -> None:
        if not 0 < self.intensity < 1:
            raise ValueError(f"inlet.intensity = {self.intensity}: give a fraction, e.g. 0.01")
        if self.viscosity_ratio <= 0:
            raise ValueError(f"inlet.viscosity_ratio = {self.viscosity_ratio}: must be > 0")

    def k(self, speed: float) -> float:
        """Turbulent kinetic energy k = 3/2 (I U)² [m²/s²]."""
        return 1.5 * (self.intensity * speed) ** 2

    def omega(self, speed: float, nu: float) -> float:
        """Specific dissipation ω = k / ν_t [1/s]."""
        return self.k(speed) / (self.viscosity_ratio * nu)

    def epsilon(self, speed: float, nu: float) -> float:
        """Dissipation ε = C_μ k² / ν_t [m²/s³]."""
        return C_MU * self.k(speed) ** 2 / (self.viscosity_ratio * nu)


@dataclass(frozen=True)
class StoppingRule:
    """Converged when the moving average of every force and moment changes by less than
    ``tolerance`` (a fraction) over ``window`` iterations; forces are scaled by the run's
    largest load as a force (the largest mean force, or the largest mean moment over the
    reference length if larger), moments by that force times the reference length."""

    tolerance: float = 0.01
    window: int = 50
    max_iterations: int = 400

    def __post_init__(self) -> None:
        if not 0 < self.tolerance < 1:
            raise ValueError(f"stopping.tolerance = {self.tolerance}: give a fraction, e.g. 0.01")
        if self.window < 2 or self.max_iterations < 2 * self.window:
            raise ValueError(
                f"stopping: window {self.window}, max_iterations {self.max_iterations}; need "
                "window ≥ 2 and max_iterations ≥ 2·window"
            )


@dataclass(frozen=True)
class RunSpec:
    """One steady (or unsteady) run of a body in a uniform stream.

    Parameters
    ----------
    velocity : (u, v, w) of the vehicle in the body frame [m/s]; freestream U∞ = −velocity.
    fluid : density and kinematic viscosity.
    reference_point_m : moment reference point in the body frame [m] (the CG).
    turbulence_model : ``kOmegaSST`` (default), ``kEpsilon`` or ``RNGkEpsilon`` (as seed 001;
        wall functions only).
    wall_treatment : wall functions (y+ 30–100) or low-Re (y+ ≈ 1, smooth hulls only).
    y_plus : target y+ of the first cell [-] (default 50 with wall functions, 1 low-Re).
    mesh_level : 0…5; consecutive levels differ by √2 in cell size.
    n_layers : prism layers; None grows them from the first cell at ``layer_expansion`` until
        the last is half the surface cell (at most :data:`MAX_LAYERS`).
    member_cells : member-aware refinement: each surface region (STL solid) is refined until
        its thinnest member is at least this many surface cells across [-] (None: every
        region at the same snappy level).
    background_extent_m : the length [m] the background cell of a mesh level scales with
        (None: the body's largest extent). A study of one body stretched to several sizes
        (``rovhydro study dimensions``) fixes it to the baseline's, so every size is meshed
        with the same cells.
    refine_kind : per-kind refinement, ``{kind: snappy level}`` (0…:data:`MAX_REFINE_LEVEL`):
        the surface region (STL solid) of that kind is meshed at that level whatever
        ``member_cells`` gives it (``--refine-kind KIND=LEVEL``); stored as sorted pairs.
    audit_min_ratio : the mesh audit's threshold [-]: each kind keeps at least this fraction
        of its STL area and silhouettes and inflates none beyond 1 / ratio (0: accept every
        mesh). Not part of a campaign run's identity: the mesh does not depend on it.
    auto_refine : when the audit refuses a snapped mesh, raise the snappy level of each kind
        it flags by one and mesh again, at most ``AUTO_REFINE_LEVELS`` times
        (``rovhydro.cfd._runner``); a kind of ``refine_kind`` is never raised. False
        (``--no-auto-refine``): refused at the levels written.
    """

    velocity: tuple[float, float, float]
    fluid: Fluid
    reference_point_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    turbulence_model: str = "kOmegaSST"
    wall_treatment: WallTreatment = WallTreatment.WALL_FUNCTIONS
    y_plus: float | None = None
    inlet: InletTurbulence = field(default_factory=InletTurbulence)
    mesh_level: int = 1
    domain: Domain = SEED001_DOMAIN
    n_layers: int | None = None
    layer_expansion: float = 1.3
    stopping: StoppingRule = field(default_factory=StoppingRule)
    solver: str = "simpleFoam"
    n_procs: int = 1
    member_cells: float | None = None
    background_extent_m: float | None = None
    refine_kind: tuple[tuple[str, int], ...] = ()
    audit_min_ratio: float = AUDIT_MIN_RATIO
    auto_refine: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "refine_kind", refine_kind_pairs(self.refine_kind))
        ratio = self.audit_min_ratio
        if not (isinstance(ratio, int | float) and math.isfinite(ratio) and 0 <= ratio <= 1):
            raise ValueError(
                f"audit_min_ratio = {ratio}: give the fraction of each kind's area and "
                f"silhouettes the mesh must keep, in [0, 1] (default {AUDIT_MIN_RATIO}; "
                "0 accepts every mesh), e.g. --audit-min-ratio 0.85"
            )
        object.__setattr__(self, "audit_min_ratio", float(ratio))
        velocity = tuple(float(c) for c in self.velocity)
        if len(velocity) != 3 or not all(math.isfinite(c) for c in velocity):
            raise ValueError(f"velocity = {self.velocity}: give three finite numbers (u, v, w) m/s")
        if math.hypot(*velocity) <= 0:
            raise ValueError("velocity: (u, v, w) is zero; give a speed > 0")
        object.__setattr__(self, "velocity", velocity)
        object.__setattr__(
            self, "reference_point_m", tuple(float(c) for c in self.reference_point_m)
        )
        object.__setattr__(self, "wall_treatment", WallTreatment(self.wall_treatment))
        object.__setattr__(self, "mesh_level", mesh_level(self.mesh_level))
        if self.turbulence_model not in TURBULENCE_MODELS:
            raise ValueError(
                f"turbulence_model = {self.turbulence_model!r}: use one of "
                f"{', '.join(TURBULENCE_MODELS)}"
            )
        if self.turbulence_model != "kOmegaSST" and self.wall_treatment is WallTreatment.LOW_RE:
            raise ValueError(
                f"turbulence_model = {self.turbulence_model}: k-ε models run with wall "
                "functions only (seed 001); use kOmegaSST for low-Re walls"
            )
        if self.solver not in SOLVERS:
            raise ValueError(f"solver = {self.solver!r}: use one of {', '.join(SOLVERS)}")
        if self.n_procs < 1:
            raise ValueError(f"n_procs = {self.n_procs}: give at least 1 process")
        if self.member_cells is not None and not (0 < self.member_cells <= 16):
            raise ValueError(
                f"member_cells = {self.member_cells}: give cells across a member in (0, 16]"
            )
        extent = self.background_extent_m
        if extent is not None and not (math.isfinite(extent) and extent > 0):
            raise ValueError(
                f"background_extent_m = {extent}: give a length > 0 [m] (or None: the body's)"
            )
        if (self.n_layers is not None and self.n_layers < 0) or self.layer_expansion <= 1.0:
            raise ValueError("layers: n_layers ≥ 0 (or None: automatic) and layer_expansion > 1")

    # --- the template of a vehicle's runs ----------------------------------------------
    @classmethod
    def vehicle_template(cls, vehicle: Vehicle, fluid: Fluid | None = None, **kwargs) -> RunSpec:
        """The settings a vehicle's campaign shares: its fluid (or ``fluid``), moments about
        its CG (``vehicle.r_g`` [m]); ``kwargs`` are the other fields.

        The velocity is a placeholder (+x at 1 m/s): every run of a test matrix sets its own.
        """
        return cls(
            (1.0, 0.0, 0.0),
            vehicle.fluid_properties if fluid is None else fluid,
            reference_point_m=tuple(vehicle.r_g),
            **kwargs,
        )

    # --- constructors from the CLI's three forms ---------------------------------------
    @classmethod
    def along(cls, direction: str, speed: float, fluid: Fluid, **kwargs) -> RunSpec:
        """Motion along a body axis: ``+x`` means u = +speed."""
        vector = direction_vector(direction)
        _check_speed(speed)
        return cls(vector3(speed * c for c in vector), fluid, **kwargs)

    @classmethod
    def with_drift(cls, speed: float, drift_deg: float, fluid: Fluid, **kwargs) -> RunSpec:
        """Horizontal oblique motion: β = atan2(−v, u), so u = U cos β, v = −U sin β."""
        _check_speed(speed)
        beta = math.radians(drift_deg)
        return cls((speed * math.cos(beta), -speed * math.sin(beta), 0.0), fluid, **kwargs)

    @classmethod
    def with_aoa(cls, speed: float, aoa_deg: float, fluid: Fluid, **kwargs) -> RunSpec:
        """Vertical oblique motion: α = atan2(w, u), so u = U cos α, w = U sin α."""
        _check_speed(speed)
        alpha = math.radians(aoa_deg)
        return cls((speed * math.cos(alpha), 0.0, speed * math.sin(alpha)), fluid, **kwargs)

    # --- derived quantities -------------------------------------------------------------
    @property
    def speed(self) -> float:
        """|U| [m/s]."""
        return math.hypot(*self.velocity)

    @property
    def freestream(self) -> np.ndarray:
        """U∞ = −(u, v, w) [m/s] in the body frame."""
        return -np.asarray(self.velocity)

    @property
    def flow_direction(self) -> np.ndarray:
        """Unit vector of the freestream."""
        return self.freestream / self.speed

    @property
    def drift_deg(self) -> float:
        return math.degrees(math.atan2(-self.velocity[1], self.velocity[0]))

    @property
    def aoa_deg(self) -> float:
        return math.degrees(math.atan2(self.velocity[2], self.velocity[0]))

    @property
    def target_y_plus(self) -> float:
        return self.y_plus if self.y_plus is not None else self.wall_treatment.default_y_plus

    def layer_count(self, first_cell_m: float, surface_cell_m: float) -> int:
        """Prism layers: ``n_layers``, or enough for the last layer to reach half the cell."""
        return layer_count(self.n_layers, self.layer_expansion, first_cell_m, surface_cell_m)

    def with_mesh_level(self, level: int | str) -> RunSpec:
        return replace(self, mesh_level=mesh_level(level))

    def as_dict(self) -> dict:
        """Plain data for ``rovhydro-case.json``."""
        data = asdict(self)
        if self.member_cells is None:  # absent: the ids of earlier runs stay the same
            data.pop("member_cells")
        if self.background_extent_m is None:  # absent: earlier ids stay the same
            data.pop("background_extent_m")
        if self.refine_kind:
            data["refine_kind"] = dict(self.refine_kind)
        else:  # absent: earlier ids stay the same
            data.pop("refine_kind")
        if self.audit_min_ratio == AUDIT_MIN_RATIO:  # the default: as earlier records
            data.pop("audit_min_ratio")
        if self.auto_refine:  # the default: the ids of earlier runs stay the same
            data.pop("auto_refine")
        data["fluid"] = self.fluid.as_dict()
        data["wall_treatment"] = self.wall_treatment.value
        data["freestream"] = self.freestream.tolist()
        data["speed"] = self.speed
        data["drift_deg"] = self.drift_deg
        data["aoa_deg"] = self.aoa_deg
        data["target_y_plus"] = self.target_y_plus
        return data


def layer_count(
    n_layers: int | None, expansion: float, first_cell_m: float, surface_cell_m: float
) -> int:
    """Prism layers: ``n_layers``, or enough for the last layer, growing from ``first_cell_m``
    at ``expansion``, to reach half the surface cell (at most :data:`MAX_LAYERS`)."""
    if n_layers is not None:
        return n_layers
    ratio = 0.5 * surface_cell_m / first_cell_m
    if ratio <= 1.0:
        return 1
    return min(MAX_LAYERS, 1 + math.ceil(math.log(ratio) / math.log(expansion)))


def refine_kind_pairs(
    value: Mapping[str, int] | Iterable[tuple[str, int]] | Iterable[str] | None,
) -> tuple[tuple[str, int], ...]:
    """Per-kind refinement as sorted ``(kind, level)`` pairs, from a mapping, pairs, or the
    command line's ``KIND=LEVEL`` texts (``--refine-kind frame=5``, repeated or
    comma-separated); each level an integer in 0…:data:`MAX_REFINE_LEVEL`, each kind once."""
    if value is None:
        return ()
    if isinstance(value, str):
        value = [value]
    items = value.items() if isinstance(value, Mapping) else value
    out: dict[str, int] = {}
    # a text may hold several, comma-separated: --refine-kind frame=5,skid=4
    texts = [p for item in items for p in (item.split(",") if isinstance(item, str) else [item])]
    for item in texts:
        if isinstance(item, str):
            kind, sep, text = item.partition("=")
            try:
                level = int(text.strip()) if sep else -1
            except ValueError:
                level = -1
            if not sep or not kind.strip() or level < 0:
                raise ValueError(
                    f"--refine-kind {item!r}: give KIND=LEVEL with a snappy level 0…"
                    f"{MAX_REFINE_LEVEL}, e.g. --refine-kind frame=5"
                )
            kind = kind.strip()
        else:
            kind, level = item
        if not isinstance(level, int) or isinstance(level, bool):
            raise ValueError(f"refine_kind {kind!r}: the level {level!r} is not an integer")
        if not 0 <= level <= MAX_REFINE_LEVEL:
            raise ValueError(
                f"--refine-kind {kind}={level}: give a snappy level 0…{MAX_REFINE_LEVEL} "
                "(the default surface is 3; each level halves the cell)"
            )
        if kind in out and out[kind] != level:
            raise ValueError(f"--refine-kind {kind}: given twice ({out[kind]} and {level})")
        out[str(kind)] = level
    return tuple(sorted(out.items()))


def _check_speed(speed: float) -> None:
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"speed = {speed}: give a speed > 0 in m/s")


def mesh_settings(
    member_cells: float | None,
    refine_kind: Iterable[str] | None,
    audit_min_ratio: float | None,
    auto_refine: bool | None = None,
) -> dict[str, Any]:
    """The ``RunSpec`` fields of the mesh options that were given (``--member-cells``,
    ``--refine-kind KIND=LEVEL`` parsed by :func:`refine_kind_pairs`, ``--audit-min-ratio``,
    ``--no-auto-refine``: ``auto_refine`` False; an option left out keeps the verb's default)."""
    settings: dict[str, Any] = {}
    if member_cells is not None:
        settings["member_cells"] = member_cells
    pairs = refine_kind_pairs(refine_kind)
    if pairs:
        settings["refine_kind"] = pairs
    if audit_min_ratio is not None:
        settings["audit_min_ratio"] = audit_min_ratio
    if auto_refine is not None:
        settings["auto_refine"] = bool(auto_refine)
    return settings
