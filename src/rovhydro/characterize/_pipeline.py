"""``characterize``: vehicle TOML → geometry, added mass, forces, coefficients, model,
maneuvers and report in one folder, each stage reused while its inputs are unchanged."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Protocol

import numpy as np

from rovhydro.capability import CAPABILITY_JSON, read_capability
from rovhydro.identify import (
    covariance_blocks,
    read_fit_summaries,
    read_numerics,
    read_run_usage,
    read_uncertainty,
    runs_path,
)
from rovhydro.maneuver import SCENARIO_SETS
from rovhydro.model import read_model
from rovhydro.spec import (
    CoefficientSet,
    Vehicle,
    read_added_mass_file,
    read_force_table,
)

from ._capability import CAPABILITY_DIR, write_capability_stage
from ._code import source_root, stage_code_hashes
from ._fidelity import Fidelity, fidelity, refine_advice
from ._forces import (
    FORCES_BY_PART_JSON,
    FORCES_CSV,
    NUMERICS_JSON,
    campaign_runs,
    cfd_template,
    read_part_loads,
    write_buildup_forces,
    write_cfd_forces,
    write_measured_forces,
)
from ._identification import COEFFICIENTS_JSON, FITS_JSON, UNCERTAINTY_JSON, write_coefficients
from ._model import (
    MANEUVERS_DIR,
    MODEL_JSON,
    PLAN_JSON,
    SCENARIOS,
    maneuver_records,
    read_plan,
    speed_range,
    write_maneuvers,
    write_model_file,
)
from ._report import FolderRecords, write_partial_report, write_report
from ._stability import (
    STABILITY_JSON,
    STABILITY_PNG,
    read_stability_file,
    write_stability,
    write_stability_stub,
)
from ._stages import StageRecord, file_hash, read_if_present, run_stage
from ._surfaces import (
    ADDED_MASS_JSON,
    PROPERTIES_JSON,
    VIEWS_DIR,
    bem_panels,
    cfd_stl_name,
    read_properties,
    write_added_mass,
    write_geometry,
)

STAGES = (
    "geometry",
    "added-mass",
    "forces",
    "identification",
    "model",
    "maneuvers",
    "stability",
    "capability",
    "report",
)


class StageProgress(Protocol):
    """What the pipeline tells a progress display (the CLI draws rich bars from it)."""

    def start(self, stage: str, total: int | None) -> None: ...

    def update(
        self, stage: str, completed: int, total: int | None = None, info: str = ""
    ) -> None: ...

    def finish(self, stage: str, record: StageRecord) -> None: ...

    # optional (issue 24), called when present: ``not_run(stage, status, message)`` for a stage
    # that failed or was skipped (the CLI prints it; a display without it is not told)


class _Silent:
    def start(self, stage: str, total: int | None) -> None:
        pass

    def update(self, stage: str, completed: int, total: int | None = None, info: str = "") -> None:
        pass

    def finish(self, stage: str, record: StageRecord) -> None:
        pass


# the stages whose outputs are primary (coefficients.json, model.json): a characterization
# without them is incomplete (the CLI exits non-zero); any other stage may fail or be skipped
# and the folder still gets its report.html, summary.json and stability.json
PRIMARY_STAGES = ("identification", "model")


@dataclass(frozen=True)
class Characterization:
    """The folder and the record of every stage of one ``characterize`` run, in order.

    ``stages`` maps every stage name to ``{"status": "ok" | "failed" | "skipped", "message"}``
    (the ``stages`` of ``summary.json``); ``records`` holds the stages that ran.
    """

    out_dir: Path
    fidelity: Fidelity
    records: tuple[StageRecord, ...]
    stages: dict[str, dict[str, str]] = field(default_factory=dict)

    def record(self, stage: str) -> StageRecord:
        """The record of ``stage``; ValueError naming its status when it did not run."""
        found = next((r for r in self.records if r.name == stage), None)
        if found is None:
            state = self.stages.get(stage, {"status": "unknown", "message": ""})
            raise ValueError(f"stage {stage} has no record: {state['status']} {state['message']}")
        return found

    @property
    def missing_primary(self) -> list[str]:
        """The primary stages (:data:`PRIMARY_STAGES`) that did not produce their outputs."""
        return [s for s in PRIMARY_STAGES if self.stages.get(s, {}).get("status") != "ok"]

    @property
    def not_ok(self) -> dict[str, dict[str, str]]:
        """The stages that failed or were skipped, with their messages."""
        return {n: s for n, s in self.stages.items() if s["status"] != "ok"}

    @property
    def wall_s(self) -> float:
        """Time [s] of the stages computed in this run (reused ones cost nothing)."""
        return sum(r.wall_s for r in self.records if not r.reused)


def default_executor():
    """Up to two CFD runs at a time, one MPI rank each.

    Measured on the example's quick mesh (docs/campaign.md, "One case on 2 ranks or two
    cases on 1 rank"): meshing is serial and the solver scales 1.5× on 2 ranks, so two
    single-rank runs side by side finish a pair of runs about 1.4× sooner.
    """
    from rovhydro.campaign import LocalExecutor

    return LocalExecutor(max(1, min(2, os.cpu_count() or 1)), 1)


def _fluid(vehicle: Vehicle) -> dict:
    water = vehicle.fluid_properties
    return {"rho": water.rho, "nu": water.nu}


# advice written for another verb's options, as characterize gives it (issue 24: every
# message names an option the verb has)
CHARACTERIZE_ADVICE = {
    "raise --panels": "raise the panels (--fidelity quick solves on 3 000, standard on 6 000)",
}


def stage_message(name: str, err: BaseException) -> str:
    """What ``summary.json`` says of a stage that failed: the stage, the error and its text
    (advice naming another verb's options in characterize's terms)."""
    kind = "" if isinstance(err, ValueError) else f"{type(err).__name__}: "
    text = str(err)
    for other, ours in CHARACTERIZE_ADVICE.items():
        text = text.replace(other, ours)
    return f"stage {name} failed: {kind}{text}"


def _hashes(out_dir: Path, names) -> dict[str, str]:
    return {n: file_hash(out_dir / n) for n in names if (out_dir / n).is_file()}


# The modules holding what each stage runs (every function its compute calls); the stage's
# code hash covers these and every rovhydro module they import, transitively (``_code``):
# editing any of them recomputes the stage, editing another stage's code does not.
# ``tests/characterize/test_stage_code.py`` checks that every function a stage's compute calls
# is inside its closure. The CFD runs inside the forces stage are cached by the campaign store
# on top of this.
_C = "rovhydro.characterize."
STAGE_CODE: dict[str, tuple[str, ...]] = {
    "geometry": (_C + "_surfaces",),
    "added-mass": (_C + "_surfaces",),
    "forces": (_C + "_forces",),
    "identification": (_C + "_identification",),
    "model": (_C + "_model", _C + "_surfaces", "rovhydro.spec", "rovhydro.identify"),
    "maneuvers": (_C + "_model", "rovhydro.model"),
    "stability": (_C + "_stability", _C + "_model", "rovhydro.model"),
    "capability": (_C + "_capability", "rovhydro.model"),
    "report": (_C + "_report", "rovhydro.model"),
}


def characterize(
    vehicle_toml: str | Path,
    out_dir: str | Path,
    level: str | Fidelity = "estimate",
    *,
    experiment_csv: str | Path | None = None,
    forces_csv: str | Path | None = None,
    source: str | None = None,
    executor=None,
    progress: StageProgress | None = None,
    maneuvers: str | None = None,
    retry_failed: bool = False,
) -> Characterization:
    """Run (or resume) every stage of a characterization into ``out_dir``.

    Parameters
    ----------
    vehicle_toml : the vehicle spec with a ``[geometry]`` section.
    out_dir : the folder DIR (created); see docs/characterize.md for its files.
    level : ``estimate``, ``quick``, ``standard`` or a :class:`Fidelity`.
    experiment_csv : measured ForceTable (rows of source ``experiment``, and optionally another
        code's ``cfd`` rows) compared point by point in the report.
    forces_csv : measured forces (a ForceTable) in place of the fidelity's build-up or CFD
        runs; the level then only sets the BEM panels and the drift-model order. The stages
        after the forces are the same (``rovhydro pipeline`` is this).
    source : with ``forces_csv``, the rows to use (experiment / cfd / empirical / all;
        default: the experiment rows of a mixed table, see ``identify.select_source``).
    executor : ``rovhydro.campaign`` LocalExecutor or DaskExecutor for the CFD runs
        (default: two runs at a time on 1 rank each, :func:`default_executor`).
    progress : receives start / update / finish per stage (and ``not_run(stage, status,
        message)``, when it has that method, for a stage that failed or was skipped).
    maneuvers : the scenario set of the maneuvers (``vehicle`` or ``seed-000``; default: the
        vehicle's ``maneuvers``).
    retry_failed : the CFD campaign's stored runs that failed (any failure status) are run
        again, its finished runs kept (``campaign run --retry-failed``); the forces stage and
        those after it are computed again.

    A stage that fails does not stop the run: it is recorded as failed with its message, the
    stages that need its outputs are skipped, and the report stage still writes report.html,
    summary.json and stability.json with what succeeded (``Characterization.stages``). Bad
    arguments and an unreadable vehicle still raise ``ValueError``.
    """
    vehicle_toml, out_dir = Path(vehicle_toml), Path(out_dir)
    fid = level if isinstance(level, Fidelity) else fidelity(level)
    experiment = Path(experiment_csv) if experiment_csv is not None else None
    if experiment is not None and not experiment.is_file():
        raise ValueError(f"--experiment {experiment}: no such file")
    measured = Path(forces_csv) if forces_csv is not None else None
    if measured is not None and not measured.is_file():
        raise ValueError(f"--forces {measured}: no such file")
    if source is not None and measured is None:
        raise ValueError("--source chooses rows of --forces FORCES.csv; give --forces too")
    from rovhydro.geometry import load_vehicle_toml  # cb_m / cg_m may be relative

    vehicle = load_vehicle_toml(vehicle_toml)
    if vehicle.geometry is None:
        raise ValueError(
            f"{vehicle_toml}: no [geometry] section; characterize needs the shape "
            "(see docs/geometry-and-added-mass.md)"
        )
    show = progress or _Silent()
    out_dir.mkdir(parents=True, exist_ok=True)
    version = metadata.version("rovhydro")
    geometry = vehicle.geometry.model_dump(mode="json")
    # a CAD file edited under the same name must not reuse stages: its content is an input
    geometry["mesh_files"] = {
        c.name: file_hash(vehicle.geometry.mesh_path(c))
        for c in vehicle.geometry.component
        if c.shape == "mesh"
    }
    cfd_case = fid.cfd_case if fid.cfd and forces_csv is None else 0
    scenario_set = maneuvers or vehicle.maneuvers
    if scenario_set not in SCENARIO_SETS:
        raise ValueError(f"--maneuvers {scenario_set!r}: use one of {', '.join(SCENARIO_SETS)}")
    records: list[StageRecord] = []
    codes = stage_code_hashes(STAGE_CODE, source_root())
    status: dict[str, dict[str, str]] = {}

    def not_run(name: str, state: str, message: str) -> None:
        status[name] = {"status": state, "message": message}
        tell = getattr(show, "not_run", None)
        if tell is not None:
            tell(name, state, message)

    def stage(
        name: str, inputs, compute, total: int | None = 1, needs=(), again: str = ""
    ) -> StageRecord | None:
        """Run stage ``name`` (``inputs``: a dict or a function making it), or record why not;
        ``again``: why it is computed again even if its inputs are those of its record."""
        blocked = next((n for n in needs if status.get(n, {}).get("status") != "ok"), None)
        if blocked is not None:
            not_run(
                name,
                "skipped",
                f"not run: it needs the outputs of the {blocked} stage, which "
                + ("failed" if status[blocked]["status"] == "failed" else "was skipped"),
            )
            return None
        show.start(name, total)
        try:
            code = codes[name]
            # an output edited or broken by hand may have been read by every later stage
            first = next((r for r in records if r.recomputed_because), None)
            force = f"it follows stage {first.name}, which was recomputed" if first else again
            made = inputs() if callable(inputs) else inputs
            record = run_stage(
                out_dir, name, {"rovhydro": version, "code": code, **made}, compute, force=force
            )
        except Exception as err:  # noqa: BLE001 — one stage's failure is reported, not raised
            not_run(name, "failed", stage_message(name, err))
            return None
        records.append(record)
        # a stage that ran but flags its result (the added mass outside ±10 %) says so
        status[name] = {"status": "ok", "message": str(record.summary.get("flag", ""))}
        show.finish(name, record)
        return record

    stage(
        "geometry",
        {"geometry": geometry, "cfd_case": cfd_case, "title": vehicle.name},
        lambda: write_geometry(vehicle, out_dir, cfd_case),
    )
    try:
        panels, second = bem_panels(vehicle, fid.panels)
    except Exception:  # noqa: BLE001 — a surface that does not build fails the geometry stage
        panels, second = fid.panels, None
    advice = refine_advice(fid)  # the flag's way on, in characterize's options (an input)
    stage(
        "added-mass",
        {
            "geometry": geometry,
            "rho": vehicle.fluid_properties.rho,
            "panels": panels,
            "second_panels": second,
            "max_panels": fid.max_panels,
            "refine_advice": advice,
        },
        lambda: write_added_mass(vehicle, out_dir, panels, second, fid.max_panels, advice),
        needs=("geometry",),
    )
    if measured is not None:
        stage(
            "forces",
            {"measured": file_hash(measured), "source": source},
            lambda: write_measured_forces(measured, out_dir, source),
        )
    elif fid.cfd:
        executor = executor or default_executor()
        stl = out_dir / cfd_stl_name(cfd_case)
        runs = campaign_runs(fid, vehicle.length_m)
        settings = cfd_template(vehicle, fid, 1).as_dict()
        settings.pop("n_procs", None)

        def on_campaign(p) -> None:
            show.update(
                "forces",
                p.done + p.failed,
                p.total,
                f"done {p.done} · failed {p.failed} · running {p.running}",
            )

        stage(
            "forces",
            lambda: {
                "stl": file_hash(stl),
                "settings": settings,
                "runs": [(r.kind, r.label, r.nu, r.mesh_level) for r in runs],
            },
            lambda: write_cfd_forces(
                vehicle, out_dir, fid, stl, executor, on_campaign, retry_failed=retry_failed
            ),
            total=len(runs),
            needs=("geometry",),
            # the finished runs are kept (the campaign's store); the failed ones run again
            again="--retry-failed: the campaign's failed runs are run again"
            if retry_failed
            else "",
        )
    else:
        stage(
            "forces",
            {
                "geometry": geometry,
                "fluid": _fluid(vehicle),
                "speeds": fid.speeds_m_s,
                "directions": fid.directions,
            },
            lambda: write_buildup_forces(vehicle, out_dir, fid),
        )
    # every stage file is read once per run, through its one reader, when a stage first needs it
    # (after the stage that writes it); the later stages and the report take these records
    forces = functools.cache(lambda: read_force_table(out_dir / FORCES_CSV))
    added_mass = functools.cache(lambda: read_added_mass_file(out_dir / ADDED_MASS_JSON))
    numerics = functools.cache(lambda: read_if_present(read_numerics, out_dir / NUMERICS_JSON))
    fits = functools.cache(lambda: read_fit_summaries(out_dir / FITS_JSON))
    coefficients = functools.cache(lambda: CoefficientSet.read_json(out_dir / COEFFICIENTS_JSON))
    plan = functools.cache(lambda: read_if_present(read_plan, out_dir / PLAN_JSON))
    metrics = functools.cache(lambda: maneuver_records(out_dir / MANEUVERS_DIR, SCENARIOS))
    stage(
        "identification",
        lambda: {
            "forces": file_hash(out_dir / FORCES_CSV),
            "numerics": file_hash(out_dir / "numerics.json")
            if (out_dir / "numerics.json").is_file()
            else None,
            "added_mass": file_hash(out_dir / ADDED_MASS_JSON),
            "geometry": geometry,
            "fluid": _fluid(vehicle),
            "length_m": vehicle.length_m,
            "fourier_order": fid.fourier_order,
            "aoa_fourier_order": fid.aoa_fourier_order,
        },
        lambda: write_coefficients(
            vehicle,
            out_dir,
            forces(),
            np.asarray(added_mass()["matrix"], dtype=float),
            fid.fourier_order,
            fid.aoa_fourier_order,
            numerics(),
        ),
        needs=("added-mass", "forces"),
    )
    inputs = {
        "vehicle": vehicle_toml,
        "forces": out_dir / FORCES_CSV,
        "coefficients": out_dir / COEFFICIENTS_JSON,
        "fits": out_dir / FITS_JSON,
        "added_mass": out_dir / ADDED_MASS_JSON,
    }
    notes = {"fidelity": fid.name, **{k: v for r in records for k, v in r.versions.items()}}
    if measured is not None and status["forces"]["status"] == "ok":
        chosen = next(r for r in records if r.name == "forces").summary.get("chosen", "")
        notes["forces"] = f"measured: {measured.name} ({chosen})"
    stage(
        "model",
        lambda: {
            "vehicle_spec": vehicle.model_dump(mode="json"),
            "files": {k: file_hash(p) for k, p in inputs.items()},
            "notes": notes,
        },
        lambda: write_model_file(
            vehicle,
            out_dir,
            inputs,
            coefficients(),
            added_mass(),
            speed_range(forces(), out_dir / FORCES_CSV),
            notes,
            covariance_blocks(fits()),
        ),
        needs=("identification",),
    )
    model_file = functools.cache(lambda: read_model(out_dir / MODEL_JSON))  # read once, if needed
    stage(
        "maneuvers",
        lambda: {
            "model": file_hash(out_dir / MODEL_JSON),
            "scenarios": SCENARIOS,
            "scenario_set": scenario_set,
        },
        lambda: write_maneuvers(
            out_dir,
            model_file(),
            SCENARIOS,
            lambda name: show.update("maneuvers", SCENARIOS.index(name) + 1, len(SCENARIOS), name),
            scenario_set,
        ),
        total=len(SCENARIOS),
        needs=("model",),
    )
    if status.get("maneuvers", {}).get("status") == "ok" and plan() is not None:
        bad = plan().not_ok()
        if bad:  # the stage ran; which of its scenarios did not, and why
            status["maneuvers"]["message"] = "; ".join(
                f"{n} {e.status}: {e.message}" for n, e in bad.items()
            )
    stage(
        "stability",
        lambda: {
            "model": file_hash(out_dir / MODEL_JSON),
            "forces": file_hash(out_dir / FORCES_CSV),
            "maneuvers": _hashes(out_dir, [f"{MANEUVERS_DIR}/{s}/metrics.json" for s in SCENARIOS]),
            "status": {n: dict(s) for n, s in status.items()},
        },
        lambda: write_stability(
            out_dir,
            model_file(),
            forces(),
            metrics(),
            {n: dict(s) for n, s in status.items()},
        ),
        needs=("model",),
    )
    stage(
        "capability",
        lambda: {"model": file_hash(out_dir / MODEL_JSON)},
        lambda: write_capability_stage(out_dir, model_file()),
        needs=("model",),
    )
    shown = [
        f"{CAPABILITY_DIR}/capability.json",
        f"{CAPABILITY_DIR}/capability.png",
        FORCES_CSV,
        STABILITY_JSON,
        STABILITY_PNG,
        COEFFICIENTS_JSON,
        FITS_JSON,
        ADDED_MASS_JSON,
        PROPERTIES_JSON,
        MODEL_JSON,
        PLAN_JSON,
        *(str(p.relative_to(out_dir)) for p in sorted((out_dir / VIEWS_DIR).glob("view-*.png"))),
        *(f"{MANEUVERS_DIR}/{s}/{f}" for s in SCENARIOS for f in ("metrics.json", f"{s}.png")),
    ]
    if status["stability"]["status"] != "ok":  # stability.json still names what happened
        write_stability_stub(out_dir, status)
    before_report = {n: dict(s) for n, s in status.items()}

    def present(name: str) -> bool:
        return (out_dir / name).is_file()

    folder_records = functools.cache(
        lambda: FolderRecords(
            forces=forces() if present(FORCES_CSV) else None,
            added_mass=added_mass() if present(ADDED_MASS_JSON) else None,
            properties=read_if_present(read_properties, out_dir / PROPERTIES_JSON),
            coefficients=coefficients() if present(COEFFICIENTS_JSON) else None,
            fits=tuple(fits()) if present(FITS_JSON) else (),
            run_usage=read_if_present(read_run_usage, runs_path(out_dir / COEFFICIENTS_JSON)),
            uncertainty=read_if_present(read_uncertainty, out_dir / UNCERTAINTY_JSON),
            numerics=numerics(),
            part_loads=read_if_present(read_part_loads, out_dir / FORCES_BY_PART_JSON),
            stability=read_if_present(read_stability_file, out_dir / STABILITY_JSON),
            capability=read_if_present(read_capability, out_dir / CAPABILITY_DIR / CAPABILITY_JSON),
            plan=plan(),
            metrics=metrics(),
        )
    )
    stage(
        "report",
        lambda: {
            "files": _hashes(out_dir, shown),
            "fidelity": fid.name,
            "experiment": None if experiment is None else file_hash(experiment),
            "stages": [(r.name, r.input_hash, r.wall_s) for r in records],
            "status": before_report,
        },
        lambda: write_report(
            out_dir,
            vehicle.name,
            fid.name,
            list(records),
            experiment,
            model_file(),
            before_report,
            folder_records(),
        ),
        needs=("model",),
    )
    if status["report"]["status"] != "ok":  # the folder still gets its report, with what is there
        status["report"]["message"] += (
            "; report.html and summary.json were written with what succeeded (no model)"
            if status["model"]["status"] != "ok"
            else "; report.html and summary.json were written with what succeeded"
        )
        write_partial_report(
            out_dir,
            vehicle,
            fid.name,
            list(records),
            {n: dict(s) for n, s in status.items()},
            folder_records(),
        )
    return Characterization(out_dir, fid, tuple(records), status)
