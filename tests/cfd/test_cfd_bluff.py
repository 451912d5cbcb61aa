"""`rovhydro validate bluff` on a small mesh: a real OpenFOAM run of the cube face-on.

Hoerner 1965 (Fluid-Dynamic Drag, ch. 3) gives C_D = 1.05 for a cube face-on at Re 10⁴–10⁶.
On mesh level 0 (18 k cells) the steady SST k-ω run is within 10 % (measured 1.12); the
default level 2 is the bench (bench/bluff.py).
"""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from rovhydro.cfd import BLUFF_CASES
from rovhydro.cli import app

INTERFACE_KEYS = {
    "case",
    "reynolds",
    "cd",
    "cd_experiment",
    "experiment_source",
    "error_pct",
    "cells",
    "wall_s",
    "status",
}


def test_cases_cite_their_experiment_and_are_in_the_rov_range():
    assert set(BLUFF_CASES) == {"cube", "square-bar", "circular-cylinder", "flat-plate"}
    published = {"cube": 1.05, "square-bar": 2.1, "circular-cylinder": 1.2, "flat-plate": 1.17}
    for name, case in BLUFF_CASES.items():
        assert case.cd_experiment == published[name]
        assert "19" in case.experiment_source  # a year: Hoerner 1965, Lyn et al. 1995
        # an ROV's members: 20–200 mm at 0.2–2 m/s in water, Re 4e3–4e5
        assert 4e3 <= case.reynolds <= 4e5


def test_validate_bluff_cube_small_mesh(tmp_path, openfoam):
    out = tmp_path / "cube.json"
    result = CliRunner().invoke(
        app, ["validate", "bluff", "--case", "cube", "--mesh", "0", "--json", str(out)]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert INTERFACE_KEYS <= set(data)
    assert data["case"] == "cube" and data["status"] in ("converged", "not-converged")
    assert data["cd_experiment"] == 1.05
    assert data["cd"] == pytest.approx(1.05, rel=0.10)
    assert data["error_pct"] == pytest.approx(100 * (data["cd"] / 1.05 - 1), abs=1e-9)
    assert data["cells"] > 5000 and data["wall_s"] > 0


def test_validate_bluff_rejects_an_unknown_case(tmp_path):
    result = CliRunner().invoke(
        app, ["validate", "bluff", "--case", "sphere", "--json", str(tmp_path / "x.json")]
    )
    assert result.exit_code != 0
    assert "--case 'sphere'" in result.output and "cube" in result.output
    assert "Traceback" not in result.output


def test_each_case_has_a_method_and_transient_needs_a_shedding_frequency():
    from rovhydro.cfd import BLUFF_METHODS, bluff_method

    assert BLUFF_METHODS == ("steady", "transient")
    assert bluff_method("square-bar") == "transient"  # measured closer to Lyn et al. 1995
    assert bluff_method("cube") == "steady"
    assert bluff_method("square-bar", "steady") == "steady"
    with pytest.raises(ValueError, match="--method transient: cube"):
        bluff_method("cube", "transient")
    with pytest.raises(ValueError, match="--method 'les'"):
        bluff_method("square-bar", "les")


def test_validate_bluff_square_bar_sheds_vortices_in_urans(tmp_path, openfoam):
    """URANS of the square bar on mesh level 0: the wake sheds (the lift oscillates, which a
    steady wake cannot) and the time-mean C_D is within 15 % of Lyn et al. 1995's 2.1."""
    out = tmp_path / "bar.json"
    result = CliRunner().invoke(
        app,
        ["validate", "bluff", "--case", "square-bar", "--mesh", "0", "--json", str(out)],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(out.read_text())
    assert INTERFACE_KEYS <= set(data)
    assert data["method"] == "transient"
    assert data["cl_std"] > 0.3  # a shedding wake; a steady symmetric one gives ~0
    assert data["cd"] == pytest.approx(2.1, rel=0.15)
    assert data["averaged_s"] == pytest.approx(6 * 0.1 / (0.132 * 0.214), rel=0.02)
