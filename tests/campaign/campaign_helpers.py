"""Helpers of the campaign tests: the tiny real-OpenFOAM cube case and fake runs.

The shared tiny case is a 0.2 m cube at mesh level 0 in a 2 L / 4 L / 3 L domain without
layers: ~19 k cells, 30 iterations, ~6 s a run on one core. The stopping tolerance is tiny so
every run stops at the iteration limit (``not-converged`` with mean ± std over the last 10
iterations): runs are then deterministic.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
VEHICLE = REPO / "examples" / "sjtu-4500m-model.toml"
CUBE_EDGE_M = 0.2
CUBE_OPTIONS = [
    "--mesh",
    "0",
    "--domain",
    "2,4,3,3",
    "--layers",
    "0",
    "--max-iterations",
    "30",
    "--window",
    "10",
    "--tolerance",
    "1e-6",
    "--poll-s",
    "0.2",
    "--no-progress",
]


def campaign_command(out: Path, stl: Path, directions: str, *extra: str) -> list[str]:
    """The `rovhydro campaign run` command of the tiny cube case (straight runs at 1 m/s)."""
    return [
        sys.executable,
        "-m",
        "rovhydro.cli",
        "campaign",
        "run",
        str(VEHICLE),
        "--stl",
        str(stl),
        "--matrix",
        "straight",
        "--directions",
        directions,
        "--speeds",
        "1",
        *CUBE_OPTIONS,
        "--out",
        str(out),
        *extra,
    ]


def fake_result(nu, status: str = "converged") -> dict:
    """A plain result as a worker returns it, with forces that follow from ν (no OpenFOAM)."""
    forces = [-10.0 * c * abs(c) for c in nu]
    return {
        "status": status,
        "message": "fake",
        "forces": forces,
        "forces_std": [0.01 * abs(f) for f in forces],
        "iterations": 10,
        "cells": 100,
        "y_plus": {"min": 1.0, "mean": 2.0, "max": 3.0},
        "wall_s": 0.01,
        "case_dir": "",
        "log_path": None,
        "log_tail": "",
        # two parts carrying 60 % and 40 % of every load
        "forces_by_part": {
            part: dict(zip("XYZKMN", (share * f for f in forces), strict=True))
            for part, share in (("hull", 0.6), ("frame", 0.4))
        },
    }


def fake_run_one(task) -> dict:
    """A "run one case" callable for driver tests: writes nothing, returns fake forces."""
    if math.isclose(task.run.nu[2], 0.5):
        return fake_result(task.run.nu, "diverged") | {"forces": None, "forces_std": None}
    return fake_result(task.run.nu)
