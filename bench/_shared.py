"""What the benches share: the options and set-up of a vehicle's CFD campaign, and a timed
``characterize`` from a clean folder.

Imported by the bench scripts beside it (``python bench/grid_study.py`` puts this folder on
the path); the run settings themselves are ``rovhydro.cfd.RunSpec.vehicle_template``.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from rovhydro.cfd import RunSpec, StoppingRule, write_vehicle_stl
from rovhydro.spec import Vehicle, load_vehicle

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "sjtu-4500m-model.toml"
TABLE6 = REPO / "examples" / "data" / "seed001_table6.csv"


def cfd_parser(description: str, out: str | None = None) -> argparse.ArgumentParser:
    """The options every CFD bench takes: --vehicle, --speed [m/s], --member-cells and
    --max-iterations; with ``out`` (a folder under ``bench-out/``) also --out and --np."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--vehicle", type=Path, default=EXAMPLE)
    if out is not None:
        parser.add_argument("--out", type=Path, default=REPO / "bench-out" / out)
    parser.add_argument("--speed", type=float, default=1.0)
    parser.add_argument(
        "--member-cells",
        type=float,
        default=1.5,
        help="member-aware refinement, cells across a member (0: off)",
    )
    if out is not None:
        parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--max-iterations", type=int, default=400)
    return parser


def run_options(args: argparse.Namespace) -> dict:
    """The RunSpec fields the common options set (member cells, the stopping rule)."""
    return {
        "member_cells": args.member_cells or None,
        "stopping": StoppingRule(max_iterations=args.max_iterations),
    }


def campaign_setup(args: argparse.Namespace) -> tuple[Vehicle, Path, RunSpec]:
    """(vehicle, its STL in ``args.out``, the campaign's template RunSpec on ``args.np`` ranks)."""
    vehicle = load_vehicle(args.vehicle)
    args.out.mkdir(parents=True, exist_ok=True)
    stl = write_vehicle_stl(vehicle, args.out / "vehicle.stl")
    template = RunSpec.vehicle_template(vehicle, n_procs=args.np, **run_options(args))
    return vehicle, stl, template


def characterize_parser(description: str, out: str) -> argparse.ArgumentParser:
    """The options of the ``characterize`` benches: --out (default ``$TMPDIR/<out>``),
    --fidelity, --jobs (CFD runs at once) and --np (MPI ranks per run)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--out", type=Path, default=Path(tempfile.gettempdir()) / out)
    parser.add_argument("--fidelity", default="quick")
    # characterize's default executor: two runs at a time on 1 rank each (docs/campaign.md)
    parser.add_argument("--jobs", type=int, default=2, help="CFD runs at once")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per CFD run")
    return parser


def timed_characterize(vehicle: Path, level: str, out: Path, jobs: int, n_procs: int):
    """(result, wall time [s]) of ``characterize`` at ``level`` in a clean ``out`` (nothing
    reused), compared against seed 001 Table 6."""
    from rovhydro.campaign import LocalExecutor
    from rovhydro.characterize import characterize

    if out.exists():
        shutil.rmtree(out)
    started = time.perf_counter()
    result = characterize(
        vehicle, out, level, experiment_csv=TABLE6, executor=LocalExecutor(jobs, n_procs)
    )
    return result, time.perf_counter() - started
