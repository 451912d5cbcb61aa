"""Least squares with standard errors, t-based 95 % intervals, R² and residuals.

For y = A·θ + e with n observations and k regressors (seed 000 §2.1, Eqs. 19–22):
θ̂ = (AᵀA)⁻¹Aᵀy, s² = ‖y − Aθ̂‖²/(n − k), Cov(θ̂) = s²(AᵀA)⁻¹ and the 95 % interval
θ̂_i ± t(0.975, n − k)·√Cov_ii. With weights w_i = 1/σ_i² (rows of unequal uncertainty, e.g.
CFD runs with their oscillation std) the same formulas hold for the rows scaled by √w_i:
θ̂ = (AᵀWA)⁻¹AᵀWy, s² = Σ w_i e_i²/(n − k), Cov(θ̂) = s²(AᵀWA)⁻¹ (weighted least squares).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rovhydro.spec import Coefficient, CoefficientSet


@dataclass(frozen=True)
class FitResult:
    """One least-squares fit of one force component.

    ``model`` is ``asymmetric``, ``axis``, ``axis-linear``, ``fourier`` (observed is then the
    non-dimensional C(β)) or ``regressors``.
    ``design`` (n, k) holds the regressor values, ``observed`` (n,) the fitted quantity (a
    force [N, N·m] or a non-dimensional coefficient), ``covariance`` (k, k) s²(AᵀA)⁻¹ (NaN
    when n = k), ``nu`` (n, 6) and ``run_id`` the rows used. ``unresolved`` holds terms the
    fit tried and left at zero (value 0, ``assumed``, the interval they had), e.g. a rate fit's
    positive linear term: they go into the coefficient set, not into the fit.
    """

    component: str
    model: str
    coefficients: tuple[Coefficient, ...]
    design: np.ndarray
    observed: np.ndarray
    covariance: np.ndarray
    r_squared: float
    nu: np.ndarray
    run_id: tuple[str, ...]
    unresolved: tuple[Coefficient, ...] = ()

    @property
    def fitted(self) -> np.ndarray:
        return self.design @ self.values

    @property
    def residuals(self) -> np.ndarray:
        return self.observed - self.fitted

    @property
    def values(self) -> np.ndarray:
        return np.array([c.value for c in self.coefficients])

    @property
    def dof(self) -> int:
        """Residual degrees of freedom n − k."""
        return self.design.shape[0] - self.design.shape[1]

    def coefficient_set(self) -> CoefficientSet:
        return CoefficientSet.of((*self.coefficients, *self.unresolved))


@dataclass(frozen=True)
class LinearFit:
    """A least-squares fit y ≈ A·θ without coefficient names (any regression, any units).

    ``values`` (k,) θ̂, ``covariance`` (k, k) s²(AᵀA)⁻¹ (NaN when n = k), ``std_error`` and
    ``ci95`` (k,) the standard errors and t-based 95 % intervals (None when n = k),
    ``r_squared`` as in :func:`least_squares`, ``dof`` = n − k, ``residuals`` (n,) y − Aθ̂ of
    the unweighted rows.
    """

    values: np.ndarray
    covariance: np.ndarray
    std_error: tuple[float | None, ...]
    ci95: tuple[tuple[float, float] | None, ...]
    r_squared: float
    dof: int
    residuals: np.ndarray

    def prediction_ci95(self, design: np.ndarray) -> np.ndarray | None:
        """(m, 2) 95 % interval of the fitted mean A·θ̂ at the rows of ``design`` (t-based,
        √(a Cov aᵀ)); None when n = k."""
        from scipy import stats

        if self.dof <= 0:
            return None
        a = np.atleast_2d(np.asarray(design, dtype=float))
        centre = a @ self.values
        half = float(stats.t.ppf(0.975, self.dof)) * np.sqrt(
            np.einsum("ij,jk,ik->i", a, self.covariance, a)
        )
        return np.column_stack([centre - half, centre + half])


def linear_fit(
    design: np.ndarray,
    observed: np.ndarray,
    what: str,
    weights: np.ndarray | None = None,
) -> LinearFit:
    """Fit ``observed`` ≈ ``design`` · θ by (weighted) least squares with 95 % intervals.

    The one least-squares routine of rovhydro: :func:`least_squares` names its result as
    hydrodynamic coefficients; other fits (e.g. a power law in log space, rovhydro.study) use
    it directly. ``what`` names the fitted terms in error messages.

    Parameters
    ----------
    design : (n, k) regressor values [any units].
    observed : (n,) observations.
    what : the terms fitted, for messages (e.g. ``"Xu|u|, Xuu"``).
    weights : (n,) positive row weights 1/σ² (None: ordinary least squares).
    """
    from scipy import stats

    a = np.asarray(design, dtype=float)
    y = np.asarray(observed, dtype=float)
    y_raw, a_raw = y, a
    has_constant = bool(a.size) and bool(
        np.any(np.all(np.isclose(a, a[:1]), axis=0) & np.any(a != 0, axis=0))
    )
    w = np.ones_like(y)
    if weights is not None:
        w = np.asarray(weights, dtype=float)
        if w.shape != y.shape or not np.all(np.isfinite(w) & (w > 0)):
            raise ValueError(f"{what}: weights must be positive and finite, one per row")
        y_mean = float(np.sum(w * y) / np.sum(w))
        root = np.sqrt(w)
        a, y = a * root[:, None], y * root  # WLS = OLS on the rows scaled by √w
    else:
        y_mean = float(y.mean()) if y.size else 0.0
    n, k = a.shape
    if n < k:
        raise ValueError(
            f"{what}: {n} usable rows for {k} coefficients; a fit needs at least as "
            "many rows (with that force measured) as coefficients"
        )
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(y))):
        raise ValueError(
            f"{what}: the regressors or observations are not finite (velocities "
            "or forces too large, or NaN); check the force and velocity columns"
        )
    rank = np.linalg.matrix_rank(a)
    if rank < k:
        raise ValueError(
            f"{what}: the regressors are linearly dependent over the {n} rows (rank "
            f"{rank} < {k}); e.g. u|u| and u² cannot be separated with one sign of u — add runs "
            "in both directions or fit fewer coefficients"
        )
    normal_inv = np.linalg.inv(a.T @ a)
    theta = np.linalg.lstsq(a, y, rcond=None)[0]
    residual = y - a @ theta
    dof = n - k
    # R² about the (weighted) mean with a constant term, about zero without (scaled rows)
    total = np.sum((y - np.sqrt(w) * y_mean) ** 2) if has_constant else np.sum(y**2)
    r_squared = 1.0 - float(np.sum(residual**2)) / float(total) if total > 0 else 1.0
    if dof > 0:
        covariance = float(residual @ residual) / dof * normal_inv
        t = float(stats.t.ppf(0.975, dof))
        se = np.sqrt(np.diag(covariance))
        ci: list[tuple[float, float] | None] = [
            (float(v - t * s), float(v + t * s)) for v, s in zip(theta, se, strict=True)
        ]
        errors: list[float | None] = [float(s) for s in se]
    else:
        covariance = np.full((k, k), np.nan)
        errors, ci = [None] * k, [None] * k
    spread = [x for x in (*theta, r_squared, *(e for e in errors if e is not None))]
    if not np.all(np.isfinite(spread)):
        raise ValueError(
            f"{what}: the fit overflows floating-point arithmetic (observations up "
            f"to {np.abs(observed).max():.3g}, regressors up to {np.abs(design).max():.3g}); "
            "check the force and velocity columns for wrong units or typed values"
        )
    return LinearFit(
        np.asarray(theta, dtype=float),
        covariance,
        tuple(errors),
        tuple(ci),
        r_squared,
        dof,
        y_raw - a_raw @ theta,
    )


def least_squares(
    design: np.ndarray,
    observed: np.ndarray,
    names: Sequence[str],
    source: str,
    weights: np.ndarray | None = None,
) -> tuple[tuple[Coefficient, ...], np.ndarray, float]:
    """Fit ``observed`` ≈ ``design`` · θ; return coefficients, covariance and R².

    Parameters
    ----------
    design : (n, k) regressor values [SI]; column j belongs to ``names[j]``.
    observed : (n,) observations [N, N·m or -].
    names : coefficient names (the grammar of :func:`rovhydro.spec.parse_name`).
    source : provenance written into every :class:`~rovhydro.spec.Coefficient`.
    weights : (n,) positive row weights 1/σ² (None: ordinary least squares).

    Returns
    -------
    coefficients, covariance (k, k), r_squared. R² is centred (about the mean) when the design
    has a constant column and uncentred (about zero) otherwise, as for regression through the
    origin. With n = k the fit is exact and standard errors and intervals are ``None``
    (:func:`linear_fit` does the arithmetic).
    """
    fit = linear_fit(design, observed, ", ".join(names), weights)
    coefficients = tuple(
        Coefficient(name, float(v), std_error=e, ci95=c, source=source)
        for name, v, e, c in zip(names, fit.values, fit.std_error, fit.ci95, strict=True)
    )
    return coefficients, fit.covariance, fit.r_squared
