"""rovhydro.campaign — CFD campaigns: test matrices, run identity, a crash-safe result store,
local, Dask and Slurm executors (one grammar: ``parse_executor``), the cost of a campaign
before it runs (``estimate_campaign``).

Depends on: rovhydro.spec (the ForceTable of ``records_force_table``), rovhydro.cfd (run
specification, case writer, runner, statuses), rovhydro.geometry (the symmetry check, imported
there); sqlite3, dask.distributed (imported only by the Dask executor), dask_jobqueue (only by
the Slurm executor), trimesh.
"""

from ._cfd_adapter import RunTask, run_task
from ._driver import CampaignPlan, CampaignProgress, PlannedRun, plan_campaign, run_campaign
from ._executors import DaskExecutor, LocalExecutor, RunEvent
from ._export import (
    campaign_status,
    export_campaign,
    grid_study_solutions,
    records_force_table,
    superseded_notes,
)
from ._fingerprint import code_fingerprint
from ._grammar import executor_from_flags, parse_executor
from ._identity import identity_record, openfoam_version, run_id
from ._lock import CampaignBusyError
from ._matrix import (
    MATRIX_KINDS,
    CampaignRun,
    arm_matrix_prime,
    build_matrix,
    grid_study_matrix,
    matrix_from_mapping,
    mirror_forces,
    mirror_pairs,
    oblique_horizontal_matrix,
    oblique_vertical_matrix,
    rotating_arm_matrix,
    rotation_matrix,
    straight_line_matrix,
)
from ._plan import estimate_campaign
from ._request import parse_numbers, requested_matrix
from ._session import CampaignSession, plan_session, run_session
from ._slurm import SlurmExecutor, read_cluster_config
from ._store import STORE_NAME, ResultStore, RunRecord, StoreError
from ._worker import run_in_process_group

__all__ = [
    "SlurmExecutor",
    "estimate_campaign",
    "executor_from_flags",
    "parse_executor",
    "read_cluster_config",
    "MATRIX_KINDS",
    "STORE_NAME",
    "CampaignBusyError",
    "CampaignPlan",
    "CampaignProgress",
    "CampaignRun",
    "CampaignSession",
    "DaskExecutor",
    "LocalExecutor",
    "PlannedRun",
    "ResultStore",
    "RunEvent",
    "RunRecord",
    "RunTask",
    "StoreError",
    "build_matrix",
    "campaign_status",
    "export_campaign",
    "grid_study_matrix",
    "grid_study_solutions",
    "identity_record",
    "code_fingerprint",
    "matrix_from_mapping",
    "mirror_forces",
    "mirror_pairs",
    "oblique_horizontal_matrix",
    "oblique_vertical_matrix",
    "openfoam_version",
    "parse_numbers",
    "plan_campaign",
    "records_force_table",
    "superseded_notes",
    "requested_matrix",
    "arm_matrix_prime",
    "rotating_arm_matrix",
    "rotation_matrix",
    "run_campaign",
    "run_id",
    "run_in_process_group",
    "plan_session",
    "run_session",
    "run_task",
    "straight_line_matrix",
]
