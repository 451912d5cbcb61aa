"""Horizontal oblique sweep of the example ROV: ±180° in 30° steps, Fourier fit of Y(β), N(β).

Runs a real OpenFOAM campaign (coarse mesh by default) through ``rovhydro.campaign`` with
mirroring off, so both signs of β are computed and the port/starboard antisymmetry is a
check, not an assumption. Prints per β the forces with their std, the wall time per run and
the ratio of runs a mirrored campaign would compute; checks (issue 6)

* max |Y| lies at |β| ∈ [60°, 120°];
* Y(−β) = −Y(β) within the runs' oscillation band plus 3 % of max |Y|;

subtracts the ideal-fluid load −C_A(ν)ν of the vehicle's added mass, fits seed 000's Fourier
model (``rovhydro.identify.fit_drift_fourier``) and keeps the figures ``oblique-Y.png``,
``oblique-N.png`` in the campaign folder. The campaign resumes: rerun to finish it.

    python bench/oblique.py [--out bench-out/oblique] [--mesh coarse] [--jobs 1] [--np 2]

Cost (measured with OpenFOAM v1912 on 2 shared cores, December 2026): ~100 k cells at level 1, 0.11 s per iteration on 2
ranks, ≤ 400 iterations → ~1 min a run, 12 runs.
"""

from __future__ import annotations

import time

import numpy as np
import trimesh
from _shared import campaign_setup, cfd_parser

from rovhydro.campaign import (
    LocalExecutor,
    ResultStore,
    build_matrix,
    mirror_pairs,
    plan_campaign,
    records_force_table,
    run_campaign,
)
from rovhydro.cfd import mesh_level
from rovhydro.geometry import surface_is_symmetric
from rovhydro.identify import fit_drift_fourier, subtract_ideal_fluid, write_force_table
from rovhydro.identify.plots import plot_fit


def main() -> None:
    parser = cfd_parser(__doc__.splitlines()[0], out="oblique")
    parser.add_argument("--mesh", default="coarse")
    parser.add_argument("--step", type=float, default=30.0, help="drift-angle step [deg]")
    parser.add_argument("--jobs", type=int, default=1)
    args = parser.parse_args()

    vehicle, stl, template = campaign_setup(args)
    angles = np.arange(-180.0, 180.0 + 1e-9, args.step)
    runs = build_matrix(
        ["oblique-h"], speeds=[args.speed], angles_deg=angles, mesh_level=mesh_level(args.mesh)
    )
    plan = plan_campaign(args.out, stl, runs, template, mirror=False)
    surface = trimesh.load(stl, force="mesh")
    symmetric = surface_is_symmetric(surface.vertices, surface.faces)
    computed_if_mirrored = len(runs) - len(
        mirror_pairs(runs, symmetric, template.reference_point_m)
    )
    start = time.monotonic()
    progress = run_campaign(
        plan,
        LocalExecutor(args.jobs, args.np),
        on_progress=lambda p: print(
            f"  done {p.done} failed {p.failed} remaining {p.remaining}", flush=True
        ),
    )
    wall = time.monotonic() - start
    print(
        f"{len(runs)} runs in {wall:.0f} s ({progress.skipped} already stored); "
        f"mirroring would compute {computed_if_mirrored}/{len(runs)} = "
        f"{computed_if_mirrored / len(runs):.2f} of them (surface symmetric: {symmetric})"
    )
    with ResultStore(plan.store_path, create=False) as store:
        records = store.records()
    print(
        f"{'beta':>7} {'X':>9} {'Y':>9} {'Y_std':>7} {'N':>9} {'N_std':>7} {'cells':>7} "
        f"{'wall_s':>7} status"
    )
    for r in records:
        beta = np.degrees(np.arctan2(0.0 - r.nu[1], r.nu[0]))
        forces = r.forces if r.has_forces else [np.nan] * 6
        stds = r.forces_std if r.has_forces else [np.nan] * 6
        print(
            f"{beta:7.1f} {forces[0]:9.2f} {forces[1]:9.2f} {stds[1]:7.2f} {forces[5]:9.2f} "
            f"{stds[5]:7.2f} {r.cells or 0:7d} {r.wall_s or 0:7.0f} {r.status.value}"
        )
    if progress.remaining or progress.failed:
        print("campaign not complete: rerun to resume (finished runs are kept)")
        return
    table = records_force_table(records, "bench/oblique.py: OpenFOAM oblique runs about the CG")
    write_force_table(table, args.out / "forces.csv")
    beta = np.degrees(table.drift_angle)
    y, y_std = table.forces[:, 1], table.forces_std[:, 1]
    y_max = float(np.max(np.abs(y)))
    at = round(abs(float(beta[np.argmax(np.abs(y))])), 6)
    print(
        f"max |Y| = {y_max:.2f} N at |β| = {at:.0f}° (expected in [60°, 120°]): "
        f"{'ok' if 60.0 <= at <= 120.0 else 'FAIL'}"
    )
    worst = 0.0
    for i, b in enumerate(beta):
        j = np.flatnonzero(np.isclose(beta, -b))
        if b > 0 and j.size and not np.isclose(abs(b), 180.0):
            excess = abs(y[i] + y[j[0]]) - (y_std[i] + y_std[j[0]] + 0.03 * y_max)
            worst = max(worst, excess)
            print(
                f"  Y({b:+.0f}°) + Y({-b:+.0f}°) = {y[i] + y[j[0]]:+.2f} N, band "
                f"{y_std[i] + y_std[j[0]] + 0.03 * y_max:.2f} N"
            )
    print(f"antisymmetry Y(−β) = −Y(β): {'ok' if worst <= 0.0 else 'FAIL'}")
    corrected = subtract_ideal_fluid(
        table, vehicle.added_mass_matrix(), f"{args.vehicle.name} added mass"
    )
    for component in ("Y", "N"):
        order = max(1, min(3, len(set(np.round(beta, 6))) // 4))  # 3 for 30° steps
        fit = fit_drift_fourier(corrected, component, vehicle.length_m, order=order)
        path = plot_fit(fit, args.out / f"oblique-{component}.png")
        terms = ", ".join(f"{c.name} = {c.value:.4g}" for c in fit.coefficients)
        print(f"{component}: Fourier fit R² = {fit.r_squared:.4f}: {terms} → {path}")


if __name__ == "__main__":
    main()
