"""The zyx (roll–pitch–yaw) rotation matrix R(Θ), written once (Fossen 2021, Eq. 2.18).

Θ = [φ, θ, ψ] [rad]: R = R_z(ψ) R_y(θ) R_x(φ) turns body (or a component's local frame) into
NED (or the body frame). The spec's extent check, geometry's ``Pose`` and dynamics' J(η) call
these functions; the numba right-hand side in ``dynamics._compiled`` writes the same nine
entries inline (a compiled function cannot call this one) and is tested against it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def rotation_matrix(theta_nb: ArrayLike) -> np.ndarray:
    """R(Θ) (…, 3, 3) for Θ = [φ, θ, ψ] (…, 3) [rad] (Fossen 2021, §2.2.1, Eq. 2.18).

    Parameters
    ----------
    theta_nb : roll, pitch, yaw [rad], with any leading batch axes.

    Returns
    -------
    The rotation (…, 3, 3) that takes a vector in the rotated frame into the reference frame.
    """
    theta = np.asarray(theta_nb, dtype=float)
    return rotation_from_trig(np.cos(theta), np.sin(theta))


def rotation_from_trig(cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """R(Θ) (…, 3, 3) from cos Θ and sin Θ (…, 3) [-] (Fossen 2021, §2.2.1, Eq. 2.18)."""
    cphi, cth, cpsi = cos[..., 0], cos[..., 1], cos[..., 2]
    sphi, sth, spsi = sin[..., 0], sin[..., 1], sin[..., 2]
    out = np.empty(cos.shape[:-1] + (3, 3))
    out[..., 0, 0] = cpsi * cth
    out[..., 0, 1] = -spsi * cphi + cpsi * sth * sphi
    out[..., 0, 2] = spsi * sphi + cpsi * cphi * sth
    out[..., 1, 0] = spsi * cth
    out[..., 1, 1] = cpsi * cphi + sphi * sth * spsi
    out[..., 1, 2] = -cpsi * sphi + sth * spsi * cphi
    out[..., 2, 0] = -sth
    out[..., 2, 1] = cth * sphi
    out[..., 2, 2] = cth * cphi
    return out


def rotation_matrix_deg(rotation_deg: ArrayLike) -> np.ndarray:
    """R(Θ) (…, 3, 3) for roll, pitch, yaw in degrees, as a TOML component pose gives them."""
    return rotation_matrix(np.radians(np.asarray(rotation_deg, dtype=float)))
