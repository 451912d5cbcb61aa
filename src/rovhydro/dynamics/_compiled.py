"""The right-hand side of :class:`ManeuveringModel` and its RK4 step compiled with numba.

The same equations as :meth:`ManeuveringModel.rhs` (Fossen 2021, Eqs. 6.1–6.3 and §10.3,
written out per component), which stays the reference: tests compare the two within 1e-12
relative on the same states. Chosen over JAX by measurement on this 2-core machine (see
``bench/simulate_batch.py``): numba runs one vehicle's RK4 step in a few µs without
tracing overhead and a batch in parallel over the members (``prange``), with no GPU needed.

:class:`CompiledModel` flattens the model's (broadcast) parameters into per-member arrays;
``rhs(t, x, tau)`` and ``rk4_step(x, tau, h)`` take states (…, 12) with the model's batch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._kinematics import SINGULARITY_COS_THETA, EulerSingularityError

try:  # numba is a dependency; the numpy path works without it
    import numba
    from numba import njit, prange

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    HAVE_NUMBA = False

# batches at least this large run on numba's threads (prange); smaller ones serially
PARALLEL_MIN = 64
# status codes of the kernels
_OK, _SINGULAR, _NONFINITE = 0, 1, 2


if HAVE_NUMBA:

    @njit(cache=True, inline="always", error_model="numpy")
    def _coriolis_add(M, n, w, sign, load):  # pragma: no cover - compiled
        """load += sign · C(M, n)ν with C(ν)ν = [ν2 × a1; ν1 × a1 + ν2 × a2], a = Mν."""
        for i in range(6):
            acc = 0.0
            for j in range(6):
                acc += M[i, j] * n[j]
            w[i] = acc
        a1x, a1y, a1z, a2x, a2y, a2z = w[0], w[1], w[2], w[3], w[4], w[5]
        n1x, n1y, n1z, n2x, n2y, n2z = n[0], n[1], n[2], n[3], n[4], n[5]
        load[0] += sign * (n2y * a1z - n2z * a1y)
        load[1] += sign * (n2z * a1x - n2x * a1z)
        load[2] += sign * (n2x * a1y - n2y * a1x)
        load[3] += sign * (n1y * a1z - n1z * a1y + n2y * a2z - n2z * a2y)
        load[4] += sign * (n1z * a1x - n1x * a1z + n2z * a2x - n2x * a2z)
        load[5] += sign * (n1x * a1y - n1y * a1x + n2x * a2y - n2y * a2x)

    @njit(cache=True, error_model="numpy")
    def _rhs_member(
        x, tau, out, work, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx, four, L, rho
    ):  # pragma: no cover - compiled
        """ẋ of one member into ``out`` (12,); returns a status code."""
        cphi, sphi = math.cos(x[3]), math.sin(x[3])
        cth, sth = math.cos(x[4]), math.sin(x[4])
        cpsi, spsi = math.cos(x[5]), math.sin(x[5])
        for i in range(12):
            if not math.isfinite(x[i]):
                return _NONFINITE
        if cth < SINGULARITY_COS_THETA:
            return _SINGULAR
        u, v, w, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
        r00 = cpsi * cth
        r01 = -spsi * cphi + cpsi * sth * sphi
        r02 = spsi * sphi + cpsi * cphi * sth
        r10 = spsi * cth
        r11 = cpsi * cphi + sphi * sth * spsi
        r12 = -cpsi * sphi + sth * spsi * cphi
        r20 = -sth
        r21 = cth * sphi
        r22 = cth * cphi
        out[0] = r00 * u + r01 * v + r02 * w
        out[1] = r10 * u + r11 * v + r12 * w
        out[2] = r20 * u + r21 * v + r22 * w
        yaw_rate = (sphi * q + cphi * r) / cth
        out[3] = p + yaw_rate * sth
        out[4] = cphi * q - sphi * r
        out[5] = yaw_rate
        load = work[0:6]
        nu = work[6:12]
        nur = work[12:18]
        tmp = work[18:24]
        z = work[24:37]
        # restoring −g(η), Fossen 2021 Eq. 4.6: g = [(W−B)k; m × k], k = [sθ, −cθsφ, −cθcφ]
        k0, k1, k2 = sth, -cth * sphi, -cth * cphi
        load[0] = tau[0] - WmB * k0
        load[1] = tau[1] - WmB * k1
        load[2] = tau[2] - WmB * k2
        load[3] = tau[3] - (fm[1] * k2 - fm[2] * k1)
        load[4] = tau[4] - (fm[2] * k0 - fm[0] * k2)
        load[5] = tau[5] - (fm[0] * k1 - fm[1] * k0)
        for i in range(6):
            nu[i] = x[6 + i]
            nur[i] = x[6 + i]
        if vc[0] != 0.0 or vc[1] != 0.0 or vc[2] != 0.0:
            cb0 = r00 * vc[0] + r10 * vc[1] + r20 * vc[2]  # R(Θ)ᵀ v_c
            cb1 = r01 * vc[0] + r11 * vc[1] + r21 * vc[2]
            cb2 = r02 * vc[0] + r12 * vc[1] + r22 * vc[2]
            nur[0] -= cb0
            nur[1] -= cb1
            nur[2] -= cb2
            # M_A [ω × v_c^b; 0]
            c0, c1, c2 = q * cb2 - r * cb1, r * cb0 - p * cb2, p * cb1 - q * cb0
            for i in range(6):
                load[i] -= MA[i, 0] * c0 + MA[i, 1] * c1 + MA[i, 2] * c2
            _coriolis_add(MRB, nu, tmp, -1.0, load)
            _coriolis_add(MA, nur, tmp, -1.0, load)
        else:
            _coriolis_add(Msym, nu, tmp, -1.0, load)
        # damping: Σ value · Π z[factor], z = [1, ν_r, |ν_r|]
        z[0] = 1.0
        for i in range(6):
            z[1 + i] = nur[i]
            z[7 + i] = abs(nur[i])
        for term in range(vals.shape[0]):
            prod = vals[term]
            for j in range(fidx.shape[1]):
                prod *= z[fidx[term, j]]
            load[dof[term]] += prod
        n_orders = four.shape[2]
        if n_orders > 0:  # seed 000 §2.1 large-drift model
            uu, vv = nur[0], nur[1]
            beta = math.atan2(-vv, uu)
            half = 0.5 * rho * (uu * uu + vv * vv)
            for f in range(6):
                c = 0.0
                for kk in range(n_orders):
                    c += four[f, 0, kk] * math.cos(kk * beta) + four[f, 1, kk] * math.sin(kk * beta)
                load[f] += half * L ** (2 if f < 3 else 3) * c
        for i in range(6):
            acc = 0.0
            for j in range(6):
                acc += Minv[i, j] * load[j]
            out[6 + i] = acc
        return _OK

    @njit(cache=True, parallel=True, error_model="numpy")
    def _rhs_batch(
        X, TAU, OUT, WORK, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx, four, L, rho
    ):  # noqa: E501  # pragma: no cover
        status = np.zeros(X.shape[0], dtype=np.int64)
        for b in prange(X.shape[0]):
            status[b] = _rhs_member(
                X[b], TAU[b], OUT[b], WORK[b], Minv[b], Msym[b], MRB[b], MA[b], WmB[b],
                fm[b], vc[b], vals[b], dof, fidx, four[b], L[b], rho[b],
            )  # fmt: skip
        return status

    @njit(cache=True, error_model="numpy")
    def _rk4_member(
        x, tau, h, n_steps, k, xs, work, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx, four,
        L, rho,
    ):  # fmt: skip  # pragma: no cover - compiled
        """n_steps RK4 steps of one member in place (load held); returns a status code."""
        for _ in range(n_steps):
            for stage in range(4):
                if stage == 0:
                    for i in range(12):
                        xs[i] = x[i]
                else:
                    c = h if stage == 3 else 0.5 * h
                    for i in range(12):
                        xs[i] = x[i] + c * k[stage - 1, i]
                s = _rhs_member(
                    xs, tau, k[stage], work, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof,
                    fidx, four, L, rho,
                )  # fmt: skip
                if s != _OK:
                    return s
            for i in range(12):
                x[i] += h / 6.0 * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])
                if not math.isfinite(x[i]):
                    return _NONFINITE
        return _OK

    @njit(cache=True, parallel=True, error_model="numpy")
    def _rk4_batch(
        X, TAU, h, n_steps, K, XS, WORK, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx, four,
        L, rho,
    ):  # fmt: skip  # pragma: no cover - compiled
        status = np.zeros(X.shape[0], dtype=np.int64)
        for b in prange(X.shape[0]):
            status[b] = _rk4_member(
                X[b], TAU[b], h, n_steps, K[b], XS[b], WORK[b], Minv[b], Msym[b], MRB[b],
                MA[b], WmB[b], fm[b], vc[b], vals[b], dof, fidx, four[b], L[b], rho[b],
            )  # fmt: skip
        return status

    # the same loops without threads: one vehicle or a small batch (no thread start-up)
    @njit(cache=True, parallel=False, error_model="numpy")
    def _rhs_serial(
        X, TAU, OUT, WORK, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx, four, L, rho
    ):  # noqa: E501  # pragma: no cover
        status = np.zeros(X.shape[0], dtype=np.int64)
        for b in range(X.shape[0]):
            status[b] = _rhs_member(
                X[b], TAU[b], OUT[b], WORK[b], Minv[b], Msym[b], MRB[b], MA[b], WmB[b],
                fm[b], vc[b], vals[b], dof, fidx, four[b], L[b], rho[b],
            )  # fmt: skip
        return status

    @njit(cache=True, parallel=False, error_model="numpy")
    def _rk4_serial(
        X, TAU, h, n_steps, K, XS, WORK, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx, four,
        L, rho,
    ):  # fmt: skip  # pragma: no cover - compiled
        status = np.zeros(X.shape[0], dtype=np.int64)
        for b in range(X.shape[0]):
            status[b] = _rk4_member(
                X[b], TAU[b], h, n_steps, K[b], XS[b], WORK[b], Minv[b], Msym[b], MRB[b],
                MA[b], WmB[b], fm[b], vc[b], vals[b], dof, fidx, four[b], L[b], rho[b],
            )  # fmt: skip
        return status

    @njit(cache=True, parallel=True, error_model="numpy")
    def _rk4_record(
        X, TAU, h, k, m, OUT, K, XS, WORK, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx,
        four, L, rho,
    ):  # fmt: skip  # pragma: no cover - compiled
        """m records of every member: OUT[j] = X, then k RK4 steps (load held), j < m."""
        status = np.zeros(X.shape[0], dtype=np.int64)
        for b in prange(X.shape[0]):
            for j in range(m):
                for i in range(12):
                    OUT[j, b, i] = X[b, i]
                s = _rk4_member(
                    X[b], TAU[b], h, k, K[b], XS[b], WORK[b], Minv[b], Msym[b], MRB[b],
                    MA[b], WmB[b], fm[b], vc[b], vals[b], dof, fidx, four[b], L[b], rho[b],
                )  # fmt: skip
                if s != _OK:
                    status[b] = s
                    break
        return status

    @njit(cache=True, parallel=False, error_model="numpy")
    def _rk4_record_serial(
        X, TAU, h, k, m, OUT, K, XS, WORK, Minv, Msym, MRB, MA, WmB, fm, vc, vals, dof, fidx,
        four, L, rho,
    ):  # fmt: skip  # pragma: no cover - compiled
        """m records of every member: OUT[j] = X, then k RK4 steps (load held), j < m."""
        status = np.zeros(X.shape[0], dtype=np.int64)
        for b in range(X.shape[0]):
            for j in range(m):
                for i in range(12):
                    OUT[j, b, i] = X[b, i]
                s = _rk4_member(
                    X[b], TAU[b], h, k, K[b], XS[b], WORK[b], Minv[b], Msym[b], MRB[b],
                    MA[b], WmB[b], fm[b], vc[b], vals[b], dof, fidx, four[b], L[b], rho[b],
                )  # fmt: skip
                if s != _OK:
                    status[b] = s
                    break
        return status


# ---------------------------------------------------------------------------------------
# The batch kernel: blocks of LANES members integrated in lock-step, structure of arrays
# (every quantity an array over the block's lanes, innermost), so that LLVM vectorises each
# statement across the members (SIMD). Matrices are kept as their nonzero entries only (the
# union pattern over the batch: a port/starboard-symmetric vehicle has half of them zero).
# sin/cos are the Cephes polynomials (Moshier 1989, sin.c), branch-free so they vectorise.
# When a member fails (pitch singular, non-finite) the whole call is re-run by the one-member
# kernels above, which give its status and the other members' states exactly as before.
# ---------------------------------------------------------------------------------------
LANES = 32
_FOPI = 1.27323954473516268615  # 4/π
_DP1, _DP2, _DP3 = 7.85398125648498535156e-1, 3.77489470793079817668e-8, 2.69515142907905952645e-15
_S0, _S1, _S2 = 1.58962301576546568060e-10, -2.50507477628578072866e-8, 2.75573136213857245213e-6
_S3, _S4, _S5 = -1.98412698295895385996e-4, 8.33333333332211858878e-3, -1.66666666666666307295e-1
_C0, _C1, _C2 = -1.13585365213876817300e-11, 2.08757008419747316778e-9, -2.75573141792967388112e-7
_C3, _C4, _C5 = 2.48015872888517045348e-5, -1.38888888888730564116e-3, 4.16666666666665929218e-2
_FAST = {"contract"}  # FMA contraction only: no reassociation, NaN/inf kept (checked below)
# rows (of LANES values each) of the block's work array: state, stage state, stage ẋ, RK4
# sum, load, ν_r, Mν, ω × v_c^b, damping factors z
_X, _XS, _F, _ACC, _LOAD, _NUR, _A, _C, _Z = 0, 12, 24, 36, 48, 54, 60, 66, 69
_ROWS = 82

if HAVE_NUMBA:

    @njit(cache=True, inline="always", error_model="numpy", fastmath=_FAST)
    def _sincos(x):  # pragma: no cover - compiled
        """(sin x, cos x) without branches (Cephes sin.c, octant reduction + minimax)."""
        ax = abs(x)
        y = math.floor(ax * _FOPI)
        y += y - 2.0 * math.floor(0.5 * y)  # the even octant
        j = y - 8.0 * math.floor(0.125 * y)  # 0, 2, 4, 6
        z = ((ax - y * _DP1) - y * _DP2) - y * _DP3
        zz = z * z
        ps = z + z * zz * (((((_S0 * zz + _S1) * zz + _S2) * zz + _S3) * zz + _S4) * zz + _S5)
        pc = (
            1.0
            - 0.5 * zz
            + zz * zz * (((((_C0 * zz + _C1) * zz + _C2) * zz + _C3) * zz + _C4) * zz + _C5)
        )
        swap = (j == 2.0) | (j == 6.0)
        s = pc if swap else ps
        c = ps if swap else pc
        s = -s if j >= 4.0 else s
        c = -c if (j == 2.0) | (j == 4.0) else c
        return (-s if x < 0.0 else s), c

    @njit(cache=True, error_model="numpy", fastmath=_FAST)
    def _sincos_loop(a, s, c):  # pragma: no cover - compiled
        for i in range(a.shape[0]):
            s[i], c[i] = _sincos(a[i])

    @njit(cache=True, inline="always", error_model="numpy", fastmath=_FAST)
    def _spmv_add(vals, ij, w, acc, v, sign):  # pragma: no cover - compiled
        """w[acc + i] += sign · Σ M[i, j] w[v + j] over the nonzeros (rows of LANES)."""
        for k in range(ij.shape[0]):  # unsigned offsets: no negative-index wraparound
            oa = np.uint64((acc + ij[k, 0]) * LANES)
            ov = np.uint64((v + ij[k, 1]) * LANES)
            om = np.uint64(k * LANES)
            for lane in range(np.uint64(LANES)):
                w[oa + lane] += sign * vals[om + lane] * w[ov + lane]

    @njit(cache=True, inline="always", error_model="numpy", fastmath=_FAST)
    def _coriolis_block(w, n):  # pragma: no cover - compiled
        """load −= C(ν)ν = [ν2 × a1; ν1 × a1 + ν2 × a2], a = Mν (rows _A), ν at rows n."""
        A, N, LD, L = _A * LANES, n * LANES, _LOAD * LANES, LANES
        for lane in range(LANES):
            a1x, a1y, a1z = w[A + lane], w[A + L + lane], w[A + 2 * L + lane]
            a2x, a2y, a2z = w[A + 3 * L + lane], w[A + 4 * L + lane], w[A + 5 * L + lane]
            n1x, n1y, n1z = w[N + lane], w[N + L + lane], w[N + 2 * L + lane]
            n2x, n2y, n2z = w[N + 3 * L + lane], w[N + 4 * L + lane], w[N + 5 * L + lane]
            w[LD + lane] -= n2y * a1z - n2z * a1y
            w[LD + L + lane] -= n2z * a1x - n2x * a1z
            w[LD + 2 * L + lane] -= n2x * a1y - n2y * a1x
            w[LD + 3 * L + lane] -= n1y * a1z - n1z * a1y + n2y * a2z - n2z * a2y
            w[LD + 4 * L + lane] -= n1z * a1x - n1x * a1z + n2z * a2x - n2x * a2z
            w[LD + 5 * L + lane] -= n1x * a1y - n1y * a1x + n2x * a2y - n2y * a2x

    @njit(cache=True, inline="always", error_model="numpy", fastmath=_FAST)
    def _zero_rows(w, row, count):  # pragma: no cover - compiled
        for i in range(row * LANES, (row + count) * LANES):
            w[i] = 0.0

    @njit(cache=True, error_model="numpy", fastmath=_FAST)
    def _rhs_block(w, pf, p):  # pragma: no cover - compiled
        """ẋ of one block (state at rows _XS of w) into rows _F of w; returns the number of
        lanes that are singular or have a NaN pitch (0 means all well). Every row offset in
        the lane loops is a constant, so LLVM proves them independent and vectorises. ``p``:
        the block's parameters (see :class:`_Blocks`)."""
        minv, msym, mrb, ma, mac, ij_minv, ij_sym, ij_rb, ij_a, ij_ac, vals, dof, fidx, current = p
        L = LANES
        XS, KO, LD, NR, C = _XS * L, _F * L, _LOAD * L, _NUR * L, _C * L
        bad = 0
        for lane in range(LANES):
            sphi, cphi = _sincos(w[XS + 3 * L + lane])
            sth, cth = _sincos(w[XS + 4 * L + lane])
            spsi, cpsi = _sincos(w[XS + 5 * L + lane])
            bad += 0 if cth >= SINGULARITY_COS_THETA else 1  # also NaN
            u, v, ww = w[XS + 6 * L + lane], w[XS + 7 * L + lane], w[XS + 8 * L + lane]
            p, q, r = w[XS + 9 * L + lane], w[XS + 10 * L + lane], w[XS + 11 * L + lane]
            r00 = cpsi * cth
            r01 = -spsi * cphi + cpsi * sth * sphi
            r02 = spsi * sphi + cpsi * cphi * sth
            r10 = spsi * cth
            r11 = cpsi * cphi + sphi * sth * spsi
            r12 = -cpsi * sphi + sth * spsi * cphi
            r20 = -sth
            r21 = cth * sphi
            r22 = cth * cphi
            w[KO + lane] = r00 * u + r01 * v + r02 * ww
            w[KO + L + lane] = r10 * u + r11 * v + r12 * ww
            w[KO + 2 * L + lane] = r20 * u + r21 * v + r22 * ww
            yaw_rate = (sphi * q + cphi * r) / cth
            w[KO + 3 * L + lane] = p + yaw_rate * sth
            w[KO + 4 * L + lane] = cphi * q - sphi * r
            w[KO + 5 * L + lane] = yaw_rate
            # restoring −g(η), Fossen 2021 Eq. 4.6
            k0, k1, k2 = sth, -cth * sphi, -cth * cphi
            g, m0, m1, m2 = pf[6 * L + lane], pf[7 * L + lane], pf[8 * L + lane], pf[9 * L + lane]
            w[LD + lane] = pf[lane] - g * k0
            w[LD + L + lane] = pf[L + lane] - g * k1
            w[LD + 2 * L + lane] = pf[2 * L + lane] - g * k2
            w[LD + 3 * L + lane] = pf[3 * L + lane] - (m1 * k2 - m2 * k1)
            w[LD + 4 * L + lane] = pf[4 * L + lane] - (m2 * k0 - m0 * k2)
            w[LD + 5 * L + lane] = pf[5 * L + lane] - (m0 * k1 - m1 * k0)
            vc0, vc1, vc2 = pf[10 * L + lane], pf[11 * L + lane], pf[12 * L + lane]
            cb0 = r00 * vc0 + r10 * vc1 + r20 * vc2  # R(Θ)ᵀ v_c
            cb1 = r01 * vc0 + r11 * vc1 + r21 * vc2
            cb2 = r02 * vc0 + r12 * vc1 + r22 * vc2
            w[NR + lane], w[NR + L + lane], w[NR + 2 * L + lane] = u - cb0, v - cb1, ww - cb2
            w[NR + 3 * L + lane], w[NR + 4 * L + lane], w[NR + 5 * L + lane] = p, q, r
            w[C + lane] = q * cb2 - r * cb1  # ω × v_c^b
            w[C + L + lane] = r * cb0 - p * cb2
            w[C + 2 * L + lane] = p * cb1 - q * cb0
        if current:
            _spmv_add(mac, ij_ac, w, _LOAD, _C, -1.0)  # − M_A [ω × v_c^b; 0]
            _zero_rows(w, _A, 6)
            _spmv_add(mrb, ij_rb, w, _A, _XS + 6, 1.0)
            _coriolis_block(w, _XS + 6)
            _zero_rows(w, _A, 6)
            _spmv_add(ma, ij_a, w, _A, _NUR, 1.0)
            _coriolis_block(w, _NUR)
        else:
            _zero_rows(w, _A, 6)
            _spmv_add(msym, ij_sym, w, _A, _XS + 6, 1.0)
            _coriolis_block(w, _XS + 6)
        Z = _Z * L
        for lane in range(LANES):  # z = [1, ν_r, |ν_r|]
            w[Z + lane] = 1.0
        for i in range(6):
            for lane in range(LANES):
                nr = w[NR + i * L + lane]
                w[Z + (1 + i) * L + lane] = nr
                w[Z + (7 + i) * L + lane] = abs(nr)
        width = fidx.shape[1]
        for term in range(dof.shape[0]):  # damping: Σ value · Π z[factor]
            od, ov = (_LOAD + dof[term]) * L, term * L
            if width == 2:
                od, ov = np.uint64(od), np.uint64(ov)
                o0 = np.uint64((_Z + fidx[term, 0]) * L)
                o1 = np.uint64((_Z + fidx[term, 1]) * L)
                for lane in range(np.uint64(LANES)):
                    w[od + lane] += vals[ov + lane] * w[o0 + lane] * w[o1 + lane]
            else:
                for lane in range(LANES):
                    prod = vals[ov + lane]
                    for jj in range(width):
                        prod *= w[(_Z + fidx[term, jj]) * L + lane]
                    w[od + lane] += prod
        _zero_rows(w, _F + 6, 6)
        _spmv_add(minv, ij_minv, w, _F + 6, _LOAD, 1.0)
        return bad

    @njit(cache=True, error_model="numpy", fastmath=_FAST)
    def _rk4_block(x, pf, h, k_steps, m, out, p):  # pragma: no cover - compiled
        """m records of one block x (12·LANES), in place: out[j] = x, then k_steps RK4 steps
        with the load held. Returns 1 if a member went singular or non-finite (the block
        stops there; the caller re-runs with the one-member kernel), else 0."""
        L, n12 = LANES, 12 * LANES
        w = np.zeros(_ROWS * LANES)
        X, XS, F, ACC = _X * L, _XS * L, _F * L, _ACC * L
        for i in range(n12):
            w[X + i] = x[i]
        for j in range(m):
            for i in range(n12):
                out[j, i] = w[X + i]
            for _ in range(k_steps):
                for i in range(n12):
                    w[XS + i] = w[X + i]
                bad = _rhs_block(w, pf, p)  # k1
                for i in range(n12):
                    w[ACC + i] = w[F + i]
                    w[XS + i] = w[X + i] + 0.5 * h * w[F + i]
                bad += _rhs_block(w, pf, p)  # k2
                for i in range(n12):
                    w[ACC + i] += 2.0 * w[F + i]
                    w[XS + i] = w[X + i] + 0.5 * h * w[F + i]
                bad += _rhs_block(w, pf, p)  # k3
                for i in range(n12):
                    w[ACC + i] += 2.0 * w[F + i]
                    w[XS + i] = w[X + i] + h * w[F + i]
                bad += _rhs_block(w, pf, p)  # k4
                for i in range(n12):
                    xn = w[X + i] + h / 6.0 * (w[ACC + i] + w[F + i])
                    w[X + i] = xn
                    bad += 0 if math.isfinite(xn) else 1
                if bad:
                    return 1
        for i in range(n12):
            x[i] = w[X + i]
        return 0

    @njit(cache=True, parallel=True, error_model="numpy")
    def _rk4_blocks(
        X, PF, h, k_steps, m, OUT, minv, msym, mrb, ma, mac, ij_minv, ij_sym, ij_rb, ij_a,
        ij_ac, vals, dof, fidx, current,
    ):  # fmt: skip  # pragma: no cover - compiled
        """:func:`_rk4_block` over the blocks X (nb, 12·LANES) on numba's threads; OUT
        (nb, m, 12·LANES) receives the records. Returns the failure flag per block."""
        failed = np.zeros(X.shape[0], dtype=np.int64)
        for b in prange(X.shape[0]):
            p = (
                minv[b], msym[b], mrb[b], ma[b], mac[b], ij_minv, ij_sym, ij_rb, ij_a, ij_ac,
                vals[b], dof, fidx, current[b],
            )  # fmt: skip
            failed[b] = _rk4_block(X[b], PF[b], h, k_steps, m, OUT[b], p)
        return failed


def sincos_array(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(sin a, cos a) by the kernels' own branch-free Cephes polynomials (for the tests)."""
    a = np.ascontiguousarray(a, dtype=float)
    s, c = np.empty_like(a), np.empty_like(a)
    _sincos_loop(a.ravel(), s.ravel(), c.ravel())
    return s, c


def _lanes(a: np.ndarray, nb: int) -> np.ndarray:
    """(n, …) per-member values → (nb, size·LANES) blocks (component-major, lanes last),
    the last member repeated as padding."""
    n = a.shape[0]
    pad = nb * LANES - n
    if pad:
        a = np.concatenate([a, np.repeat(a[-1:], pad, axis=0)])
    a = a.reshape(nb, LANES, -1)
    return np.ascontiguousarray(np.moveaxis(a, 1, -1)).reshape(nb, -1)


def _sparse(m: np.ndarray, nb: int, columns: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """Nonzero entries of the (n, 6, 6) matrices (union pattern over the members, columns
    below ``columns`` only): values (nb, nnz, LANES) and their indices (nnz, 2)."""
    pattern = np.any(m != 0.0, axis=0)
    pattern[:, columns:] = False
    ij = np.ascontiguousarray(np.argwhere(pattern), dtype=np.int64).reshape(-1, 2)
    return _lanes(m[:, ij[:, 0], ij[:, 1]], nb), ij


@dataclass(frozen=True)
class _Blocks:
    """The parameters in the lane-blocked layout of :func:`_rk4_blocks`."""

    nb: int
    args: tuple
    fixed: np.ndarray  # (nb, 7·LANES): W − B, first moment, current; τ is put before it

    @classmethod
    def of(cls, params: tuple) -> _Blocks:
        minv, msym, mrb, ma, wmb, fm, vc, vals, dof, fidx, four, _length, _rho = params
        nb = -(-minv.shape[0] // LANES)
        minv_b, ij_minv = _sparse(minv, nb)
        msym_b, ij_sym = _sparse(msym, nb)
        mrb_b, ij_rb = _sparse(mrb, nb)
        ma_b, ij_a = _sparse(ma, nb)
        mac_b, ij_ac = _sparse(ma, nb, columns=3)
        vc_b = _lanes(vc, nb)
        current = np.any(vc_b != 0.0, axis=1).astype(np.int64)
        if fidx.shape[1] == 0:  # terms without factors: constant loads
            fidx = np.zeros((fidx.shape[0], 1), dtype=np.int64)
        fixed = np.concatenate([wmb[:, None], fm, vc], axis=1)  # rows 6–12 of pf
        args = (
            minv_b, msym_b, mrb_b, ma_b, mac_b, ij_minv, ij_sym, ij_rb, ij_a, ij_ac,
            _lanes(vals, nb), dof, fidx, current,
        )  # fmt: skip
        return cls(nb, args, _lanes(fixed, nb))


@dataclass
class CompiledModel:
    """Per-member parameter arrays of a :class:`ManeuveringModel` for the numba kernels.

    Build with :meth:`of`; ``shape`` is the batch shape of the states it integrates.
    Batches of at least ``PARALLEL_MIN`` members without the Fourier drift model integrate
    in the lane-blocked SIMD kernel (:func:`_rk4_blocks`), the others member by member.
    """

    shape: tuple[int, ...]
    params: tuple
    _blocks: _Blocks | None = None

    @classmethod
    def of(cls, model, state_shape: tuple[int, ...] = ()) -> CompiledModel:
        """Flatten ``model``'s parameters, broadcast to ``state_shape`` + its batch shape."""
        if not HAVE_NUMBA:
            raise RuntimeError("the compiled right-hand side needs numba: pip install numba")
        d = model.damping
        shape = np.broadcast_shapes(tuple(state_shape), model.batch_shape)
        n = int(np.prod(shape)) if shape else 1

        def flat(a, tail):
            a = np.asarray(a, dtype=float)
            return np.ascontiguousarray(np.broadcast_to(a, shape + tail).reshape((n,) + tail))

        # held DOFs have zero rows/columns in M_inv already
        params = (
            flat(model.M_inv, (6, 6)),
            flat(model._M_sym, (6, 6)),
            flat(model._M_RB_sym, (6, 6)),
            flat(model._M_A_sym, (6, 6)),
            flat(model._W_minus_B, ()),
            flat(model._first_moment, (3,)),
            flat(model.current_ned, (3,)),
            flat(d.values, (len(d.names),)),
            np.ascontiguousarray(d.dof, dtype=np.int64),
            np.ascontiguousarray(np.atleast_2d(d.factor_index), dtype=np.int64),
            flat(d.fourier, d.fourier.shape[-3:]),
            flat(d.length_m, ()),
            flat(d.rho, ()),
        )
        return cls(shape, params)

    @property
    def blocked(self) -> bool:
        """Whether whole RK4 steps run in the lane-blocked batch kernel."""
        return self.n >= PARALLEL_MIN and self.params[10].shape[-1] == 0

    def blocks(self) -> _Blocks:
        if self._blocks is None:
            self._blocks = _Blocks.of(self.params)
        return self._blocks

    def _run_blocks(self, X: np.ndarray, TAU: np.ndarray, h: float, k: int, m: int):
        """(records (m, n, 12), state after, ok) from the blocked kernel; ok False when a
        member failed (the caller then re-runs with the one-member kernel)."""
        blocks, n = self.blocks(), self.n
        xb = _lanes(X, blocks.nb)
        pf = np.concatenate([_lanes(TAU, blocks.nb), blocks.fixed], axis=1)
        out = np.empty((blocks.nb, m, 12 * LANES))
        failed = _rk4_blocks(xb, pf, float(h), int(k), int(m), out, *blocks.args)
        if np.any(failed):
            return None, None, False

        def members(a):  # (…, nb, 12·LANES) → (…, n, 12)
            a = a.reshape(a.shape[:-1] + (12, LANES))
            a = np.moveaxis(a, -1, -2)
            return a.reshape(a.shape[:-3] + (blocks.nb * LANES, 12))[..., :n, :]

        return members(np.moveaxis(out, 1, 0)), np.ascontiguousarray(members(xb)), True

    @property
    def n(self) -> int:
        return self.params[0].shape[0]

    def _flat(self, x: np.ndarray, tail: int) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return np.ascontiguousarray(np.broadcast_to(x, self.shape + (tail,)).reshape(self.n, tail))

    def _raise(self, status: np.ndarray, t: float, X: np.ndarray) -> None:
        if np.any(status == _SINGULAR):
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
        out = np.empty_like(X)
        work = np.empty((self.n, 40))
        kernel = _rhs_batch if self.n >= PARALLEL_MIN else _rhs_serial
        status = kernel(X, TAU, out, work, *self.params)
        if np.any(status):
            self._raise(status, t, X)
            out[status == _NONFINITE] = np.nan  # as the numpy path would give
        return out.reshape(self.shape + (12,))

    def rk4(
        self, x: np.ndarray, tau: np.ndarray, h: float, n_steps: int = 1, t: float = 0.0
    ) -> tuple[np.ndarray, int]:
        """``n_steps`` RK4 steps of length h [s] with the load τ held; returns (x, status)
        where status 2 marks a non-finite state (x then holds the member's last values)."""
        X, TAU = self._flat(x, 12).copy(), self._flat(tau, 6)
        n = self.n
        if self.blocked:
            _, after, ok = self._run_blocks(X, TAU, h, int(n_steps), 1)
            if ok:
                return after.reshape(self.shape + (12,)), _OK
        kernel = _rk4_batch if n >= PARALLEL_MIN else _rk4_serial
        status = kernel(
            X,
            TAU,
            float(h),
            int(n_steps),
            np.empty((n, 4, 12)),
            np.empty((n, 12)),
            np.empty((n, 40)),
            *self.params,
        )
        if np.any(status == _SINGULAR):
            self._raise(status, t, X)
        code = _NONFINITE if np.any(status == _NONFINITE) else _OK
        return X.reshape(self.shape + (12,)), code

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
        if self.blocked:
            records, after, ok = self._run_blocks(X, TAU, h, k, m)
            if ok:
                if out is not None:
                    out[...] = records.reshape(out.shape)
                    records = out
                shape = self.shape + (12,)
                return records.reshape((m,) + shape), after.reshape(shape), _OK
        if out is None or not out.flags.c_contiguous:
            out = np.empty((m, n, 12))
        else:
            out = out.reshape(m, n, 12)
        kernel = _rk4_record if n >= PARALLEL_MIN else _rk4_record_serial
        status = kernel(
            X,
            TAU,
            float(h),
            int(k),
            int(m),
            out,
            np.empty((n, 4, 12)),
            np.empty((n, 12)),
            np.empty((n, 40)),
            *self.params,
        )
        if np.any(status == _SINGULAR):
            self._raise(status, t, X)
        code = _NONFINITE if np.any(status == _NONFINITE) else _OK
        return out.reshape((m,) + self.shape + (12,)), X.reshape(self.shape + (12,)), code


def numba_threads() -> int:
    """Threads numba runs the batch kernels on (0 without numba)."""
    return numba.get_num_threads() if HAVE_NUMBA else 0
