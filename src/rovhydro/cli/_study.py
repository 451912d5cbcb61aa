"""``rovhydro study …``: the seed papers' parametric studies (one module per study verb)."""

from __future__ import annotations

import importlib

import typer

study_app = typer.Typer(
    help="The seed papers' parametric studies (principal dimensions, payload).",
    no_args_is_help=True,
)

# One module per study verb; each defines register(study_app).
_STUDY_MODULES: list[str] = [
    "study_dimensions",
]


def register(app: typer.Typer) -> None:
    for name in _STUDY_MODULES:
        importlib.import_module(f"rovhydro.cli._{name}").register(study_app)
    app.add_typer(study_app, name="study")
