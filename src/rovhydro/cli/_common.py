"""Options and error handling shared by the CLI verbs."""

from __future__ import annotations

import functools
import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape

from rovhydro import _outputs, spec
from rovhydro._errors import error_message, shown_warnings
from rovhydro.spec import Fluid

console = Console(stderr=True)

# The CLI form of the one fluid syntax, shared by every verb that takes a fluid.
FluidKindOption = Annotated[
    str | None, typer.Option("--fluid", help="fresh|sea (default: the vehicle's fluid)")
]
TemperatureOption = Annotated[
    float | None, typer.Option("--temperature-c", help="water temperature [°C]")
]
SalinityOption = Annotated[float | None, typer.Option("--salinity-g-kg", help="salinity [g/kg]")]
DensityOption = Annotated[float | None, typer.Option("--rho", help="density [kg/m³] (with --nu)")]
ViscosityOption = Annotated[
    float | None, typer.Option("--nu", help="kinematic viscosity [m²/s] (with --rho)")
]


def fluid_from_options(
    fluid: str | None,
    temperature_c: float | None,
    salinity_g_kg: float | None,
    rho: float | None,
    nu: float | None,
    default: Fluid | None = None,
) -> Fluid:
    """``spec.fluid_from_options``, an option conflict refused as a usage error of the verb."""
    values = (fluid, temperature_c, salinity_g_kg, rho, nu)
    conflict = spec.fluid_options_conflict(*values)
    if conflict is not None:
        raise typer.BadParameter(conflict[0], param_hint=conflict[1])
    return spec.fluid_from_options(*values, default=default)


_FORCE_HELP = (
    "write into a non-empty output folder that holds files not written by this verb "
    "(another verb's earlier output there is replaced, other files are left)"
)
ForceOption = Annotated[bool, typer.Option("--force", "--overwrite", help=_FORCE_HELP)]


def input_file(flag: str, help: str, default: Any = None) -> Any:
    """An optional input-file option (it must exist and be a file), declared in one line
    (``default=...``: the form of an ``Annotated`` declaration, its default after ``=``)."""
    decls = (flag,) if default is ... else (default, flag)
    return typer.Option(*decls, exists=True, dir_okay=False, help=help)


# the model a verb simulates (simulate, capability, sensitivity) and the folder it writes
ModelArgument = Annotated[
    Path, typer.Argument(help="vehicle TOML or model.json", exists=True, dir_okay=False)
]
OutFolderOption = Annotated[Path, typer.Option("--out", help="output folder")]
# the CFD verbs' mesh level and every long verb's progress switch
MeshLevelOption = Annotated[
    str, typer.Option("--mesh", help="mesh level 0…5 or coarse/medium/fine")
]
ProgressOption = Annotated[
    bool, typer.Option("--progress/--no-progress", help="show a progress bar")
]

# the input files of the verbs that simulate the vehicle in its environment (simulate,
# capability): one declaration each, the help naming what the file holds
_TETHER = "tether TOML (the keys of a vehicle's [tether] table); overrides the vehicle's"
TetherOption = Annotated[Path | None, input_file("--tether", _TETHER, ...)]
_CURRENT = "current CSV depth_m,speed_m_s,toward_deg (simulate: as given; capability: its shape)"
CurrentProfileOption = Annotated[Path | None, input_file("--current-profile", _CURRENT, ...)]
_CURVE = "thrust-curve TOML (thrusters as built), e.g. examples/thrusters/t200-16v.toml"
ThrusterCurveOption = Annotated[Path | None, input_file("--thruster-curve", _CURVE, ...)]
# simulate's --force is the surge force [N]: there the same switch is --overwrite only
OverwriteOption = Annotated[bool, typer.Option("--overwrite", help=_FORCE_HELP)]


# --- the one output guard (rovhydro._outputs): the CLI's notes on its console ---------------
def note(text: str) -> None:
    """A ``note:`` line of a verb on stderr."""
    console.print(f"[yellow]note:[/] {escape(text)}", highlight=False, soft_wrap=True)


output_folder = functools.partial(_outputs.output_folder, note=note)


def warn(text: str) -> None:
    """A ``warning:`` line of a verb on stderr (a warning the library returned, not raised)."""
    console.print(f"[yellow]warning:[/] {escape(str(text))}", highlight=False, soft_wrap=True)


def say_result(lines: Iterable[str], warned: Iterable[str] = (), wrote: str = "") -> None:
    """A verb's result: the lines its package describes it by (plain text, no markup), the
    warnings the package returned (``warning:`` lines) and the ``wrote …`` line."""
    for line in lines:
        console.print(line, markup=False, highlight=False)
    for text in warned:
        warn(text)
    if wrote:
        console.print(wrote, highlight=False)


def say_written(subject: str, facts: list[str], out: Path | str, tail: str = "") -> None:
    """The closing line of a verb: ``SUBJECT: FACT, FACT … → OUT`` (and ``tail``)."""
    console.print(f"{subject}: {', '.join(facts)} → {out}{tail}", highlight=False)


def note_replacing(path: Path) -> None:
    """Say that an output file of an earlier run is about to be replaced."""
    path = Path(path)
    if path.is_file():
        note(f"replacing {path}")


# --- the one error path of every verb (the messages: rovhydro._errors) ----------------------
def friendly_errors(func: Callable) -> Callable:
    """Run a verb through the one error path: clear lines on stderr, no traceback.

    Warnings print as ``warning: …`` lines (those ``rovhydro._errors.shown_warnings`` lets
    through). Applied to every registered verb by
    :func:`rovhydro.cli._register_all`; applying it twice is harmless.
    """
    if getattr(func, "_rovhydro_errors", False):
        return func

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with shown_warnings(warn):
            try:
                return func(*args, **kwargs)
            except (typer.TyperException, typer.Exit, typer.Abort):
                raise
            except KeyboardInterrupt:
                console.print("[bold red]interrupted[/]", highlight=False)
                sys.exit(130)
            except Exception as err:  # noqa: BLE001 — the one place errors become messages
                if os.environ.get("ROVHYDRO_TRACEBACK"):
                    raise
                message, code = error_message(err)
                console.print(
                    f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True
                )
                sys.exit(code)

    wrapper._rovhydro_errors = True  # type: ignore[attr-defined]
    return wrapper


def wrap_commands(app: typer.Typer) -> None:
    """Put every command of ``app`` and its sub-apps through :func:`friendly_errors`."""
    for info in app.registered_commands:
        if info.callback is not None:
            info.callback = friendly_errors(info.callback)
    for group in app.registered_groups:
        if group.typer_instance is not None:
            wrap_commands(group.typer_instance)


# --- the mesh options of every verb that meshes a vehicle for CFD: declared once here -------
# (cfd run, campaign run, characterize, study dimensions, optimize run; study payload keeps
# its own --member-cells default). The flags are the ones the mesh
# audit's advice names (rovhydro.cfd.AUDIT_OPTIONS); the values go to RunSpec, which checks them.
MESH_OPTIONS_PANEL = "Mesh and its audit"


def _mesh_option(flag: str, help: str, **more: Any) -> Any:
    return typer.Option(flag, help=help, rich_help_panel=MESH_OPTIONS_PANEL, **more)


# (docs/cfd.md: the mesh audit and member-aware refinement)
_MEMBER_CELLS = "refine each surface kind until its thinnest member is ≥ N surface cells across"
_REFINE_KIND = (
    "KIND=LEVEL: a surface kind's snappy level (0…7, default 3); repeat or comma-separate"
)
_AUDIT_MIN_RATIO = "mesh audit: share of each kind's STL area the mesh keeps (default 0.90; 0: any)"
MemberCellsOption = Annotated[float | None, _mesh_option("--member-cells", _MEMBER_CELLS)]
RefineKindOption = Annotated[
    list[str] | None, _mesh_option("--refine-kind", _REFINE_KIND, metavar="KIND=LEVEL")
]
AuditMinRatioOption = Annotated[float | None, _mesh_option("--audit-min-ratio", _AUDIT_MIN_RATIO)]
_NO_AUTO_REFINE = (
    "a mesh the audit refuses is refused as it stands (default: each flagged kind not set by "
    "--refine-kind is raised a snappy level and meshed again, at most two)"
)
NoAutoRefineOption = Annotated[bool, _mesh_option("--no-auto-refine", _NO_AUTO_REFINE)]


def mesh_settings(
    member_cells: float | None,
    refine_kind: list[str] | None,
    audit_min_ratio: float | None,
    no_auto_refine: bool = False,
) -> dict[str, Any]:
    """``rovhydro.cfd.mesh_settings`` (imported when a verb runs: ``--help`` stays fast);
    ``--no-auto-refine`` is ``auto_refine`` False, its absence the verb's default."""
    from rovhydro.cfd import mesh_settings as settings

    return settings(member_cells, refine_kind, audit_min_ratio, False if no_auto_refine else None)
