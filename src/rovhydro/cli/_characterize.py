"""`rovhydro characterize`: vehicle TOML → geometry, added mass, forces, coefficients,
model.json, maneuvers and report.html in one folder, with a progress bar per stage."""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import typer
from rich.markup import escape

from ._common import ForceOption, ProgressOption, console, friendly_errors, input_file
from ._options import EXECUTOR, MESH, ExecutorOptions, with_options
from ._progress import progress_bar

_say = functools.partial(console.print, sep="\n", markup=False, highlight=False)


@friendly_errors
@with_options
def characterize(
    vehicle_toml: Path = typer.Argument(..., exists=True, dir_okay=False, help="vehicle TOML"),
    fidelity: str = typer.Option(
        "estimate", "--fidelity", help="estimate (seconds) | quick (minutes) | standard (hours)"
    ),
    out: Path = typer.Option(..., "--out", help="output folder (re-runs reuse finished stages)"),
    experiment: Path | None = input_file(  # noqa: B008
        "--experiment", "measured ForceTable CSV to compare against"
    ),
    forces: Path | None = input_file(  # noqa: B008
        "--forces", "measured ForceTable CSV in place of the build-up or CFD runs"
    ),
    source: str | None = typer.Option(
        None, "--source", help="with --forces: experiment|cfd|empirical|all (default experiment)"
    ),
    dry_run: bool = typer.Option(False, "--dry-run", help="print the CFD plan; run nothing"),
    progress: ProgressOption = True,
    mesh_options: dict = MESH,
    maneuvers: str | None = typer.Option(
        None, "--maneuvers", help="vehicle (sized to its thrusters) | seed-000 (1500 N, 50 N·m)"
    ),
    force: ForceOption = False,
    retry_failed: bool = typer.Option(
        False, "--retry-failed", help="run the CFD campaign's failed runs again (resume)"
    ),
    executor: ExecutorOptions = EXECUTOR,
) -> None:
    """Characterize a vehicle: shape and mass in, maneuvering model and report out.

    With --forces FORCES.csv, measured forces take the place of the fidelity's runs and the
    same stages follow (identification, model.json, maneuvers, report).
    """
    from rovhydro._outputs import check_output_folder, refuse_overwriting_inputs
    from rovhydro.characterize import cell_budget_line, with_mesh_options
    from rovhydro.characterize import characterize as run_characterize
    from rovhydro.characterize import fidelity as fidelity_named
    from rovhydro.characterize._request import (
        chosen_executor,
        dry_run_lines,
        is_characterize_folder,
        result_lines,
    )

    from ._common import output_folder

    given = {"VEHICLE_TOML": vehicle_toml, "--experiment": experiment, "--forces": forces}
    refuse_overwriting_inputs(given, folders={"--out": out})
    own = is_characterize_folder
    check_output_folder(out, "characterize", force=force, own=own)
    chosen = chosen_executor(executor.executor, executor.cluster_config)
    level = with_mesh_options(
        fidelity_named(fidelity), **mesh_options, forces_given=forces is not None
    )
    if dry_run:
        return _say(*dry_run_lines(vehicle_toml, level, chosen))
    _say(cell_budget_line(level))
    bars = progress_bar("{task.description:<15}", "{task.fields[info]}", show=progress)
    with output_folder(out, "characterize", force=force, replace=False, own=own), bars:
        result = run_characterize(
            vehicle_toml,
            out,
            level,
            experiment_csv=experiment,
            forces_csv=forces,
            source=source,
            executor=chosen,
            progress=_stage_bars(bars),
            maneuvers=maneuvers,
            retry_failed=retry_failed,
        )
    _say(*result_lines(result, out, experiment))
    if result.missing_primary:  # no coefficients or no model: the run did not do its job
        raise typer.Exit(1)


def _stage_bars(bars: Any):
    """One bar per stage (made when the stage first shows; None leaves a field as it is)."""
    from rovhydro.characterize._request import StageLines

    tasks: dict = {}

    def bar(stage: str, completed: int | None, total: int | None, info: str) -> None:
        if stage not in tasks:
            tasks[stage] = bars.add_task(stage, total=total or 1, info="")
        given = {"completed": completed, "total": total}
        bars.update(tasks[stage], info=info, **{k: v for k, v in given.items() if v is not None})

    def note(kind: str, text: str) -> None:
        bars.console.print(f"[yellow]{kind}:[/] {escape(text)}", highlight=False, soft_wrap=True)

    return StageLines(bar, note)


def register(app: typer.Typer) -> None:
    app.command("characterize")(characterize)
