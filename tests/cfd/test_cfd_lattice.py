"""The member cases of the cross-flow correction (issue 25): the lattice panel and the circular
cylinder at the vehicle's Reynolds number, meshed at the vehicle's cells across a member."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from rovhydro.cfd import bluff_case
from rovhydro.cfd._bluff import BLUFF_SIZE_M, MEMBER_CASES, record_cells_across, write_bluff_case
from rovhydro.cli import app
from rovhydro.spec import Fluid

KEYS = {"cd", "reference_cd", "error", "cells_across"}  # issue 25's interface


def test_the_lattice_panel_is_four_bars_of_solidity_0_31_against_en_1991():
    case = bluff_case("lattice-panel")
    assert case.bars == 4 and case.pitch_d == 4.0
    # φ = projected area / enclosed area = 4 D / (3 · 4 D + D) = 4/13
    assert case.solidity == pytest.approx(4.0 / 13.0)
    assert abs(case.solidity - 0.31) < 0.01  # the point of EN 1991-1-4 Fig. 7.33 quoted
    assert case.cd_experiment == 1.6 and "EN 1991-1-4" in case.experiment_source
    assert set(MEMBER_CASES) == {"lattice-panel", "cylinder-re"}


def test_the_cylinder_is_at_the_reynolds_number_of_the_example_s_housing():
    """The pressure housing of examples/sjtu-4500m-model.toml: d = 0.18 m at 1 m/s in fresh
    water at 16 °C (ITTC 7.5-02-01-03 viscosity)."""
    nu = Fluid.fresh(16.0).nu
    assert bluff_case("cylinder-re").reynolds == pytest.approx(1.0 * 0.18 / nu, rel=0.02)
    assert bluff_case("cylinder-re").cd_experiment == 1.2


def test_cells_across_mesh_the_member_at_d_over_n(tmp_path):
    record, area = write_bluff_case(tmp_path / "l", "lattice-panel", 2, "steady", 1.8)
    h = record["mesh"]["background_cell_m"]
    assert h == pytest.approx(BLUFF_SIZE_M / 1.8)
    assert record_cells_across(record) == pytest.approx(1.8, rel=1e-3)
    # the reference area: four bars' projected area over the slab's 2-cell span... of the
    # body inside the domain (the symmetry planes at ±h)
    assert area == pytest.approx(4 * BLUFF_SIZE_M * 2 * h)
    # no refinement anywhere: the member sees the background cell only
    snappy = (tmp_path / "l" / "case" / "system" / "snappyHexMeshDict").read_text()
    assert "level (3 3)" not in snappy and "levels ((1e+15 2))" not in snappy
    from foamlib import FoamFile

    regions = FoamFile(tmp_path / "l" / "case" / "system" / "snappyHexMeshDict")[
        "castellatedMeshControls", "refinementRegions"
    ]
    assert "body" in regions  # the distance shells along the surface too (docs/cfd.md)
    levels = {name: [int(lv) for _, lv in regions[name]["levels"]] for name in regions}
    assert all(lv == 0 for each in levels.values() for lv in each), levels
    # four separate bars at y = ±0.2, ±0.6 m (pitch 4 D)
    from rovhydro.geometry import read_stl

    v = np.asarray(read_stl(tmp_path / "l" / "lattice-panel.stl").vertices)
    centres = sorted({round(float(y), 3) for y in v[:, 1]})
    assert centres[0] == pytest.approx(-0.65) and centres[-1] == pytest.approx(0.65)
    with pytest.raises(ValueError, match="--cells-across"):
        write_bluff_case(tmp_path / "bad", "square-bar", 2, "steady", 0.0)


def test_an_unknown_case_names_every_case():
    with pytest.raises(ValueError, match="lattice-panel, cylinder-re"):
        bluff_case("truss")


@pytest.mark.slow
def test_one_bar_at_the_vehicle_s_resolution_reports_its_error(tmp_path, openfoam):
    """The square bar at 1.8 cells across (quick's frame bars): the --json interface, E/D by
    algebra from C_D and the published 2.1."""
    out = tmp_path / "bar.json"
    result = CliRunner().invoke(
        app,
        ["validate", "bluff", "--case", "square-bar", "--method", "steady",
         "--cells-across", "1.8", "--json", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert KEYS <= set(data) and data["reference_cd"] == 2.1
    assert data["error"] == pytest.approx(data["cd"] / 2.1 - 1.0, abs=1e-12)
    assert data["cells_across"] == pytest.approx(1.8, rel=1e-3)
    assert data["cells"] < 20_000  # tiny: a uniform D/1.8 mesh


@pytest.mark.slow
def test_the_lattice_panel_at_the_vehicle_s_resolution_is_within_15_percent(tmp_path, openfoam):
    """Issue 25's acceptance line: the lattice panel at the frame's 1.8 cells across within
    15 % of EN 1991-1-4's c_f,0 = 1.6 (steady SST k-ω; measured +6.2 %, 2026-12-24)."""
    out = tmp_path / "lattice.json"
    result = CliRunner().invoke(
        app,
        ["validate", "bluff", "--case", "lattice-panel", "--method", "steady",
         "--cells-across", "1.8", "--json", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert data["status"] == "converged" and data["solidity"] == pytest.approx(4 / 13)
    assert abs(data["error"]) < 0.15
