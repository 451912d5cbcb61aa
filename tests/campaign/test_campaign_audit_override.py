"""A campaign run refused by the mesh audit proceeds when the campaign is run again with a
lower ``--audit-min-ratio`` (the override): the run keeps its id (the threshold is no part of
it), is run again only if the stored audit passes the new threshold, and the finished runs
are not touched. A fake "run one case" callable judges a fixed audit as ``run_case`` does."""

from __future__ import annotations

import threading
from dataclasses import replace

import pytest
from campaign_helpers import fake_result

from rovhydro.campaign import ResultStore, plan_campaign, run_campaign, straight_line_matrix
from rovhydro.cfd import RunSpec, RunStatus, audit_passes
from rovhydro.spec import Fluid

TEMPLATE = RunSpec((1.0, 0.0, 0.0), Fluid.fresh(16), reference_point_m=(0.0, 0.0, 0.0))
# the +y run's mesh: its frame keeps 86 % of its x silhouette (issue 24's fairing)
LOST = {
    "kinds": {"frame": {"area_ratio": 0.97, "frontal_ratio": {"x": 0.86, "y": 1.0, "z": 0.99}}},
    # as run_case writes it: its automatic refinement did not get the frame through
    "audit_refinement": [{"kind": "frame", "from_level": 3, "to_level": 5}],
}


class AuditedRuns:
    """Every run meshes to ``LOST`` for +y and to a clean mesh otherwise; the threshold of
    the task's template decides, as ``rovhydro.cfd.run_case`` does with the case record's."""

    def __init__(self):
        self.labels, self.lock = [], threading.Lock()

    def __call__(self, task) -> dict:
        with self.lock:
            self.labels.append(task.run.label)
        if task.run.nu[1] == 0:
            return fake_result(task.run.nu)
        threshold = task.template.audit_min_ratio
        audit = LOST | {"threshold": threshold}
        if audit_passes(LOST, threshold):
            return fake_result(task.run.nu) | {"mesh_audit": audit | {"status": "ok"}}
        return fake_result(task.run.nu, RunStatus.MESH_LOST_GEOMETRY.value) | {
            "forces": None,
            "forces_std": None,
            "mesh_audit": audit | {"status": "mesh-lost-geometry"},
        }


def _plan(tmp_path, stl, template):
    runs = straight_line_matrix([1.0], ["+x", "+y"], mesh_level=0)
    return plan_campaign(
        tmp_path / "c", stl, runs, template, mirror=False, openfoam="OpenFOAM test"
    )


def test_a_refused_run_proceeds_with_a_lower_threshold_and_keeps_its_id(tmp_path, cube_stl):
    first = _plan(tmp_path, cube_stl, TEMPLATE)
    calls = AuditedRuns()
    progress = run_campaign(first, run_one=calls)
    assert progress.done == 1 and progress.failed == 1 and len(calls.labels) == 2
    # again at the same threshold: the same mesh would be refused again, nothing runs
    again = AuditedRuns()
    run_campaign(first, run_one=again)
    assert again.labels == []
    # a threshold that still refuses 86 % (0.88): nothing runs either
    stricter = AuditedRuns()
    run_campaign(
        _plan(tmp_path, cube_stl, replace(TEMPLATE, audit_min_ratio=0.88)), run_one=stricter
    )
    assert stricter.labels == []
    # the override the advice would give (0.86): the same ids, only the refused run runs
    lowered = _plan(tmp_path, cube_stl, replace(TEMPLATE, audit_min_ratio=0.86))
    assert [p.id for p in lowered.runs] == [p.id for p in first.runs]
    override = AuditedRuns()
    progress = run_campaign(lowered, run_one=override)
    assert len(override.labels) == 1 and "+y" in override.labels[0]
    assert progress.done == 2 and progress.failed == 0
    with ResultStore(lowered.store_path, create=False) as store:
        records = store.records([p.id for p in lowered.runs])
    assert all(r.has_forces for r in records)


def test_a_refine_kind_the_surface_lacks_is_refused_when_planning(tmp_path, cube_stl):
    template = replace(TEMPLATE, refine_kind={"skid": 5})
    with pytest.raises(ValueError, match="--refine-kind skid: the surface has no such kind"):
        _plan(tmp_path, cube_stl, template)
