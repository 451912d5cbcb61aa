"""Added-mass files are checked on load (issue 18 item 2)."""

from __future__ import annotations

import json
import shutil
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

from rovhydro.spec import SpecError, SpecWarning, load_vehicle, vehicle_from_dict

EXAMPLES = Path(__file__).parents[2] / "examples"
TOML = EXAMPLES / "sjtu-4500m-model.toml"
FILE = EXAMPLES / "sjtu-4500m-model.added_mass.json"
RHO_16C = 998.9459373330415  # the file's rho: fresh water 16 °C (ITTC 7.5-02-01-03)


@pytest.fixture()
def folder(tmp_path: Path) -> Path:
    shutil.copy(TOML, tmp_path / TOML.name)
    shutil.copy(FILE, tmp_path / FILE.name)
    return tmp_path


def _edit(folder: Path, **changes) -> None:
    path = folder / FILE.name
    data = json.loads(path.read_text())
    data.update(changes)
    path.write_text(json.dumps(data))


def _load(folder: Path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SpecWarning)
        vehicle = load_vehicle(folder / TOML.name)
        matrix = vehicle.added_mass_matrix()
    return matrix, [str(w.message) for w in caught if issubclass(w.category, SpecWarning)]


def _matrix() -> np.ndarray:
    return np.array(json.loads(FILE.read_text())["matrix"])


def test_the_example_file_loads_unchanged_and_silently(folder):
    matrix, found = _load(folder)
    np.testing.assert_allclose(matrix, _matrix(), rtol=0, atol=1e-12)  # about the origin
    assert found == []


@pytest.mark.parametrize(
    ("matrix", "pattern"),
    [
        (np.eye(5).tolist(), r"must be 6x6 \(got shape \(5, 5\)\)"),
        ([[1.0] * 6] * 5 + [[1.0] * 5], r"6 rows of 6 numbers"),
        ((np.eye(6) * np.r_[np.nan, 1, 1, 1, 1, 1]).tolist(), r"NaN/inf entries at .*\[0, 0\]"),
        ("not a matrix", r"'matrix' must be 6 rows of 6 numbers"),
    ],
)
def test_malformed_matrices_are_refused_naming_the_file(folder, matrix, pattern):
    _edit(folder, matrix=matrix)
    with pytest.raises(SpecError, match=r"added_mass_file.*" + pattern):
        _load(folder)


def test_a_matrix_with_a_negative_eigenvalue_is_refused(folder):
    a = _matrix()
    w, q = np.linalg.eigh(a)
    w[0] = -137.0  # the case: one eigenvalue −137
    _edit(folder, matrix=(q @ np.diag(w) @ q.T).tolist())
    with pytest.raises(SpecError, match=r"not positive definite \(eigenvalue -137"):
        _load(folder)


def test_a_negative_diagonal_is_refused(folder):
    a = _matrix()
    a[0, 0] = -284.0
    _edit(folder, matrix=a.tolist())
    with pytest.raises(SpecError, match=r"not positive definite.*diagonal is positive"):
        _load(folder)


def test_asymmetry_beyond_five_percent_is_refused_and_a_small_one_removed(folder):
    a = _matrix()
    big = a.copy()
    big[0, 4] *= 4.0  # the coupling surge–pitch only on one side
    _edit(folder, matrix=big.tolist())
    with pytest.raises(SpecError, match=r"not symmetric"):
        _load(folder)
    small = a.copy()
    small[2, 0] += 5.0
    _edit(folder, matrix=small.tolist())
    matrix, found = _load(folder)
    assert any("asymmetric" in w for w in found)
    assert matrix[0, 2] == pytest.approx(matrix[2, 0]) == pytest.approx(a[2, 0] + 2.5)


def test_the_file_rho_is_rescaled_when_close_and_refused_when_another_fluid(folder):
    _edit(folder, rho=1025.0)  # computed for sea water; the vehicle is in fresh water 16 °C
    matrix, found = _load(folder)
    np.testing.assert_allclose(matrix, _matrix() * RHO_16C / 1025.0, rtol=1e-12)
    assert any("rescaled by 0.97458" in w for w in found)
    _edit(folder, rho=1.2)  # computed in air
    with pytest.raises(SpecError, match=r"rho = 1.2 kg/m³ but the vehicle's fluid has 998.9"):
        _load(folder)


def test_the_reference_point_is_honoured_by_the_fluid_kinetic_energy(folder):
    # Independent of Hᵀ M H: the fluid's kinetic energy ½ν_cᵀ M_A(c) ν_c for the body velocity
    # seen at c (v_c = v_o + ω × r_c, Fossen 2021 Eq. 3.29 applied to a point) must equal
    # ½ν_oᵀ M_A(o) ν_o for every motion (ν_o, ω) about the origin.
    c = np.array([0.30, -0.10, 0.25])
    a_c = _matrix()
    _edit(folder, reference_point_m=c.tolist())
    a_o, _ = _load(folder)
    rng = np.random.default_rng(3)
    for _ in range(20):
        nu_o = rng.normal(size=6)
        nu_c = np.r_[nu_o[:3] + np.cross(nu_o[3:], c), nu_o[3:]]
        assert nu_o @ a_o @ nu_o == pytest.approx(nu_c @ a_c @ nu_c, rel=1e-10)
    assert not np.allclose(a_o, a_c)  # the move did something


def test_an_added_mass_a_thousand_times_too_big_is_warned_about(folder):
    _edit(folder, matrix=(_matrix() * 1000.0).tolist())  # grams, say
    _, found = _load(folder)
    assert any("surge added mass" in w and "× the displaced mass" in w for w in found)


def test_a_truncated_file_is_refused_with_its_path(folder):
    path = folder / FILE.name
    path.write_text(path.read_text()[:200])
    with pytest.raises(SpecError, match=r"sjtu-4500m-model.added_mass.json is not valid JSON"):
        _load(folder)


def test_the_same_checks_apply_to_an_inline_matrix():
    data = tomllib.loads(TOML.read_text(encoding="utf-8"))
    data.pop("added_mass_file")
    a = _matrix()
    a[1, 1] = -594.0
    data["added_mass"] = a.tolist()
    with pytest.raises(SpecError, match=r"field '\(top level\)': added_mass: .*positive definite"):
        vehicle_from_dict(data, base_dir=EXAMPLES)


def test_one_reader_of_the_file_serves_the_vehicle_and_the_addedmass_stage(folder):
    from rovhydro import addedmass, spec

    assert addedmass.read_added_mass_file is spec.read_added_mass_file
    (folder / FILE.name).unlink()
    with pytest.raises(
        SpecError, match=r"added_mass_file.*does not exist; run `rovhydro added-mass"
    ):
        _load(folder)
    with pytest.raises(FileNotFoundError, match=r"does not exist; run `rovhydro added-mass"):
        addedmass.read_added_mass_file(folder / FILE.name)
