"""The loss side of the mesh audit judges a kind's surface by its presence in the meshed body,
whatever patch snappy gave its faces (``kept_ratios``), on hand-made triangle sets.

A kind: the 1 × 1 m square plate z = 0 (two triangles), surface cell c = 0.1 m, so a piece of
it is present where a wall face lies within d = PRESENT_CELLS · c = 0.05 m.
"""

from __future__ import annotations

import numpy as np
import pytest

from rovhydro.cfd._audit import PRESENT_CELLS, kept_ratios, kind_verdict

CELL_M = 0.1
D_M = PRESENT_CELLS * CELL_M


def _rect(x0: float, x1: float, z: float = 0.0, n: int = 10) -> np.ndarray:
    """The rectangle x0 ≤ x ≤ x1, 0 ≤ y ≤ 1 at height z, as 2 n² triangles (a meshed patch's
    faces, about c wide)."""
    xs, ys = np.linspace(x0, x1, n + 1), np.linspace(0.0, 1.0, n + 1)
    out = []
    for i in range(n):
        for j in range(n):
            a, b = [xs[i], ys[j], z], [xs[i + 1], ys[j], z]
            c, d = [xs[i + 1], ys[j + 1], z], [xs[i], ys[j + 1], z]
            out += [[a, b, c], [a, c, d]]
    return np.array(out, dtype=float)


KIND = _rect(0.0, 1.0, n=1)  # the STL: two triangles


def test_faces_given_to_the_neighbouring_patch_count_as_kept():
    # snappy gave the plate's faces beyond x = 0.8 (its junction) to a neighbour's patch: its
    # own patch shows 80 % of its area and z silhouette, the meshed body all of it
    own, neighbour = _rect(0.0, 0.8), _rect(0.8, 1.0)
    assert kept_ratios(KIND, own, CELL_M)["area"] == pytest.approx(0.8 + D_M, abs=0.05)
    kept = kept_ratios(KIND, np.concatenate([own, neighbour]), CELL_M)
    assert kept == pytest.approx({"area": 1.0, "x": 1.0, "y": 1.0, "z": 1.0})
    entry = {"kept_ratio": kept, "area_ratio": 0.8, "frontal_ratio": {"x": 1, "y": 1, "z": 0.8}}
    assert kind_verdict(entry, 0.9) == ([], [])  # judged by presence: not lost


def test_a_part_with_no_meshed_face_near_it_is_lost_there():
    # the mesh has faces over x ≤ 0.6 only: the plate is present up to x = 0.6 + d (a piece
    # within d of the last face) and lost beyond; pieces are judged at their centroids, at
    # most one cell wide: the hand value 0.6 + 0.05 = 0.65 to within half a cell
    kept = kept_ratios(KIND, _rect(0.0, 0.6), CELL_M)
    assert kept["area"] == pytest.approx(0.6 + D_M, abs=CELL_M / 2)
    assert kept["z"] == pytest.approx(kept["area"], rel=1e-9)  # a flat plate: its z view
    assert kept["x"] == 1.0 and kept["y"] == 1.0  # edge-on: no silhouette to lose
    entry = {"kept_ratio": kept, "area_ratio": 1.0, "frontal_ratio": {"x": 1, "y": 1, "z": 1}}
    assert kind_verdict(entry, 0.9)[0] == ["area", "z"]


def test_a_face_a_gap_away_is_not_the_surface():
    # a neighbour's wall 0.6 c above the plate (a gap it does not fill, as the 12 mm beside
    # the 20 mm cells of test_cfd_audit_inflation) does not keep it; one 0.4 c away does
    # (within a snapped face's chord and snap tolerance of it)
    assert kept_ratios(KIND, _rect(0.0, 1.0, z=0.6 * CELL_M), CELL_M)["area"] == 0.0
    assert kept_ratios(KIND, _rect(0.0, 1.0, z=0.4 * CELL_M), CELL_M)["area"] == 1.0
    assert kept_ratios(KIND, np.zeros((0, 3, 3)), CELL_M)["z"] == 0.0  # no mesh at all


def test_the_report_table_shows_what_the_verdict_is_judged_by():
    # the first case's kind in the report's audit table: its own patch at 80 % of its area
    # and z silhouette, kept whole in the meshed body, so "ok" — and the table says why
    from rovhydro.characterize._audit_table import audit_table_rows

    own, neighbour = _rect(0.0, 0.8), _rect(0.8, 1.0)
    kept = kept_ratios(KIND, np.concatenate([own, neighbour]), CELL_M)
    entry = {
        "kept_ratio": kept,
        "area_ratio": 0.8,
        "frontal_ratio": {"x": 1.0, "y": 1.0, "z": 0.8},
        "surface_level": 3,
        "lost": [],
        "inflated": [],
    }
    (row,) = audit_table_rows({"+x": {"status": "ok", "kinds": {"plate": entry}}})
    assert (row["area_ratio"], row["frontal_ratio"]) == (0.8, 0.8)  # own patch
    assert row["kept_area_ratio"] == pytest.approx(1.0)
    assert row["kept_frontal_ratio"] == pytest.approx(1.0)
    assert row["verdict"] == "ok"
    # an audit written before the presence check: kept is its own patch
    old = {k: v for k, v in entry.items() if k != "kept_ratio"}
    (row,) = audit_table_rows({"+x": {"status": "ok", "kinds": {"plate": old}}})
    assert (row["kept_area_ratio"], row["kept_frontal_ratio"]) == (0.8, 0.8)
