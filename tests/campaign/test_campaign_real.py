"""Real OpenFOAM campaigns of the tiny cube case: kill and resume, Dask, status and export."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import numpy as np
import pytest
from campaign_helpers import CUBE_EDGE_M, campaign_command
from typer.testing import CliRunner

from rovhydro.campaign import STORE_NAME, ResultStore
from rovhydro.campaign._lock import process_start_time, processes_inside
from rovhydro.cli import app
from rovhydro.identify import read_force_table

pytestmark = pytest.mark.slow
FORCES = ("X", "Y", "Z", "K", "M", "N")


def _export(directory, out):
    result = CliRunner().invoke(app, ["campaign", "export", str(directory), "--out", str(out)])
    assert result.exit_code == 0, result.output
    return read_force_table(out)


def _same_forces(a, b):
    order = np.argsort(a.run_id), np.argsort(b.run_id)
    assert sorted(a.run_id) == sorted(b.run_id)
    # serial OpenFOAM runs of the same case reproduce to round-off
    np.testing.assert_allclose(a.forces[order[0]], b.forces[order[1]], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(
        a.forces_std[order[0]], b.forces_std[order[1]], rtol=1e-9, atol=1e-12
    )


def test_status_json_and_forcetable_export_of_a_real_campaign(reference_campaign, tmp_path):
    out = tmp_path / "status.json"
    result = CliRunner().invoke(
        app, ["campaign", "status", str(reference_campaign), "--json", str(out)]
    )
    assert result.exit_code == 0, result.output
    entries = json.loads(out.read_text())
    assert len(entries) == 3
    for e in entries:
        assert e["status"] == "not-converged" and e["finished_at"].endswith("Z")
        # the campaign process and this one fingerprint the same code the same way
        assert e["this_code"] is True
        assert all(isinstance(e[f], float) and isinstance(e[f"{f}_std"], float) for f in FORCES)
    table = _export(reference_campaign, tmp_path / "forces.csv")
    assert set(table.source) == {"cfd"} and len(table) == 3
    plus_x = table.pure_axis("u")
    plus_z = table.pure_axis("w")
    assert plus_x.forces[0, 0] < 0 and plus_z.forces[0, 2] < 0  # drag opposes the motion
    assert int(table.extra["cells"][0]) <= 30_000
    assert float(table.extra["y_plus_max"][0]) > 0


def _wait_for(condition, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def _finished(directory):
    if not (directory / STORE_NAME).exists():
        return []
    with ResultStore(directory / STORE_NAME, create=False) as store:
        return [r for r in store.records() if r.has_forces]


def test_sigkill_of_the_driver_loses_nothing_and_the_resume_finishes(
    reference_campaign, cube_stl, tmp_path
):
    out = tmp_path / "killed"
    command = campaign_command(out, cube_stl, "+x,+y,+z", "--jobs", "1")
    driver = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    try:
        (first,) = _wait_for(lambda: _finished(out), 120, "the first run to finish")
        with ResultStore(out / STORE_NAME, create=False) as store:
            first_result = store.result_of(first.id)
        # kill while the second run's OpenFOAM tools work in its case folder
        busy = _wait_for(lambda: processes_inside(out / "runs"), 60, "the second run to start")
        started = {pid: process_start_time(pid) for pid in busy}
        os.kill(driver.pid, signal.SIGKILL)
        driver.wait()
    finally:
        if driver.poll() is None:
            os.killpg(driver.pid, signal.SIGKILL)
    resumed = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert "1 already in the store" in resumed.stderr
    with ResultStore(out / STORE_NAME, create=False) as store:
        again = store.record(first.id)
        assert again == first and store.result_of(first.id) == first_result
        records = store.records()
    assert all(r.has_forces for r in records) and len(records) == 3
    assert sorted(r.attempts for r in records if r.id != first.id) == [1, 2]  # killed: 2
    # no process of the killed campaign survives (pids checked with their start times)
    assert not processes_inside(out)
    assert all(process_start_time(pid) != t for pid, t in started.items())
    _same_forces(
        _export(out, tmp_path / "resumed.csv"),
        _export(reference_campaign, tmp_path / "reference.csv"),
    )


def test_dask_local_cluster_with_two_workers_runs_a_real_two_run_campaign(
    reference_campaign, cube_stl, tmp_path
):
    out = tmp_path / "dask"
    done = subprocess.run(
        campaign_command(out, cube_stl, "+x,+y", "--dask-local", "2"),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    records = _finished(out)
    assert len(records) == 2 and {r.status.value for r in records} == {"not-converged"}
    assert [r.attempts for r in records] == [1, 1]
    assert not processes_inside(out)
    # same ids as the local executor's runs, and the same forces
    reference = _export(reference_campaign, tmp_path / "reference.csv")
    table = _export(out, tmp_path / "dask.csv")
    _same_forces(
        table, reference.select([i for i, r in enumerate(reference.run_id) if r in table.run_id])
    )


def test_rotation_about_z_gives_a_yaw_moment_opposing_r_and_a_negative_nr_r(cube_stl, tmp_path):
    from rovhydro.campaign import LocalExecutor, plan_campaign, rotation_matrix, run_campaign
    from rovhydro.cfd import Domain, RunSpec, StoppingRule
    from rovhydro.spec import Fluid

    template = RunSpec(
        (1.0, 0.0, 0.0),
        Fluid.fresh(16),
        mesh_level=0,
        n_layers=0,
        domain=Domain(2, 4, 3, 3),
        stopping=StoppingRule(tolerance=1e-6, window=10, max_iterations=30),
    )
    runs = rotation_matrix([10.0, 20.0, 40.0], ["z"], mesh_level=0)
    plan = plan_campaign(tmp_path / "rotation", cube_stl, runs, template, poll_s=0.2)
    progress = run_campaign(plan, LocalExecutor(2, cores=2))
    assert progress.done == 3, progress.log
    with ResultStore(plan.store_path, create=False) as store:
        records = store.records()
    r = np.array([rec.nu[5] for rec in records])
    n = np.array([rec.forces[5] for rec in records])
    assert np.all(n * r < 0)  # the yaw moment opposes the yaw rate
    regressor = r * np.abs(r)
    nr_r = float(regressor @ n / (regressor @ regressor))  # N = Nr|r|·r|r|, least squares
    assert nr_r < 0
    # a cube spinning about its axis of symmetry feels (almost) no force: |F| small beside
    # the force N/(L/2) that would make its moment at the half edge
    forces = np.array([rec.forces[:3] for rec in records])
    assert np.all(np.abs(forces).max(axis=1) < 0.3 * np.abs(n) / (CUBE_EDGE_M / 2))
    # issue 11: rotating runs are MRF cases (a zone around the body in a stationary domain)
    case = plan.run_dir(records[0].id) / "case"
    assert "cellZone" in (case / "constant" / "MRFProperties").read_text()
    assert "rotating" in (case / "log.topoSet").read_text()


def test_oblique_runs_of_a_plane_mesh_once_and_resume_without_rerunning(cube_stl, tmp_path):
    """Three drift angles of the tiny cube, two at a time: one snappyHexMesh for the three
    (one store entry), the same cell count in each, and a second start skips all three."""
    from rovhydro.campaign import (
        LocalExecutor,
        oblique_horizontal_matrix,
        plan_campaign,
        run_campaign,
    )
    from rovhydro.cfd import Domain, RunSpec, StoppingRule
    from rovhydro.spec import Fluid

    template = RunSpec(
        (1.0, 0.0, 0.0),
        Fluid.fresh(16),
        mesh_level=0,
        n_layers=0,
        domain=Domain(2, 4, 3, 3),
        stopping=StoppingRule(tolerance=1e-6, window=10, max_iterations=30),
    )
    runs = oblique_horizontal_matrix([1.0], [20.0, 50.0, 80.0], mesh_level=0)
    plan = plan_campaign(tmp_path / "oblique", cube_stl, runs, template, poll_s=0.2)
    progress = run_campaign(plan, LocalExecutor(2, cores=2))
    assert progress.done == 3, progress.log
    entries = [p for p in (plan.directory / "meshes").iterdir() if p.is_dir()]
    assert len(entries) == 1 and (entries[0] / "polyMesh" / "owner").is_file()
    cases = [plan.run_dir(p.id) / "case" for p in plan.runs]
    assert sum((case / "log.snappyHexMesh").is_file() for case in cases) == 1
    assert sum((case / "log.meshStore").is_file() for case in cases) == 3
    with ResultStore(plan.store_path, create=False) as store:
        records = store.records()
    assert len({r.cells for r in records}) == 1
    # the drag turns with the inflow: Y grows with β (v = −U sin β < 0 pushes +Y)
    y = [r.forces[1] for r in sorted(records, key=lambda r: -r.nu[1])]
    assert 0 < y[0] < y[1] < y[2], y
    again = run_campaign(plan, LocalExecutor(2, cores=2))
    assert again.skipped == 3 and again.done == 3


def test_a_campaign_resumed_under_new_code_computes_again_and_exports_each_run_once(
    reference_campaign, cube_stl, tmp_path, monkeypatch
):
    """The reference campaign's folder resumed by a code whose case writer writes otherwise
    (its fingerprint changed): the +x run is computed again rather than taken from the store,
    forces.csv holds it once (the new one; the old one named superseded), and the +y, +z runs
    only the old code computed are exported with a note saying so."""
    import shutil

    from rovhydro.campaign import _fingerprint

    folder = tmp_path / "campaign"
    shutil.copytree(reference_campaign, folder)
    monkeypatch.setattr(_fingerprint, "case_writer_fingerprint", lambda: "f" * 16)
    command = campaign_command(folder, cube_stl, "+x")[3:]  # the CLI's arguments
    result = CliRunner().invoke(app, command)
    assert result.exit_code == 0, result.output
    assert "done 1, failed 0" in result.output and "(0 already in the store)" in result.output
    # and says why: the stored +x was another code's
    assert "1 stored run(s) were computed by another code" in result.output
    status = tmp_path / "status.json"
    done = CliRunner().invoke(app, ["campaign", "status", str(folder), "--json", str(status)])
    assert done.exit_code == 0, done.output
    entries = json.loads(status.read_text())
    assert sorted(e["this_code"] for e in entries) == [False, False, False, True]
    table = _export(folder, tmp_path / "forces.csv")
    assert len(table) == 3  # +x once, +y, +z
    new_x = next(e["id"] for e in entries if e["this_code"])
    assert new_x in table.run_id
    notes = " ".join(table.notes)
    assert "superseded by the run of this code" in notes and "campaign run" in notes
    # the same case run again gives the same forces (the code fingerprint moved, not the case)
    old = _export(reference_campaign, tmp_path / "old.csv")
    row = list(table.run_id).index(new_x)
    np.testing.assert_allclose(table.forces[row], old.pure_axis("u").forces[0], rtol=1e-9)
