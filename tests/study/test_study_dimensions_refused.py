"""Real OpenFOAM: a dimension study none of whose runs gives forces exits non-zero naming the
fix (issue 24: at its defaults every run of the example ended ``mesh-lost-geometry``, the
study wrote an empty study.csv and exited 0).

The small box of ``test_study_dimensions_cfd`` at mesh level 0, with the audit's threshold
at 1.0: a snapped mesh never keeps every area and silhouette exactly, so the audit refuses
both scales before any solve (two meshings, ~5 s each).
"""

from __future__ import annotations

import csv
import json
import re

import pytest
from test_study_dimensions_cfd import TINY, _study, box_toml  # noqa: F401 (the fixture)

pytestmark = pytest.mark.slow


def test_a_study_without_forces_exits_non_zero_naming_the_options(box_toml, tmp_path):  # noqa: F811
    out = tmp_path / "study"
    # no automatic refinement: no level keeps every ratio at exactly 1.0 either
    result = _study(box_toml, out, "--audit-min-ratio", "1.0", "--no-auto-refine")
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
    assert audit["threshold"] == 1.0 and audit["status"] == "mesh-lost-geometry"
