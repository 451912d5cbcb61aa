"""The BEM panel-doubling uncertainty of M_A (issue 14, item 1), with real Capytaine solves of
a sphere and a prolate spheroid, whose analytic added mass (Lamb 1932 §92, §373) is the error
the uncertainty must bound."""

import math

import numpy as np
import pytest
from test_addedmass_analytic import spheroid_mesh

from rovhydro.addedmass import (
    added_mass_bem,
    lamb_prolate_coefficients,
    solve_added_mass_file,
    sphere_added_mass,
)
from rovhydro.addedmass._uncertainty import (
    SAFETY_FACTOR,
    moved_uncertainty,
    panel_doubling_uncertainty,
)
from rovhydro.geometry import Box, build_surface, remesh_for_bem
from rovhydro.spec import Fluid

RHO = 1000.0
COARSE, FINE = (12, 16), (17, 22)  # 352 and 704 panels: a doubling


def _exact(a: float, b: float) -> np.ndarray:
    volume = 4.0 / 3.0 * math.pi * a * b * b
    if a == b:
        return np.diag([sphere_added_mass(a, RHO)] * 3 + [0.0] * 3)
    k1, k2, kp = lamb_prolate_coefficients(a, b)
    inertia = kp * RHO * volume * (a * a + b * b) / 5.0
    return (
        np.diag([k1, k2, k2, 0.0, 0.0, 0.0]) * RHO * volume + np.diag([0, 0, 0, 0, 1, 1]) * inertia
    )


def _check(a: float, b: float, point=(0.0, 0.0, 0.0)):
    shape_b = b if a != b else b * (1 - 1e-9)  # the spheroid helper needs a > b
    coarse_mesh, fine_mesh = spheroid_mesh(a, shape_b, *COARSE), spheroid_mesh(a, shape_b, *FINE)
    fine = added_mass_bem(fine_mesh.vertices, fine_mesh.faces, RHO, point)
    coarse = added_mass_bem(coarse_mesh.vertices, coarse_mesh.faces, RHO, point, checked=False)
    record = panel_doubling_uncertainty(
        fine.matrix, coarse.matrix, len(fine_mesh.faces), len(coarse_mesh.faces)
    )
    return fine, coarse, record


@pytest.mark.parametrize("a, b", [(1.0, 1.0), (1.0, 0.5)])
def test_panel_doubling_uncertainty_bounds_the_actual_error(a, b):
    fine, _, record = _check(a, b)
    assert record["panels"] == [352, 704] and record["refinement_ratio"] == pytest.approx(2**0.5)
    u = np.array(record["matrix"])
    exact = _exact(a, b)
    error = np.abs(fine.matrix - exact)
    scale = np.max(np.diag(exact))
    nonzero = np.abs(exact) > 0
    # every entry with an analytic nonzero value: the 95 % half-width covers the error …
    assert np.all(error[nonzero] <= u[nonzero])
    # … and is informative (a few % of the value, not a blanket)
    assert np.all(u[nonzero] < 0.2 * np.abs(exact[nonzero]))
    # the entries that vanish for the exact body are BEM noise at 1e-5 of the diagonal
    assert np.all(error[~nonzero] <= u[~nonzero] + 1e-5 * scale)
    assert np.allclose(u, u.T) and np.all(u >= 0)


def test_uncertainty_moves_with_the_matrix():
    # solved about c directly vs the origin's record moved to c (the difference moves like M_A)
    c = (0.3, -0.1, 0.2)
    _, _, at_origin = _check(1.0, 0.5)
    _, _, at_c = _check(1.0, 0.5, c)
    moved = moved_uncertainty(at_origin, (0.0, 0.0, 0.0), c)
    scale = np.max(np.abs(at_c["matrix"]))
    assert np.allclose(moved["matrix"], at_c["matrix"], atol=1e-6 * scale)
    assert moved["safety_factor"] == SAFETY_FACTOR


def test_refused_when_the_coarse_mesh_is_not_coarser():
    with pytest.raises(ValueError, match="more panels"):
        panel_doubling_uncertainty(np.eye(6), np.eye(6), 300, 300)


def test_solve_added_mass_file_records_the_check():
    body = [Box("hull", "frame", size_m=(1.0, 0.6, 0.4))]
    water = Fluid.fresh(15.0)
    solved = solve_added_mass_file(body, water, panels=400, vehicle="box", symmetry="auto")
    check = solved.record["uncertainty"]
    n_coarse, n_fine = check["panels"]
    assert n_fine == solved.record["panels"] and n_coarse < n_fine
    # recomputed here from an independent coarse solve of the same surface
    coarse_bem = remesh_for_bem(build_surface(body, 16), 200)
    assert len(coarse_bem.mesh.faces) == n_coarse
    coarse = added_mass_bem(
        coarse_bem.mesh.vertices, coarse_bem.mesh.faces, water.rho, checked=False
    )
    fine = solved.matrix
    expected = SAFETY_FACTOR * np.abs(fine - coarse.matrix) / (math.sqrt(n_fine / n_coarse) - 1)
    kept = fine != 0.0  # couplings the symmetry removed carry no uncertainty
    assert np.allclose(np.array(check["matrix"])[kept], expected[kept], rtol=1e-9)
    assert np.all(np.array(check["matrix"])[~kept] == 0.0)
    assert (
        solve_added_mass_file(body, water, panels=400, vehicle="box", uncertainty=False)
        .record.keys()
        .isdisjoint({"uncertainty"})
    )


def test_no_coarser_mesh_leaves_a_note_instead_of_an_uncertainty():
    # 100 panels is the remesher's floor: the check's N/2 mesh is the same mesh
    body = [Box("hull", "frame", size_m=(1.0, 0.6, 0.4))]
    record = solve_added_mass_file(body, Fluid.fresh(15.0), panels=100, vehicle="box").record
    assert "uncertainty" not in record
    assert record["uncertainty_note"].startswith("panel-doubling check not run")
