"""Real OpenFOAM: a dimension study none of whose runs gives forces exits non-zero naming the
fix (issue 24: at its defaults every run of the example ended ``mesh-lost-geometry``, the
study wrote an empty study.csv and exited 0).

The small box of ``test_study_dimensions_cfd`` with a 4 mm bar standing 0.3 m on it, at mesh
level 0 without the automatic refinement: the bar is a fifth of a surface cell across, snappy
drops it, and the audit refuses both scales before any solve (two meshings, ~5 s each). (Until
2026-12-24 this used the box alone at a threshold of 1.0, "a snapped mesh never keeps every
area exactly"; since the audit judges loss by the surface present in the meshed body, a box
keeps all of it.)
"""

from __future__ import annotations

import csv
import json
import re
import shutil

import pytest
from test_study_dimensions_cfd import BOX_VEHICLE, _study

from rovhydro.cfd import AUDIT_MIN_RATIO

pytestmark = pytest.mark.slow

THIN_BAR = """
[[geometry.component]]
name = "mast"
shape = "box"
kind = "frame"
size_m = [0.004, 0.004, 0.3]
position_m = [0.0, 0.0, -0.25]
"""


@pytest.fixture
def box_with_mast_toml(tmp_path):
    if shutil.which("simpleFoam") is None:
        pytest.skip("OpenFOAM not installed (apt-get install -y openfoam)")
    path = tmp_path / "box-mast.toml"
    path.write_text(BOX_VEHICLE + THIN_BAR, encoding="utf-8")
    return path


def test_a_study_without_forces_exits_non_zero_naming_the_options(box_with_mast_toml, tmp_path):
    out = tmp_path / "study"
    result = _study(box_with_mast_toml, out, "--no-auto-refine")
    assert result.exit_code == 1, result.output
    rows = list(csv.DictReader((out / "study.csv").open()))
    assert [r["status"] for r in rows] == ["mesh-lost-geometry"] * 2  # every row written
    text = " ".join(result.output.split())
    assert "no run of the study gave forces (2 runs: mesh-lost-geometry)" in text
    # each run's audit message, as a warning: the advice names this verb's options
    accept = re.findall(r"--audit-min-ratio (0\.\d\d)", text)
    assert accept and all(float(a) < 1.0 for a in accept)
    audits = list((out / "campaign" / "runs").glob("*/mesh_audit.json"))
    assert len(audits) == 2
    audit = json.loads(audits[0].read_text())
    assert audit["threshold"] == AUDIT_MIN_RATIO and audit["status"] == "mesh-lost-geometry"
    assert "frame" in audit["message"]  # the mast, dropped
