"""One mesh for the oblique runs of a plane, the inflow turned (issue 11, cost): real runs of a
1 m cube on a coarse mesh.

The cube is symmetric about the vertical plane x = −y, which maps the vehicle's velocity at
drift β = 30° onto β = 60°; so on a mesh that is itself symmetric about that plane (the shared
mesh of the two directions is) the force at 60° must be the reflected force at 30°:
X(60°) = −Y(30°), Y(60°) = −X(30°). And the force on the shared mesh must be the force of
today's mesh made for that one direction, within the coarse mesh's own spread.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from rovhydro.cfd import RunSpec, StoppingRule, mesh_key, run_case, write_body_case
from rovhydro.spec import load_vehicle

pytestmark = pytest.mark.slow
VEHICLE = Path(__file__).parents[2] / "examples" / "sjtu-4500m-model.toml"
SMALL = {"mesh_level": 0, "n_layers": 0, "stopping": StoppingRule(0.01, 30, 200)}


@pytest.fixture(scope="module")
def cube_stl(tmp_path_factory):
    import trimesh

    path = tmp_path_factory.mktemp("cube") / "cube.stl"
    mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    text = trimesh.exchange.stl.export_stl_ascii(mesh).strip()
    text = "solid frame" + text.removeprefix("solid").removesuffix("endsolid") + "endsolid frame\n"
    path.write_text(text, encoding="utf-8")
    return path


def _spec(beta: float) -> RunSpec:
    water = load_vehicle(VEHICLE).fluid_properties
    return RunSpec.with_drift(1.0, beta, water, **SMALL)


def test_shared_mesh_is_made_once_and_turning_the_inflow_gives_the_reflected_force(
    tmp_path, cube_stl, openfoam
):
    dirs = np.array([_spec(b).flow_direction for b in (30.0, 60.0)])
    store = tmp_path / "meshes"
    results = {}
    for beta in (30.0, 60.0):  # cold starts (the warm start is the next test's)
        case = tmp_path / f"shared{beta:g}"
        write_body_case(case, _spec(beta), cube_stl, shared_directions=dirs)
        results[beta] = run_case(case, timeout_s=600, mesh_store=store, warm_start=False)
        assert results[beta].status.has_forces, results[beta].message
        assert results[beta].warm_start_from is None
    # one mesh: the same meshing inputs, made by the first run and copied by the second
    assert mesh_key(tmp_path / "shared30") == mesh_key(tmp_path / "shared60")
    assert results[30.0].mesh["reused"] is False and results[60.0].mesh["reused"] is True
    assert not (tmp_path / "shared60" / "log.snappyHexMesh").exists()
    assert results[30.0].cells == results[60.0].cells
    f30, f60 = results[30.0].statistics, results[60.0].statistics
    band = f30.std[:2] + f60.std[:2]
    drag = float(np.hypot(*f30.mean[:2]))
    reflected = np.array([-f30.mean[1], -f30.mean[0]])
    assert np.all(np.abs(f60.mean[:2] - reflected) <= band + 0.03 * drag), (f30.mean, f60.mean)
    # against the mesh made for 30° alone (the path of every run before shared meshes)
    own = tmp_path / "own30"
    write_body_case(own, _spec(30.0), cube_stl)
    alone = run_case(own, timeout_s=600)
    assert alone.status.has_forces, alone.message
    assert alone.mesh.get("reused") is None
    diff = np.abs(alone.statistics.mean[:2] - f30.mean[:2])
    assert np.all(diff <= alone.statistics.std[:2] + f30.std[:2] + 0.05 * drag), (
        alone.statistics.mean,
        f30.mean,
    )


def test_a_different_direction_set_gives_a_different_mesh(tmp_path, cube_stl):
    two = np.array([_spec(b).flow_direction for b in (30.0, 60.0)])
    three = np.array([_spec(b).flow_direction for b in (30.0, 60.0, 120.0)])
    write_body_case(tmp_path / "a", _spec(30.0), cube_stl, shared_directions=two)
    write_body_case(tmp_path / "b", _spec(60.0), cube_stl, shared_directions=two)
    write_body_case(tmp_path / "c", _spec(30.0), cube_stl, shared_directions=three)
    write_body_case(tmp_path / "d", replace(_spec(30.0), mesh_level=1), cube_stl)
    keys = [mesh_key(tmp_path / n) for n in "abcd"]
    assert keys[0] == keys[1] and len(set(keys)) == 3


def test_a_warm_start_from_the_neighbouring_angle_converges_sooner_to_the_same_force(
    tmp_path, cube_stl, openfoam
):
    """β = 30° solved first; β = 60° once cold and once started from the 30° solution (its
    velocity field turned by 30°): same force within the runs' spread, fewer iterations."""
    dirs = np.array([_spec(b).flow_direction for b in (30.0, 60.0)])
    store = tmp_path / "meshes"
    write_body_case(tmp_path / "first", _spec(30.0), cube_stl, shared_directions=dirs)
    first = run_case(tmp_path / "first", timeout_s=600, mesh_store=store)
    assert first.status.name == "CONVERGED", first.message
    runs = {}
    for name, warm in (("cold", False), ("warm", True)):
        write_body_case(tmp_path / name, _spec(60.0), cube_stl, shared_directions=dirs)
        runs[name] = run_case(tmp_path / name, timeout_s=600, mesh_store=store, warm_start=warm)
        assert runs[name].status.has_forces, runs[name].message
    cold, warm = runs["cold"], runs["warm"]
    assert cold.warm_start_from is None
    assert warm.warm_start_from == str((tmp_path / "first").resolve())
    assert (tmp_path / "warm" / "log.mapFields").is_file()
    drag = float(np.hypot(*cold.statistics.mean[:2]))
    band = cold.statistics.std[:3] + warm.statistics.std[:3] + 0.02 * drag
    assert np.all(np.abs(warm.statistics.mean[:3] - cold.statistics.mean[:3]) <= band)
    assert warm.iterations < cold.iterations, (warm.iterations, cold.iterations)


def test_an_interrupted_mesh_store_entry_is_made_again(tmp_path, openfoam):
    """A run killed while meshing leaves only a ``.partial`` folder: the next run meshes
    (blockMesh runs), stores it complete, and the run after copies it (blockMesh does not)."""
    from rovhydro.cfd import write_plate_case

    water = load_vehicle(VEHICLE).fluid_properties
    spec = RunSpec.along("+x", 1.0, water, stopping=StoppingRule(0.01, 5, 20))
    store = tmp_path / "meshes"
    cases = [tmp_path / n for n in ("a", "b")]
    for case in cases:
        write_plate_case(case, spec, (1.0, 0.5, 0.5), (10, 4, 5))
    key = mesh_key(cases[0])
    (store / f"{key}.partial-99999" / "polyMesh").mkdir(parents=True)  # the killed run's
    first = run_case(cases[0], timeout_s=120, mesh_store=store, warm_start=False)
    second = run_case(cases[1], timeout_s=120, mesh_store=store, warm_start=False)
    assert first.status.has_forces and second.status.has_forces, (first.message, second.message)
    assert (first.mesh["reused"], second.mesh["reused"]) == (False, True)
    assert (cases[0] / "log.blockMesh").is_file() and not (cases[1] / "log.blockMesh").exists()
    assert (store / key / "polyMesh" / "faces").is_file()
    assert first.cells == second.cells == 10 * 4 * 5
