"""6x6 added mass by BEM (Capytaine 3.0) in unbounded fluid, with its checks and moves.

Calls as measured with Capytaine 3.0.0 (docs/geometry-and-added-mass.md, "Added mass"; the
sphere and Lamb's prolate spheroid in tests/addedmass check them): no free surface
(``free_surface=np.inf``), infinite frequency, the *direct* boundary integral method, one LU
factorisation for the six rigid-body modes, the vehicle's fluid density. The mesh must be one fused, closed surface:
overlapping member meshes give negative added mass or NaN Green-function errors.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rovhydro.spec import move_mass_matrix, vector3

SYMMETRY_TOLERANCE = 1e-2  # ‖A − Aᵀ‖/‖A‖ accepted before symmetrising
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class AddedMass:
    """A 6x6 added-mass matrix [SI] about ``reference_point_m`` (body frame, FRD)."""

    matrix: np.ndarray
    reference_point_m: tuple[float, float, float]
    rho: float
    panels: int
    asymmetry: float = 0.0
    notes: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {
            "matrix": np.asarray(self.matrix).tolist(),
            "reference_point_m": [float(v) for v in self.reference_point_m],
            "rho": float(self.rho),
            "panels": int(self.panels),
            "order": list(DOF_NAMES),
            "asymmetry": float(self.asymmetry),
            **self.notes,
        }

    def moved_to(self, point_m) -> AddedMass:
        """The same added mass about another point (Fossen 2021, Eq. 3.42)."""
        matrix = move_added_mass(self.matrix, self.reference_point_m, point_m)
        return AddedMass(
            matrix,
            vector3(point_m),
            self.rho,
            self.panels,
            self.asymmetry,
            dict(self.notes),
        )


def move_added_mass(matrix: np.ndarray, from_point_m, to_point_m) -> np.ndarray:
    """M_A(o) = Hᵀ(r) M_A(c) H(r), r = c − o: from point c to point o [m] (Fossen Eq. 3.42)."""
    r = np.asarray(from_point_m, dtype=float) - np.asarray(to_point_m, dtype=float)
    return move_mass_matrix(np.asarray(matrix, dtype=float), r)


def symmetrised(matrix: np.ndarray) -> tuple[np.ndarray, float]:
    """(½(A + Aᵀ), ‖A − Aᵀ‖/‖A‖) after checking the asymmetry and positive definiteness.

    Raises ValueError when ‖A − Aᵀ‖/‖A‖ ≥ 1e-2 (a mesh problem: refine it, or fuse members
    that overlap) or when the symmetric matrix is not positive definite.
    """
    a = np.asarray(matrix, dtype=float)
    if not np.all(np.isfinite(a)):
        raise ValueError(
            "added mass: the BEM matrix has NaN/inf entries; fuse overlapping "
            "members into one surface and remesh"
        )
    asym = float(np.linalg.norm(a - a.T) / np.linalg.norm(a))
    if asym >= SYMMETRY_TOLERANCE:
        raise ValueError(
            f"added mass: ‖A − Aᵀ‖/‖A‖ = {asym:.3g} ≥ {SYMMETRY_TOLERANCE}: the "
            "panels are too coarse or the surface is not one closed body; raise "
            "--panels"
        )
    sym = 0.5 * (a + a.T)
    eig = np.linalg.eigvalsh(sym)
    if eig.min() <= 0:
        raise ValueError(
            f"added mass: not positive definite (smallest eigenvalue "
            f"{eig.min():.4g}); the mesh has overlapping or inverted panels"
        )
    return sym, asym


def _rigid_modes(centres: np.ndarray, normals: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Normal velocity n·(e_k) and n·(e_k × (x − c)) of the six unit rigid modes, (panels, 6)."""
    out = np.empty((len(centres), 6))
    arm = centres - point
    for k in range(3):
        e = np.eye(3)[k]
        out[:, k] = normals @ e
        out[:, 3 + k] = np.einsum("ij,ij->i", np.cross(e, arm), normals)
    return out


def added_mass_bem(
    vertices: np.ndarray,
    faces: np.ndarray,
    rho: float,
    reference_point_m=(0.0, 0.0, 0.0),
    checked: bool = True,
) -> AddedMass:
    """6x6 added mass [SI] of a closed, outward-oriented triangle surface in unbounded fluid.

    Parameters
    ----------
    vertices, faces : the fused, remeshed surface [m] (body frame)
    rho : fluid density [kg/m³]
    reference_point_m : point the moments and rotations refer to [m]
    checked : refuse an asymmetric or indefinite result (:func:`symmetrised`); ``False`` for
        the coarse solve of the panel-doubling check, which only estimates the error of the
        fine one: it is symmetrised, ½(A + Aᵀ), without those checks (NaN is still refused)

    The direct method: D φ = S ∂φ/∂n for each rigid mode, A_ij = −ρ ∫ φ_j ∂φ_i/∂n dS
    (Newman 1977, Eq. 4.137; sign as Capytaine's normals), solved with one LU factorisation.
    The result is checked (:func:`symmetrised`) before it is returned.
    """
    try:
        import capytaine as cpt
    except ImportError as err:  # pragma: no cover - dependency of the project
        raise ImportError("added mass needs capytaine: pip install capytaine") from err
    from scipy.linalg import lu_factor, lu_solve

    mesh = cpt.Mesh(vertices=np.asarray(vertices, dtype=float), faces=np.asarray(faces))
    engine = cpt.DefaultMatrixEngine()
    s, d = engine.build_matrices(
        mesh,
        mesh,
        free_surface=np.inf,
        water_depth=np.inf,
        wavenumber=0.0,
        adjoint_double_layer=False,
        diagonal_term_in_double_layer=True,
    )
    s, d = np.asarray(s), np.asarray(d)
    point = np.asarray(reference_point_m, dtype=float)
    bc = _rigid_modes(mesh.faces_centers, mesh.faces_normals, point)
    phi = lu_solve(lu_factor(d), s @ bc)
    raw = -rho * (bc * mesh.faces_areas[:, None]).T @ phi
    if checked:
        matrix, asym = symmetrised(np.real(raw))
    else:
        a = np.real(raw)
        if not np.all(np.isfinite(a)):
            symmetrised(a)  # raises the NaN message
        matrix, asym = 0.5 * (a + a.T), float(np.linalg.norm(a - a.T) / np.linalg.norm(a))
    return AddedMass(matrix, vector3(point), float(rho), int(len(faces)), asym)
