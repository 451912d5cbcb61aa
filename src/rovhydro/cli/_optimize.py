"""`rovhydro optimize fit|run`: shape-optimization studies (seed 002 §4–5): a sweep's minimum
with its 95 % interval; a CFD shape study of the buoyancy block (``rovhydro.optimize``)."""

from __future__ import annotations

from pathlib import Path

import typer

from rovhydro._jsonio import write_json
from rovhydro._outputs import refuse_overwriting_inputs

from ._common import ProgressOption, console, note_replacing, wrap_commands
from ._options import CAMPAIGN, CampaignSettings, WakePlanesOption, with_options
from ._progress import progress_bar

optimize_app = typer.Typer(
    help="Shape optimization: sweep fits with a sound minimum; surrogate-based optimizer.",
    no_args_is_help=True,
)


@optimize_app.command("fit")
def fit(
    table: Path = typer.Argument(..., help="Sweep table CSV (header row; '#' comments)."),
    x: str = typer.Option(..., "--x", help="Column of the swept parameter."),
    y: str = typer.Option(..., "--y", help="Column of the response (e.g. x_drag_N)."),
    json_out: Path = typer.Option(..., "--json", help="Result JSON; OUT.png goes beside it."),
    degree: int = typer.Option(2, "--degree", min=1, help="Polynomial degree."),
    x_range: str | None = typer.Option(None, "--range", help="Fit rows LO ≤ x ≤ HI, e.g. 20:30."),
    min_r2: float = typer.Option(0.9, "--min-r2", help="Warn that the fit is poor below this R²."),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="Write OUT.png."),
) -> None:
    """Fit a polynomial to a one-parameter sweep; report its minimum, 95 % interval, warnings."""
    from rovhydro.optimize._describe import fit_lines, fit_table

    figure = json_out.with_suffix(".png")
    files = {"--json": json_out, f"--json {json_out}: its figure": figure}
    refuse_overwriting_inputs({"TABLE": table}, files)
    json_out.parent.mkdir(parents=True, exist_ok=True)
    result, summary = fit_table(
        table, x, y, degree=degree, x_range=x_range, min_r2=min_r2, figure=figure if plot else None
    )
    note_replacing(json_out)
    write_json(json_out, summary)
    console.print(*fit_lines(result, x), sep="\n")
    for note in result.warnings:
        console.print(f"[yellow]warning:[/] {note}", highlight=False)
    console.print(f"wrote {json_out}")


@optimize_app.command("run")
@with_options
def run(
    vehicle_toml: Path = typer.Argument(..., help="Vehicle TOML with a [geometry] section."),
    params: list[str] = typer.Option(
        ..., "--param", help="NAME=LO:HI (param1|param2|param3 or geometry.components.C.F)"
    ),
    out: Path = typer.Option(..., "--out", help="Study folder (resumed if present)."),
    objective: str = typer.Option(
        "X", "--objective", help="force terms [w*]F[@DIR] joined by '+': X, X+0.5*Z, X+Z@+z"
    ),
    budget: int = typer.Option(12, "--budget", min=1, help="CFD evaluations in all."),
    block_only: bool = typer.Option(False, "--block-only", help="the block alone (Fig. 15)"),
    final_check: bool = typer.Option(
        True, "--final-check/--no-final-check", help="after --block-only: the whole vehicle too"
    ),
    speed: str = typer.Option("0.5144", "--speed", help="speed(s) [m/s]; the mean objective"),
    max_buoyancy_loss: float | None = typer.Option(
        None, "--max-buoyancy-loss", help="limit on the buoyancy-volume loss [-]"
    ),
    max_cb_shift_m: float | None = typer.Option(
        None, "--max-cb-shift-m", help="limit on the shift of the centre of buoyancy [m]"
    ),
    n_initial: int | None = typer.Option(
        None, "--n-initial", min=1, help="Latin-hypercube points first (default max(4, 2d+2))"
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the search."),
    ei_stop: float | None = typer.Option(
        None,
        "--ei-stop",
        help="stop when the expected improvement is below this fraction of the best (0.001)",
    ),
    wake: bool = typer.Option(True, "--wake/--no-wake", help="foamToVTK output, wake slices"),
    wake_planes: WakePlanesOption = None,
    progress: ProgressOption = True,
    cfd: CampaignSettings = CAMPAIGN,
) -> None:
    """Optimise buoyancy-block geometry against CFD drag; cached, resumable; before/after report."""
    from rovhydro.optimize import run_study, write_study_report
    from rovhydro.optimize._describe import evaluation_line, study_lines, study_options

    refuse_overwriting_inputs({"VEHICLE_TOML": vehicle_toml}, folders={"--out": out})
    parameters, speeds, planes = study_options(params, speed, objective, wake_planes)
    vehicle, template = cfd.template(vehicle_toml)
    bar = progress_bar("optimize", "best {task.fields[best]}", show=progress)
    task, best = bar.add_task("optimize", total=budget, best="–"), []

    def report(evaluation) -> None:  # one line per evaluation, the best value so far
        best.extend([] if evaluation.value is None else [evaluation.value])
        shown = f"{min(best):.4g}" if best else "–"
        bar.update(task, completed=evaluation.index + 1, best=shown)
        bar.console.print(evaluation_line(evaluation), highlight=False)

    with bar:
        study = run_study(
            vehicle,
            parameters,
            template,
            out,
            objective=objective,
            speeds=speeds,
            budget=budget,
            block_only_model=block_only,
            final_check=final_check,
            max_buoyancy_loss=max_buoyancy_loss,
            max_cb_shift_m=max_cb_shift_m,
            n_initial=n_initial,
            seed=seed,
            ei_stop=ei_stop,
            **cfd.runs(),
            progress=report,
        )
        done = study.optimization  # the journal's evaluations included
        bar.update(task, completed=len(done.evaluations), best=f"{done.best_value:.4g}")
    files = write_study_report(study, out, wake=wake, wake_planes=planes)
    console.print(*study_lines(study, files), sep="\n", highlight=False)


def register(app: typer.Typer) -> None:
    wrap_commands(optimize_app)  # the one error path, also on the app of a test
    app.add_typer(optimize_app, name="optimize")
