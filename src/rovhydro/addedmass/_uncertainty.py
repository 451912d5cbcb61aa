"""The BEM discretisation uncertainty of M_A from a panel-doubling check (issue 14, item 1).

M_A is solved on the requested mesh (N panels) and again on a mesh of about N/2 panels. N/2
and N rather than N and 2N: the matrix the user asked for is the N one, and a 2N solve costs
~8× its time and 4× its memory (dense BEM, O(N³) LU, O(N²) storage: 6 000 panels ≈ 20 s and
2.8 GB on this project's 2-core machines, docs/geometry-and-added-mass.md), while N/2 costs
~1/8. The estimate is then for the N result — the one that is used.

With panel size h ∝ N^(-1/2) the refinement ratio is r = √(N_fine/N_coarse) (√2 for a
doubling) and, assuming the error behaves as C·h^p, Richardson's estimate of the fine result's
error is ε = (A_coarse − A_fine)/(r^p − 1). The order assumed is p = 1: a uniform mesh of a
body with sharp edges converges as O(h) (edge singularities; measured, see the notes of the
project on Capytaine); smooth bodies converge faster (a sphere at O(h²)), for which p = 1
overstates the error — conservative. The uncertainty is Roache's grid convergence index for a
two-grid study, U = F_s·|A_coarse − A_fine|/(r^p − 1) with F_s = 3 (Roache 1998, "Verification
and Validation in Computational Science and Engineering", §5.6; ~95 % coverage), entry by entry.
It is a 95 % half-width: the Monte-Carlo maneuvers draw each entry A_ij (i ≤ j, A_ji = A_ij)
from a normal of standard deviation U_ij/1.96.

Entries that are zero for the exact body (the couplings a symmetric body cannot have) carry
only BEM noise, ~1e-6 of the diagonal, which does not converge: their U is no bound of it.

The signed difference D = A_fine − A_coarse is kept as well, so that the uncertainty can be
moved with the matrix to another reference point (D moves as M_A does, Fossen 2021, Eq. 3.42).
"""

from __future__ import annotations

import math

import numpy as np

from ._bem import move_added_mass

CONVERGENCE_ORDER = 1.0  # p assumed for panel BEM on bodies with edges (O(h))
SAFETY_FACTOR = 3.0  # Roache's F_s for a two-grid study
COVERAGE_Z = 1.96  # the 95 % half-width over the standard deviation of a normal
METHOD = (
    "panel-doubling check: GCI U = Fs·|A(N/2) − A(N)|/(r^p − 1), Fs = 3, p = 1, "
    "r = √(N/N_coarse) (Roache 1998 §5.6); a 95 % half-width per entry"
)


def coarse_panels(panels: int) -> int:
    """Panel target of the coarse solve of the check: N/2, at least the remesher's 100."""
    return max(100, panels // 2)


def panel_doubling_uncertainty(
    fine: np.ndarray,
    coarse: np.ndarray,
    panels_fine: int,
    panels_coarse: int,
    order: float = CONVERGENCE_ORDER,
    safety_factor: float = SAFETY_FACTOR,
) -> dict:
    """The ``uncertainty`` record of ``added_mass.json`` from the two solves.

    Parameters
    ----------
    fine, coarse : (6, 6) M_A [SI] on the N-panel and the ~N/2-panel mesh, same point.
    panels_fine, panels_coarse : their actual panel counts (N_fine > N_coarse).
    order : convergence order p assumed.
    safety_factor : F_s of the grid convergence index.

    Returns
    -------
    ``{"matrix": U (6, 6) 95 % half-widths [SI], "difference": A_fine − A_coarse [SI],
    "panels": [N_coarse, N_fine], "refinement_ratio": r, "order": p, "safety_factor": F_s,
    "method": …}``.
    """
    if not panels_fine > panels_coarse > 0:
        raise ValueError(
            f"panel-doubling check: the fine mesh ({panels_fine} panels) must have more panels "
            f"than the coarse one ({panels_coarse}); raise --panels"
        )
    r = math.sqrt(panels_fine / panels_coarse)
    difference = np.asarray(fine, dtype=float) - np.asarray(coarse, dtype=float)
    record = {
        "difference": difference.tolist(),
        "panels": [int(panels_coarse), int(panels_fine)],
        "refinement_ratio": r,
        "order": float(order),
        "safety_factor": float(safety_factor),
        "method": METHOD,
    }
    return {"matrix": uncertainty_of(record).tolist()} | record


def uncertainty_of(record: dict) -> np.ndarray:
    """U (6, 6) [SI] of an ``uncertainty`` record, from its signed difference."""
    r, p = float(record["refinement_ratio"]), float(record["order"])
    d = np.asarray(record["difference"], dtype=float)
    return float(record["safety_factor"]) * np.abs(d) / (r**p - 1.0)


def moved_uncertainty(record: dict, from_point_m, to_point_m) -> dict:
    """The ``uncertainty`` record for the matrix moved from one reference point to another."""
    d = move_added_mass(np.asarray(record["difference"], dtype=float), from_point_m, to_point_m)
    out = dict(record) | {"difference": d.tolist()}
    return out | {"matrix": uncertainty_of(out).tolist()}
