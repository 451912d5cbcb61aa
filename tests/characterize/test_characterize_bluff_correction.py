"""The forces stage's bluff-body correction: a computed run's load by part is corrected, and
the port/starboard mirror row takes the mirror of its source's corrected load (a mirror has
no load by part of its own)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from rovhydro.characterize._forces import _bluff_corrected  # the stage's internals under test
from rovhydro.identify import ForceTable, bluff_factors
from rovhydro.spec import FORCES


def _parts(y: float, n: float) -> dict:
    frame = {f: 0.0 for f in FORCES} | {"Y": y, "N": n}
    return {"frame": frame | {f"{f}_pressure": v for f, v in frame.items()}}


def test_the_mirror_row_is_the_mirror_of_its_sources_corrected_load():
    nu = np.zeros((2, 6))
    nu[0, 1], nu[1, 1] = 1.0, -1.0
    forces = np.zeros((2, 6))
    forces[0, [1, 5]] = [-800.0, 40.0]
    forces[1, [1, 5]] = [800.0, -40.0]
    table = ForceTable(nu=nu, forces=forces, source="cfd", run_id=("py", "my"))
    records = [SimpleNamespace(id="py", mirror_of=None), SimpleNamespace(id="my", mirror_of="py")]
    out = _bluff_corrected(table, records, {"py": _parts(-800.0, 40.0)})
    k = bluff_factors()["frame"]
    assert out.forces[0, 1] == pytest.approx(-800.0 * k)
    assert out.forces[1, 1] == pytest.approx(800.0 * k)  # Y negated
    assert out.forces[1, 5] == pytest.approx(-40.0 * k)  # N negated
    assert out.extra_float("Y_uncorrected").tolist() == [-800.0, 800.0]
    assert "bluff-body bias" in out.notes[-1]
