"""The three fidelity levels of ``rovhydro characterize`` (docs/characterize.md)."""

from __future__ import annotations

from dataclasses import dataclass, replace

from rovhydro.spec import DIRECTIONS

QUICK_MESH_LEVEL = 2  # ~0.35 m background, 44 mm surface cells: see docs/characterize.md


@dataclass(frozen=True)
class Fidelity:
    """Settings of one fidelity level.

    Parameters
    ----------
    name : ``estimate``, ``quick`` or ``standard``.
    panels : BEM panels of the added-mass solve.
    max_panels : the cap of its refinement: the panels are doubled until each diagonal term's
        panel-doubling half-width is within ±10 % of it, a doubling past this not being
        solved (flagged then; issue 24). None: ``panels`` (no refinement). Dense BEM costs
        O(N³) time, O(N²) memory: 4 000 panels ≈ 10 s and 1 GB, 6 000 ≈ 20 s and 2.8 GB,
        12 000 ≈ 80 s and 8 GB on this project's 2-core machines (notes on Capytaine).
    cfd : forces from an OpenFOAM campaign (False: the empirical drag build-up).
    cfd_case : seed 001 §5.2 simplification of the CFD surface (3: no cuboids, no cylinders).
    speeds_m_s : straight-line speeds [m/s] (build-up or CFD).
    directions : straight-line directions (``+x`` = forward …).
    check_speeds_m_s, check_directions : extra straight-line runs that check the assumption
        of a drag coefficient constant with speed (seed 001 Fig. 16).
    mesh_level : CFD mesh level (1 coarse, 2 medium; ``rovhydro.cfd.mesh_level``).
    oblique_speed_m_s, drift_deg, aoa_deg : oblique runs in the horizontal (β) and vertical
        (α) planes at one speed; empty: none.
    rates_deg_s : pure rotation rates [deg/s] about x, y, z; empty: rotational damping from
        the build-up.
    arm_rates_prime, pitch_arm_rates_prime : rotating-arm runs at ``oblique_speed_m_s`` (the
        design speed), signed non-dimensional rates r′ = rL/U (yaw: Yur, Nur) and q′ = qL/U
        (pitch: Zuq, Muq); negative r′ are mirrored on a port–starboard symmetric surface, q′
        of both signs are each run (no top–bottom symmetry); empty: none (issue 23).
    grid_levels : mesh levels of an ITTC grid study of the first straight-line run; empty: none.
    direction_grid_levels : coarser mesh levels at which every straight-line direction is run
        again (first speed) for its own three-level ITTC grid study (with ``mesh_level``: the
        grid uncertainty of that direction's coefficient); empty: none.
    member_cells : member-aware refinement, surface cells across each member's thinnest
        dimension (``rovhydro.cfd.RunSpec.member_cells``); None: one surface level.
    refine_kind : per-kind snappy levels ``((kind, level), …)`` set by hand
        (``RunSpec.refine_kind``, ``--refine-kind KIND=LEVEL``); empty: none.
    audit_min_ratio : the mesh audit's threshold (``RunSpec.audit_min_ratio``,
        ``--audit-min-ratio``); None: its default ``rovhydro.cfd.AUDIT_MIN_RATIO``.
    auto_refine : the audit's automatic refinement of a refused mesh (``RunSpec.auto_refine``;
        False: ``--no-auto-refine``).
    cell_budget : the cells one run of ``mesh_level`` may have (printed, and compared with
        the meshed cells in the forces stage summary).
    max_iterations, window : CFD stopping rule (iteration limit, averaging window).
    fourier_order : order of seed 000's drift model fitted to the oblique runs.
    aoa_fourier_order : order of its vertical-plane counterpart C(α) (full series: 2k + 1
        unknowns over the distinct α of the oblique-v and the ±x, ±z runs).
    bluff_correction : correct each part's pressure load of the CFD runs for the steady
        method's measured bluff-body bias (``rovhydro.identify.KIND_BLUFF_CASE``; calibrated,
        docs/vv-and-empirical.md); False: the loads as computed.
    """

    name: str
    panels: int
    cfd: bool
    max_panels: int | None = None
    cfd_case: int = 3
    speeds_m_s: tuple[float, ...] = (0.2, 0.4, 0.6, 0.8, 1.0)
    directions: tuple[str, ...] = DIRECTIONS
    check_speeds_m_s: tuple[float, ...] = ()
    check_directions: tuple[str, ...] = ("+x",)
    mesh_level: int = 1
    oblique_speed_m_s: float = 1.0
    drift_deg: tuple[float, ...] = ()
    aoa_deg: tuple[float, ...] = ()
    rates_deg_s: tuple[float, ...] = ()
    arm_rates_prime: tuple[float, ...] = ()
    pitch_arm_rates_prime: tuple[float, ...] = ()
    grid_levels: tuple[int, ...] = ()
    direction_grid_levels: tuple[int, ...] = ()
    member_cells: float | None = None
    refine_kind: tuple[tuple[str, int], ...] = ()
    audit_min_ratio: float | None = None
    auto_refine: bool = True
    cell_budget: int | None = None
    max_iterations: int = 400
    window: int = 50
    fourier_order: int = 3
    aoa_fourier_order: int = 2
    bluff_correction: bool = True

    def with_overrides(self, **changes) -> Fidelity:
        """The same level with some settings changed (None keeps a setting)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


FIDELITIES: dict[str, Fidelity] = {
    # 1 800: the example (with its small parts) has a BEM asymmetry of 1.1 % at 1 500 panels
    # one doubling at most everywhere: estimate stays seconds (the corpus test runs it on
    # every example, < 1 min each), quick and standard stay within 3 and 8 GB
    "estimate": Fidelity("estimate", panels=1800, max_panels=5000, cfd=False),
    # seed 001 Fig. 16: C_D nearly constant over the operating Re range, so one speed per
    # direction gives F = C·x|x|; a second speed in +x checks it
    # the full surface (seed 001's Table 6 CFD is of the full model); every member ≥ 1.5
    # surface cells across (the 40 mm bars: level 4 on the frame); levels 1 and 0 of every
    # direction for its grid uncertainty
    "quick": Fidelity(
        "quick",
        panels=3000,
        max_panels=6500,
        cfd=True,
        cfd_case=0,
        speeds_m_s=(1.0,),
        check_speeds_m_s=(0.5,),
        mesh_level=QUICK_MESH_LEVEL,
        direction_grid_levels=(QUICK_MESH_LEVEL - 1, QUICK_MESH_LEVEL - 2),
        member_cells=1.5,
        cell_budget=200_000,
        max_iterations=250,
        # issue 11: the coupling. Five |β| in (0°, 180°) besides 90° (negative β by
        # mirroring, free on the symmetric surface), four α in (−90°, 90°) (no top/bottom
        # symmetry: each is run), three rates per axis (two terms and one residual degree of
        # freedom, so Kp, Mq, Nr … get 95 % intervals)
        # issue 23: ±5° and ±10° in β and α so the slopes at zero drift are measured, not
        # extrapolated; rotating-arm runs for the rotary derivatives at speed
        drift_deg=(
            -150.0,
            -120.0,
            -70.0,
            -45.0,
            -15.0,
            -10.0,
            -5.0,
            5.0,
            10.0,
            15.0,
            45.0,
            70.0,
            120.0,
            150.0,
        ),
        aoa_deg=(-60.0, -25.0, -10.0, -5.0, 5.0, 10.0, 25.0, 60.0),
        rates_deg_s=(10.0, 25.0, 40.0),
        arm_rates_prime=(-0.3, -0.2, -0.1, 0.1, 0.2, 0.3),
        pitch_arm_rates_prime=(-0.2, -0.1, 0.1, 0.2),
    ),
    "standard": Fidelity(
        "standard",
        panels=6000,
        max_panels=13000,
        cfd=True,
        cfd_case=0,
        speeds_m_s=(0.2, 0.4, 0.6, 0.8, 1.0),
        mesh_level=2,
        drift_deg=tuple(
            sorted({float(b) for b in range(-180, 180, 15)} | {-10.0, -5.0, 5.0, 10.0})
        ),
        aoa_deg=(-75.0, -45.0, -16.0, -10.0, -8.0, -5.0, 5.0, 8.0, 10.0, 16.0, 45.0, 75.0),
        rates_deg_s=(10.0, 20.0, 40.0),
        arm_rates_prime=(-0.3, -0.2, -0.1, 0.1, 0.2, 0.3),
        pitch_arm_rates_prime=(-0.3, -0.2, -0.1, 0.1, 0.2, 0.3),
        aoa_fourier_order=3,
        grid_levels=(1, 2, 3),
        member_cells=2.0,
        cell_budget=1_000_000,
        max_iterations=1000,
        window=100,
    ),
}


def refine_advice(level: Fidelity) -> str:
    """How a flagged added mass is refined further, in characterize's options."""
    finer = [
        f"--fidelity {f.name} refines it up to {f.max_panels} panels"
        for f in FIDELITIES.values()
        if f.max_panels and f.max_panels > (level.max_panels or level.panels)
    ]
    return (
        "; ".join(finer)
        if finer
        else "`rovhydro added-mass VEHICLE --panels N --json FILE` solves it on more panels"
    )


def cell_budget_line(name: str | Fidelity) -> str:
    """The CFD mesh of a fidelity (by name, or one with the command line's mesh options) in
    one line: level, member cells, per-kind levels, audit threshold, cell budget."""
    return _budget_line(name if isinstance(name, Fidelity) else fidelity(name))


def cell_budget_lines() -> list[str]:
    """One line per fidelity: its mesh, member cells and cell budget (printed by the CLI)."""
    return [_budget_line(f) for f in FIDELITIES.values()]


def _budget_line(f: Fidelity) -> str:
    if not f.cfd:
        return f"{f.name} no CFD (component drag build-up)"
    members = (
        "one surface level"
        if f.member_cells is None
        else f"members ≥ {f.member_cells:g} cells across"
    )
    if f.refine_kind:
        members += ", " + ", ".join(f"{k} at snappy level {v}" for k, v in f.refine_kind)
    if f.audit_min_ratio is not None:
        members += f", mesh audit threshold {f.audit_min_ratio:g}"
    if not f.auto_refine:
        members += ", no automatic refinement"
    return (
        f"{f.name} mesh level {f.mesh_level}, {members}, budget {f.cell_budget or 0:,} "
        f"cells a run, surface case {f.cfd_case}"
    )


def with_mesh_options(
    fid: Fidelity,
    member_cells: float | None = None,
    refine_kind: tuple[tuple[str, int], ...] = (),
    audit_min_ratio: float | None = None,
    auto_refine: bool | None = None,
    *,
    forces_given: bool = False,
) -> Fidelity:
    """``fid`` with the mesh options of the command line (``--member-cells``,
    ``--refine-kind``, ``--audit-min-ratio``, ``--no-auto-refine``: ``auto_refine`` False;
    None / empty keep the fidelity's). Refused, naming the options, when no CFD would run: a
    fidelity without CFD, or measured ``--forces``."""
    given = [
        flag
        for flag, value in (
            ("--member-cells", member_cells),
            ("--refine-kind", refine_kind or None),
            ("--audit-min-ratio", audit_min_ratio),
            ("--no-auto-refine", None if auto_refine is None else True),
        )
        if value is not None
    ]
    if given and (not fid.cfd or forces_given):
        why = "--forces replaces the CFD runs" if forces_given else f"{fid.name} runs no CFD"
        raise ValueError(
            f"{', '.join(given)}: options of the CFD mesh, but {why}: use --fidelity "
            "quick or standard without --forces, or leave them out"
        )
    return fid.with_overrides(
        member_cells=member_cells,
        refine_kind=tuple(refine_kind) or None,
        audit_min_ratio=audit_min_ratio,
        auto_refine=auto_refine,
    )


def fidelity(name: str) -> Fidelity:
    """The settings of a fidelity level by name."""
    if name not in FIDELITIES:
        raise ValueError(f"--fidelity {name!r}: use one of {', '.join(FIDELITIES)}")
    return FIDELITIES[name]
