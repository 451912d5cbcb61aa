"""Option groups: a set of options declared once and given to a verb as one typed value.

A verb parameter whose default is a group (``water: FluidOptions = FLUID``) is, under
``@with_options``, replaced in the signature typer reads by the group's options, and the verb
gets one value built from them. A verb called from Python (``pipeline`` calls
``characterize``) may leave out any option: its default applies.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from typer.models import OptionInfo

from ._common import (
    AuditMinRatioOption,
    DensityOption,
    FluidKindOption,
    MemberCellsOption,
    MeshLevelOption,
    NoAutoRefineOption,
    RefineKindOption,
    SalinityOption,
    TemperatureOption,
    ViscosityOption,
    fluid_from_options,
    mesh_settings,
)

if TYPE_CHECKING:
    from rovhydro.campaign._settings import CampaignSettings
else:  # the verbs' annotation of the group's value, imported only when a verb runs
    CampaignSettings = Any


@dataclass(frozen=True)
class OptionGroup:
    """Options (name → annotation, default) and the function that makes their value."""

    options: Mapping[str, tuple[Any, Any]]
    build: Callable[..., Any]


def _default(default: Any) -> Any:
    return default.default if isinstance(default, OptionInfo) else default


def with_options(func: Callable) -> Callable:
    """Give each parameter of ``func`` whose default is an :class:`OptionGroup` the value of
    that group (its options take the parameter's place in the signature typer reads)."""
    signature = inspect.signature(func)
    groups = {
        p.name: p.default
        for p in signature.parameters.values()
        if isinstance(p.default, OptionGroup)
    }
    params = [p for p in signature.parameters.values() if p.name not in groups]
    annotations = {k: v for k, v in func.__annotations__.items() if k not in groups}
    for group in groups.values():
        for name, (annotation, default) in group.options.items():
            kind = inspect.Parameter.KEYWORD_ONLY
            params.append(inspect.Parameter(name, kind, default=default, annotation=annotation))
            annotations[name] = annotation

    # called from Python, an option left out takes its default (a required one stays required)
    names = [p.name for p in params]
    plain = {p.name: _default(p.default) for p in params if p.default is not p.empty}
    plain = {n: d for n, d in plain.items() if d is not ...}

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        given = set(names[: len(args)]) | set(kwargs)
        kwargs |= {n: d for n, d in plain.items() if n not in given}
        for key, group in groups.items():
            kwargs[key] = group.build(**{n: kwargs.pop(n) for n in group.options})
        return func(*args, **kwargs)

    wrapper.__signature__ = signature.replace(parameters=params)  # type: ignore[attr-defined]
    wrapper.__annotations__ = annotations
    return wrapper


# --- the fluid: --fluid fresh|sea --temperature-c --salinity-g-kg, or --rho --nu ---------------
@dataclass(frozen=True)
class FluidOptions:
    """The fluid options as given; :meth:`fluid` resolves them (the verb's default if none)."""

    fluid_kind: str | None
    temperature_c: float | None  # [°C]
    salinity_g_kg: float | None  # [g/kg]
    rho: float | None  # [kg/m³]
    nu: float | None  # [m²/s]

    @property
    def given(self) -> bool:
        return any(v is not None for v in vars(self).values())

    def fluid(self, default=None):
        """The ``rovhydro.spec.Fluid`` of the options (``default`` when none is given)."""
        return fluid_from_options(
            self.fluid_kind, self.temperature_c, self.salinity_g_kg, self.rho, self.nu, default
        )


FLUID: Any = OptionGroup(
    {
        "fluid_kind": (FluidKindOption, None),
        "temperature_c": (TemperatureOption, None),
        "salinity_g_kg": (SalinityOption, None),
        "rho": (DensityOption, None),
        "nu": (ViscosityOption, None),
    },
    FluidOptions,
)

# --- the mesh options (cli/_common.py: --member-cells, --refine-kind, --audit-min-ratio,
# --no-auto-refine) ---
MESH: Any = OptionGroup(
    {
        "member_cells": (MemberCellsOption, None),
        "refine_kind": (RefineKindOption, None),
        "audit_min_ratio": (AuditMinRatioOption, None),
        "no_auto_refine": (NoAutoRefineOption, False),
    },
    mesh_settings,  # the RunSpec fields of the mesh options given
)


# --- a campaign's shared run settings: rovhydro.campaign's CampaignSettings, passed whole ---
_CAMPAIGN_OPTIONS: dict[str, tuple[Any, Any]] = {
    "domain": (
        str,
        typer.Option("seed001", help="seed001, seed002 or UP,DOWN,WIDTH,HEIGHT in body lengths"),
    ),
    "layers": (int | None, typer.Option(None, help="prism layers (default: automatic)")),
    "max_iterations": (int, typer.Option(400, help="iteration limit per run")),
    "window": (int, typer.Option(50, help="averaging / stopping-rule window [iterations]")),
    "tolerance": (
        float,
        typer.Option(0.01, help="stopping rule: change of every force's moving average [-]"),
    ),
    "timeout_s": (float | None, typer.Option(None, help="wall-clock limit per run [s]")),
    "poll_s": (float, typer.Option(1.0, help="how often a run's forces are checked [s]")),
}
_RANKS = (int, typer.Option(1, "--np", help="MPI ranks per run"))


def campaign_options(
    *,
    ranks: bool = True,
    poll: bool = True,
    level: bool = True,
    member_cells: float | None = None,
) -> OptionGroup:
    """The group of ``rovhydro.campaign``'s ``CampaignSettings``: ``ranks`` declares ``--np``,
    ``level`` ``--mesh`` (campaign run has its own), ``poll`` ``--poll-s`` (not for ``cfd
    run``'s one run); ``member_cells``: a verb's default of ``--member-cells``."""
    options = dict(_CAMPAIGN_OPTIONS) | ({"n_procs": _RANKS} if ranks else {})
    options |= {"mesh_level": (MeshLevelOption, "coarse")} if level else {}
    options = {k: v for k, v in options.items() if poll or k != "poll_s"}
    options |= MESH.options | {"member_cells": (MemberCellsOption, member_cells)} | FLUID.options

    def build(**v: Any):
        from rovhydro.campaign._settings import CampaignSettings

        water = FluidOptions(**{n: v.pop(n) for n in FLUID.options})
        mesh = mesh_settings(**{n: v.pop(n) for n in MESH.options})
        return CampaignSettings(**v, mesh=mesh, fluid=lambda own: water.fluid(default=own))

    return OptionGroup(options, build)


CAMPAIGN: Any = campaign_options()
CAMPAIGN_RUN: Any = campaign_options(ranks=False, level=False)  # its own --np, --mesh
ONE_RUN: Any = campaign_options(poll=False)  # cfd run


# the wake survey of a verb's +x / −x runs (cfd run, optimize run: rovhydro.cfd.wake_survey)
WakePlanesOption = Annotated[
    str | None,
    typer.Option(
        "--wake-planes", help="wake survey on planes D1,D2,… body lengths behind the aft end"
    ),
]


# --- the executor of a verb's CFD runs: one grammar (rovhydro.campaign.parse_executor) ---------
@dataclass(frozen=True)
class ExecutorOptions:
    """``--executor`` as typed (None: the verb's default) and ``--cluster-config``."""

    executor: str | None
    cluster_config: Path | None


_EXECUTOR_HELP = (
    "local (campaign run: --jobs runs of --np ranks; characterize: two runs of 1 rank), "
    "local:JOBSxNP, dask, dask:tcp://HOST:PORT, dask-local:N or slurm:PARTITION[:JOBSxRANKS] "
    "(docs/cluster.md)"
)


def executor_options(default: str | None = None) -> OptionGroup:
    """The :class:`ExecutorOptions` group; ``default``: a verb's ``--executor`` (campaign run's
    ``local``; None: characterize's default executor)."""
    executor = (str | None, typer.Option(default, "--executor", help=_EXECUTOR_HELP))
    config = typer.Option(None, "--cluster-config", help="Slurm site file (TOML [slurm])")
    return OptionGroup(
        {"executor": executor, "cluster_config": (Path | None, config)}, ExecutorOptions
    )


EXECUTOR: Any = executor_options()
