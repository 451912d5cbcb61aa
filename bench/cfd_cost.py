"""Cost of one OpenFOAM run of the example ROV: mesh levels 1 and 2, on 1 and 2 cores.

Prints cells, meshing time, seconds per iteration and iterations to convergence (the stopping
rule on the forces) for each combination, and the ratios against the level-1 serial run in
the same process (parallel speed-up, level-2 cost). Usage:

    python bench/cfd_cost.py [--vehicle examples/sjtu-4500m-model.toml] [--speed 1.0]
                             [--max-iterations 400] [--work DIR]
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from _shared import cfd_parser, run_options

from rovhydro.cfd import RunSpec, run_case, write_body_case, write_vehicle_stl
from rovhydro.spec import load_vehicle


def main() -> None:
    parser = cfd_parser(__doc__.splitlines()[0])
    parser.add_argument("--work", default=None)
    args = parser.parse_args()
    work = Path(args.work or tempfile.mkdtemp(prefix="cfd-cost-"))
    vehicle = load_vehicle(args.vehicle)
    stl = write_vehicle_stl(vehicle, work / "vehicle.stl")
    print(
        f"{vehicle.name}: +x at {args.speed} m/s, {vehicle.fluid_properties.description}; "
        f"cases in {work}"
    )
    print(
        f"{'level':>5} {'ranks':>5} {'cells':>8} {'mesh s':>7} {'s/iter':>7} {'iters':>6} "
        f"{'status':>14} {'X [N]':>9} {'speed-up':>8} {'vs L1x1':>10}"
    )
    serial: dict[int, float] = {}  # s/iteration of the serial run of each level
    for level in (1, 2):
        for ranks in (1, 2):
            spec = RunSpec.along(
                "+x",
                args.speed,
                vehicle.fluid_properties,
                reference_point_m=tuple(vehicle.r_g),
                mesh_level=level,
                n_procs=ranks,
                **run_options(args),
            )
            case = work / f"level{level}-np{ranks}"
            write_body_case(case, spec, stl)
            result = run_case(case, n_procs=ranks)
            per_it = result.timings_s.get("per_iteration", float("nan"))
            serial.setdefault(level, per_it)
            cost = per_it / serial[1]  # s/iteration against the level-1 serial run
            x = result.statistics.mean[0] if result.statistics is not None else float("nan")
            print(
                f"{level:5d} {ranks:5d} {result.cells or 0:8d} "
                f"{result.timings_s.get('meshing', float('nan')):7.1f} {per_it:7.3f} "
                f"{result.iterations:6d} {result.status.value:>14} {x:9.1f} "
                f"{serial[level] / per_it:8.2f} {cost:10.2f}"
            )


if __name__ == "__main__":
    main()
