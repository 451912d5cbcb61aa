"""``characterize --retry-failed``: a resumed characterization runs its campaign's failed
runs again (``campaign run --retry-failed``'s semantics, checked on a real store in
tests/campaign/test_campaign_driver.py). Here: the option reaches the campaign, and the CLI
has it (the advice of a failed run may name it)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

import rovhydro.campaign
from rovhydro.characterize import fidelity
from rovhydro.characterize._forces import write_cfd_forces
from rovhydro.cli import app

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


class _Stop(Exception):
    pass


@pytest.mark.parametrize("retry", [False, True])
def test_the_forces_stage_hands_retry_failed_to_the_campaign(tmp_path, monkeypatch, retry):
    seen = {}

    def session(*args, **kwargs):
        seen.update(kwargs)
        raise _Stop

    monkeypatch.setattr(rovhydro.campaign, "run_session", session)
    from rovhydro.spec import load_vehicle

    vehicle = load_vehicle(EXAMPLES / "torpedo-auv.toml")
    executor = rovhydro.campaign.LocalExecutor(jobs=1, n_procs=1)
    with pytest.raises(_Stop):
        write_cfd_forces(
            vehicle, tmp_path, fidelity("quick"), tmp_path / "v.stl", executor, retry_failed=retry
        )
    assert seen["retry_failed"] is retry and seen["mirror"] is True


def test_characterize_has_the_option():
    result = CliRunner().invoke(app, ["characterize", "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0 and "--retry-failed" in result.output
