"""Rotating runs (pure rotation, rotating arm): the campaign's side of ``rovhydro.cfd``'s
rotating cases.

A run at ν = (V, Ω) is written by :func:`rovhydro.cfd.write_mrf_case` (the default,
``ROTATION_METHOD``: a spherical MRF zone around the body turning about the reference point,
inside a stationary domain with the towing stream −V) or by
:func:`rovhydro.cfd.write_srf_case` (the whole domain turning about the point where the
vehicle's velocity vanishes, :meth:`CampaignRun.rotation_centre`): the method of a pure
rotation of a vehicle with perforated plates (:func:`rotation_method`), else a comparison.
docs/campaign.md compares them against the rotating-mesh reference (bench/rotation.py).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from rovhydro.cfd import (
    ROTATION_METHODS,
    RunSpec,
    has_porous_plates,
    write_mrf_case,
    write_srf_case,
)

from ._matrix import CampaignRun, vector3

ROTATION_METHOD = "mrf"


def rotation_method(run: CampaignRun, porous: bool) -> str:
    """The method of a rotating run on a surface with (``porous``) or without perforated plates.

    A pure rotation (V = 0) of a surface with porous plates is an SRF case
    (:func:`rovhydro.cfd.write_srf_case`): SRFSimpleFoam solves the velocity relative to the
    body, on which the plates' resistance must act, and an MRF case would mesh them solid
    (v1912's porosity resists MRF's absolute velocity, wrong by Ω × r). For a pure rotation
    SRF turns about the CG, its wake is a weak swirl and its fixed outer faces do no harm
    (bench/rotation.py: N at 0.915 of the rotating-mesh reference, MRF 0.913). Everything
    else is :data:`ROTATION_METHOD` (MRF): an arm run's SRF would over-constrain the wake
    leaving the domain (16 % too much drag, docs/campaign.md), so its perforated plates are
    walls and the run says so (``rovhydro.cfd`` ``porous_as_walls``, the run's message)."""
    if porous and not any(run.velocity):
        return "srf"
    return ROTATION_METHOD


def nominal_stream(run: CampaignRun, reference_point_m, vertices: np.ndarray) -> np.ndarray:
    """The velocity of the body's fastest surface point [m/s] (nominal U∞ of the case)."""
    from rovhydro.cfd import fastest_point_velocity

    return fastest_point_velocity(
        run.rate, run.rotation_centre(reference_point_m), np.asarray(vertices)
    )


def arm_mesh_groups(
    runs: Sequence[CampaignRun],
    computed: Iterable[int],
    reference_point_m,
    vertices: np.ndarray,
) -> dict[int, tuple[tuple[float, float, float], ...]]:
    """The rotating-arm runs that share one mesh: run index → the nominal velocities of its
    group (:func:`nominal_stream`, in the order of ``runs``).

    A group is the computed arm runs (u with r or q) of one mesh level and one speed |V|, when
    it holds two or more: every rate and both axes. An arm case turns the whole domain
    (``zone="domain"``), so its mesh depends on the rate only through the sizing stream (the
    fastest surface point: its direction for the wake box, its speed for the first cell); the
    group's mesh has every member's wake box and the first cell of the fastest
    (:func:`rovhydro.cfd.write_mrf_case` ``shared_streams``), made once.
    """
    groups: dict[tuple, list[int]] = {}
    for i in computed:
        run = runs[i]
        if run.kind == "arm" and run.rotates and any(run.velocity):
            speed = round(float(np.linalg.norm(run.velocity)), 9)
            groups.setdefault((run.mesh_level, speed), []).append(i)
    out: dict[int, tuple[tuple[float, float, float], ...]] = {}
    for members in groups.values():
        if len(members) < 2:
            continue
        members.sort()
        streams = tuple(
            vector3(nominal_stream(runs[i], reference_point_m, vertices)) for i in members
        )
        out.update({i: streams for i in members})
    return out


def write_rotating_case(
    case_dir: str | Path,
    template: RunSpec,
    run: CampaignRun,
    stl_path: str | Path,
    method: str | None = None,
    shared_streams=None,
) -> dict:
    """Write the case of a rotating run (``mrf`` or ``srf``); returns the case record.

    ``method``: None, the run's own (:func:`rotation_method`: SRF for a pure rotation of a
    surface with perforated plates, else MRF). ``shared_streams``: the nominal velocities of
    the arm runs whose mesh this one shares (:func:`arm_mesh_groups`; MRF only)."""
    if method is None:
        method = rotation_method(run, has_porous_plates(stl_path))
    if method not in ROTATION_METHODS:
        raise ValueError(f"rotation method {method!r}: use one of {', '.join(ROTATION_METHODS)}")
    spec = RunSpec(**{**_spec_fields(template), "mesh_level": run.mesh_level})
    if method == "mrf":
        return write_mrf_case(
            case_dir, spec, stl_path, run.rate, run.velocity, shared_streams=shared_streams
        )
    if shared_streams is not None:
        raise ValueError("shared_streams: a shared arm mesh is an MRF case; use method 'mrf'")
    centre = run.rotation_centre(template.reference_point_m)
    return write_srf_case(case_dir, spec, stl_path, run.rate, centre, run.nu)


def _spec_fields(template: RunSpec) -> dict:
    from dataclasses import fields

    return {f.name: getattr(template, f.name) for f in fields(template)}
