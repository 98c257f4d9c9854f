"""Many LAT collisions at once: a compiled, parallel kernel.

Each case is the collision of :func:`ehdcollide.models.lat.solve` (eqs. 10,
21-27 of the paper; the right-hand side is :func:`~ehdcollide.models.lat.rates`,
reused here): the state ``(A, V, y)`` with ``A = alpha``, ``V`` the approach
velocity and ``y = ln(S + A)`` the log of the central film, started at
``S = 1, V = 1`` and ``F_e(alpha0) = 1`` (eq. 7 with eq. 10). The work done on
the film (``D`` in ``lat.solve``) is not needed for the outcome and is left out.

Integrator
----------
The system is stiff at small ``eps``: the film relaxes the deformation at a
rate of about ``1.5 k sqrt(A) S / ck`` (``k = 8/(9 pi^2 eps)``), 1e3 v0/S0
and more for ``eps = 1e-5`` against a collision time of order one, and the
Jacobian reaches 1e11 near the end of a rebound at large ``St``. An explicit
method would be held to these rates by stability (measured on ``lat.solve``'s
own steps: ``|lambda| dt`` up to 9), so each case is integrated with RODAS,
the stiffly accurate, L-stable Rosenbrock method of order 4 with an embedded
order 3 (Hairer & Wanner, *Solving ODEs II*, 2nd ed., 1996, sect. IV.7; the
coefficient set of their code RODAS), with the analytic Jacobian
(:func:`jacobian`) and the predictive (Gustafsson) step-size controller. The
3x3 linear systems have a known zero and are solved in closed form.

Several cases share one thread as *lanes* stepped in lockstep, each with its
own step size; a lane that finishes takes the next case. The stages of
different lanes are independent, which lets the processor overlap their
latencies (exp, pow, divisions) -- about twice the throughput of one case at
a time, measured.

Tolerance
---------
The local tolerance is ``rtol_case = rtol * min(1, sqrt(St / 10))``, with
absolute floors ``rtol_case * alpha0`` for ``A`` and ``rtol_case`` for ``V``
and ``y``.
The scaling with ``St`` is empirical: at small ``St`` the collision is taken in
a few long steps whose errors in ``e`` are the largest for a given local
tolerance; tightening there costs little. With the default :data:`RTOL` the
restitution is within a few 1e-7 of ``lat.solve(rtol=1e-10)`` for
St in [0.5, 100] and eps in [1e-5, 0.1] (``benchmarks/bench_batch.py``).

End of a collision
------------------
``V`` decreases monotonically while the deformation lasts (the force
``k A^1.5`` is >= 0), so the restitution, the largest separating velocity
(the paper's definition), is ``-V`` when the deformation has relaxed; the
rigid phase that follows (eq. 7) only slows the separation with its suction.
The integration stops when ``A <= RELAXED * alpha0`` (as ``lat.solve``) or,
earlier, when the separation velocity the remaining deformation can still
give at the present ``A' < 0``, ``dV = k A^2.5 / (2.5 St |A'|)`` (the
integral of ``F/St`` with ``A`` falling linearly), is below :data:`END_TOL`;
``dV`` is then added. This avoids the singular point where ``S``, ``alpha``
and the film vanish together (see ``lat.RELAXED``).

Note: ``lat.solve(...).restitution`` is never below ``rigid.REST_SPEED = 1e-6``
when the deformation relaxes with a separating speed smaller than that (its
rigid tail is sampled down to ``-REST_SPEED``); the restitution here is the
speed at the end of the deformation, so the two differ by up to 1e-6 there.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba import njit, prange

from ehdcollide.models.lat import DEFAULT_CK, rates
from ehdcollide.core.result import REBOUND_THRESHOLD

#: A collision also ends when ``alpha`` has relaxed to this fraction of
#: ``alpha0`` (the end of ``lat.solve``).
RELAXED = 1e-8
#: Default relative tolerance of the step-size control.
RTOL = 5e-6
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
def _kernel(St, eps, ck, rtol, nchunks, e, amax, steps, status):
    n = St.shape[0]
    for c in prange(nchunks):
        _run(St, eps, ck, rtol, c * n // nchunks, (c + 1) * n // nchunks, e, amax, steps, status)


class Collisions(NamedTuple):
    """Result of :func:`collide_many`: arrays of the broadcast input shape."""

    restitution: np.ndarray  #: largest separating velocity over v0
    rebound: np.ndarray  #: restitution > REBOUND_THRESHOLD
    max_deformation: np.ndarray | None  #: largest alpha / S0 (when asked for)
    steps: np.ndarray  #: integration steps tried (accepted and rejected)
    status: np.ndarray  #: 0 relaxed, 1 not relaxed by t_max, 2 step limit


def _check(name, x):
    x = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} must be finite")
    if not np.all(x > 0.0):
        raise ValueError(f"{name} must be > 0")
    return x


def collide_many(St, eps, ck=DEFAULT_CK, *, max_deformation=False, rtol=RTOL) -> Collisions:
    """Restitution of many LAT collisions (the model of ``lat.solve``).

    Parameters
    ----------
    St, eps, ck : array_like
        Stokes number (eq. 28), elasticity parameter (eq. 29) and the outer
        deformation coefficient of eq. (18), broadcast against each other; all
        finite and > 0, and ``ck <= 0.5``.
    max_deformation : bool
        Also return the largest deformation ``alpha / S0``.
    rtol : float
        Relative tolerance of the integration (default :data:`RTOL`).

    Returns
    -------
    Collisions
        ``restitution`` (float), ``rebound`` (bool, restitution >
        :data:`~ehdcollide.trajectory.REBOUND_THRESHOLD`), ``max_deformation``
        (float, or ``None``), ``steps`` and ``status`` (int; 0 is normal).

    Threads: numba's (``numba.set_num_threads``).
    """
    St = _check("St", St)
    eps = _check("eps", eps)
    ck = _check("ck", ck)
    if np.any(ck > 0.5):
        raise ValueError("ck must satisfy 0 < ck <= 0.5")
    if not (math.isfinite(rtol) and 0.0 < rtol <= 1e-3):
        raise ValueError("rtol must be in (0, 1e-3]")
    St, eps, ck = np.broadcast_arrays(St, eps, ck)
    shape = St.shape
    St, eps, ck = (np.array(a, dtype=np.float64).ravel() for a in (St, eps, ck))  # writeable copies
    n = St.size
    e = np.empty(n)
    amax = np.empty(n)
    steps = np.empty(n, dtype=np.int64)
    status = np.empty(n, dtype=np.int64)
    if n:
        # chunks of cases for the threads; each chunk is run LANES at a time
        nchunks = min(n, max(1, n // (4 * LANES)), 16 * numba.get_num_threads())
        _kernel(St, eps, ck, float(rtol), nchunks, e, amax, steps, status)
    e = e.reshape(shape)
    return Collisions(
        restitution=e,
        rebound=e > REBOUND_THRESHOLD,
        max_deformation=amax.reshape(shape) if max_deformation else None,
        steps=steps.reshape(shape),
        status=status.reshape(shape),
    )
