"""Grid study of one straight-line run of the example ROV → ITTC verdict and U_G.

Runs the ``grid`` matrix of ``rovhydro.campaign`` (+x at one speed, mesh levels with the
constant ratio √2) for real with OpenFOAM, exports the ``grid,value,h`` SOLUTIONS.csv of
the chosen quantity (``campaign export --grid-study``) and verifies it with ``rovhydro.vv``
(the same code as ``rovhydro verify``). Prints cells, iterations, wall time and the value per
level, the convergence class, p, C, U_G and the corrected solution, and the cost ratio of the
finest level against the coarsest (the baseline in the same process). Resumes when rerun.

    python bench/grid_study.py [--out bench-out/grid] [--levels 1,2,3] [--np 2] [--quantity X]
"""

from __future__ import annotations

import time

from _shared import campaign_setup, cfd_parser

from rovhydro.campaign import (
    LocalExecutor,
    ResultStore,
    build_matrix,
    grid_study_solutions,
    plan_campaign,
    run_campaign,
)
from rovhydro.vv import grid_study, read_solutions


def main() -> None:
    parser = cfd_parser(__doc__.splitlines()[0], out="grid")
    parser.add_argument("--levels", default="1,2,3")
    parser.add_argument("--quantity", default="X")
    args = parser.parse_args()

    _, stl, template = campaign_setup(args)
    levels = [int(x) for x in args.levels.split(",")]
    runs = build_matrix(["grid"], speeds=[args.speed], grid_levels=levels)
    plan = plan_campaign(args.out, stl, runs, template)
    start = time.monotonic()
    progress = run_campaign(plan, LocalExecutor(1, args.np))
    print(
        f"{len(runs)} levels in {time.monotonic() - start:.0f} s "
        f"({progress.skipped} already stored)"
    )
    with ResultStore(plan.store_path, create=False) as store:
        records = store.records()
    k = "XYZKMN".index(args.quantity)
    for r in records:
        value = r.forces[k] if r.has_forces else float("nan")
        print(
            f"level {r.mesh_level}: {r.cells or 0:8d} cells, {r.iterations or 0:4d} it, "
            f"{r.wall_s or 0:6.0f} s, {args.quantity} = {value:.3f} ± "
            f"{(r.forces_std[k] or 0) if r.has_forces else float('nan'):.3f} "
            f"({r.status.value})"
        )
    if progress.remaining or progress.failed:
        print("grid study not complete: rerun to resume (finished levels are kept)")
        return
    coarse, fine = (
        min(records, key=lambda r: r.mesh_level),
        max(records, key=lambda r: r.mesh_level),
    )
    print(
        f"cost ratio finest/coarsest: cells {fine.cells / coarse.cells:.2f}, wall "
        f"{fine.wall_s / coarse.wall_s:.2f}"
    )
    solutions = args.out / "solutions.csv"
    solutions.write_text(grid_study_solutions(records, args.quantity), encoding="utf-8")
    data = read_solutions(solutions)
    study = grid_study(data.values, h=data.h).as_dict()
    print(
        f"ITTC verification of {args.quantity}: {study['convergence']}, R = {study['R']}, "
        f"p = {study['p']}, C = {study['C']}, U_G = {study['U']}, S_C = {study['S_C']}"
    )
    print(f"same as: rovhydro verify {solutions} --json {args.out / 'verify.json'}")


if __name__ == "__main__":
    main()
