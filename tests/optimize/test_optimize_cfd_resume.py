"""Real OpenFOAM: an interrupted CFD shape study resumed reuses every finished evaluation.

A 0.4 × 0.2 × 0.12 m buoyancy block with a small frame below, block-only model, mesh level 0
without layers in a 2 L / 4 L / 3 L domain, 30 iterations (~6 s a run on one core); every run
stops at the iteration limit, so repeated runs would give identical forces.
"""

from __future__ import annotations

import json

import pytest

from rovhydro.campaign import ResultStore, run_in_process_group
from rovhydro.cfd import Domain, RunSpec, StoppingRule, read_wake_csv
from rovhydro.optimize import JOURNAL_NAME, Parameter, run_study, write_study_report
from rovhydro.spec import load_vehicle

pytestmark = pytest.mark.slow

TINY_VEHICLE = """
name = "tiny buoyancy-block test vehicle"
length_m = 0.4
breadth_m = 0.2
height_m = 0.2
mass_kg = 10.0
cg_m = [0.0, 0.0, 0.02]
cb_m = [0.0, 0.0, -0.03]
buoyancy_n = 98.0
fluid = { kind = "fresh", temperature_c = 16 }

[inertia]
principal_kg_m2 = [0.1, 0.2, 0.2]

[geometry]
[[geometry.component]]
name = "block"
shape = "buoyancy_block"
size_m = [0.4, 0.2, 0.12]
position_m = [0.0, 0.0, -0.04]
head = { variant = "baseline" }

[[geometry.component]]
name = "frame"
shape = "box_frame"
size_m = [0.4, 0.2, 0.1]
member_m = 0.02
position_m = [0.0, 0.0, 0.06]
"""


class Interrupt(Exception):
    """Stands for Ctrl-C / a killed job after some evaluations finished."""


class CountedRuns:
    """The real "run one case" callable, counting solver invocations (one per case run)."""

    def __init__(self):
        self.calls = []

    def __call__(self, task):
        self.calls.append(task.run_id)
        return run_in_process_group(task)


@pytest.fixture
def study_inputs(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_VEHICLE, encoding="utf-8")
    vehicle = load_vehicle(path)
    template = RunSpec(
        (1.0, 0.0, 0.0),
        vehicle.fluid_properties,
        reference_point_m=tuple(vehicle.r_g),
        mesh_level=0,
        n_layers=0,
        domain=Domain(2, 4, 3, 3),
        stopping=StoppingRule(tolerance=1e-6, window=10, max_iterations=30),
    )
    return vehicle, template


def _study(vehicle, template, out, runs, progress=None):
    return run_study(
        vehicle,
        [Parameter("param1", 0.0, 30.0)],
        template,
        out,
        objective="X",
        speeds=(1.0,),
        budget=3,
        block_only_model=True,
        final_check=False,
        max_buoyancy_loss=0.05,
        run_one=runs,
        poll_s=0.2,
        progress=progress,
    )


def test_interrupted_study_resumes_without_rerunning_a_finished_cfd_evaluation(
    study_inputs, tmp_path
):
    vehicle, template = study_inputs
    out = tmp_path / "study"
    first = CountedRuns()

    def interrupt_after_two(evaluation):
        if evaluation.index == 1:
            raise Interrupt

    with pytest.raises(Interrupt):
        _study(vehicle, template, out, first, interrupt_after_two)
    assert len(first.calls) == 2 and len(set(first.calls)) == 2
    journal = [json.loads(line) for line in (out / JOURNAL_NAME).read_text().splitlines()]
    assert len(journal) == 2

    resumed = CountedRuns()
    study = _study(vehicle, template, out, resumed)
    result = study.optimization
    assert (result.n_reused, result.n_calls) == (2, 1)
    assert [e.reused for e in result.evaluations] == [True, True, False]
    # one new evaluation and the baseline (param1 = 0) of the drag table: two new cases only
    assert len(resumed.calls) == 2 and not set(resumed.calls) & set(first.calls)
    assert study.baseline_params == {"param1": 0.0}
    with ResultStore(out / "campaign" / "campaign.sqlite", create=False) as store:
        records = store.records()
    assert len(records) == 4 and all(r.attempts == 1 and r.has_forces for r in records)
    assert study.n_cfd_runs == 4

    # without the journal every evaluation is still found in the store by its content hash
    (out / JOURNAL_NAME).unlink()
    again = CountedRuns()
    replay = _study(vehicle, template, out, again)
    assert again.calls == [] and replay.optimization.n_calls == 3
    assert replay.optimization.best_params == result.best_params
    assert replay.optimization.best_value == result.best_value

    (row,) = study.comparisons
    assert row.model == "block-only" and row.baseline_x_drag_n > 0
    assert row.optimum_x_drag_n == pytest.approx(result.best_value)
    files = write_study_report(study, out, wake=True, wake_planes=(0.5, 1.0))
    vtk = list((out / "wake" / "block-only-optimum" / "VTK").rglob("*.vtu"))
    assert vtk and (out / "wake-block-only.png").stat().st_size > 10_000
    assert "reduction_pct" in (out / "drag-table.csv").read_text()
    summary = json.loads((out / "study.json").read_text())
    assert summary["n_cfd_runs"] == 4 and summary["optimization"]["n_reused"] == 2
    assert set(files) >= {"history", "drag_table", "views", "profiles", "wake_block-only"}
    # the wake survey of baseline and optimum (seed 002 Fig. 24's comparison), one scale
    assert (out / "wake-profiles-block-only.png").stat().st_size > 10_000
    for state in ("baseline", "optimum"):
        wake = read_wake_csv(out / "wake" / f"block-only-{state}" / "wake.csv")
        assert sorted(set(wake["x_over_L"])) == [0.5, 1.0]
        deficit = summary["wake_survey"]["block-only"][state]["centre_deficit"]
        assert deficit[0] > 0.05  # the block leaves a wake half a length behind it
