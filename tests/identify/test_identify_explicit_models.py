"""The explicit models of ``identify --model`` (library, not CLI): fits of known forces.

Synthetic surge runs X(u) = Xu|u|·u|u| + Xuu·u² with chosen values; the fits must return
them (an exact model, so to rounding), and the skipping rules must follow the rows present.
"""

import numpy as np
import pytest

from rovhydro.identify import ForceTable, axis_fit, fit_model, own_axis_speeds

XUU_ABS, XUU = -160.0, 12.0  # Xu|u| [kg/m], Xuu [kg/m]


def _surge_table(speeds) -> ForceTable:
    u = np.asarray(speeds, dtype=float)
    nu = np.zeros((u.size, 6))
    nu[:, 0] = u
    forces = np.full((u.size, 6), np.nan)
    forces[:, 0] = XUU_ABS * u * np.abs(u) + XUU * u**2
    return ForceTable(nu=nu, forces=forces, source="experiment", rho=998.0)


def test_asymmetric_fit_returns_the_chosen_pair_and_skips_axes_without_runs():
    table = _surge_table([-1.0, -0.5, 0.5, 1.0, 1.5])
    fits, skipped = fit_model(table, "asymmetric")
    assert len(fits) == 1
    values = {c.name: c.value for c in fits[0].coefficients}
    assert values["Xu|u|"] == pytest.approx(XUU_ABS, rel=1e-9)
    assert values["Xuu"] == pytest.approx(XUU, abs=1e-6)
    assert [s.split(" ")[0] for s in skipped] == ["Y", "Z"]  # no sway or heave rows
    # the vehicle policy fits the same pair from the same rows
    policy = {c.name: c.value for c in axis_fit(table, "u").coefficients}
    assert policy == pytest.approx(values)


def test_one_direction_is_refused_for_asymmetric_when_the_axis_is_named():
    table = _surge_table([0.5, 1.0, 1.5])
    np.testing.assert_array_equal(own_axis_speeds(table, "u"), [0.5, 1.0, 1.5])
    with pytest.raises(ValueError, match=r"--axes u: cannot fit asymmetric: X \(3 pure-u rows"):
        fit_model(table, "asymmetric", axes=["u"])
    with pytest.raises(ValueError, match=r"no axis has enough.*one direction only"):
        fit_model(table, "asymmetric")


def test_unknown_names_are_refused_naming_the_option():
    table = _surge_table([-1.0, 1.0])
    with pytest.raises(ValueError, match=r"--axes: 'x' is not one of u v w p q r"):
        fit_model(table, "axis", axes=["x"])
    with pytest.raises(ValueError, match=r"--model regressors: give the names"):
        fit_model(table, "regressors")
    with pytest.raises(ValueError, match=r"--model splines: use one of"):
        fit_model(table, "splines")
