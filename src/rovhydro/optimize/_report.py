"""The files of a CFD shape study (``rovhydro optimize run``), written into its folder.

``OUT/study.json`` (history, optimum, limits, drag table, run ids), ``OUT/history.png``
(optimizer history and surrogate), ``OUT/drag-table.csv`` (seed 002 Table 19's layout),
``OUT/views/{baseline,optimum}/view-*.png`` and ``OUT/views/profiles.png`` (geometry before and
after), ``OUT/wake/<model>-<state>/VTK/`` (``foamToVTK``, for ParaView) and
``OUT/wake-<model>.png`` (pressure and speed on y = 0, U_x behind the body); with
``wake_planes`` the wake survey of baseline and optimum (seed 002 Fig. 24's comparison):
``OUT/wake/<model>-<state>/wake.csv`` (``x_over_L,y_m,z_m,u_over_U``, see
:func:`rovhydro.cfd.wake_survey`) and ``OUT/wake-profiles-<model>.png`` (both on one scale).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from .._jsonio import write_json
from ._study import WHOLE_VEHICLE, Study, drag_table_csv


def _slug(text: str) -> str:
    return text.replace(" ", "-")


def write_study_report(
    study: Study,
    out: str | Path,
    *,
    wake: bool = True,
    wake_planes: Sequence[float] | None = None,
) -> dict[str, str]:
    """Write the study's files into ``out``; returns {what: path} of the files written.

    ``wake_planes``: distances behind the aft end [body lengths] of a wake survey of the
    baseline and optimum +x runs of every model (None: no survey).
    """
    import trimesh

    from rovhydro.cfd import WAKE_CSV, write_wake_csv
    from rovhydro.cfd.plots import plot_wake_profiles
    from rovhydro.geometry import build_surface, components_from_spec
    from rovhydro.geometry.plots import plot_views

    from ._study_plots import plot_profiles, plot_wake
    from ._wake import wake_of_run, wake_survey_of_run
    from .plots import plot_history

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = {"history": str(plot_history(study.optimization, out / "history.png"))}
    table = out / "drag-table.csv"
    table.write_text(drag_table_csv(study.comparisons), encoding="utf-8")
    files["drag_table"] = str(table)
    models = [c.model for c in study.comparisons]
    shown = WHOLE_VEHICLE if WHOLE_VEHICLE in models else models[0]
    for state in ("baseline", "optimum"):
        folder = out / "views" / state
        folder.mkdir(parents=True, exist_ok=True)
        surface = build_surface(components_from_spec(study.geometries[(shown, state)]))
        plot_views(surface, folder, title=f"{shown}, {state}")
    files["views"] = str(out / "views")
    files["profiles"] = str(
        plot_profiles(
            study.geometries[(shown, "baseline")],
            study.geometries[(shown, "optimum")],
            out / "views" / "profiles.png",
        )
    )
    if wake:
        for model in models:
            samples, meshes = {}, {}
            for state in ("baseline", "optimum"):
                record = study.records[(model, state)]
                if record.case_dir is None:
                    raise ValueError(f"{model} {state}: run {record.id} kept no case folder")
                surface = build_surface(components_from_spec(study.geometries[(model, state)]))
                mesh = trimesh.Trimesh(surface.mesh.vertices, surface.mesh.faces)
                _, samples[state] = wake_of_run(
                    record.case_dir, out / "wake" / f"{_slug(model)}-{state}", mesh.bounds
                )
                meshes[state] = mesh
            files[f"wake_{_slug(model)}"] = str(
                plot_wake(samples, out / f"wake-{_slug(model)}.png", meshes)
            )
    surveys_out = {}
    for model in models if wake_planes is not None else []:
        surveys = {}
        for state in ("baseline", "optimum"):
            record = study.records[(model, state)]
            if record.case_dir is None:
                raise ValueError(f"{model} {state}: run {record.id} kept no case folder")
            folder = out / "wake" / f"{_slug(model)}-{state}"
            surveys[state] = wake_survey_of_run(record.case_dir, folder, list(wake_planes or ()))
            files[f"wake_csv_{_slug(model)}_{state}"] = str(
                write_wake_csv(folder / WAKE_CSV, surveys[state])
            )
        surveys_out[model] = {k: v.as_dict() for k, v in surveys.items()}
        files[f"wake_profiles_{_slug(model)}"] = str(
            plot_wake_profiles(
                surveys,
                out / f"wake-profiles-{_slug(model)}.png",
                title=f"{model}: wake u/U behind the body, baseline and optimum "
                f"({study.comparisons[0].speed_m_s:g} m/s)",
            )
        )
    summary = study.to_dict() | {"files": files}
    if surveys_out:
        summary["wake_survey"] = surveys_out
    write_json(out / "study.json", summary)
    files["study"] = str(out / "study.json")
    return files
