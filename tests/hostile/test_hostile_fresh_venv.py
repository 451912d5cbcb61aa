"""Clean install, for real (issue 27, acceptance): a fresh virtual environment made from
``pip install -c constraints.txt -e .`` and nothing else refuses a truncated STL naming the file
and "truncated" / "not an STL" — so no module that import-cad's failure paths import (trimesh's
encoding detection: charset_normalizer) is missing from the declared dependencies.

The environment has no system site packages: what it holds is what pyproject.toml declares,
at the versions of constraints.txt (measured: about 30 s from the package index on the 2-core
machine). Without a reachable package index the install fails and so does this test, with
pip's message: a clean install that cannot be checked is not reported as passing.
"""

from __future__ import annotations

import os
import struct
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# the child sees only the fresh environment: no PYTHONPATH of the caller's; wide lines so that
# rich does not wrap a path inside the message
ENV = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
ENV["COLUMNS"] = "400"


# session scope, not module: under pytest-xdist a worker interleaves other files' tests,
# and a module fixture is torn down and made again between them (it was, twice, in CI)
@pytest.fixture(scope="session")
def fresh_env(tmp_path_factory) -> Path:
    env = tmp_path_factory.mktemp("fresh-venv") / "env"
    venv.EnvBuilder(with_pip=True, system_site_packages=False, clear=True).create(env)
    python = env / "bin" / "python"
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check"]
        + ["-c", str(ROOT / "constraints.txt"), "-e", str(ROOT)],
        capture_output=True,
        text=True,
        timeout=1200,
        env=ENV,
    )
    assert install.returncode == 0, f"pip install into a fresh venv failed:\n{install.stderr}"
    # the environment is fresh: the test's own interpreter's packages are not visible in it
    probe = subprocess.run(
        [str(python), "-c", "import sys; print(sys.prefix)"],
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert Path(probe.stdout.strip()).resolve() == env.resolve()
    assert Path(sys.prefix).resolve() != env.resolve()
    return env


def _import_cad(env: Path, stl: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(env / "bin" / "rovhydro"), "import-cad", str(stl), "--units", "mm"]
        + ["--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=stl.parent,
        env=ENV,
    )


@pytest.mark.slow
def test_a_fresh_venv_refuses_a_truncated_binary_stl_naming_the_file(fresh_env, tmp_path):
    stl = tmp_path / "cut-off.stl"
    # a binary STL whose header declares 100 triangles but that holds 1 (cut off in transfer)
    stl.write_bytes(b"\0" * 80 + struct.pack("<I", 100) + b"\0" * 50)
    result = _import_cad(fresh_env, stl, tmp_path / "v.toml")
    text = " ".join(result.stderr.split())
    assert result.returncode == 2, result.stderr
    assert str(stl) in text and ("truncated" in text or "not an STL" in text), text
    assert "No module named" not in text and "Traceback" not in text
    assert not (tmp_path / "v.toml").exists()


@pytest.mark.slow
def test_a_fresh_venv_refuses_a_garbage_stl_without_a_missing_module(fresh_env, tmp_path):
    stl = tmp_path / "garbage.stl"
    # bytes that are neither ASCII STL nor a consistent binary one (trimesh's encoding path)
    stl.write_bytes(bytes(range(256)) * 3)
    result = _import_cad(fresh_env, stl, tmp_path / "v.toml")
    text = " ".join(result.stderr.split())
    assert result.returncode == 2, result.stderr
    assert str(stl) in text and ("truncated" in text or "not an STL" in text), text
    assert "No module named" not in text and "charset_normalizer" not in text
