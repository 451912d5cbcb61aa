"""The wake survey (``cfd run --wake-planes``) on a bluff box with real OpenFOAM.

A 1.88 × 1.13 × 1.06 m box towed along +x at 1 m/s, mesh level 0 without layers, 120
iterations. Behind a bluff body the velocity deficit on the wake axis decays with distance
(the far wake of any body recovers towards the freestream, u/U → 1) and 1.5 body sizes from
the axis the stream is undisturbed: checked against those two facts, not against numbers of the code.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import typer
from cfd_box import BOX_EXTENTS_M
from typer.testing import CliRunner

from rovhydro.cfd import WAKE_COLUMNS, read_wake_csv
from rovhydro.cli import _cfd

VEHICLE = Path(__file__).parents[2] / "examples" / "sjtu-4500m-model.toml"
PLANES = (0.25, 0.5, 1.0, 2.0)


def _app() -> typer.Typer:
    app = typer.Typer()
    _cfd.register(app)
    return app


@pytest.mark.slow
def test_wake_deficit_recovers_towards_the_freestream_behind_a_box(tmp_path, box_stl, openfoam):
    out = tmp_path / "run"
    args = ["cfd", "run", str(VEHICLE), "--direction", "+x", "--speed", "1.0", "--mesh", "0"]
    args += ["--layers", "0", "--stl", str(box_stl), "--max-iterations", "120"]
    args += ["--wake-planes", "0.25,0.5,1,2", "--out", str(out), "--timeout-s", "300"]
    result = CliRunner().invoke(_app(), args)
    assert result.exit_code == 0, result.output
    with (out / "wake.csv").open() as handle:
        assert tuple(csv.DictReader(handle).fieldnames) == WAKE_COLUMNS
    data = read_wake_csv(out / "wake.csv")
    assert sorted(set(data["x_over_L"])) == list(PLANES)
    assert (out / "wake.png").stat().st_size > 10_000
    centre, outside = [], []
    for d in PLANES:
        on = data["x_over_L"] == d
        y, z, u = data["y_m"][on], data["z_m"][on], data["u_over_U"][on]
        y_line = np.isclose(z, 0.0, atol=1e-6) & ~np.isclose(y, 0.0, atol=1e-9)
        assert y_line.sum() >= 50  # the whole line lies in the fluid behind the body
        # u/U on the wake axis: the mean of the two lines' points nearest the centre
        near = np.argsort(np.hypot(y, z))[:3]
        centre.append(float(u[near].mean()))
        # the ends of the lines, 1.5 body sizes from the axis: the undisturbed stream
        reach = 1.5 * max(BOX_EXTENTS_M[1:])
        far = np.hypot(y, z) > 0.95 * reach
        assert far.sum() >= 4
        outside.append(float(np.abs(u[far] - 1.0).max()))
    deficit = [1.0 - c for c in centre]
    assert deficit[0] > 0.3  # a bluff body leaves a strong wake just behind it
    assert all(a > b for a, b in zip(deficit, deficit[1:], strict=False)), deficit
    assert deficit[-1] < 0.75 * deficit[0], deficit
    assert max(outside) < 0.05, outside


def test_wake_planes_are_refused_for_a_run_not_along_x(tmp_path):
    for extra in (["--direction", "+y"], ["--drift", "30"]):
        args = ["cfd", "run", str(VEHICLE), "--speed", "1", "--out", str(tmp_path / "o")]
        result = CliRunner().invoke(_app(), args + extra + ["--wake-planes", "0.5,1"])
        assert result.exit_code == 2
        assert "--wake-planes" in result.output and "±x" in result.output
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("text", ["0,1", "-0.5", "a,b", "1,1", ""])
def test_bad_wake_plane_distances_are_refused(tmp_path, text):
    args = ["cfd", "run", str(VEHICLE), "--speed", "1", "--direction", "+x"]
    result = CliRunner().invoke(_app(), args + ["--wake-planes", text, "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert "--wake-planes" in result.output
