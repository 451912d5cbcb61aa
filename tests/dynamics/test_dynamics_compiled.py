"""The numba right-hand side and RK4 step against the numpy reference (issue 14, item 6)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from rovhydro.dynamics import ManeuveringModel, simulate_rk4
from rovhydro.dynamics._compiled import CompiledModel
from rovhydro.dynamics._kinematics import EulerSingularityError
from rovhydro.spec import Coefficient, load_vehicle

EXAMPLE = Path(__file__).parents[2] / "examples" / "sjtu-4500m-model.toml"


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def _states(n: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, 12)) * [5, 5, 5, 0.4, 0.4, 3, 1, 0.6, 0.3, 0.3, 0.3, 0.5]
    tau = rng.normal(size=(n, 6)) * [800, 500, 300, 60, 60, 100]
    return x, tau


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    # per component, against the size of that component over the states (a zero entry has
    # no relative error to speak of)
    scale = np.max(np.abs(b), axis=0)
    return float(np.max(np.abs(a - b) / np.where(scale > 0, scale, 1.0)))


@pytest.mark.parametrize("current", [(0.0, 0.0, 0.0), (0.3, -0.2, 0.05)])
def test_compiled_rhs_equals_numpy_within_1e_12(vehicle, current):
    coefficients = vehicle.coefficients()
    for name, value in (("Nv|r|", -40.0), ("Yur", 12.0), ("CX_c1", -0.3), ("CN_s2", 0.02)):
        coefficients.add(Coefficient(name, value))  # cross terms and the Fourier drift model
    model = ManeuveringModel.from_vehicle(vehicle, coefficients, current_ned=current)
    assert model.damping.has_fourier
    x, tau = _states(200)
    reference = model.rhs(0.0, x, tau)
    compiled = CompiledModel.of(model, (200,)).rhs(0.0, x, tau)
    assert _relative(compiled, reference) < 1e-12
    held = replace(model, free_dofs=(0, 1, 5))
    assert _relative(CompiledModel.of(held, (200,)).rhs(0.0, x, tau), held.rhs(0.0, x, tau)) < 1e-12


def test_compiled_batch_model_equals_numpy(vehicle):
    vehicles, sets = [], []
    for k in range(5):
        v = vehicle.model_copy(update={"mass_kg": 480.0 + 10 * k})
        c = v.coefficients()
        c.add(Coefficient("Xu|u|", -400.0 - 30 * k))
        vehicles.append(v)
        sets.append(c)
    batch = ManeuveringModel.from_vehicles(vehicles, sets, current_ned=(0.2, 0.0, 0.0))
    x, tau = _states(5, seed=7)
    assert _relative(CompiledModel.of(batch).rhs(0.0, x, tau), batch.rhs(0.0, x, tau)) < 1e-12


def test_compiled_trajectory_equals_the_numpy_trajectory(vehicle):
    model = ManeuveringModel.from_vehicle(vehicle, current_ned=(0.2, 0.1, 0.0))
    x0 = np.zeros(12)
    x0[6] = 0.5
    tau = [300.0, 20.0, 0.0, 0.0, 0.0, 15.0]
    numba_run = simulate_rk4(model, x0, tau, 20.0, 0.05, backend="numba")
    numpy_run = simulate_rk4(model, x0, tau, 20.0, 0.05, backend="numpy")
    assert numba_run.states.shape == numpy_run.states.shape == (401, 12)
    np.testing.assert_array_equal(numba_run.t, numpy_run.t)
    assert _relative(numba_run.states, numpy_run.states) < 1e-10  # 400 steps of round-off
    np.testing.assert_array_equal(numba_run.tau, numpy_run.tau)


def _numpy_rk4(model, x, tau, h):
    f = model.rhs
    k1 = f(0.0, x, tau)
    k2 = f(0.0, x + h / 2 * k1, tau)
    k3 = f(0.0, x + h / 2 * k2, tau)
    k4 = f(0.0, x + h * k3, tau)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def _fleet(vehicle, n, current):
    rng = np.random.default_rng(11)
    vehicles, sets = [], []
    for _ in range(n):
        v = vehicle.model_copy(update={"mass_kg": 500.0 * rng.uniform(0.9, 1.1)})
        c = v.coefficients()
        c.add(Coefficient("Nr|r|", c.value("Nr|r|") * rng.uniform(0.7, 1.3)))
        c.add(Coefficient("Nv|r|", -40.0 * rng.uniform(0.5, 1.5)))
        vehicles.append(v)
        sets.append(c)
    return ManeuveringModel.from_vehicles(vehicles, sets, current_ned=current)


@pytest.mark.parametrize("current", [(0.0, 0.0, 0.0), (0.3, -0.2, 0.05)])
def test_blocked_batch_rk4_equals_numpy_within_1e_12(vehicle, current):
    # 203 members: six full lane blocks and a padded one; states far from the trajectory
    # (large yaw angles too, where the kernel's own sin/cos must hold)
    model = _fleet(vehicle, 203, current)
    x, tau = _states(203, seed=5)
    x[:, 5] += np.linspace(-400.0, 400.0, 203)
    for m in (model, replace(model, free_dofs=(0, 1, 5))):
        compiled = CompiledModel.of(m)
        assert compiled.blocked
        new, status = compiled.rk4(x, tau, 0.05, 1)
        assert status == 0
        assert _relative(new - x, _numpy_rk4(m, x, tau, 0.05) - x) < 1e-12


def test_blocked_records_equal_numpy_steps(vehicle):
    model = _fleet(vehicle, 70, (0.2, 0.0, 0.0))
    x, tau = _states(70, seed=9)
    x[:, 3:5] *= 0.3
    records, after, status = CompiledModel.of(model).run_records(x, tau, 0.02, 3, 4)
    assert status == 0 and records.shape == (4, 70, 12)
    ref = x
    for j in range(4):
        assert _relative(records[j], ref) < 1e-12
        for _ in range(3):
            ref = _numpy_rk4(model, ref, tau, 0.02)
    assert _relative(after, ref) < 1e-12


def test_blocked_kernel_failing_member_keeps_the_per_member_status(vehicle):
    model = _fleet(vehicle, 80, (0.0, 0.0, 0.0))
    x, tau = _states(80, seed=2)
    x[:, 3:5] *= 0.3
    x[37, 7] = np.nan  # one member non-finite: status 2, the others integrate on
    compiled = CompiledModel.of(model)
    assert compiled.blocked
    new, status = compiled.rk4(x, tau, 0.01, 5)
    assert status == 2
    ref = x
    with np.errstate(invalid="ignore"):
        for _ in range(5):
            ref = _numpy_rk4(model, ref, tau, 0.01)
    ok = np.arange(80) != 37
    assert _relative(new[ok], ref[ok]) < 1e-12
    x[37, 7] = 0.0
    x[37, 4] = 1.5706  # cos θ < 1e-3: the zyx singularity is reported, not integrated over
    with pytest.raises(EulerSingularityError):
        compiled.rk4(x, tau, 0.01, 5)


def test_kernel_sin_cos_match_libm():
    from rovhydro.dynamics._compiled import sincos_array

    a = np.concatenate([np.linspace(-7.0, 7.0, 20001), np.linspace(-2000.0, 2000.0, 20001)])
    s, c = sincos_array(a)
    assert np.max(np.abs(s - np.sin(a))) < 1e-15
    assert np.max(np.abs(c - np.cos(a))) < 1e-15
    assert not np.any(np.isfinite(sincos_array(np.array([np.nan, np.inf]))[0]))
