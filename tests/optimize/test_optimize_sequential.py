"""Sequential GP/expected-improvement optimizer: known optima, constraints, resumption."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import minimize

from rovhydro.optimize import (
    JOURNAL_NAME,
    Constraint,
    DesignSpace,
    Parameter,
    fit_gaussian_process,
    minimize_sequential,
)


class Counted:
    """Wrap an objective; count calls; optionally raise after ``stop_after`` calls."""

    def __init__(self, function, stop_after=None, check=None):
        self.function, self.stop_after, self.check, self.calls = function, stop_after, check, []

    def __call__(self, params):
        if self.stop_after is not None and len(self.calls) >= self.stop_after:
            raise KeyboardInterrupt("interrupted by the test")
        if self.check is not None:
            self.check(params)
        self.calls.append(dict(params))
        return self.function(params)


def shifted_quadratic(p):
    return (p["a"] - 0.7) ** 2 + 2.0 * (p["b"] + 1.1) ** 2 + 3.0


def branin(p):
    x1, x2 = p["x1"], p["x2"]
    b, c, t = 5.1 / (4 * np.pi**2), 5 / np.pi, 1 / (8 * np.pi)
    return (x2 - b * x1**2 + c * x1 - 6) ** 2 + 10 * (1 - t) * np.cos(x1) + 10


SQUARE = DesignSpace([Parameter("a", -2.0, 2.0), Parameter("b", -2.0, 2.0)])


def test_shifted_quadratic_optimum_within_30_evaluations():
    objective, seen = Counted(shifted_quadratic), []
    result = minimize_sequential(objective, SQUARE, budget=30, seed=1, progress=seen.append)
    assert len(objective.calls) == result.n_calls == len(result.evaluations) == len(seen) <= 30
    assert result.best_params["a"] == pytest.approx(0.7, abs=0.02)
    assert result.best_params["b"] == pytest.approx(-1.1, abs=0.02)
    assert result.best_value == pytest.approx(3.0, abs=1e-3)


def test_branin_global_minimum_within_30_evaluations():
    space = DesignSpace([Parameter("x1", -5.0, 10.0), Parameter("x2", 0.0, 15.0)])
    result = minimize_sequential(branin, space, budget=30, seed=0)
    assert len(result.evaluations) <= 30
    assert result.best_value < 0.397887 + 0.02  # Branin's global minimum 0.397887


# a block-head-like case: chamfer angle and arc length, drag bowl at (27.5°, 290 mm), with
# a buoyancy-volume loss limit that excludes that optimum and an (inactive) CB-shift limit
BLOCK = DesignSpace(
    [Parameter("chamfer_deg", 0.0, 30.0), Parameter("arc_mm", 100.0, 330.0)],
    [
        Constraint(
            "buoyancy_volume_loss",
            lambda p: 1e-3 * p["chamfer_deg"] + 1e-4 * p["arc_mm"],
            upper=0.045,
        ),
        Constraint("cb_shift_m", lambda p: 2e-4 * p["arc_mm"], upper=0.07),
    ],
)


def block_drag(p):
    return 100.0 + 0.05 * (p["chamfer_deg"] - 27.5) ** 2 + 1e-3 * (p["arc_mm"] - 290.0) ** 2


def test_constrained_optimum_is_feasible_and_no_infeasible_point_is_evaluated():
    assert not BLOCK.is_feasible({"chamfer_deg": 27.5, "arc_mm": 290.0})

    def must_be_feasible(params):
        assert BLOCK.is_feasible(params), BLOCK.violations(params)

    objective = Counted(block_drag, check=must_be_feasible)
    result = minimize_sequential(objective, BLOCK, budget=25, seed=0)
    assert BLOCK.is_feasible(result.best_params)
    reference = minimize(
        lambda v: block_drag({"chamfer_deg": v[0], "arc_mm": v[1]}),
        [10.0, 150.0],
        method="SLSQP",
        bounds=[(0, 30), (100, 330)],
        constraints=[{"type": "ineq", "fun": lambda v: 0.045 - 1e-3 * v[0] - 1e-4 * v[1]}],
    )
    assert reference.success
    assert result.best_value == pytest.approx(reference.fun, abs=0.05)
    assert result.best_value > block_drag({"chamfer_deg": 27.5, "arc_mm": 290.0})


def test_no_feasible_point_is_a_clear_error():
    space = DesignSpace([Parameter("a", 0.0, 1.0)], [Constraint("c", lambda p: p["a"], lower=2)])
    with pytest.raises(ValueError, match="no feasible point"):
        minimize_sequential(lambda p: p["a"], space, budget=5)


def test_interrupted_run_resumes_from_the_journal(tmp_path):
    interrupted = Counted(block_drag, stop_after=8)
    with pytest.raises(KeyboardInterrupt):
        minimize_sequential(interrupted, BLOCK, budget=12, folder=tmp_path, seed=4)
    journal = (tmp_path / JOURNAL_NAME).read_text().splitlines()
    assert len(journal) == 8 and not list(tmp_path.glob("*.tmp"))
    done = [json.loads(line)["params"] for line in journal]
    assert done == interrupted.calls

    resumed = Counted(block_drag)
    result = minimize_sequential(resumed, BLOCK, budget=12, folder=tmp_path, seed=4)
    assert result.n_reused == 8 and result.n_calls == len(resumed.calls) == 12 - 8
    assert not any(c in done for c in resumed.calls)  # no finished evaluation repeated
    assert [e.params for e in result.evaluations[:8]] == done

    fresh = minimize_sequential(block_drag, BLOCK, budget=12, seed=4)  # same as uninterrupted
    assert [e.params for e in fresh.evaluations] == [e.params for e in result.evaluations]


def test_journal_entries_of_another_objective_are_not_reused(tmp_path):
    """A journal is a cache of one objective: entries written under another fingerprint
    (the vehicle file or the CFD settings changed between two runs into one folder) are
    left out and counted, never taken as this objective's values."""
    first = Counted(block_drag)
    minimize_sequential(first, BLOCK, budget=6, folder=tmp_path, seed=4, fingerprint="sea")
    lines = (tmp_path / JOURNAL_NAME).read_text().splitlines()
    assert [json.loads(line)["fingerprint"] for line in lines] == ["sea"] * 6

    def heavier(p):  # the same design space, another objective (denser water)
        return 1.025 * block_drag(p)

    other = Counted(heavier)
    result = minimize_sequential(
        other, BLOCK, budget=6, folder=tmp_path, seed=4, fingerprint="fresh"
    )
    assert result.n_reused == 0 and result.n_stale == 6 and len(other.calls) == 6
    assert result.to_dict()["n_stale"] == 6
    assert result.best_value == pytest.approx(1.025 * block_drag(result.best_params))

    again = Counted(block_drag)
    same = minimize_sequential(again, BLOCK, budget=6, folder=tmp_path, seed=4, fingerprint="sea")
    assert same.n_reused == 6 and same.n_stale == 6 and again.calls == []


def test_an_optimum_on_a_corner_of_the_bounds_is_not_evaluated_twice():
    """A plane falling towards a corner of the bounds (as the ROV-1000 head drag towards
    30°, 332 mm): the surrogate keeps proposing the corner, and every proposal within 0.1 %
    of the ranges of a finished evaluation is a repeat, not a new (CFD) evaluation."""
    plane = Counted(lambda p: 10.0 - p["a"] - 0.5 * p["b"])
    result = minimize_sequential(plane, SQUARE, budget=12, seed=1)
    assert result.best_params == pytest.approx({"a": 2.0, "b": 2.0}, abs=0.05)
    u = np.array([SQUARE.to_unit(c) for c in plane.calls])
    gaps = np.linalg.norm(u[:, None, :] - u[None, :, :], axis=-1)[np.triu_indices(len(u), 1)]
    assert gaps.min() >= 1e-3, gaps.min()


def test_the_expected_improvement_rule_stops_on_a_found_corner_optimum():
    """The same plane with ``ei_stop``: once the corner is found, the surrogate expects less
    than 0.1 % of the best value from any new point, and the search stops before the budget,
    saying why; with the rule off it spends every evaluation."""
    plane = Counted(lambda p: 10.0 - p["a"] - 0.5 * p["b"])
    stopped = minimize_sequential(plane, SQUARE, budget=30, seed=1, ei_stop=1e-3)
    assert stopped.best_value == pytest.approx(7.0, abs=0.05)  # 10 − 2 − 0.5·2
    assert len(stopped.evaluations) < 30
    assert stopped.stop_reason is not None and "expected improvement" in stopped.stop_reason
    assert stopped.to_dict()["stop_reason"] == stopped.stop_reason
    spent = minimize_sequential(Counted(plane.function), SQUARE, budget=30, seed=1)
    assert len(spent.evaluations) == 30 and spent.stop_reason is None
    with pytest.raises(ValueError, match="ei_stop"):
        minimize_sequential(plane.function, SQUARE, budget=3, ei_stop=0.0)


def test_journal_entries_outside_the_space_are_never_the_optimum(tmp_path):
    cheat = {"params": {"chamfer_deg": 27.5, "arc_mm": 290.0}, "value": 0.0, "phase": "initial"}
    (tmp_path / JOURNAL_NAME).write_text(json.dumps(cheat) + "\n")
    result = minimize_sequential(block_drag, BLOCK, budget=8, folder=tmp_path, seed=0)
    assert result.n_reused == 0 and result.best_value > 0.0
    assert all(BLOCK.is_feasible(e.params) for e in result.evaluations)


def test_failed_evaluations_are_recorded_and_never_the_optimum():
    space = DesignSpace([Parameter("a", 0.0, 1.0)])
    # 4 Latin-hypercube points in 1-D: one always falls in [0.75, 1], where the objective fails
    result = minimize_sequential(
        lambda p: np.nan if p["a"] > 0.75 else (p["a"] - 0.3) ** 2, space, budget=10, seed=2
    )
    failed = [e for e in result.evaluations if e.value is None]
    assert 1 <= len(failed) <= 2
    assert result.best.value is not None
    assert result.best_params["a"] == pytest.approx(0.3, abs=0.05)


def test_gaussian_process_interpolates_its_data():
    rng = np.random.default_rng(0)
    u = rng.random((15, 2))
    y = np.sin(4 * u[:, 0]) + u[:, 1] ** 2
    mean, std = fit_gaussian_process(u, y).predict(u)
    assert np.allclose(mean, y, atol=1e-2 * np.ptp(y))
    assert np.all(std < 0.05 * np.ptp(y))


def test_history_figure(tmp_path):
    from rovhydro.optimize.plots import plot_history

    result = minimize_sequential(block_drag, BLOCK, budget=8, seed=0)
    assert plot_history(result, tmp_path / "history.png").stat().st_size > 10_000
    line = DesignSpace([Parameter("a", 0.0, 1.0)])
    one_d = minimize_sequential(lambda p: (p["a"] - 0.4) ** 2, line, budget=6)
    assert plot_history(one_d, tmp_path / "history1d.png").stat().st_size > 10_000
