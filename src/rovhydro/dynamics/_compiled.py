"""The compiled path: :class:`ManeuveringModel`'s parameters flattened for the numba kernels.

The kernels are made from the one definition of the equations of motion,
:mod:`rovhydro.dynamics._equations` (which numpy runs too), so the compiled and the numpy
right-hand sides have the same terms by construction; the tests compare them within 1e-12
over every coefficient family (``tests/dynamics/test_dynamics_parity.py``). numba was chosen
over JAX by measurement on this 2-core machine (``bench/simulate_batch.py``): no tracing or
dispatch cost per step, threads over the batch, no accelerator needed.

What the kernels cannot run is refused by name (:func:`missing_features`): a model whose
right-hand side is not the equations' (a subclass overriding ``rhs``, e.g. the MoorDyn
tether, advanced in Python every step) or a damping model that overrides ``force``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _equations as eq
from ._equations import HAVE_NUMBA, LANES, PARALLEL_MIN, numba_threads, sincos_array
from ._kinematics import EulerSingularityError

__all__ = [
    "HAVE_NUMBA",
    "LANES",
    "PARALLEL_MIN",
    "CompiledModel",
    "KERNEL_KINDS",
    "compile_kernels",
    "missing_features",
    "numba_threads",
    "sincos_array",
]

_OK, _SINGULAR, _NONFINITE = eq.OK, eq.SINGULAR, eq.NONFINITE
_NO_RECORDS = np.empty((0, 1, 12))


def missing_features(model) -> list[str]:
    """What of ``model`` the compiled kernels do not hold (empty: they hold all of it)."""
    from ._damping import DampingModel
    from ._model import ManeuveringModel

    missing = []
    if getattr(model, "begin_step", None) is not None:
        missing.append(
            f"tether ({type(model).__name__}.begin_step advances a MoorDyn cable every step "
            "in Python)"
        )
    elif type(model).rhs is not ManeuveringModel.rhs:
        missing.append(f"{type(model).__name__}.rhs (a right-hand side of its own)")
    if type(model.damping).force is not DampingModel.force:
        missing.append(f"{type(model.damping).__name__}.force (a damping law of its own)")
    return missing


@dataclass
class CompiledModel:
    """Per-member parameter rows of a :class:`ManeuveringModel` for the numba kernels.

    Build with :meth:`of`; ``shape`` is the batch shape of the states it integrates. Batches
    of at least ``PARALLEL_MIN`` members run in blocks of ``LANES`` in lock-step on numba's
    threads (the lane loops vectorise across the members), smaller ones member by member.
    """

    shape: tuple[int, ...]
    P: np.ndarray  # (n, rows) the parameter rows of _equations, one member per row
    dof: np.ndarray
    factors: np.ndarray
    n_beta: int
    n_alpha: int

    @classmethod
    def of(cls, model, state_shape: tuple[int, ...] = ()) -> CompiledModel:
        """Flatten ``model``'s parameters, broadcast to ``state_shape`` + its batch shape.

        Raises ``ValueError`` naming what the kernels lack (:func:`missing_features`) and
        ``RuntimeError`` without numba."""
        if not HAVE_NUMBA:
            raise RuntimeError("the compiled right-hand side needs numba: pip install numba")
        missing = missing_features(model)
        if missing:
            raise ValueError(
                f"backend = 'numba': the compiled kernels do not hold {'; '.join(missing)}, so "
                "this model runs on numpy: use backend='numpy' (or 'auto', which chooses it)"
            )
        shape = np.broadcast_shapes(tuple(state_shape), model.batch_shape)
        rows = np.moveaxis(model._rows, 0, -1)
        P = np.broadcast_to(rows, shape + rows.shape[-1:]).reshape(-1, rows.shape[-1])
        d = model.damping
        return cls(
            shape,
            np.array(P, order="C"),  # a writable copy: one numba signature (see _flat)
            np.ascontiguousarray(d.dof, dtype=np.int64),
            np.ascontiguousarray(d.factor_index, dtype=np.int64),
            int(d.fourier.shape[-1]),
            int(d.fourier_alpha.shape[-1]),
        )

    @property
    def n(self) -> int:
        return self.P.shape[0]

    @property
    def blocked(self) -> bool:
        """Whether whole RK4 steps run in blocks of LANES members on numba's threads."""
        return self.n >= PARALLEL_MIN

    def _flat(self, x: np.ndarray, tail: int) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape == (self.n, tail) and x.flags.c_contiguous and x.flags.writeable:
            return x
        # always a writable C array: numba compiles a kernel once per read-only flag of its
        # arguments (a broadcast view is read-only), and each compile costs ~15 s
        return np.array(np.broadcast_to(x, self.shape + (tail,)).reshape(self.n, tail), order="C")

    def _raise(self, t: float, X: np.ndarray) -> None:
        from ._kinematics import check_pitch

        check_pitch(X[:, 4], t)
        raise EulerSingularityError(  # a stage crossed ±90° (the state itself did not)
            f"pitch angle theta crossed ±90° inside the RK4 steps from t = {t:.4g} s, where "
            "zyx Euler angles are singular: the vehicle pitches over in this maneuver; check "
            "the CB/CG and the pitch damping, or simulate the horizontal plane (drop "
            "--six-dof)"
        )

    def rhs(self, t: float, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """ẋ (…, 12), as :meth:`ManeuveringModel.rhs`."""
        X, TAU = self._flat(x, 12), self._flat(tau, 6)
        out = np.empty((self.n, 12))
        kernel = eq.rhs_parallel if self.n >= PARALLEL_MIN else eq.rhs_serial
        if kernel(X, TAU, out, self.P, self.dof, self.factors, self.n_beta, self.n_alpha):
            self._raise(t, X)
        return out.reshape(self.shape + (12,))

    def _kernel(self):
        return eq.rk4_blocks if self.n >= PARALLEL_MIN else eq.rk4_serial

    def step_in_place(self, X: np.ndarray, TAU: np.ndarray, h: float, n_steps: int = 1) -> int:
        """``n_steps`` RK4 steps of X (n, 12), C-contiguous, in place with TAU (n, 6) held;
        the status code (0 ok, 1 a stage crossed the pitch singularity, 2 non-finite). The
        lean path of a controller loop: no checks, no allocation."""
        return self._kernel()(
            X, TAU, _NO_RECORDS, self.P, h, n_steps, 1, self.dof, self.factors, self.n_beta,
            self.n_alpha,
        )  # fmt: skip

    def rk4(
        self, x: np.ndarray, tau: np.ndarray, h: float, n_steps: int = 1, t: float = 0.0
    ) -> tuple[np.ndarray, int]:
        """``n_steps`` RK4 steps of length h [s] with the load τ held; returns (x, status)
        where status 2 marks a non-finite state (x then holds the members' last values)."""
        X, TAU = self._flat(x, 12).copy(), self._flat(tau, 6)
        status = self.step_in_place(X, TAU, float(h), int(n_steps))
        if status == _SINGULAR:
            self._raise(t, X)
        return X.reshape(self.shape + (12,)), status

    def run_records(
        self,
        x: np.ndarray,
        tau: np.ndarray,
        h: float,
        k: int,
        m: int,
        out: np.ndarray | None = None,
        t: float = 0.0,
    ) -> tuple[np.ndarray, np.ndarray, int]:
        """m records, each followed by k RK4 steps with τ held: returns (records (m, …, 12),
        the state after the last steps, status) — status 2: a member became non-finite.
        ``out`` (m, …, 12), C-contiguous, receives the records in place when given."""
        X, TAU = self._flat(x, 12).copy(), self._flat(tau, 6)
        n = self.n
        if out is None or not out.flags.c_contiguous:
            out = np.empty((m, n, 12))
        else:
            out = out.reshape(m, n, 12)
        status = self._kernel()(
            X, TAU, out, self.P, float(h), int(k), int(m), self.dof, self.factors, self.n_beta,
            self.n_alpha,
        )  # fmt: skip
        if status == _SINGULAR:
            self._raise(t, X)
        return out.reshape((m,) + self.shape + (12,)), X.reshape(self.shape + (12,)), status


KERNEL_KINDS = ("serial", "blocked")  # one member; PARALLEL_MIN members on numba's threads


def compile_kernels(model, kinds: tuple[str, ...] = KERNEL_KINDS) -> list[str]:
    """Compile every numba kernel rovhydro calls, for ``model``'s signatures, into numba's
    on-disk cache (``cache=True``), so later processes load them instead of compiling.

    The kernels are compiled per argument signature (~15–60 s each on one core); a process
    that finds them cached loads them in well under a second. Runs the real entry points of
    :class:`CompiledModel` — the right-hand side and the RK4 records, one member (``serial``)
    and :data:`PARALLEL_MIN` members (``blocked``: blocks of :data:`LANES` on numba's threads)
    — so the signatures are those of a simulation. ``kinds``: which of the two (each may be
    compiled in its own process: they share no signature). Returns the kernels run."""
    unknown = set(kinds) - set(KERNEL_KINDS)
    if unknown:
        raise ValueError(f"kinds {sorted(unknown)}: give some of {', '.join(KERNEL_KINDS)}")
    run = []
    for kind in kinds:
        compiled = CompiledModel.of(model, () if kind == "serial" else (PARALLEL_MIN,))
        x = np.zeros(compiled.shape + (12,))
        tau = np.zeros(compiled.shape + (6,))
        compiled.rhs(0.0, x, tau)
        compiled.run_records(x, tau, 0.01, 1, 2)
        compiled.step_in_place(compiled._flat(x, 12).copy(), compiled._flat(tau, 6), 0.01)
        label = "blocked" if compiled.blocked else "serial"  # what was compiled, as run
        run += [f"rhs ({label})", f"rk4 ({label})"]
    sincos_array(np.zeros(2))
    return run
