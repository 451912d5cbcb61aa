"""rovhydro.cfd — viscous CFD with OpenFOAM: run specification, case writer, runner, forces.

Depends on: rovhydro.spec (Fluid, Vehicle), rovhydro.empirical (first-cell height),
rovhydro.geometry (surfaces, SUBOFF offsets); OpenFOAM v1912 (Debian) at run time, trimesh.
Figures: the public module ``rovhydro.cfd.plots`` (matplotlib, imported there only).
"""

from ._audit import (
    AUDIT_JSON,
    LOST_GEOMETRY_FRACTION,
    audit_mesh,
    audit_summary,
    projected_area,
    stl_solids,
    wall_thickness_m,
    write_audit,
)
from ._bluff import (
    BLUFF_CASES,
    BluffCase,
    BluffResult,
    bluff_method,
    reynolds_speed_m_s,
    run_bluff,
    write_bluff_case,
)
from ._bluff import METHODS as BLUFF_METHODS
from ._case import (
    CASE_RECORD,
    surface_levels,
    write_body_case,
    write_plate_case,
)
from ._forces import (
    ForceHistory,
    ForceStatistics,
    read_forces,
    window_statistics,
)
from ._openfoam import OpenFoamNotFoundError, openfoam_environment
from ._rotating import (
    ROTATION_METHODS,
    fastest_point_velocity,
    write_mrf_case,
    write_rotating_mesh_case,
    write_srf_case,
)
from ._runner import RunResult, mesh_key, run_case
from ._spec import (
    DOMAINS,
    REFINEMENT_RATIO,
    SEED001_DOMAIN,
    SEED002_DOMAIN,
    TURBULENCE_MODELS,
    Domain,
    InletTurbulence,
    RunSpec,
    StoppingRule,
    WallTreatment,
    domain_from_text,
    mesh_level,
)
from ._status import STATUSES, RunStatus
from ._suboff import (
    SUBOFF_FLUID,
    TABLE9_EXPERIMENT_N,
    TABLE9_SEED002_CFD_N,
    TABLE9_SPEEDS_KN,
    SuboffPoint,
    ittc57_friction_n,
    run_suboff_3d_smoke,
    run_suboff_point,
    run_suboff_validation,
    suboff_spec,
    validation_context,
)
from ._surface import write_suboff_stl, write_vehicle_stl
from ._table import FORCE_TABLE_COLUMNS, force_table_csv, run_force_table
from ._wedge import hull_wetted_area_m2, write_suboff_wedge_case

__all__ = [
    "ROTATION_METHODS",
    "fastest_point_velocity",
    "write_mrf_case",
    "write_rotating_mesh_case",
    "write_srf_case",
    "BLUFF_CASES",
    "BluffCase",
    "BluffResult",
    "BLUFF_METHODS",
    "bluff_method",
    "reynolds_speed_m_s",
    "run_bluff",
    "write_bluff_case",
    "AUDIT_JSON",
    "LOST_GEOMETRY_FRACTION",
    "audit_mesh",
    "audit_summary",
    "projected_area",
    "stl_solids",
    "surface_levels",
    "wall_thickness_m",
    "write_audit",
    "FORCE_TABLE_COLUMNS",
    "SUBOFF_FLUID",
    "SuboffPoint",
    "TABLE9_EXPERIMENT_N",
    "TABLE9_SEED002_CFD_N",
    "TABLE9_SPEEDS_KN",
    "force_table_csv",
    "hull_wetted_area_m2",
    "ittc57_friction_n",
    "run_suboff_3d_smoke",
    "run_suboff_point",
    "run_suboff_validation",
    "suboff_spec",
    "validation_context",
    "write_suboff_stl",
    "write_suboff_wedge_case",
    "write_vehicle_stl",
    "CASE_RECORD",
    "DOMAINS",
    "REFINEMENT_RATIO",
    "SEED001_DOMAIN",
    "SEED002_DOMAIN",
    "STATUSES",
    "TURBULENCE_MODELS",
    "Domain",
    "ForceHistory",
    "ForceStatistics",
    "InletTurbulence",
    "OpenFoamNotFoundError",
    "RunResult",
    "RunSpec",
    "RunStatus",
    "StoppingRule",
    "WallTreatment",
    "domain_from_text",
    "mesh_level",
    "openfoam_environment",
    "read_forces",
    "mesh_key",
    "run_case",
    "run_force_table",
    "window_statistics",
    "write_body_case",
    "write_plate_case",
]
