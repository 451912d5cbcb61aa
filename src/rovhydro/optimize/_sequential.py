"""Sequential surrogate-based minimisation over a bounded, constrained design space.

The "sequential optimization" seed 002's conclusion names as future work: a space-filling
Latin-hypercube start, then one evaluation at a time where a Gaussian-process model of the
results has the largest expected improvement (efficient global optimisation, Jones, Schonlau &
Welch 1998). Constraints are checked on every candidate before the objective is called, so
infeasible points are never evaluated and never reported; every finished evaluation goes to an
:class:`~rovhydro.optimize.EvaluationJournal`, so a re-run after an interruption reuses them.

The objective is any ``objective(params: dict[str, float]) -> float`` (e.g. X-drag [N] from a
CFD campaign); a non-finite return value marks a failed evaluation: kept in the journal, never
the optimum, and given the worst successful value in the surrogate so that the search steers
away from where the objective fails.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ._gp import GaussianProcess, expected_improvement, fit_gaussian_process
from ._journal import EvaluationJournal, parameter_key
from ._space import DesignSpace

Objective = Callable[[dict[str, float]], float]
INITIAL, SURROGATE = "initial", "surrogate"
# unit-cube distance below which a candidate repeats an evaluation: 0.1 % of each range (e.g.
# 0.03° of a 0–30° chamfer, 0.3 mm of a 0–332 mm arc), finer than any geometry is built to.
# At 1e-6 the ROV-1000 head study (2026-12-24) spent 2 of its 10 CFD evaluations on points
# 4e-5 from its optimum on the bounds' corner (drag equal to 1e-5)
_DUPLICATE = 1e-3
_MAX_FEASIBILITY_CHECKS = 4096


@dataclass(frozen=True)
class Evaluation:
    """One finished evaluation; ``value`` is None when the objective returned a non-finite value,
    ``reused`` is True when it came from the journal (no objective call in this run)."""

    index: int
    params: dict[str, float]
    value: float | None
    phase: str
    reused: bool = False


@dataclass(frozen=True)
class OptimizationResult:
    """History and optimum of :func:`minimize_sequential`.

    ``best`` is the feasible evaluation with the lowest value; ``surrogate`` the GP fitted to the
    evaluations (None with fewer than two successful ones); ``n_calls`` the objective calls made by
    this run and ``n_reused`` the evaluations taken from the journal; ``n_stale`` the journal's
    entries left unused because they were made for another objective (another fingerprint).
    """

    space: DesignSpace
    evaluations: tuple[Evaluation, ...]
    best: Evaluation
    surrogate: GaussianProcess | None
    n_calls: int
    n_reused: int
    journal: Path | None = None
    n_stale: int = 0
    stop_reason: str | None = None  # why it stopped before the budget (None: budget spent)

    @property
    def best_params(self) -> dict[str, float]:
        return dict(self.best.params)

    @property
    def best_value(self) -> float:
        assert self.best.value is not None
        return self.best.value

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: optimum, counts, bounds and every evaluation."""
        return {
            "best_params": self.best_params,
            "best_value": self.best_value,
            "n_evaluations": len(self.evaluations),
            "n_calls": self.n_calls,
            "n_reused": self.n_reused,
            "n_stale": self.n_stale,
            "stop_reason": self.stop_reason,
            "parameters": [
                {"name": p.name, "lower": p.lower, "upper": p.upper} for p in self.space.parameters
            ],
            "constraints": [
                {"name": c.name, "lower": c.lower, "upper": c.upper} for c in self.space.constraints
            ],
            "journal": None if self.journal is None else str(self.journal),
            "evaluations": [
                {
                    "index": e.index,
                    "params": e.params,
                    "value": e.value,
                    "phase": e.phase,
                    "reused": e.reused,
                }
                for e in self.evaluations
            ],
        }


def _value(e: Evaluation) -> float:
    """The objective of a feasible evaluation (``inf`` for a failed one)."""
    return math.inf if e.value is None else e.value


def minimize_sequential(
    objective: Objective,
    space: DesignSpace,
    budget: int = 30,
    *,
    n_initial: int | None = None,
    folder: str | Path | None = None,
    seed: int = 0,
    xi: float = 0.0,
    progress: Callable[[Evaluation], None] | None = None,
    fingerprint: str | None = None,
    ei_stop: float | None = None,
) -> OptimizationResult:
    """Minimise ``objective`` over ``space`` with at most ``budget`` evaluations.

    Parameters
    ----------
    objective : ``objective(params) -> value``; params maps every parameter name to a value
        [unit of the parameter]; value [any unit, e.g. N].
    space : bounds and constraints; constraints are evaluated before every objective call.
    budget : total number of evaluations, journal entries included.
    n_initial : Latin-hypercube points before the surrogate takes over (default
        max(4, 2d + 2), at most ``budget``).
    folder : where the journal ``evaluations.jsonl`` lives; None keeps no journal.
    seed : seeds the initial design and the candidate search (a re-run repeats itself).
    xi : expected-improvement margin in standard deviations of the observed values [-];
        0 (plain EI) converges best, a positive margin explores more.
    progress : called with each :class:`Evaluation` as it finishes (e.g. a progress bar).
    fingerprint : what the objective is (e.g. a hash of the vehicle and the CFD settings),
        written into every journal entry; entries with another fingerprint (or none) are not
        reused — a journal is a cache of *this* objective, and the vehicle or settings may have
        changed between two runs into one folder (counted in ``n_stale``). None: every entry
        of the journal is taken as this objective's.
    ei_stop : stop before the budget when the surrogate's best candidate expects to improve
        on the best value by less than this fraction of it, |EI| < ei_stop · |best| [-] (e.g.
        0.001: a next evaluation is expected to gain under 0.1 %; Jones et al. 1998 stop EGO
        on EI below 1 % of the current best); None: spend the budget. The reason is the
        result's ``stop_reason``.

    Returns
    -------
    OptimizationResult; the journal's feasible entries inside the bounds come first in its
    history (``reused`` True), then the new evaluations in the order they were made.
    """
    if int(budget) != budget or budget < 1:
        raise ValueError(f"budget: must be a positive integer, got {budget!r}")
    if ei_stop is not None and not (math.isfinite(ei_stop) and ei_stop > 0):
        raise ValueError(
            f"ei_stop (--ei-stop): give a positive fraction (e.g. 0.001), got {ei_stop!r}"
        )
    d = space.dimension
    n_initial = min(budget, max(4, 2 * d + 2) if n_initial is None else int(n_initial))
    if n_initial < 1:
        raise ValueError(f"n_initial: must be ≥ 1, got {n_initial}")
    journal = EvaluationJournal(folder) if folder is not None else None
    history, n_stale = _from_journal(journal, space, fingerprint)
    seen = {parameter_key(e.params, space.names) for e in history}
    n_reused, n_calls = len(history), 0

    def evaluate(params: dict[str, float], phase: str) -> None:
        nonlocal n_calls
        start = time.perf_counter()
        raw = float(objective(dict(params)))
        n_calls += 1
        value = raw if math.isfinite(raw) else None
        evaluation = Evaluation(index=len(history), params=params, value=value, phase=phase)
        if journal is not None:
            journal.append(
                {
                    "index": evaluation.index,
                    "params": params,
                    "value": value,
                    "phase": phase,
                    "seconds": time.perf_counter() - start,
                    **({} if fingerprint is None else {"fingerprint": fingerprint}),
                }
            )
        history.append(evaluation)
        seen.add(parameter_key(params, space.names))
        if progress is not None:
            progress(evaluation)

    for params in _initial_design(space, n_initial, seed):
        if len(history) >= budget:
            break
        if parameter_key(params, space.names) not in seen:
            evaluate(params, INITIAL)
    stop_reason = None
    while len(history) < budget:
        ok = [e for e in history if e.value is not None]
        u_done = np.array([space.to_unit(e.params) for e in history])
        rng = np.random.default_rng([seed, len(history)])
        if len(ok) < 2:
            candidate = _first_feasible(space, rng.random((256, d)), u_done)
        else:
            gp = _surrogate(space, history, seed)
            best = min(ok, key=_value)
            candidate, ei = _propose(
                space, gp, u_done, space.to_unit(best.params), _value(best), rng, xi
            )
            if candidate is not None and ei_stop is not None and ei < ei_stop * abs(_value(best)):
                stop_reason = (
                    f"expected improvement {ei:.3g} below {ei_stop:g} of the best value "
                    f"{_value(best):.6g} after {len(history)} evaluations"
                )
                break
        if candidate is None:
            stop_reason = "no feasible candidate that repeats no evaluation"
            break
        evaluate(space.from_unit(candidate), SURROGATE)
    return _result(space, history, n_calls, n_reused, journal, seed, n_stale, stop_reason)


def _from_journal(
    journal: EvaluationJournal | None, space: DesignSpace, fingerprint: str | None = None
) -> tuple[list[Evaluation], int]:
    """The journal's entries that belong to ``space`` (all names, inside bounds, feasible)
    and, with a ``fingerprint``, to this objective; and the count left out for another one."""
    if journal is None:
        return [], 0
    history: list[Evaluation] = []
    keys = set()
    stale = 0
    for record in journal.records:
        if fingerprint is not None and record.get("fingerprint") != fingerprint:
            stale += 1
            continue
        params = record["params"]
        if not all(n in params for n in space.names):
            continue
        params = {n: float(params[n]) for n in space.names}
        key = parameter_key(params, space.names)
        if key in keys or not space.is_feasible(params):
            continue
        keys.add(key)
        value = record.get("value")
        history.append(
            Evaluation(
                index=len(history),
                params=params,
                value=None if value is None else float(value),
                phase=str(record.get("phase", INITIAL)),
                reused=True,
            )
        )
    return history, stale


def _initial_design(space: DesignSpace, n: int, seed: int) -> Iterator[dict[str, float]]:
    """Feasible points of successive Latin-hypercube samples of size ``n``, in order."""
    from scipy.stats import qmc

    sampler = qmc.LatinHypercube(d=space.dimension, seed=seed)
    found = checked = 0
    while found < n and checked < _MAX_FEASIBILITY_CHECKS:
        for u in sampler.random(n):
            checked += 1
            params = space.from_unit(u)
            if space.is_feasible(params):
                found += 1
                yield params
                if found == n:
                    return
    if found == 0:
        raise ValueError(
            f"constraints: no feasible point among {checked} samples of the "
            "bounds; relax the limits or widen the parameter bounds"
        )


def _propose(
    space: DesignSpace,
    gp: GaussianProcess,
    u_done: np.ndarray,
    u_best: np.ndarray,
    best: float,
    rng: np.random.Generator,
    xi: float,
) -> tuple[np.ndarray | None, float]:
    """The feasible unit-cube point of largest expected improvement, and its expected
    improvement (None, 0 when every candidate is infeasible or a repeat).

    EI is ranked over 1024 uniform points and 512 around the best point ``u_best``; the first
    feasible, non-repeated one in that order is refined by bounded truncated Newton. A
    refinement that leaves the feasible set is pulled back along the segment from the start to
    the last feasible point (bisection), where a constrained optimum on a limit lies.
    """
    from scipy.optimize import minimize

    d = space.dimension
    near = u_best + np.repeat([[0.05], [0.01]], 256, axis=0) * rng.standard_normal((512, d))
    pool = np.vstack([rng.random((1024, d)), np.clip(near, 0.0, 1.0)])
    margin = xi * gp.y_scale

    def neg_ei(u: np.ndarray) -> float:
        mean, std = gp.predict(u[None, :])
        return -float(expected_improvement(mean, std, best, margin)[0])

    mean, std = gp.predict(pool)
    order = np.argsort(-expected_improvement(mean, std, best, margin), kind="stable")
    start = _first_feasible(space, pool[order], u_done)
    if start is None:
        return None, 0.0
    local = minimize(neg_ei, start, method="TNC", bounds=[(0.0, 1.0)] * d, options={"maxfun": 100})
    refined = _pulled_back(space, start, np.clip(local.x, 0.0, 1.0))
    ei_refined, ei_start = -neg_ei(refined), -neg_ei(start)
    if ei_refined > ei_start and _acceptable(space, refined, u_done):
        return refined, ei_refined
    return start, ei_start


def _pulled_back(space: DesignSpace, inside: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The feasible point nearest ``target`` on the segment from the feasible ``inside``."""
    if space.is_feasible(space.from_unit(target)):
        return target
    lo, hi = 0.0, 1.0
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        if space.is_feasible(space.from_unit(inside + mid * (target - inside))):
            lo = mid
        else:
            hi = mid
    return inside + lo * (target - inside)


def _first_feasible(
    space: DesignSpace, candidates: np.ndarray, u_done: np.ndarray
) -> np.ndarray | None:
    for u in candidates:
        if _acceptable(space, u, u_done):
            return u
    return None


def _acceptable(space: DesignSpace, u: np.ndarray, u_done: np.ndarray) -> bool:
    """Not a repeat of a finished evaluation, and feasible (checked in that order: cheap first)."""
    if u_done.size and np.min(np.linalg.norm(u_done - u, axis=1)) < _DUPLICATE:
        return False
    return space.is_feasible(space.from_unit(u))


def _surrogate(space: DesignSpace, history: list[Evaluation], seed: int) -> GaussianProcess:
    """GP of all evaluations; a failed one counts as the worst successful value, so the
    surrogate steers away from where the objective fails."""
    worst = max(e.value for e in history if e.value is not None)
    return fit_gaussian_process(
        np.array([space.to_unit(e.params) for e in history]),
        np.array([worst if e.value is None else e.value for e in history]),
        seed=seed,
    )


def _result(
    space, history, n_calls, n_reused, journal, seed, n_stale=0, stop_reason=None
) -> OptimizationResult:
    ok = [e for e in history if e.value is not None]
    if not ok:
        raise ValueError(
            f"objective: all {len(history)} evaluations returned a non-finite "
            "value; check the objective (e.g. the CFD runs' logs)"
        )
    surrogate = _surrogate(space, history, seed) if len(ok) >= 2 else None
    return OptimizationResult(
        space=space,
        evaluations=tuple(history),
        best=min(ok, key=lambda e: e.value),
        surrogate=surrogate,
        n_calls=n_calls,
        n_reused=n_reused,
        journal=None if journal is None else journal.path,
        n_stale=n_stale,
        stop_reason=stop_reason,
    )
