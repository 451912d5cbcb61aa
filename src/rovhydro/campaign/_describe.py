"""What a campaign verb shows: its plan and cost, its final counts, the status of its runs.

Each function returns the lines (``str``) or rich ``Table`` s to print, in order; the verbs
(``campaign run|plan|status``, ``characterize --dry-run``) print them as they are.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ._plan import CampaignCost, estimate_campaign, executor_workers


def _table(title: str, columns: Sequence[str], rows: Sequence[Sequence[str]]):
    from rich.table import Table

    table = Table(title=title)
    for column in columns:
        table.add_column(column)
    for row in rows:
        table.add_row(*row)
    return table


def plan_lines(cost: CampaignCost, executor: Any = None, tasks: Sequence[Any] = ()) -> list:
    """The plan in a few lines: runs by kind and level, the totals and what they rest on (and
    the job script of a Slurm ``executor`` for ``tasks``, not submitted)."""
    doc = cost.as_json()
    kinds: dict = {}
    for r in cost.computed:
        kinds.setdefault((r.kind, r.mesh_level), []).append(r)
    rows = [
        (
            kind,
            str(level),
            str(len(rs)),
            f"{sum(r.cells for r in rs) / len(rs):,.0f}",
            f"{sum(r.iterations for r in rs) / len(rs):.0f}",
            f"{sum(r.wall_s for r in rs) / len(rs) / 60:.1f}",
        )
        for (kind, level), rs in kinds.items()
    ]
    columns = ("kind", "level", "runs", "cells/run", "iterations", "min/run")
    c = cost.cost
    lines: list = [
        _table(f"{doc['runs']} runs ({doc['mirrored_runs']} by mirroring)", columns, rows),
        f"cells {doc['cells_total']:,} · {doc['core_hours']:.2f} core-hours · "
        f"{doc['wall_hours']:.2f} h wall on {doc['workers']} worker(s) × "
        f"{doc['ranks_per_run']} rank(s); {c.per_cell_iteration_s:.3g} s a cell-iteration, "
        f"measured {c.measured_at} on {c.machine}",
    ]
    if executor is not None and hasattr(executor, "job_script"):
        lines += ["Slurm job script (not submitted):", executor.job_script(tasks, cost)]
    return lines


def planned_line(plan: Any, out: Path) -> str:
    """``N runs (M by port/starboard mirroring) → OUT`` of a campaign's plan."""
    mirrored = sum(p.mirror_of is not None for p in plan.runs)
    symmetric = "" if plan.symmetric else "; surface not symmetric"
    return f"{len(plan.runs)} runs ({mirrored} by port/starboard mirroring{symmetric}) → {out}"


def superseded_lines(plan: Any) -> list[str]:
    """``campaign run``'s line naming the stored runs of another code that the plan computes
    again ([] when there are none, or no store yet)."""
    from ._export import code_label, superseded_records
    from ._store import ResultStore

    if not plan.store_path.is_file():
        return []
    with ResultStore(plan.store_path, create=False) as store:
        old = superseded_records(store.records(), [p.identity for p in plan.runs])
    if not old:
        return []
    return [
        f"{len(old)} stored run(s) were computed by another code ({code_label(old[0].identity)}; "
        "this code writes or runs the case otherwise): computed again, the old results kept "
        "in the store and left out of `campaign export`"
    ]


def dry_run_lines(plan: Any, executor: Any) -> list:
    """``campaign run --dry-run``: the plan's cost on ``executor`` (its computed runs)."""
    runs = [p.run for p in plan.runs]
    workers = executor_workers(executor)
    cost = estimate_campaign(plan.stl_path, runs, plan.template, workers, plan.template.n_procs)
    tasks = [plan.task(p) for p in plan.runs if p.mirror_of is None]
    return [*plan_lines(cost, executor, tasks), "--dry-run: nothing submitted"]


def counts_line(counts: Any) -> str:
    """The closing line of ``campaign run``."""
    return (
        f"done {counts.done}, failed {counts.failed}, remaining {counts.remaining} "
        f"({counts.skipped} already in the store)"
    )


def status_table(directory: Path, entries: Sequence[dict]):
    """The runs of :func:`rovhydro.campaign.campaign_status` as a table (``campaign status``)."""
    rows = [
        (
            e["id"],
            e["label"],
            e["status"],
            *("" if e[k] is None else f"{e[k]:.4g}" for k in ("X", "Y", "N")),
            "" if e["cells"] is None else str(e["cells"]),
            e["finished_at"] or "",
        )
        for e in entries
    ]
    columns = ("id", "run", "status", "X", "Y", "N", "cells", "finished_at")
    return _table(f"{directory}: {len(entries)} runs", columns, rows)
