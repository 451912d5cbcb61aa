"""Real OpenFOAM: `rovhydro study dimensions` on a small box — files, columns, resume.

A 0.4 × 0.2 × 0.2 m box (kind ``body``: case 3 keeps it) at mesh level 0 without layers in a
2 L / 4 L / 3 L domain, 30 iterations (~6 s a run on one core); every run stops at the
iteration limit, so a repeated run would give identical forces.
"""

from __future__ import annotations

import csv
import json
import shutil

import pytest
from typer.testing import CliRunner

from rovhydro.campaign import run_in_process_group
from rovhydro.cfd import Domain, RunSpec, StoppingRule
from rovhydro.cfd._case import background_cell_m
from rovhydro.cli import app
from rovhydro.spec import Fluid, load_vehicle
from rovhydro.study import run_dimension_study

pytestmark = pytest.mark.slow

BOX_VEHICLE = """
name = "small box for the dimension study"
length_m = 0.4
breadth_m = 0.2
height_m = 0.2
mass_kg = 16.0
cg_m = [0.0, 0.0, 0.01]
cb_m = [0.0, 0.0, 0.0]
buoyancy_n = 156.6
fluid = { kind = "fresh", temperature_c = 16 }

[inertia]
principal_kg_m2 = [0.1, 0.25, 0.25]

[geometry]
[[geometry.component]]
name = "box"
shape = "box"
kind = "body"
size_m = [0.4, 0.2, 0.2]
position_m = [0.0, 0.0, 0.0]
"""
TINY = [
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


@pytest.fixture
def box_toml(tmp_path):
    if shutil.which("simpleFoam") is None:
        pytest.skip("OpenFOAM not installed (apt-get install -y openfoam)")
    path = tmp_path / "box.toml"
    path.write_text(BOX_VEHICLE, encoding="utf-8")
    return path


def _study(toml, out, *extra):
    args = ["study", "dimensions", str(toml), "--vary", "length", "--out", str(out)]
    return CliRunner().invoke(app, [*args, "--scales", "0.7,1.3", *TINY, *extra])


def test_study_dimensions_writes_its_files_and_columns_and_resumes(box_toml, tmp_path):
    out = tmp_path / "study"
    result = _study(box_toml, out)
    assert result.exit_code == 0, result.output
    with (out / "study.csv").open(encoding="utf-8") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == [
            "dimension",
            "scale",
            "length_m",
            "breadth_m",
            "height_m",
            "reference_area_m2",
            "force_n",
            "cd",
            "status",
        ]
        rows = list(reader)
    assert [(r["dimension"], float(r["scale"])) for r in rows] == [
        ("length", 0.7),
        ("length", 1.3),
    ]
    rho = Fluid.fresh(16).rho
    for r, length in zip(rows, (0.28, 0.52), strict=True):
        # the stretched box: its length 0.4·scale, breadth and height kept; frontal area B·H
        assert float(r["length_m"]) == pytest.approx(length, rel=1e-5)
        assert float(r["breadth_m"]) == pytest.approx(0.2, rel=1e-5)
        assert float(r["height_m"]) == pytest.approx(0.2, rel=1e-5)
        assert float(r["reference_area_m2"]) == pytest.approx(0.04, rel=1e-5)
        assert r["status"] == "not-converged"  # stops at the 30-iteration limit
        force = float(r["force_n"])
        assert force > 0  # drag opposes the +x motion
        assert float(r["cd"]) == pytest.approx(force / (0.5 * rho * 0.04 * 1.0**2), rel=1e-5)
        # a blunt box in steady RANS on a coarse mesh: C_D of order one (Hoerner: 0.8–1.2)
        assert 0.3 < float(r["cd"]) < 3.0
    fit = json.loads((out / "fit.json").read_text(encoding="utf-8"))
    assert set(fit["fit"]["exponents"]) == {"length"}
    assert fit["fit"]["exponents"]["length"]["ci95"] is None  # two points, two unknowns
    assert fit["trends"][0]["table7"] == "decreases"
    assert "Table 7" in fit["trend_statements"][0]
    assert "frontal area" in fit["reference_area"]
    assert (out / "study.png").stat().st_size > 10_000
    # both lengths meshed with the baseline's background cell (that of the 0.4 m box), not
    # with one that follows each stretched body's largest extent (0.28 m, 0.52 m)
    cells = {
        json.loads(
            (out / "campaign" / "runs" / r["run_id"] / "case" / "rovhydro-case.json").read_text()
        )["mesh"]["background_cell_m"]
        for r in fit["rows"]
    }
    assert len(cells) == 1 and cells.pop() == pytest.approx(background_cell_m(0.4, 0))
    assert "Table 7" in result.output and "2 CFD runs computed, 0 from the store" in result.output
    # the same study again: both runs from the store, the same numbers
    again = _study(box_toml, out)
    assert again.exit_code == 0, again.output
    assert "0 CFD runs computed, 2 from the store" in again.output
    assert (out / "study.csv").read_text(encoding="utf-8").splitlines() == [
        ",".join(["dimension", "scale", *list(rows[0])[2:]]),
        *[",".join(r.values()) for r in rows],
    ]
    # other settings into the same folder are refused, with the fix, and run nothing
    other = _study(box_toml, out, "--speed", "0.5")
    assert other.exit_code == 2
    message = " ".join(other.output.split())
    assert "other settings (speed_m_s differ)" in message and "give another --out" in message


class Interrupt(Exception):
    """Stands for Ctrl-C / a killed job after the first scale finished."""


def test_an_interrupted_study_resumes_without_redoing_finished_runs(box_toml, tmp_path):
    vehicle = load_vehicle(box_toml)
    template = RunSpec(
        (1.0, 0.0, 0.0),
        vehicle.fluid_properties,
        mesh_level=0,
        n_layers=0,
        domain=Domain(2, 4, 3, 3),
        stopping=StoppingRule(tolerance=1e-6, window=10, max_iterations=30),
    )
    calls = []

    def counted_first(task):
        calls.append(task.run_id)
        return run_in_process_group(task)

    def interrupt_after_first(done, total, row):
        if done == 1:
            raise Interrupt

    out = tmp_path / "interrupted"
    with pytest.raises(Interrupt):
        run_dimension_study(
            vehicle,
            template,
            out,
            ["height"],
            (0.8, 1.2),
            run_one=counted_first,
            poll_s=0.2,
            progress=interrupt_after_first,
        )
    assert len(calls) == 1
    resumed = []

    def counted(task):
        resumed.append(task.run_id)
        return run_in_process_group(task)

    study = run_dimension_study(
        vehicle, template, out, ["height"], (0.8, 1.2), run_one=counted, poll_s=0.2
    )
    assert len(resumed) == 1 and resumed[0] not in calls  # only the unfinished scale ran
    assert (study.new_runs, study.reused_runs) == (1, 1)
    assert [r.run_id for r in study.rows][0] == calls[0]
    assert all(r.cd is not None for r in study.rows)
    # the frontal area of a height stretch grows with it: B·H·scale
    assert [r.reference_area_m2 for r in study.rows] == pytest.approx([0.032, 0.048], rel=1e-5)
