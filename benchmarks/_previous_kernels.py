"""BASELINE ONLY: the LAT kernels as they were before the shared RODAS core.

A verbatim copy (commit 9a7e980) of ``models/lat.py``'s compiled ``rates``,
``dem/batch.py``'s kernel and ``dem/contact.py``'s pair step, kept so that
``bench_batch.py`` and ``bench_contact.py`` can time the previous
implementation against the current one in the same process. Not part of the
package; do not import it from ``src/``.
"""
# ruff: noqa

from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange

@njit(cache=True)
def rates(A, V, y, k, ck, St):
    """Time derivatives ``(A', V', y', F)`` of the LAT model, ``y = ln(S + A)``."""
    h = math.exp(y)
    F = k * max(A, 0.0) ** 1.5
    g = h + (1.0 - ck) * A
    den = ck * h * g + (1.0 - ck) ** 2 * A * A
    dy = ((1.0 - ck) * V * g - F * h * h) / den
    return V + h * dy, -F / St, dy, F


#: A collision also ends when ``alpha`` has relaxed to this fraction of
#: ``alpha0`` (the end of ``lat.solve``).
RELAXED = 1e-8
#: Default relative tolerance of the step-size control.
BATCH_RTOL = 5e-6
#: A collision ends once the velocity still to be gained is below this.
END_TOL = 1e-6
#: Step limit per collision (accepted and rejected); reaching it is status 2.
MAX_STEPS = 100_000
#: Cases stepped together on one thread.
LANES = 4

# RODAS (Hairer & Wanner 1996). With M = I/(h gamma) - J, stage i solves
#   M k_i = f(y + sum_j a_ij k_j) + sum_j c_ij k_j / h,
# the new state is y + sum_j a_6j k_j + k_6 (stiffly accurate: a_6j = a_5j + [j = 5])
# and k_6 is the error estimate (embedded order 3).
_GAMMA = 0.25
_A_ROWS = (
    (1.544, 0.0, 0.0, 0.0, 0.0),
    (0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0),
    (3.314825187068521, 2.896124015972201, 0.9986419139977817, 0.0, 0.0),
    (1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950, 0.0),
    (1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950, 1.0),
)
_C_ROWS = (
    (-5.6688, 0.0, 0.0, 0.0, 0.0),
    (-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0),
    (-0.1073529058151375, -9.594562251023355, -20.47028614809616, 0.0, 0.0),
    (7.496443313967647, -10.24680431464352, -33.99990352819905, 11.70890893206160, 0.0),
    (8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054),
)


@njit(cache=True)
def _tableau():
    """The RODAS ``a_ij`` and ``c_ij`` as (6, 5) arrays (row 0 is zero)."""
    a = np.zeros((6, 5))
    c = np.zeros((6, 5))
    for i in range(5):
        for m in range(5):
            a[i + 1, m] = _A_ROWS[i][m]
            c[i + 1, m] = _C_ROWS[i][m]
    return a, c


@njit(cache=True)
def jacobian(A, V, y, k, ck, St):
    """Partial derivatives of :func:`lat.rates` ``(A', V', y')`` in ``(A, V, y)``.

    ``V' = -k A^1.5 / St`` depends on ``A`` alone, so its zero entries are left
    out: returns ``(JAA, JAV, JAy, JVA, JyA, JyV, Jyy)``.
    """
    h = math.exp(y)
    Ap = max(A, 0.0)
    sA = math.sqrt(Ap)
    F = k * Ap * sA
    FA = 1.5 * k * sA
    c = 1.0 - ck
    g = h + c * A
    den = ck * h * g + c * c * A * A
    dy = (c * V * g - F * h * h) / den
    num_A = c * c * V - FA * h * h
    num_V = c * g
    num_y = c * V * h - 2.0 * F * h * h
    den_A = ck * h * c + 2.0 * c * c * A
    den_y = ck * h * (g + h)
    dy_A = (num_A - dy * den_A) / den
    dy_V = num_V / den
    dy_y = (num_y - dy * den_y) / den
    return h * dy_A, 1.0 + h * dy_V, h * (dy + dy_y), -FA / St, dy_A, dy_V, dy_y


@njit(cache=True)
def _hermite_max(a0, a1, m0, m1, amax):
    """Largest of ``amax`` and the cubic Hermite interpolant on [0, 1]."""
    # p(s) = a0 + m0 s + c2 s^2 + c3 s^3 through (a0, m0) and (a1, m1)
    c2 = 3.0 * (a1 - a0) - 2.0 * m0 - m1
    c3 = 2.0 * (a0 - a1) + m0 + m1
    qa, qb, qc = 3.0 * c3, 2.0 * c2, m0  # p'(s) = qa s^2 + qb s + qc
    if abs(qa) < 1e-14 * (abs(qb) + abs(qc)):
        roots = (-qc / qb, -1.0) if qb != 0.0 else (-1.0, -1.0)
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return amax
        sq = math.sqrt(disc)
        roots = ((-qb + sq) / (2.0 * qa), (-qb - sq) / (2.0 * qa))
    for s in roots:
        if 0.0 < s < 1.0:
            amax = max(amax, a0 + s * (m0 + s * (c2 + s * c3)))
    return amax


# Per-lane columns of the real-valued work array.
_K, _CK, _ST, _A0, _TMAX, _RTOL, _T, _DT, _DTACC, _ERRACC, _AMAX, _NCOL = range(12)


@njit(cache=True)
def _start(j, i, St, eps, ck, rtol, par, Y, F, ints):
    """Load case ``i`` into lane ``j``."""
    k = 8.0 / (9.0 * math.pi**2 * eps[i])  # lat.stiffness
    A0 = k ** (-2.0 / 3.0)  # lat.initial_deformation
    par[j, _K] = k
    par[j, _CK] = ck[i]
    par[j, _ST] = St[i]
    par[j, _A0] = A0
    par[j, _TMAX] = 1e3 * (1.0 + 1.0 / St[i])  # as lat.solve
    par[j, _RTOL] = rtol * min(1.0, math.sqrt(St[i] / 10.0))
    par[j, _T] = 0.0
    par[j, _DT] = 1e-3 * min(1.0, St[i])
    par[j, _DTACC] = par[j, _DT]
    par[j, _ERRACC] = 1.0
    par[j, _AMAX] = A0
    Y[j, 0], Y[j, 1], Y[j, 2] = A0, 1.0, math.log1p(A0)
    F[j, 0], F[j, 1], F[j, 2], _ = rates(A0, 1.0, Y[j, 2], k, ck[i], St[i])
    ints[j, 0] = i  # case
    ints[j, 1] = 0  # attempted steps
    ints[j, 2] = 0  # accepted steps
    ints[j, 3] = 0  # last step rejected


@njit(cache=True)
def _run(St, eps, ck, rtol, lo, hi, e, amax, steps, status):
    """Integrate cases ``lo <= i < hi`` on this thread, :data:`LANES` at a time."""
    L = LANES
    _A, _C = _tableau()
    par = np.empty((L, _NCOL))
    Y = np.empty((L, 3))  # state (A, V, y)
    F = np.empty((L, 3))  # its rates
    K = np.empty((L, 6, 3))  # stage increments
    M = np.empty((L, 9))  # linear-system coefficients
    ints = np.zeros((L, 4), dtype=np.int64)
    active = np.zeros(L, dtype=np.bool_)
    nxt = lo
    for j in range(L):
        if nxt < hi:
            _start(j, nxt, St, eps, ck, rtol, par, Y, F, ints)
            active[j] = True
            nxt += 1
    n_active = active.sum()
    while n_active > 0:
        # Jacobian and the closed-form solution of (I/(dt gamma) - J) x = r:
        # J[V, V] = J[V, y] = 0, so x_V = (r_V + JVA x_A)/fac and (x_A, x_y)
        # solve a 2x2 system.
        for j in range(L):
            if not active[j]:
                continue
            JAA, JAV, JAy, JVA, JyA, JyV, Jyy = jacobian(
                Y[j, 0], Y[j, 1], Y[j, 2], par[j, _K], par[j, _CK], par[j, _ST])
            fac = 1.0 / (par[j, _DT] * _GAMMA)
            ifac = 1.0 / fac
            p = fac - JAA - JAV * JVA * ifac
            q = -JAy
            s = -JyA - JyV * JVA * ifac
            u = fac - Jyy
            idet = 1.0 / (p * u - q * s)
            M[j, 0], M[j, 1], M[j, 2], M[j, 3] = u * idet, -q * idet, -s * idet, p * idet
            M[j, 4], M[j, 5], M[j, 6] = JAV * ifac, JyV * ifac, JVA * ifac
            M[j, 7], M[j, 8] = ifac, 1.0 / par[j, _DT]
        for i in range(6):
            for j in range(L):
                if not active[j]:
                    continue
                a0, a1, a2 = Y[j, 0], Y[j, 1], Y[j, 2]
                c0 = c1 = c2 = 0.0
                for m in range(i):
                    a0 += _A[i, m] * K[j, m, 0]
                    a1 += _A[i, m] * K[j, m, 1]
                    a2 += _A[i, m] * K[j, m, 2]
                    c0 += _C[i, m] * K[j, m, 0]
                    c1 += _C[i, m] * K[j, m, 1]
                    c2 += _C[i, m] * K[j, m, 2]
                if i == 0:
                    g0, g1, g2 = F[j, 0], F[j, 1], F[j, 2]
                else:
                    g0, g1, g2, _ = rates(a0, a1, a2, par[j, _K], par[j, _CK], par[j, _ST])
                hinv = M[j, 8]
                r0 = g0 + hinv * c0
                r1 = g1 + hinv * c1
                r2 = g2 + hinv * c2
                bA = r0 + M[j, 4] * r1
                by = r2 + M[j, 5] * r1
                xA = M[j, 0] * bA + M[j, 1] * by
                K[j, i, 0] = xA
                K[j, i, 1] = M[j, 7] * r1 + M[j, 6] * xA
                K[j, i, 2] = M[j, 2] * bA + M[j, 3] * by
        for j in range(L):
            if not active[j]:
                continue
            ints[j, 1] += 1
            A, V, y = Y[j, 0], Y[j, 1], Y[j, 2]
            An, Vn, yn = A + K[j, 5, 0], V + K[j, 5, 1], y + K[j, 5, 2]
            for m in range(5):
                An += _A[5, m] * K[j, m, 0]
                Vn += _A[5, m] * K[j, m, 1]
                yn += _A[5, m] * K[j, m, 2]
            rt = par[j, _RTOL]
            eA = K[j, 5, 0] / (rt * (par[j, _A0] + max(abs(A), abs(An))))
            eV = K[j, 5, 1] / (rt * (1.0 + max(abs(V), abs(Vn))))
            ey = K[j, 5, 2] / (rt * (1.0 + max(abs(y), abs(yn))))
            err = math.sqrt((eA * eA + eV * eV + ey * ey) / 3.0)
            dt = par[j, _DT]
            done = -1
            if not err <= 1.0:  # rejected, or NaN
                par[j, _DT] = dt * (0.25 if err != err else max(0.2, 0.9 / math.sqrt(math.sqrt(err))))
                ints[j, 3] = 1
            else:
                ints[j, 2] += 1
                k, ckj, Stj = par[j, _K], par[j, _CK], par[j, _ST]
                fA, fV, fy, _ = rates(An, Vn, yn, k, ckj, Stj)
                if F[j, 0] > 0.0 and fA <= 0.0:  # the deformation peaks in this step
                    par[j, _AMAX] = _hermite_max(A, An, dt * F[j, 0], dt * fA, par[j, _AMAX])
                par[j, _AMAX] = max(par[j, _AMAX], An)
                Y[j, 0], Y[j, 1], Y[j, 2] = An, Vn, yn
                F[j, 0], F[j, 1], F[j, 2] = fA, fV, fy
                par[j, _T] += dt
                if An <= RELAXED * par[j, _A0]:
                    done = 0
                elif Vn < 0.0 and fA < 0.0:
                    rest = k * An * An * math.sqrt(An) / (2.5 * Stj * -fA)
                    if rest < END_TOL:
                        Y[j, 1] = Vn - rest
                        done = 0
                if done < 0 and par[j, _T] >= par[j, _TMAX]:
                    done = 1
                # predictive controller (Gustafsson), as in Hairer & Wanner's codes
                ee = max(err, 1e-10)
                grow = min(6.0, 0.9 / math.sqrt(math.sqrt(ee)))
                if ints[j, 2] > 1:
                    g2 = (dt / par[j, _DTACC]) * 0.9 * math.sqrt(math.sqrt(par[j, _ERRACC] / (ee * ee)))
                    grow = min(grow, max(0.2, min(6.0, g2)))
                if ints[j, 3]:
                    grow = min(grow, 1.0)
                par[j, _DTACC] = dt
                par[j, _ERRACC] = max(1e-2, err)
                par[j, _DT] = dt * max(0.2, grow)
                ints[j, 3] = 0
            if done < 0 and ints[j, 1] >= MAX_STEPS:
                done = 2
            if done >= 0:
                c = ints[j, 0]
                e[c] = max(0.0, -Y[j, 1])
                amax[c] = par[j, _AMAX]
                steps[c] = ints[j, 1]
                status[c] = done
                if nxt < hi:
                    _start(j, nxt, St, eps, ck, rtol, par, Y, F, ints)
                    nxt += 1
                else:
                    active[j] = False
                    n_active -= 1


@njit(parallel=True, cache=True)
def batch_kernel(St, eps, ck, rtol, nchunks, e, amax, steps, status):
    n = St.shape[0]
    for c in prange(nchunks):
        _run(St, eps, ck, rtol, c * n // nchunks, (c + 1) * n // nchunks, e, amax, steps, status)


OUT, LAT, RIGID = 0, 1, 2

#: Relative tolerance of the sub-steps.
CONTACT_RTOL = 1e-6
#: Default onset of the force: the outer 2 % of the cut-off (see ContactLaw).
RAMP = 0.02
#: Sub-steps allowed per pair and DEM step.
MAX_SUBSTEPS = 10_000


@njit(cache=True)
def _ramp(S, w):
    """``(phi, dphi/dS)``: the force's onset over the outer ``w`` of the range.

    ``phi = 1`` for ``S <= 1 - w``, a smoothstep down to ``phi = 0`` at the
    cut-off ``S = 1`` (``S`` in units of ``S_c``); ``w = 0`` turns it off.
    """
    if w <= 0.0 or S <= 1.0 - w:
        return 1.0, 0.0
    if S >= 1.0:
        return 0.0, 0.0
    u = (S - (1.0 - w)) / w
    return 1.0 - u * u * (3.0 - 2.0 * u), -6.0 * u * (1.0 - u) / w


@njit(cache=True)
def _f(phase, x0, x1, x2, k, ck, St, ssw, w):
    """Rates of ``(A, V, y)`` (LAT) or ``(ln S, V, -)`` (RIGID), dimensionless."""
    if phase == LAT:
        dA, dV, dy, _ = rates(x0, x1, x2, k, ck, St)
        phi, _ = _ramp(math.exp(x2) - x0, w)
        return dA, phi * dV, dy
    iS = math.exp(-x0)
    phi, _ = _ramp(1.0 / iS, w)
    F = x1 * iS * (1.0 - ssw * iS)  # eq. (7) with the onset factor
    return -x1 * iS, -phi * F / St, 0.0


@njit(cache=True)
def _jac(phase, x0, x1, x2, k, ck, St, ssw, w, J):
    if phase == LAT:
        JAA, JAV, JAy, JVA, JyA, JyV, Jyy = jacobian(x0, x1, x2, k, ck, St)
        h = math.exp(x2)
        phi, dphi = _ramp(h - x0, w)
        dV = -k * max(x0, 0.0) ** 1.5 / St  # the unramped dV/dT of rates()
        J[0, 0], J[0, 1], J[0, 2] = JAA, JAV, JAy
        J[1, 0], J[1, 1], J[1, 2] = phi * JVA - dV * dphi, 0.0, dV * dphi * h  # S = h - A
        J[2, 0], J[2, 1], J[2, 2] = JyA, JyV, Jyy
        return
    iS = math.exp(-x0)
    phi, dphi = _ramp(1.0 / iS, w)
    F = x1 * iS * (1.0 - ssw * iS)
    J[:, :] = 0.0
    J[0, 0], J[0, 1] = x1 * iS, -iS
    J[1, 0] = -(phi * x1 * (-iS + 2.0 * ssw * iS * iS) + F * dphi / iS) / St  # dS/dx0 = S
    J[1, 1] = -phi * (iS - ssw * iS * iS) / St


@njit(cache=True)
def _lu3(M, piv):
    """In-place LU factorisation with partial pivoting of a 3x3 matrix."""
    for c in range(3):
        p = c
        for r in range(c + 1, 3):
            if abs(M[r, c]) > abs(M[p, c]):
                p = r
        piv[c] = p
        if p != c:
            for j in range(3):
                M[c, j], M[p, j] = M[p, j], M[c, j]
        for r in range(c + 1, 3):
            M[r, c] /= M[c, c]
            for j in range(c + 1, 3):
                M[r, j] -= M[r, c] * M[c, j]


@njit(cache=True)
def _solve3(M, piv, b):
    for c in range(3):
        p = piv[c]
        if p != c:
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, 3):
            b[r] -= M[r, c] * b[c]
    for c in range(2, -1, -1):
        for j in range(c + 1, 3):
            b[c] -= M[c, j] * b[j]
        b[c] /= M[c, c]


@njit(cache=True)
def _integrate(phase, x, T, hsub, k, ck, St, ssw, w, Aref, rtol, a, c):
    """Advance ``x`` (in place) over dimensionless time ``T`` in ``phase``.

    Stops early when the deformation has relaxed (LAT; event 1) or the pair
    has left the range ``S >= 1`` (RIGID; event 2). Returns
    ``(time advanced, event, next sub-step, sub-steps)``.
    """
    J = np.empty((3, 3))
    M = np.empty((3, 3))
    piv = np.empty(3, dtype=np.int64)
    K = np.empty((6, 3))
    b = np.empty(3)
    g = np.empty(3)
    xn = np.empty(3)
    f0, f1, f2 = _f(phase, x[0], x[1], x[2], k, ck, St, ssw, w)
    t = 0.0
    n = 0
    rejected = False
    scale0 = Aref if phase == LAT else 0.0
    while n < MAX_SUBSTEPS:
        n += 1
        last = hsub >= T - t
        dt = T - t if last else hsub
        _jac(phase, x[0], x[1], x[2], k, ck, St, ssw, w, J)
        fac = 1.0 / (dt * 0.25)
        for i in range(3):
            for j in range(3):
                M[i, j] = -J[i, j]
            M[i, i] += fac
        _lu3(M, piv)
        for i in range(6):
            for q in range(3):
                g[q] = x[q]
                b[q] = 0.0
            for m in range(i):
                for q in range(3):
                    g[q] += a[i, m] * K[m, q]
                    b[q] += c[i, m] * K[m, q]
            if i == 0:
                r0, r1, r2 = f0, f1, f2
            else:
                r0, r1, r2 = _f(phase, g[0], g[1], g[2], k, ck, St, ssw, w)
            b[0] = r0 + b[0] / dt
            b[1] = r1 + b[1] / dt
            b[2] = r2 + b[2] / dt
            _solve3(M, piv, b)
            for q in range(3):
                K[i, q] = b[q]
        for q in range(3):
            xn[q] = g[q] + K[5, q]
        e0 = K[5, 0] / (rtol * (scale0 + max(abs(x[0]), abs(xn[0]))) + (rtol if phase == RIGID else 0.0))
        e1 = K[5, 1] / (rtol * (1.0 + max(abs(x[1]), abs(xn[1]))))
        e2 = K[5, 2] / (rtol * (1.0 + max(abs(x[2]), abs(xn[2]))))
        err = math.sqrt((e0 * e0 + e1 * e1 + e2 * e2) / 3.0)
        if not err <= 1.0:
            hsub = dt * (0.25 if err != err else max(0.2, 0.9 / math.sqrt(math.sqrt(err))))
            rejected = True
            continue
        x[0], x[1], x[2] = xn[0], xn[1], xn[2]
        f0, f1, f2 = _f(phase, x[0], x[1], x[2], k, ck, St, ssw, w)
        t += dt
        grow = min(5.0, 0.9 / math.sqrt(math.sqrt(max(err, 1e-10))))
        if rejected:
            grow = min(grow, 1.0)
        rejected = False
        if not last:  # keep the controller's step, not a shortened final one
            hsub = dt * max(0.2, grow)
        event = 0
        if phase == LAT and f0 < 0.0:
            A = max(x[0], 0.0)
            if A <= RELAXED * Aref:
                event = 1
            elif x[1] < 0.0:
                rest = k * A * A * math.sqrt(A) / (2.5 * St * -f0)
                if rest < END_TOL:
                    x[1] -= rest  # the velocity the remaining deformation gives
                    event = 1
        elif phase == RIGID and x[0] >= 0.0:
            event = 2
        if event or last:
            return t, event, hsub, n
    return t, -1, hsub, n


@njit(cache=True)
def _pair_step(phase, h, A, v0, ssw, hsub, gap, v, dt, R, m, E, eta, Sc, delta, ck, w, rtol):
    """One pair over one DEM step (SI). Returns the new state and the mean force."""
    a, c = _tableau()
    x = np.empty(3)
    V = v  # m/s, approach velocity
    t_left = dt
    subs = 0
    if phase == OUT:
        h, A = gap, 0.0
        if gap > Sc:
            if v <= 0.0 or gap - v * dt >= Sc:
                return phase, h, A, v0, ssw, hsub, 0.0, 0
            t_left -= (gap - Sc) / v
            h = Sc
        v0 = abs(v) if v != 0.0 else 1e-9 * Sc / dt
        hsub = 1e-3 * Sc / v0 * min(1.0, m * v0 / (6.0 * math.pi * eta * R * R))
    t0 = Sc / v0
    St = m * v0 / (6.0 * math.pi * eta * R * R)  # eq. (28)
    eps = 4.0 * eta * v0 * R**1.5 / (math.pi * E * Sc**2.5)  # eq. (29)
    k = 8.0 / (9.0 * math.pi**2 * eps)  # F_e = k alpha^1.5, dimensionless (eq. 10)
    Aref = k ** (-2.0 / 3.0)
    if phase == OUT:
        if v > 0.0:
            phase = LAT
            A = Sc * ((V / v0) / (h / Sc) / k) ** (2.0 / 3.0)  # F_e(alpha) = eq. (7)
            h = h + A
        else:
            phase, ssw = RIGID, h
    for _ in range(8):  # phase changes within one DEM step
        if t_left <= 0.0 or phase == OUT:
            break
        if phase == RIGID and V > 0.0:  # approaching again: LAT, same force
            S = h
            F = (V / v0) * (Sc / S) * (1.0 - ssw / S)
            A = Sc * (max(F, 0.0) / k) ** (2.0 / 3.0)
            h = S + A
            phase = LAT
        if phase == LAT:
            x[0], x[1], x[2] = A / Sc, V / v0, math.log(h / Sc)
        else:
            x[0], x[1], x[2] = math.log(h / Sc), V / v0, 0.0
        used, event, hs, n = _integrate(
            phase, x, t_left / t0, hsub / t0, k, ck, St, ssw / Sc, w, Aref, rtol, a, c)
        subs += n
        hsub = hs * t0
        t_left -= used * t0
        V = x[1] * v0
        if phase == LAT:
            A, h = x[0] * Sc, math.exp(x[2]) * Sc
            if h - A >= Sc and V < 0.0:  # left the range still deformed
                h = h - A - V * t_left
                phase, A = OUT, 0.0
                t_left = 0.0
            elif event == 1:
                phase, A = RIGID, 0.0
                h = max(h, delta)
                ssw = h
        else:
            h = math.exp(x[0]) * Sc
            if event == 2:
                phase = OUT
                h -= V * t_left  # free flight for the rest of the step
                t_left = 0.0
        if event < 0:
            break
    force = m * (v - V) / dt
    return phase, h, A, v0, ssw, hsub, force, subs


@njit(parallel=True, cache=True)
def step_kernel(phase, h, A, v0, ssw, hsub, gap, v, dt, R, m, E, eta, Sc, delta, ck, w, rtol, force, subs):
    for i in prange(phase.shape[0]):
        (phase[i], h[i], A[i], v0[i], ssw[i], hsub[i], force[i], subs[i]) = _pair_step(
            phase[i], h[i], A[i], v0[i], ssw[i], hsub[i], gap[i], v[i], dt,
            R, m, E, eta, Sc, delta, ck, w, rtol)




def collide_many_previous(St, eps, ck=0.25, rtol=BATCH_RTOL):
    """The previous ``collide_many`` (restitution, max deformation, steps, status 0/1/2)."""
    St, eps, ck = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (St, eps, ck)))
    shape = St.shape
    St, eps, ck = (np.array(a, dtype=np.float64).ravel() for a in (St, eps, ck))
    n = St.size
    e, amax = np.empty(n), np.empty(n)
    steps, status = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    if n:
        nchunks = min(n, max(1, n // (4 * LANES)), 16 * numba.get_num_threads())
        batch_kernel(St, eps, ck, float(rtol), nchunks, e, amax, steps, status)
    return e.reshape(shape), amax.reshape(shape), steps.reshape(shape), status.reshape(shape)


def contact_step_previous(law, state, gap, v, dt):
    """The previous ``ContactLaw.step`` on a current ``ContactLaw`` and ``PairState``."""
    n = state.phase.shape[0]
    gap = np.ascontiguousarray(np.broadcast_to(np.asarray(gap, dtype=float), (n,)))
    v = np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=float), (n,)))
    force = np.empty(n)
    subs = np.empty(n, dtype=np.int64)
    step_kernel(state.phase, state.film, state.alpha, state.v0, state.s_switch, state.substep,
                gap, v, float(dt), law.R, law.m, law.E, law.eta, law.cutoff, law.min_film,
                law.ck, law.ramp, law.rtol, force, subs)
    return force
