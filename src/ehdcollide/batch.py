"""Many LAT collisions at once: a compiled, parallel kernel.

Each case is the collision of :func:`ehdcollide.models.lat.solve` (eqs. 10,
21-27 of the paper; the right-hand side is :func:`~ehdcollide.models.lat.rates`,
reused here): the state ``(A, V, y)`` with ``A = alpha``, ``V`` the approach
velocity and ``y = ln(S + A)`` the log of the central film, started at
``S = 1, V = 1`` and ``F_e(alpha0) = 1`` (eq. 7 with eq. 10).

Integrator
----------
The system is stiff at small ``eps``: the film relaxes the deformation at a
rate of about ``1.5 k sqrt(A) S / ck`` (``k = 8/(9 pi^2 eps)``), 1e3 S0/v0 and
more for ``eps <= 1e-5`` against a collision time of order one, and near the
end of a rebound at large ``St`` the Jacobian reaches 1e11. An explicit method
would be held to that rate by stability, so each case is integrated with
RODAS, the stiffly accurate, L-stable Rosenbrock method of order 4 with an
embedded order 3 (Hairer & Wanner, *Solving ODEs II*, 2nd ed., 1996, sect.
IV.7, coefficient set of their code RODAS), an analytic Jacobian and a standard
step-size controller. The linear systems are 3x3 with a known zero pattern and
are solved in closed form.

End of a collision
------------------
``V`` decreases monotonically while the deformation lasts (the force
``k A^1.5`` is >= 0), so the restitution, the largest separating velocity
(the paper's definition), is ``-V`` when the deformation has relaxed; the
rigid phase that follows (eq. 7) only slows the separation with its suction.
The integration stops when ``A <= RELAXED * alpha0`` (as in ``lat.solve``) or,
earlier, once the velocity the remaining deformation can still give,
``k A^2.5 / (2.5 St |A'|)`` (the integral of ``F/St`` at the present
``A' < 0``), is below ``END_TOL``: this avoids the singular point where
``S``, ``alpha`` and the film vanish together (see ``lat.RELAXED``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .models.lat import DEFAULT_CK, RELAXED, rates
from .trajectory import REBOUND_THRESHOLD

#: Relative tolerance of the step-size control (measured: restitution within
#: 1e-7 of ``lat.solve(rtol=1e-10)`` over St in [0.5, 100], eps in [1e-5, 0.1]).
RTOL = 1e-7
#: A collision ends once the velocity still to be gained is below this.
END_TOL = 1e-10
#: Step limit per collision; reaching it is reported (status 2).
MAX_STEPS = 100_000

# RODAS (Hairer & Wanner 1996), in the form of their code: with
# M = I/(h gamma) - J, stage i solves M k_i = f(y + sum a_ij k_j) + sum c_ij k_j / h;
# the last two stage arguments are y5 = y + sum a_5j k_j and y6 = y5 + k5, the
# solution is y6 + k6 (stiffly accurate) and k6 is the error estimate.
_GAMMA = 0.25
_A21 = 1.544
_A31, _A32 = 0.9466785280815826, 0.2557011698983284
_A41, _A42, _A43 = 3.314825187068521, 2.896124015972201, 0.9986419139977817
_A51, _A52, _A53, _A54 = 1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950
_C21 = -5.6688
_C31, _C32 = -2.430093356833875, -0.2063599157091915
_C41, _C42, _C43 = -0.1073529058151375, -9.594562251023355, -20.47028614809616
_C51, _C52, _C53, _C54 = 7.496443313967647, -10.24680431464352, -33.99990352819905, 11.70890893206160
_C61, _C62, _C63, _C64, _C65 = (
    8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136, -6.058818238834054,
)


@njit(cache=True)
def jacobian(A, V, y, k, ck, St):
    """Partial derivatives of :func:`lat.rates` ``(A', V', y')`` in ``(A, V, y)``.

    Returned row by row; ``V'`` depends on ``A`` alone, so its ``V`` and ``y``
    entries (zero) are left out: ``(JAA, JAV, JAy, JVA, JyA, JyV, Jyy)``.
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
def rodas_step(A, V, y, fA, fV, fy, dt, k, ck, St):
    """One RODAS step of length ``dt`` from ``(A, V, y)`` with rates ``(fA, fV, fy)``.

    Returns the new state and the error estimate ``k6`` (embedded order 3).
    """
    JAA, JAV, JAy, JVA, JyA, JyV, Jyy = jacobian(A, V, y, k, ck, St)
    fac = 1.0 / (dt * _GAMMA)
    # M = fac I - J with J[V, V] = J[V, y] = 0: eliminate k_V, solve the
    # remaining 2x2 system for (k_A, k_y) by Cramer's rule.
    ifac = 1.0 / fac
    p = fac - JAA - JAV * JVA * ifac
    q = -JAy
    s = -JyA - JyV * JVA * ifac
    u = fac - Jyy
    idet = 1.0 / (p * u - q * s)
    hi = 1.0 / dt

    # stage 1
    rA, rV, ry = fA, fV, fy
    bA = rA + JAV * rV * ifac
    by = ry + JyV * rV * ifac
    k1A = (bA * u - q * by) * idet
    k1y = (p * by - s * bA) * idet
    k1V = (rV + JVA * k1A) * ifac
    # stage 2
    gA, gV, gy, _ = rates(A + _A21 * k1A, V + _A21 * k1V, y + _A21 * k1y, k, ck, St)
    rA = gA + hi * (_C21 * k1A)
    rV = gV + hi * (_C21 * k1V)
    ry = gy + hi * (_C21 * k1y)
    bA = rA + JAV * rV * ifac
    by = ry + JyV * rV * ifac
    k2A = (bA * u - q * by) * idet
    k2y = (p * by - s * bA) * idet
    k2V = (rV + JVA * k2A) * ifac
    # stage 3
    gA, gV, gy, _ = rates(
        A + _A31 * k1A + _A32 * k2A,
        V + _A31 * k1V + _A32 * k2V,
        y + _A31 * k1y + _A32 * k2y, k, ck, St)
    rA = gA + hi * (_C31 * k1A + _C32 * k2A)
    rV = gV + hi * (_C31 * k1V + _C32 * k2V)
    ry = gy + hi * (_C31 * k1y + _C32 * k2y)
    bA = rA + JAV * rV * ifac
    by = ry + JyV * rV * ifac
    k3A = (bA * u - q * by) * idet
    k3y = (p * by - s * bA) * idet
    k3V = (rV + JVA * k3A) * ifac
    # stage 4
    gA, gV, gy, _ = rates(
        A + _A41 * k1A + _A42 * k2A + _A43 * k3A,
        V + _A41 * k1V + _A42 * k2V + _A43 * k3V,
        y + _A41 * k1y + _A42 * k2y + _A43 * k3y, k, ck, St)
    rA = gA + hi * (_C41 * k1A + _C42 * k2A + _C43 * k3A)
    rV = gV + hi * (_C41 * k1V + _C42 * k2V + _C43 * k3V)
    ry = gy + hi * (_C41 * k1y + _C42 * k2y + _C43 * k3y)
    bA = rA + JAV * rV * ifac
    by = ry + JyV * rV * ifac
    k4A = (bA * u - q * by) * idet
    k4y = (p * by - s * bA) * idet
    k4V = (rV + JVA * k4A) * ifac
    # stage 5
    y5A = A + _A51 * k1A + _A52 * k2A + _A53 * k3A + _A54 * k4A
    y5V = V + _A51 * k1V + _A52 * k2V + _A53 * k3V + _A54 * k4V
    y5y = y + _A51 * k1y + _A52 * k2y + _A53 * k3y + _A54 * k4y
    gA, gV, gy, _ = rates(y5A, y5V, y5y, k, ck, St)
    rA = gA + hi * (_C51 * k1A + _C52 * k2A + _C53 * k3A + _C54 * k4A)
    rV = gV + hi * (_C51 * k1V + _C52 * k2V + _C53 * k3V + _C54 * k4V)
    ry = gy + hi * (_C51 * k1y + _C52 * k2y + _C53 * k3y + _C54 * k4y)
    bA = rA + JAV * rV * ifac
    by = ry + JyV * rV * ifac
    k5A = (bA * u - q * by) * idet
    k5y = (p * by - s * bA) * idet
    k5V = (rV + JVA * k5A) * ifac
    # stage 6
    y6A, y6V, y6y = y5A + k5A, y5V + k5V, y5y + k5y
    gA, gV, gy, _ = rates(y6A, y6V, y6y, k, ck, St)
    rA = gA + hi * (_C61 * k1A + _C62 * k2A + _C63 * k3A + _C64 * k4A + _C65 * k5A)
    rV = gV + hi * (_C61 * k1V + _C62 * k2V + _C63 * k3V + _C64 * k4V + _C65 * k5V)
    ry = gy + hi * (_C61 * k1y + _C62 * k2y + _C63 * k3y + _C64 * k4y + _C65 * k5y)
    bA = rA + JAV * rV * ifac
    by = ry + JyV * rV * ifac
    k6A = (bA * u - q * by) * idet
    k6y = (p * by - s * bA) * idet
    k6V = (rV + JVA * k6A) * ifac
    An, Vn, yn = y6A + k6A, y6V + k6V, y6y + k6y
    return An, Vn, yn, k6A, k6V, k6y


@njit(cache=True)
def _hermite_max(a0, a1, m0, m1, amax):
    """Largest value of the cubic Hermite interpolant on [0, 1] (and ``amax``)."""
    # p(s) = a0 + m0 s + (3(a1-a0) - 2 m0 - m1) s^2 + (2(a0-a1) + m0 + m1) s^3
    c2 = 3.0 * (a1 - a0) - 2.0 * m0 - m1
    c3 = 2.0 * (a0 - a1) + m0 + m1
    # p'(s) = m0 + 2 c2 s + 3 c3 s^2
    qa, qb, qc = 3.0 * c3, 2.0 * c2, m0
    roots = np.empty(2)
    n = 0
    if abs(qa) < 1e-300:
        if qb != 0.0:
            roots[0] = -qc / qb
            n = 1
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc >= 0.0:
            sq = math.sqrt(disc)
            roots[0] = (-qb + sq) / (2.0 * qa)
            roots[1] = (-qb - sq) / (2.0 * qa)
            n = 2
    for i in range(n):
        s = roots[i]
        if 0.0 < s < 1.0:
            p = a0 + s * (m0 + s * (c2 + s * c3))
            if p > amax:
                amax = p
    return amax


@njit(cache=True)
def collide_one(St, eps, ck, rtol, cfg):
    """One LAT collision; returns ``(restitution, max alpha, steps, status)``.

    ``status`` 0: the deformation relaxed; 1: not relaxed by
    ``t_max = 1e3 (1 + 1/St)`` (as ``lat.solve``); 2: step limit reached.
    """
    k = 8.0 / (9.0 * math.pi**2 * eps)  # lat.stiffness
    A0 = k ** (-2.0 / 3.0)  # lat.initial_deformation
    t_max = 1e3 * (1.0 + 1.0 / St)
    rtol = rtol * min(1.0, (St / cfg[8]) ** cfg[9])
    atol_A = cfg[0] * rtol * A0
    atol_V = cfg[1] * rtol
    atol_y = cfg[2] * rtol
    end_tol = cfg[3]
    pred = cfg[4] > 0
    correct = cfg[5] > 0
    ry = cfg[6]
    A, V, y = A0, 1.0, math.log1p(A0)
    fA, fV, fy, F = rates(A, V, y, k, ck, St)
    amax = A
    t = 0.0
    dt = cfg[7] * min(1.0, St)
    last_rejected = False
    status = 2
    steps = 0
    nacc = 0
    dt_acc = dt
    err_acc = 1.0
    while steps < MAX_STEPS:
        steps += 1
        An, Vn, yn, k6A, k6V, k6y = rodas_step(A, V, y, fA, fV, fy, dt, k, ck, St)
        eA = k6A / (atol_A + rtol * max(abs(A), abs(An)))
        eV = k6V / (atol_V + rtol * max(abs(V), abs(Vn)))
        ey = k6y / (atol_y + ry * rtol * max(abs(y), abs(yn)))
        err = math.sqrt((eA * eA + eV * eV + ey * ey) / 3.0)
        if not err <= 1.0:  # rejected (or NaN)
            if err != err:
                dt *= 0.25
            else:
                dt *= max(0.2, 0.9 / math.sqrt(math.sqrt(err)))
            last_rejected = True
            continue
        # accepted
        nacc += 1
        fAn, fVn, fyn, F = rates(An, Vn, yn, k, ck, St)
        if fA > 0.0 and fAn <= 0.0:  # the maximum deformation is in this step
            amax = _hermite_max(A, An, dt * fA, dt * fAn, amax)
        A, V, y, fA, fV, fy = An, Vn, yn, fAn, fVn, fyn
        amax = max(amax, A)
        t += dt
        if A <= RELAXED * A0:
            status = 0
            break
        if V < 0.0 and fA < 0.0:
            rest = k * max(A, 0.0) ** 2.5 / (2.5 * St * -fA)
            if rest < end_tol:
                if correct:
                    V -= rest
                status = 0
                break
        if t >= t_max:
            status = 1
            break
        e = max(err, 1e-10)
        grow = min(6.0, 0.9 / math.sqrt(math.sqrt(e)))
        if pred and nacc > 1:
            g2 = (dt / dt_acc) * 0.9 * math.sqrt(math.sqrt(err_acc / (e * e)))
            grow = min(grow, max(0.2, min(6.0, g2)))
        dt_acc = dt
        err_acc = max(1e-2, err)
        if last_rejected:
            grow = min(grow, 1.0)
        dt *= max(0.2, grow)
        last_rejected = False
    return max(0.0, -V), amax, steps, status


@njit(parallel=True, cache=True)
def _kernel(St, eps, ck, rtol, cfg, e, amax, steps, status):
    for i in prange(St.shape[0]):
        e[i], amax[i], steps[i], status[i] = collide_one(St[i], eps[i], ck[i], rtol, cfg)


class Collisions(NamedTuple):
    """Result of :func:`collide_many`: arrays of the broadcast input shape."""

    restitution: np.ndarray  #: largest separating velocity over v0
    rebound: np.ndarray  #: restitution > REBOUND_THRESHOLD
    max_deformation: np.ndarray | None  #: largest alpha / S0 (if asked for)
    steps: np.ndarray  #: integration steps taken (accepted and rejected)
    status: np.ndarray  #: 0 relaxed, 1 not relaxed by t_max, 2 step limit


def _check(name, x):
    x = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} must be finite")
    if not np.all(x > 0.0):
        raise ValueError(f"{name} must be > 0")
    return x


def collide_many(St, eps, ck=DEFAULT_CK, *, max_deformation=False, rtol=RTOL, cfg=(1,1,1,1e-7,1,1,1,1e-3,1,0)) -> Collisions:
    """Restitution of many LAT collisions (the model of ``lat.solve``).

    Parameters
    ----------
    St, eps, ck : array_like
        Stokes number (eq. 28), elasticity parameter (eq. 29) and the outer
        deformation coefficient of eq. (18), broadcast against each other.
        All finite and > 0, ``ck <= 0.5``.
    max_deformation : bool
        Also return the largest deformation ``alpha / S0``.
    rtol : float
        Relative tolerance of the integration (default :data:`RTOL`).

    Returns
    -------
    Collisions
        ``restitution`` (float), ``rebound`` (bool, restitution >
        :data:`~ehdcollide.trajectory.REBOUND_THRESHOLD`),
        ``max_deformation`` (float or ``None``), ``steps`` and ``status``.
    """
    St = _check("St", St)
    eps = _check("eps", eps)
    ck = _check("ck", ck)
    if np.any(ck > 0.5):
        raise ValueError("ck must satisfy 0 < ck <= 0.5")
    if not (math.isfinite(rtol) and 0.0 < rtol < 1e-2):
        raise ValueError("rtol must be in (0, 1e-2)")
    St, eps, ck = np.broadcast_arrays(St, eps, ck)
    shape = St.shape
    St, eps, ck = (np.ascontiguousarray(a, dtype=np.float64).ravel() for a in (St, eps, ck))
    n = St.size
    e = np.empty(n)
    amax = np.empty(n)
    steps = np.empty(n, dtype=np.int64)
    status = np.empty(n, dtype=np.int64)
    _kernel(St, eps, ck, float(rtol), np.asarray(cfg, dtype=np.float64), e, amax, steps, status)
    e = e.reshape(shape)
    return Collisions(
        restitution=e,
        rebound=e > REBOUND_THRESHOLD,
        max_deformation=amax.reshape(shape) if max_deformation else None,
        steps=steps.reshape(shape),
        status=status.reshape(shape),
    )
