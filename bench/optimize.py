"""Bench: CFD shape optimization of the ROV-1000 buoyancy-block head, block-only model.

Seed 002 §4–5 with the sequential optimizer: parameters 1 (upper chamfer, 0–30°) and 2 (convex
lower arc + straight, 0–0.332 m) of ``examples/rov1000.toml``'s buoyancy block, X-drag at 1 kn
on the block alone (seed 002 Fig. 15) on a coarse mesh, buoyancy loss ≤ 3 %; then baseline and
optimum on the whole vehicle (seed 002 Table 19). Prints the optimum, the number of CFD runs,
and the drag reduction against the baseline run of the same process; the study folder holds the
figures (history and surrogate, views, wake slices) and can be resumed.

    python bench/optimize.py --mesh 0 --budget 10 --max-iterations 150
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from rovhydro.cfd import DOMAINS, RunSpec, StoppingRule
from rovhydro.optimize import Parameter, run_study, write_study_report
from rovhydro.spec import load_vehicle

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", default="0", help="mesh level (default 0, the coarsest)")
    parser.add_argument("--budget", type=int, default=10)
    parser.add_argument("--max-iterations", type=int, default=150)
    parser.add_argument("--speed", type=float, default=0.5144, help="m/s (1 kn)")
    parser.add_argument("--max-buoyancy-loss", type=float, default=0.03)
    parser.add_argument("--no-final-check", action="store_true")
    parser.add_argument("--out", type=Path, default=REPO / "bench-out" / "optimize")
    args = parser.parse_args()

    vehicle = load_vehicle(REPO / "examples" / "rov1000.toml")
    template = RunSpec.vehicle_template(
        vehicle,
        mesh_level=args.mesh,
        domain=DOMAINS["seed001"],
        stopping=StoppingRule(0.01, 30, args.max_iterations),
    )
    parameters = [Parameter("param1", 0.0, 30.0), Parameter("param2", 0.0, 0.332)]
    start = time.perf_counter()

    def report(e):
        value = "failed" if e.value is None else f"{e.value:.2f} N"
        print(
            f"  {e.index + 1:2d} param1 = {e.params['param1']:6.2f}°  param2 = "
            f"{1000 * e.params['param2']:5.1f} mm  X = {value}  "
            f"({time.perf_counter() - start:.0f} s)",
            flush=True,
        )

    study = run_study(
        vehicle,
        parameters,
        template,
        args.out,
        objective="X",
        speeds=(args.speed,),
        budget=args.budget,
        block_only_model=True,
        final_check=not args.no_final_check,
        max_buoyancy_loss=args.max_buoyancy_loss,
        progress=report,
    )
    wall = time.perf_counter() - start
    write_study_report(study, args.out)
    result = study.optimization
    loss, shift = study.measures.measures(result.best_params)
    print(
        f"optimum: param1 = {result.best_params['param1']:.2f}°, param2 = "
        f"{1000 * result.best_params['param2']:.1f} mm (buoyancy loss {100 * loss:.2f} %, "
        f"CB shift {1000 * shift:.1f} mm)"
    )
    print(
        f"{result.n_calls} new evaluations, {result.n_reused} from the journal; "
        f"{study.n_cfd_runs} CFD runs in the store; {wall:.0f} s"
    )
    for c in study.comparisons:
        print(
            f"{c.model:14s} X-drag {c.baseline_x_drag_n:8.2f} → {c.optimum_x_drag_n:8.2f} N "
            f"(reduction {c.x_reduction_pct:5.1f} %), |Z| {c.baseline_z_force_n:7.2f} → "
            f"{c.optimum_z_force_n:7.2f} N (reduction {c.z_reduction_pct:6.1f} %)"
        )
    print("seed 002 Table 19 (whole ROV, 27.5°, 290 mm, 0.5 m/s): X 20.1 %, Z 35.6 % reduction")
    print(f"files in {args.out}")


if __name__ == "__main__":
    main()
