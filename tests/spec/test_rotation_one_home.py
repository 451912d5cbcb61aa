"""R(Θ) has one home (``rovhydro.spec.rotation_matrix``); its callers agree with it.

The independent reference is SciPy's intrinsic z-y-x Euler rotation,
``Rotation.from_euler("ZYX", [ψ, θ, φ])`` = R_z(ψ) R_y(θ) R_x(φ) (Fossen 2021, Eq. 2.18).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from rovhydro.dynamics import rotation_matrix as dynamics_rotation_matrix
from rovhydro.geometry._components import Pose
from rovhydro.spec import GeometrySpec, rotation_matrix, rotation_matrix_deg
from rovhydro.spec._checks import _component_boxes

ANGLES_DEG = [
    (0.0, 0.0, 0.0),
    (30.0, 0.0, 0.0),
    (0.0, 45.0, 0.0),
    (0.0, 0.0, 60.0),
    (10.0, -20.0, 135.0),
    (-75.0, 80.0, -170.0),
]


def _scipy(angles_deg) -> np.ndarray:
    phi, theta, psi = angles_deg
    return Rotation.from_euler("ZYX", [psi, theta, phi], degrees=True).as_matrix()


@pytest.mark.parametrize("angles_deg", ANGLES_DEG)
def test_spec_rotation_matches_scipy(angles_deg):
    expected = _scipy(angles_deg)
    np.testing.assert_allclose(rotation_matrix(np.radians(angles_deg)), expected, atol=1e-12)
    np.testing.assert_allclose(rotation_matrix_deg(angles_deg), expected, atol=1e-12)


def test_spec_rotation_is_batched():
    angles = np.radians(np.array(ANGLES_DEG)).reshape(2, 3, 3)
    out = rotation_matrix(angles)
    assert out.shape == (2, 3, 3, 3)
    for i, a in enumerate(ANGLES_DEG):
        np.testing.assert_allclose(out.reshape(-1, 3, 3)[i], _scipy(a), atol=1e-12)


@pytest.mark.parametrize("angles_deg", ANGLES_DEG)
def test_geometry_pose_and_dynamics_call_the_one_rotation(angles_deg):
    expected = _scipy(angles_deg)
    pose = Pose(position_m=(0.1, -0.2, 0.3), rotation_deg=angles_deg)
    np.testing.assert_allclose(pose.rotation_matrix(), expected, atol=1e-12)
    np.testing.assert_allclose(pose.matrix()[:3, :3], expected, atol=1e-12)
    np.testing.assert_allclose(
        dynamics_rotation_matrix(np.radians(angles_deg)), expected, atol=1e-12
    )


@pytest.mark.parametrize("angles_deg", ANGLES_DEG)
def test_spec_extent_boxes_rotate_with_the_one_rotation(angles_deg):
    size = np.array([0.6, 0.3, 0.1])
    position = np.array([0.2, 0.0, -0.1])
    geometry = GeometrySpec.model_validate(
        {
            "component": [
                {
                    "name": "plate",
                    "shape": "box",
                    "size_m": tuple(size),
                    "position_m": tuple(position),
                    "rotation_deg": angles_deg,
                }
            ]
        }
    )
    ((lo, hi),) = _component_boxes(geometry)
    # The tight box of a rotated box: the extremes of its eight corners.
    corners = np.array(np.meshgrid(*[[-0.5, 0.5]] * 3)).reshape(3, -1).T * size
    world = corners @ _scipy(angles_deg).T + position
    np.testing.assert_allclose(lo, world.min(axis=0), atol=1e-12)
    np.testing.assert_allclose(hi, world.max(axis=0), atol=1e-12)
