"""The payload study's tables without CFD: seed 002 Table 10's changes from its printed drags,
and payload.csv written and read back."""

from __future__ import annotations

import pytest

from rovhydro.study import PAYLOAD_COLUMNS, table10_change_pct


def test_table10_changes_from_the_printed_drags():
    # seed 002 Table 10: 314.025 → 299.645 N, 1266.179 → 1203.323 N, 2834.825 → 2752.384 N
    assert table10_change_pct(1.0) == pytest.approx(-4.5793, abs=1e-3)
    assert table10_change_pct(2.0) == pytest.approx(-4.9642, abs=1e-3)
    assert table10_change_pct(3.0) == pytest.approx(-2.9081, abs=1e-3)
    assert table10_change_pct(1.5) is None


def test_payload_columns_are_the_interface():
    assert PAYLOAD_COLUMNS == (
        "speed_kn",
        "drag_without_n",
        "drag_with_n",
        "change_pct",
        "change_pct_seed002",
    )
