"""Run specification: signs of the body-frame velocity, angles, levels, inlet turbulence."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from rovhydro.cfd import (
    REFINEMENT_RATIO,
    InletTurbulence,
    RunSpec,
    RunStatus,
    StoppingRule,
    WallTreatment,
    mesh_level,
)
from rovhydro.cfd._case import background_cell_m
from rovhydro.cfd._status import STATUSES
from rovhydro.spec import Fluid

WATER = Fluid(998.2, 1.0e-6)


def test_plus_x_means_u_positive_and_freestream_along_minus_x():
    spec = RunSpec.along("+x", 1.5, WATER)
    assert spec.velocity == (1.5, 0.0, 0.0)
    np.testing.assert_allclose(spec.freestream, [-1.5, 0.0, 0.0])


def test_drift_and_aoa_follow_their_definitions():
    spec = RunSpec.with_drift(2.0, 30.0, WATER)
    u, v, _ = spec.velocity
    assert math.degrees(math.atan2(-v, u)) == pytest.approx(30.0)  # β = atan2(−v, u)
    assert spec.drift_deg == pytest.approx(30.0) and spec.speed == pytest.approx(2.0)
    spec = RunSpec.with_aoa(2.0, -16.0, WATER)
    assert spec.aoa_deg == pytest.approx(-16.0) and spec.velocity[2] < 0


def test_mesh_levels_and_aliases():
    assert [mesh_level(a) for a in ("coarse", "medium", "fine", "0", 5)] == [1, 2, 3, 0, 5]
    with pytest.raises(ValueError, match="0…5"):
        mesh_level(6)
    with pytest.raises(ValueError, match="coarse"):
        mesh_level("superfine")


def test_background_cells_shrink_by_sqrt2_per_level():
    sizes = [background_cell_m(1.88, level) for level in range(6)]
    np.testing.assert_allclose(np.array(sizes[:-1]) / np.array(sizes[1:]), REFINEMENT_RATIO)
    assert sizes[1] == pytest.approx(0.5, rel=0.01)  # the coarse mesh of the v1912 notes


def test_inlet_turbulence_from_intensity_and_viscosity_ratio():
    inlet = InletTurbulence()  # I = 1 %, ν_t/ν = 10
    assert inlet.k(1.0) == pytest.approx(1.5e-4)
    assert inlet.omega(1.0, 1e-6) == pytest.approx(1.5e-4 / 1e-5)
    assert inlet.epsilon(1.0, 1e-6) == pytest.approx(0.09 * 1.5e-4**2 / 1e-5)


def test_k_epsilon_only_with_wall_functions_and_bad_input_named():
    RunSpec.along("+x", 1.0, WATER, turbulence_model="RNGkEpsilon")
    with pytest.raises(ValueError, match="wall functions"):
        RunSpec.along(
            "+x", 1.0, WATER, turbulence_model="kEpsilon", wall_treatment=WallTreatment.LOW_RE
        )
    with pytest.raises(ValueError, match="turbulence_model"):
        RunSpec.along("+x", 1.0, WATER, turbulence_model="SpalartAllmaras")
    with pytest.raises(ValueError, match="direction"):
        RunSpec.along("x", 1.0, WATER)
    with pytest.raises(ValueError, match="speed"):
        RunSpec.along("+x", 0.0, WATER)
    with pytest.raises(ValueError, match="window"):
        StoppingRule(window=100, max_iterations=150)


def test_statuses_are_defined_once_in_order():
    assert STATUSES == (
        "queued",
        "meshing",
        "running",
        "converged",
        "not-converged",
        "diverged",
        "mesh-failed",
        "timed-out",
        "failed",
        "mesh-lost-geometry",
    )
    assert RunStatus("not-converged").has_forces and not RunStatus.DIVERGED.has_forces
    assert RunStatus("mesh-lost-geometry").is_final
    assert not RunStatus.MESH_LOST_GEOMETRY.has_forces


def test_a_vehicles_template_takes_moments_about_its_cg_in_its_fluid():
    from rovhydro.spec import fluid_from_mapping, load_vehicle

    toml = Path(__file__).parents[2] / "examples" / "sjtu-4500m-model.toml"
    vehicle = load_vehicle(toml)
    template = RunSpec.vehicle_template(vehicle, n_procs=2)
    # the CG as the TOML states it, not as RunSpec computed it
    cg = tomllib.loads(toml.read_text(encoding="utf-8"))["cg_m"]
    assert template.reference_point_m == pytest.approx(tuple(cg))
    assert template.fluid == vehicle.fluid_properties
    assert template.n_procs == 2 and template.speed == pytest.approx(1.0)
    sea = fluid_from_mapping({"kind": "sea", "temperature_c": 10.0})
    assert RunSpec.vehicle_template(vehicle, sea).fluid.rho == pytest.approx(sea.rho)
    assert sea.rho > vehicle.fluid_properties.rho  # the given fluid, not the vehicle's
