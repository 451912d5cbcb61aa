"""What the ``optimize`` verbs decide and show: the summary of ``optimize fit`` (its JSON keys
and figure), the options of ``optimize run`` read once, and the lines each verb prints."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any


def fit_table(
    table: Path,
    x: str,
    y: str,
    *,
    degree: int = 2,
    x_range: str | None = None,
    min_r2: float = 0.9,
    figure: Path | None = None,
) -> tuple[Any, dict[str, Any]]:
    """Fit columns ``x``, ``y`` of ``table`` (``--range LO:HI`` text: the rows kept) and draw
    ``figure`` when given; returns the ``SweepFit`` and the ``optimize fit --json`` summary."""
    from ._options import parse_range
    from ._sweep import fit_sweep
    from ._table import read_columns

    columns = read_columns(table, [x, y])
    bounds = None if x_range is None else parse_range(x_range)
    result = fit_sweep(columns[x], columns[y], degree=degree, x_range=bounds, min_r2=min_r2)
    summary = {"table": str(table), "x_column": x, "y_column": y, **result.to_dict()}
    if figure is not None:
        from .plots import plot_sweep

        summary["figure"] = plot_sweep(result, figure, x, y).name
    return result, summary


def fit_lines(result: Any, x: str) -> list[str]:
    """The vertex and its 95 % interval (or why there is none) and R²."""
    if result.vertex_x is None:
        return [f"no vertex (degree {result.degree}); R² = {result.r2:.4f}"]
    ci = "unbounded" if result.ci95 is None else f"[{result.ci95[0]:.4g}, {result.ci95[1]:.4g}]"
    return [
        f"vertex ({result.vertex_kind}) {x} = {result.vertex_x:.4g}, "
        f"y = {result.vertex_y:.4g}, 95 % interval {ci}, R² = {result.r2:.4f}"
    ]


def study_options(
    params: Sequence[str], speed: str, objective: str, wake_planes: str | None
) -> tuple[list[Any], tuple[float, ...], tuple[float, ...] | None]:
    """``--param`` s, ``--speed``, ``--objective`` and ``--wake-planes`` read (and refused)
    before any run: (parameters, speeds [m/s], wake planes [body lengths] or None)."""
    from rovhydro.cfd import parse_wake_planes

    from ._objective import parse_objective
    from ._options import parse_param, parse_speeds

    planes = None if wake_planes is None else parse_wake_planes(wake_planes)
    parameters = [parse_param(p) for p in params]
    speeds = parse_speeds(speed)
    parse_objective(objective)
    return parameters, speeds, planes


def evaluation_line(evaluation: Any) -> str:
    """``N: p = v, … → objective`` of one evaluation of the optimizer."""
    params = ", ".join(f"{k} = {v:.4g}" for k, v in evaluation.params.items())
    value = "failed" if evaluation.value is None else f"{evaluation.value:.5g}"
    return f"{evaluation.index + 1}: {params} → {value}"


def study_lines(study: Any, files: dict[str, str]) -> list[str]:
    """The optimum, the counts, each model's drag before and after, the files written."""
    result = study.optimization
    best = ", ".join(f"{k} = {v:.4g}" for k, v in result.best_params.items())
    lines = [
        f"optimum {best}: objective {result.best_value:.4g} "
        f"({result.n_calls} new evaluations, {result.n_reused} from the journal, "
        f"{study.n_cfd_runs} CFD runs in the store)"
    ]
    if result.stop_reason:
        lines.append(f"stopped before the budget: {result.stop_reason}")
    if result.n_stale:
        lines.append(
            f"{result.n_stale} journal entries of another vehicle or other settings were not "
            "reused (made before the vehicle file or the CFD settings changed; kept in the journal)"
        )
    lines += [
        f"{c.model} at {c.speed_m_s:g} m/s: X-drag {c.baseline_x_drag_n:.4g} → "
        f"{c.optimum_x_drag_n:.4g} N (reduction {c.x_reduction_pct:.1f} %), |Z| "
        f"{c.baseline_z_force_n:.4g} → {c.optimum_z_force_n:.4g} N "
        f"(reduction {c.z_reduction_pct:.1f} %)"
        for c in study.comparisons
    ]
    return [*lines, f"wrote {files['study']}, {files['drag_table']}, {files['history']}"]
