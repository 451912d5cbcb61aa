"""``campaign run`` into one folder: the vehicle's surface, the plan (or only its cost, for
``--dry-run``), the runs, and the lines that say so."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ._describe import counts_line, dry_run_lines, planned_line, superseded_lines
from ._lock import CampaignBusyError
from ._session import plan_session, run_session
from ._settings import CampaignSettings


def run_campaign_folder(
    out: Path,
    vehicle_toml: Path,
    stl: Path | None,
    runs: Sequence[Any],
    settings: CampaignSettings,
    executor: Any,
    *,
    case: Mapping[str, Any],
    dry_run: bool = False,
    say: Callable[..., None],
    **session: Any,
):
    """Plan ``runs`` of the vehicle of ``vehicle_toml`` (its ``settings``, ``case``: the
    ``RunSpec`` fields of turbulence and walls, on the executor's ranks) on ``stl`` (else the
    vehicle's surface, written to ``out/vehicle.stl``) in ``out`` and run them on ``executor``
    (``session``: the keywords of :func:`run_session`); ``say`` is given the lines to show.
    Returns the final counts (None for a dry run, which only prints the plan and its cost)."""
    from rovhydro.cfd import OpenFoamNotFoundError, write_vehicle_stl

    # the ranks of a run: --np, or the RANKS of local:JOBSxRANKS / slurm:P:JOBSxRANKS
    vehicle, template = settings.template(vehicle_toml, n_procs=executor.n_procs, **case)
    session |= {"timeout_s": settings.timeout_s, "poll_s": settings.poll_s}
    out.mkdir(parents=True, exist_ok=True)
    surface = stl if stl is not None else write_vehicle_stl(vehicle, out / "vehicle.stl")
    try:
        if dry_run:
            keep = ("mirror", "openfoam", "timeout_s", "poll_s")
            plan = plan_session(out, surface, runs, template, **{k: session[k] for k in keep})
            say(planned_line(plan, out), *dry_run_lines(plan, executor))
            return None
        counts = run_session(
            out,
            surface,
            runs,
            template,
            executor,
            on_plan=lambda plan: say(planned_line(plan, out), *superseded_lines(plan)),
            **session,
        ).counts
    except OpenFoamNotFoundError as err:
        raise ValueError(f"{err}; or state the workers' version with --openfoam-version") from None
    except CampaignBusyError as err:
        raise ValueError(str(err)) from None
    say(counts_line(counts))
    return counts
