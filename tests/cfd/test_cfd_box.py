"""Real 3-D runs of the 1.88 × 1.13 × 1.06 m box (seed 001's vehicle envelope) on the coarse
mesh: drag coefficient, side forces, signs, and port/starboard symmetry under drift."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import typer
from cfd_box import BOX_FRONTAL_AREA_M2
from typer.testing import CliRunner

from rovhydro.cfd import RunSpec, RunStatus, run_case, write_body_case
from rovhydro.cfd._table import FORCE_TABLE_COLUMNS
from rovhydro.cli import _cfd
from rovhydro.spec import load_vehicle

pytestmark = pytest.mark.slow
VEHICLE = Path(__file__).parents[2] / "examples" / "sjtu-4500m-model.toml"
# the coarse CI mesh: level 1 without prism layers (> 99 % of a box's drag is pressure drag)
COARSE = {"mesh_level": 1, "n_layers": 0}


def test_cfd_run_cli_box_plus_x_drag_and_side_forces(tmp_path, box_stl, openfoam):
    app = typer.Typer()
    _cfd.register(app)
    out = tmp_path / "run"
    result = CliRunner().invoke(
        app,
        [
            "cfd",
            "run",
            str(VEHICLE),
            "--direction",
            "+x",
            "--speed",
            "1.0",
            "--mesh",
            "coarse",
            "--layers",
            "0",
            "--stl",
            str(box_stl),
            "--out",
            str(out),
            "--timeout-s",
            "240",
        ],
    )
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((out / "forces.csv").open()))
    assert tuple(rows[0]) == FORCE_TABLE_COLUMNS and len(rows) == 1
    row = rows[0]
    assert row["source"] == "cfd" and row["status"] in ("converged", "not-converged")
    assert float(row["u"]) == 1.0 and int(row["cells"]) <= 100_000
    x, y, z = (float(row[k]) for k in "XYZ")
    rho = load_vehicle(VEHICLE).fluid_properties.rho
    cd = -x / (0.5 * rho * 1.0**2 * BOX_FRONTAL_AREA_M2)
    assert 0.80 <= cd <= 1.05  # acceptance band; seed 001 Table 6 box-like drag
    assert abs(y) < 0.02 * abs(x) and abs(z) < 0.02 * abs(x)
    assert float(row["y_plus_max"]) > 0 and float(row["X_std"]) >= 0


def test_plus_z_run_pushes_the_body_up(tmp_path, box_stl, openfoam):
    water = load_vehicle(VEHICLE).fluid_properties
    spec = RunSpec.along("+z", 1.0, water, **COARSE)
    write_body_case(tmp_path, spec, box_stl)
    result = run_case(tmp_path, timeout_s=240)
    assert result.status.has_forces, result.message
    x, y, z = result.statistics.mean[:3]
    assert z < 0  # moving down (w > 0) the fluid pushes up: Z < 0 in FRD
    assert abs(x) < 0.05 * abs(z) and abs(y) < 0.05 * abs(z)


def test_drift_plus_minus_beta_mirror_each_other(tmp_path, box_stl, openfoam):
    water = load_vehicle(VEHICLE).fluid_properties
    results = []
    for sign in (+1, -1):
        spec = RunSpec.with_drift(1.0, sign * 20.0, water, **COARSE)
        case = tmp_path / f"drift{sign:+d}"
        write_body_case(case, spec, box_stl)
        result = run_case(case, timeout_s=240)
        assert result.status in (RunStatus.CONVERGED, RunStatus.NOT_CONVERGED), result.message
        results.append(result.statistics)
    plus, minus = results
    band = plus.std + minus.std  # the runs' oscillation band
    x, y, n = 0, 1, 5
    assert abs(plus.mean[x] - minus.mean[x]) <= band[x] + 0.02 * abs(plus.mean[x])
    assert abs(plus.mean[y] + minus.mean[y]) <= band[y] + 0.02 * abs(plus.mean[y])
    assert abs(plus.mean[n] + minus.mean[n]) <= band[n] + 0.02 * abs(plus.mean[n])
    assert np.sign(plus.mean[y]) == -np.sign(minus.mean[y]) != 0
