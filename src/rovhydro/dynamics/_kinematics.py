"""Kinematics with zyx Euler angles: η̇ = J(η)ν (Fossen 2021, Ch. 2).

R(Θ) itself has its one home in ``rovhydro.spec`` (``rotation_matrix``), re-exported here.

η = [x, y, z, φ, θ, ψ] (NED position [m], roll, pitch, yaw [rad]); ν = [u, v, w, p, q, r].
All functions accept leading batch axes.
"""

from __future__ import annotations

import numpy as np

from rovhydro.spec import rotation_from_trig as rotation_from_trig
from rovhydro.spec import rotation_matrix as rotation_matrix

# cos θ below this is the Euler-angle singularity θ = ±90° (≈ 1e-3 rad away). For zyx angles
# θ ∈ [−90°, 90°], so cos θ ≥ 0 always: a negative cos θ means a step (or an RK4 stage) jumped
# across ±90°, which |cos θ| would not see (issue 14).
SINGULARITY_COS_THETA = 1e-3


class EulerSingularityError(ValueError):
    """The pitch angle reached θ = ±90°, where zyx Euler angles are singular."""


def check_pitch(theta: np.ndarray, t: float | None = None) -> None:
    """Raise :class:`EulerSingularityError` when any θ reached or crossed ±90°.

    The test is ``cos θ < 1e-3`` (not its absolute value): within ~1e-3 rad of ±90°, or past
    it, which a zyx Euler angle cannot be (θ ∈ [−90°, 90°]).
    """
    cth = np.cos(np.asarray(theta, dtype=float))
    if np.any(cth < SINGULARITY_COS_THETA):
        worst = float(np.degrees(np.asarray(theta).flat[np.argmin(cth)]))
        when = "" if t is None else f" at t = {t:.4g} s"
        raise EulerSingularityError(
            f"pitch angle theta = {worst:.4f}°{when} reached or crossed ±90°, where zyx Euler "
            "angles are singular (J(η) has 1/cos θ): the vehicle pitches over in this "
            "maneuver, so its pitch and heading as Euler angles are meaningless from here on; "
            "check the CB/CG and the pitch damping, or simulate the horizontal plane "
            "(drop --six-dof)"
        )


def euler_rate_matrix(theta_nb: np.ndarray) -> np.ndarray:
    """T(Θ) (…, 3, 3) with Θ̇ = T(Θ)ω (Fossen 2021, §2.2.1); raises near θ = ±90°."""
    theta_nb = np.asarray(theta_nb, dtype=float)
    check_pitch(theta_nb[..., 1])
    cphi, sphi = np.cos(theta_nb[..., 0]), np.sin(theta_nb[..., 0])
    cth, tth = np.cos(theta_nb[..., 1]), np.tan(theta_nb[..., 1])
    out = np.zeros(theta_nb.shape[:-1] + (3, 3))
    out[..., 0, 0] = 1.0
    out[..., 0, 1] = sphi * tth
    out[..., 0, 2] = cphi * tth
    out[..., 1, 1] = cphi
    out[..., 1, 2] = -sphi
    out[..., 2, 1] = sphi / cth
    out[..., 2, 2] = cphi / cth
    return out


def euler_kinematics(eta: np.ndarray) -> np.ndarray:
    """J(η) = diag(R(Θ), T(Θ)) (…, 6, 6) with η̇ = J(η)ν (Fossen 2021, §2.2.1).

    Raises :class:`EulerSingularityError` (a ``ValueError``) when |θ| is within ~1e-3 rad of 90°.
    """
    eta = np.asarray(eta, dtype=float)
    out = np.zeros(eta.shape[:-1] + (6, 6))
    out[..., 3:, 3:] = euler_rate_matrix(eta[..., 3:])
    out[..., :3, :3] = rotation_matrix(eta[..., 3:])
    return out
