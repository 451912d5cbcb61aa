"""Fixtures shared across the packages' tests: real characterize runs of the example, each made
once per session (read them in place; a test that edits or re-runs one copies it first)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "sjtu-4500m-model.toml"
EXAMPLE_ADDED_MASS = ROOT / "examples" / "sjtu-4500m-model.added_mass.json"
TABLE6 = ROOT / "examples" / "data" / "seed001_table6.csv"

# pytest-xdist runs each test file on one worker (scripts/test.sh: --dist loadfile), so a
# module's own fixtures are made once; a session fixture below is made once per worker that
# runs a test reading it. (Until 2026-12-24 the suite asked for --dist loadgroup with a group
# per shared fixture: pytest-xdist 3.8 writes the group into Item._nodeid, which pytest 9 no
# longer reads, so the groups were ignored and one file's tests, and its module fixtures,
# were spread over both workers and made on each.)


def pytest_collection_modifyitems(config, items) -> None:
    """The files that run a real engine (a test marked ``slow``) first, the others after them,
    each file's tests in their own order. pytest-xdist hands out whole files in this order
    (scripts/test.sh: ``--dist loadfile --no-loadscope-reorder``; its default order, most tests
    first, handed out the one-test real-engine files last, and one worker ran the reduced quick
    alone for the last 110 s of a 1 163-s run, 2026-12-25): the short files fill the end."""
    engine_files = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in engine_files)  # stable: files stay whole


@pytest.fixture(scope="session")
def example_characterized(tmp_path_factory) -> tuple[subprocess.CompletedProcess, Path]:
    """``rovhydro characterize vehicle.toml --fidelity estimate --out out`` of the example (a
    copy beside its added-mass file), run once through the real CLI in a subprocess: (the
    finished process, the out folder). Read it in place; a test that edits or re-runs it
    copies the folder first (shutil.copytree: the stage records are reused from a copy)."""
    folder = tmp_path_factory.mktemp("example-characterized")
    shutil.copy(EXAMPLE, folder / "vehicle.toml")
    shutil.copy(EXAMPLE_ADDED_MASS, folder / EXAMPLE_ADDED_MASS.name)
    env = dict(os.environ, COLUMNS="200")
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    done = subprocess.run(
        [sys.executable, "-m", "rovhydro.cli", "characterize", "vehicle.toml"]
        + ["--fidelity", "estimate", "--out", "out", "--no-progress"],
        capture_output=True,
        text=True,
        cwd=folder,
        env=env,
        timeout=300,
    )
    return done, folder / "out"


@pytest.fixture(scope="session")
def example_estimate(tmp_path_factory) -> tuple[Path, Path]:
    """``characterize vehicle.toml --fidelity estimate --out out --experiment TABLE6`` of the
    example (a copy beside its added-mass file; the CLI in this process): (vehicle, out).
    Shared by tests/characterize/test_characterize_estimate.py and the headless-Chromium
    report test."""
    from rovhydro.cli import _characterize

    folder = tmp_path_factory.mktemp("estimate")
    vehicle = folder / "vehicle.toml"
    shutil.copy(EXAMPLE, vehicle)
    shutil.copy(EXAMPLE_ADDED_MASS, folder / EXAMPLE_ADDED_MASS.name)
    out = folder / "out"
    app = typer.Typer()
    _characterize.register(app)
    args = [str(vehicle), "--fidelity", "estimate", "--out", str(out), "--experiment", str(TABLE6)]
    result = CliRunner().invoke(app, [*args, "--no-progress"])
    assert result.exit_code == 0, result.output
    return vehicle, out


@pytest.fixture(scope="session")
def load_bench():
    """A script of bench/ as a module: ``load_bench("drag_urans")`` (the tests that check a
    bench's recorded rows against the docs, or its arithmetic by hand)."""
    import importlib.util

    def load(name: str):
        spec = importlib.util.spec_from_file_location(name, ROOT / "bench" / f"{name}.py")
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load
