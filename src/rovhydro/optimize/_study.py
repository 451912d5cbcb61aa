"""A CFD shape study of the buoyancy block: optimise, then compare baseline and optimum.

``run_study`` binds the parameters to the vehicle's geometry (:mod:`._design`), builds the
CFD objective on one campaign store (:mod:`._objective`), runs
:func:`~rovhydro.optimize.minimize_sequential` with its journal in the same folder, and then
evaluates the baseline (the vehicle as given) and the optimum — on the block-only model the
optimizer used and, after a block-only study, on the whole vehicle (seed 002 §5.2: "the
locally optimized buoyancy block model is integrated into the overall model") — for a table
like seed 002 Table 19. Every CFD run of the study lives in ``OUT/campaign``; an interrupted
study re-run with the same arguments reuses every finished evaluation.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from rovhydro.campaign import RunRecord, code_fingerprint, run_in_process_group
from rovhydro.cfd import RunSpec
from rovhydro.spec import Vehicle

from ._design import (
    GeometryMeasures,
    GeometryParameter,
    apply_parameters,
    block_only,
    geometry_design_space,
    geometry_mapping,
)
from ._objective import CfdObjective, parse_objective
from ._sequential import Evaluation, OptimizationResult, minimize_sequential
from ._space import Parameter

BLOCK_ONLY, WHOLE_VEHICLE = "block-only", "whole vehicle"
CAMPAIGN_FOLDER = "campaign"


@dataclass(frozen=True)
class DragComparison:
    """Baseline vs optimum forces of one model in the +x run at ``speed`` (seed 002 Table 19).

    ``x_drag_n`` = |X|, ``z_force_n`` = |Z| [N]; changes are reductions in % of the baseline.
    """

    model: str
    speed_m_s: float
    baseline_x_drag_n: float
    optimum_x_drag_n: float
    baseline_z_force_n: float
    optimum_z_force_n: float

    @property
    def x_reduction_pct(self) -> float:
        return _reduction(self.baseline_x_drag_n, self.optimum_x_drag_n)

    @property
    def z_reduction_pct(self) -> float:
        return _reduction(self.baseline_z_force_n, self.optimum_z_force_n)

    def to_dict(self) -> dict[str, Any]:
        return {
            "model": self.model,
            "speed_m_s": self.speed_m_s,
            "baseline_x_drag_N": self.baseline_x_drag_n,
            "optimum_x_drag_N": self.optimum_x_drag_n,
            "x_reduction_pct": self.x_reduction_pct,
            "baseline_z_force_N": self.baseline_z_force_n,
            "optimum_z_force_N": self.optimum_z_force_n,
            "z_reduction_pct": self.z_reduction_pct,
        }


def _reduction(before: float, after: float) -> float:
    return 100.0 * (before - after) / before if before else math.nan


def drag_table_csv(rows: Sequence[DragComparison]) -> str:
    """Seed 002 Table 19's layout: item, X-drag, Z-force per model, then the change in %."""
    lines = ["model,item,x_drag_N,z_force_N"]
    for r in rows:
        lines += [
            f"{r.model},pre-optimization,{r.baseline_x_drag_n:.6g},{r.baseline_z_force_n:.6g}",
            f"{r.model},post-optimization,{r.optimum_x_drag_n:.6g},{r.optimum_z_force_n:.6g}",
            f"{r.model},reduction_pct,{r.x_reduction_pct:.4f},{r.z_reduction_pct:.4f}",
        ]
    return "\n".join(lines) + "\n"


@dataclass
class Study:
    """What :func:`run_study` did: the optimization, the models compared, the runs used."""

    optimization: OptimizationResult
    baseline_params: dict[str, float]
    bound: list[GeometryParameter]
    measures: GeometryMeasures
    objective: CfdObjective
    comparisons: list[DragComparison] = field(default_factory=list)
    # (model, "baseline" | "optimum") → the +x record at the first speed
    records: dict[tuple[str, str], RunRecord] = field(default_factory=dict)
    geometries: dict[tuple[str, str], dict] = field(default_factory=dict)

    @property
    def n_cfd_runs(self) -> int:
        """CFD runs in the study's store (each run once, however often it was asked for)."""
        from rovhydro.campaign import ResultStore

        store_path = self.objective.folder / "campaign.sqlite"
        with ResultStore(store_path, create=False) as store:
            return sum(r.attempts > 0 for r in store.records())

    def to_dict(self) -> dict[str, Any]:
        loss, shift = self.measures.measures(self.optimization.best_params)
        return {
            "optimization": self.optimization.to_dict(),
            "baseline_params": self.baseline_params,
            "paths": {b.parameter.name: b.path for b in self.bound},
            "optimum_buoyancy_volume_loss": loss,
            "optimum_cb_shift_m": shift,
            "objective": [str(t) for t in self.objective.terms],
            "speeds_m_s": list(self.objective.speeds),
            "n_cfd_runs": self.n_cfd_runs,
            "drag_table": [c.to_dict() for c in self.comparisons],
            "runs": {
                f"{m}/{w}": {"id": r.id, "status": r.status.value, "case_dir": r.case_dir}
                for (m, w), r in self.records.items()
            },
        }


def baseline_values(geometry: dict, bound: Sequence[GeometryParameter]) -> dict[str, float]:
    """The bound fields' values in the geometry as given (0 for an unset head field)."""
    out = {}
    for b in bound:
        node = next(c for c in geometry["component"] if c["name"] == b.component)
        for k in b.keys:
            node = node.get(k, 0.0) if isinstance(node, dict) else node[k]
        out[b.parameter.name] = float(node or 0.0)
    return out


def run_study(
    vehicle: Vehicle,
    parameters: Sequence[Parameter],
    template: RunSpec,
    out: str | Path,
    *,
    objective: str = "X",
    speeds: Sequence[float] = (1.0,),
    budget: int = 12,
    block_only_model: bool = False,
    final_check: bool = True,
    max_buoyancy_loss: float | None = None,
    max_cb_shift_m: float | None = None,
    n_initial: int | None = None,
    seed: int = 0,
    executor=None,
    run_one: Callable = run_in_process_group,
    timeout_s: float | None = None,
    poll_s: float = 1.0,
    progress: Callable[[Evaluation], None] | None = None,
    ei_stop: float | None = None,
) -> Study:
    """Optimise the vehicle's geometry parameters against CFD drag; compare with the baseline.

    Parameters
    ----------
    vehicle : the vehicle (its ``[geometry]`` is the baseline).
    parameters : bounded parameters ``param1…3`` or ``geometry.components.<c>.<field>``.
    template : shared CFD settings (fluid, reference point = CG, mesh level, domain, stopping).
    out : study folder: ``evaluations.jsonl`` (journal) and ``campaign/`` (the result store).
    objective : force terms (see :func:`parse_objective`), e.g. ``"X"`` or ``"X+0.5*Z"``.
    speeds : run speeds [m/s]; the objective is the mean over them; the table uses the first.
    budget : evaluations of the optimizer (journal entries included).
    block_only_model : optimise the buoyancy block alone (seed 002 Fig. 15).
    final_check : after a block-only study, also run baseline and optimum on the whole vehicle.
    max_buoyancy_loss : limit on the buoyancy-volume loss, fraction of the baseline [-].
    max_cb_shift_m : limit on the shift of the centre of buoyancy [m].
    run_one, executor, timeout_s, poll_s : campaign settings (tests swap ``run_one``).
    ei_stop : stop before the budget when the expected improvement falls below this fraction
        of the best value (:func:`minimize_sequential`); None: spend the budget.
    """
    out = Path(out)
    whole = geometry_mapping(vehicle.geometry) if vehicle.geometry is not None else None
    if whole is None:
        raise ValueError(f"vehicle {vehicle.name!r}: no [geometry] section to optimise")
    model_geometry = block_only(whole) if block_only_model else whole
    space, bound, measures = geometry_design_space(
        whole, parameters, max_buoyancy_loss=max_buoyancy_loss, max_cb_shift_m=max_cb_shift_m
    )
    terms = parse_objective(objective)

    def cfd(geometry: dict) -> CfdObjective:
        return CfdObjective(
            vehicle,
            geometry,
            bound,
            _refine_present(template, geometry),
            terms,
            tuple(float(s) for s in speeds),
            out / CAMPAIGN_FOLDER,
            executor,
            run_one,
            timeout_s,
            poll_s,
        )

    model = cfd(model_geometry)
    result = minimize_sequential(
        model,
        space,
        budget,
        n_initial=n_initial,
        folder=out,
        seed=seed,
        progress=progress,
        ei_stop=ei_stop,
        fingerprint=objective_fingerprint(
            vehicle, model_geometry, model.template, objective, speeds
        ),
    )
    study = Study(result, baseline_values(whole, bound), bound, measures, model)
    models = [(BLOCK_ONLY if block_only_model else WHOLE_VEHICLE, model)]
    if block_only_model and final_check:
        models.append((WHOLE_VEHICLE, cfd(whole)))
    for name, objective_of in models:
        study.comparisons.append(_compare(study, name, objective_of))
    return study


def objective_fingerprint(
    vehicle, geometry: dict, template: RunSpec, objective: str, speeds: Sequence[float]
) -> str:
    """What one evaluation of the study depends on, hashed (SHA-256, 16 hex digits): the
    vehicle (its fluid, mass and geometry), the geometry optimised, the CFD settings, the
    objective, the speeds and the code that writes and runs the cases
    (:func:`rovhydro.campaign.code_fingerprint`). The journal reuses only entries with this
    fingerprint, so a changed vehicle file, setting or case writer never brings back values
    of the old one."""
    data = {
        "vehicle": vehicle.model_dump(mode="json"),
        "geometry": geometry,
        "template": template.as_dict(),
        "objective": objective,
        "speeds": [float(s) for s in speeds],
        "code": code_fingerprint(),
    }
    text = json.dumps(data, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _refine_present(template: RunSpec, geometry: dict) -> RunSpec:
    """The template with ``--refine-kind`` kept for the kinds ``geometry`` has: the levels
    name kinds of the whole vehicle (a skid, a frame), which the block-only model lacks
    (the mesh refuses a kind the surface does not have)."""
    from rovhydro.spec._geometry import DEFAULT_KIND

    kinds = {c.get("kind") or DEFAULT_KIND.get(c.get("shape"), "") for c in geometry["component"]}
    kept = tuple((k, v) for k, v in template.refine_kind if k in kinds)
    return template if kept == template.refine_kind else replace(template, refine_kind=kept)


def _compare(study: Study, name: str, cfd: CfdObjective) -> DragComparison:
    speed = cfd.speeds[0]
    pair = {}
    for which, params in (
        ("baseline", study.baseline_params),
        ("optimum", study.optimization.best_params),
    ):
        geometry = (
            cfd.geometry
            if which == "baseline"
            else apply_parameters(cfd.geometry, study.bound, params)
        )
        records = cfd.evaluate_geometry(geometry)
        record = records.get(("+x", speed))
        if record is None:  # the objective had no +x run: add it
            record = _plus_x(cfd, geometry, speed)
        study.records[(name, which)] = record
        study.geometries[(name, which)] = geometry
        if not record.has_forces:
            raise ValueError(
                f"{name} {which}: the +x run at {speed:g} m/s ended "
                f"{record.status.value} ({record.message}); see {record.log_path}"
            )
        forces = record.usable_forces()
        pair[which] = (abs(forces[0]), abs(forces[2]))
    return DragComparison(
        name,
        speed,
        pair["baseline"][0],
        pair["optimum"][0],
        pair["baseline"][1],
        pair["optimum"][1],
    )


def _plus_x(cfd: CfdObjective, geometry: dict, speed: float) -> RunRecord:
    extra = CfdObjective(
        cfd.vehicle,
        geometry,
        cfd.bound,
        cfd.template,
        parse_objective("X"),
        (speed,),
        cfd.folder,
        cfd.executor,
        cfd.run_one,
        cfd.timeout_s,
        cfd.poll_s,
    )
    return extra.evaluate_geometry(geometry)[("+x", speed)]
