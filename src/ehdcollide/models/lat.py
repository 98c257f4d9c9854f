"""The Lian-Adams-Thornton closed-form model, eqs. (10), (21)-(27).

Inside ``r <= a1 = a sqrt(2(1-ck))`` (eq. 21) the film is flat, ``h = S + alpha``;
outside, the deformation is the constant ``ck alpha`` (eqs. 18-20, 23). The
viscous force is eq. (27); dimensionless (``S, alpha`` in ``S0``, ``v`` in
``v0``, force in ``F0``, ``A = alpha``, ``A' = dA/dT``)::

    F_v = (V - ck A') (S + (2-ck) A)/(S+A)^2 + (V - A') (1-ck)^2 A^2/(S+A)^3

and the model is closed by the Hertz force, eq. (10)::

    F_v = F_e = k A^(3/2),   k = 8 / (9 pi^2 eps).

(27) is linear in ``A'``. With the central film ``h = S + A`` as a variable it
reads (multiply by ``h^3``)::

    h' = [(1-ck) V h g - F h^3] / [ck h g + (1-ck)^2 A^2],   g = h + (1-ck) A

and ``A' = V + h'``, ``V' = -F/St``. During the rebound at large ``St`` the film
``h`` falls to ~1e-15; the integration therefore carries ``y = ln h``, whose
rate ``h'/h`` stays of order one there, with ``A`` and ``V`` (``S = h - A``).

Energy: ``d/dT (St V^2/2) = -F V``, ``d/dT (2/5 k A^(5/2)) = F A'``; the work
done on the film, ``D' = F (V - A') = -F h'``, is integrated with the state so
that kinetic + elastic + dissipated = initial is an independent check.

Start (as in the paper): ``S = 1, V = 1`` and ``alpha0`` with
``F_e(alpha0) = F_rigid(1, 1) = 1``. End: the deformation returns to zero
(``A = 0`` while separating). The model has no suction while ``A > 0`` (its force
is ``F_e >= 0``). Beyond that point the rigid force (eq. 7), suction included,
takes over; its closed form (:mod:`.rigid`) gives the motion back to ``S0``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.integrate import solve_ivp

from ..trajectory import Collision
from . import rigid

DEFAULT_CK = 0.25


def stiffness(eps: float) -> float:
    """``k`` in the dimensionless Hertz force ``F_e = k alpha^(3/2)`` (eq. 10)."""
    return 8.0 / (9.0 * math.pi**2 * eps)


def initial_deformation(eps: float) -> float:
    """``alpha0`` with ``F_e(alpha0) = 1``, the rigid force at ``S0`` (eq. 7)."""
    return stiffness(eps) ** (-2.0 / 3.0)


@njit(cache=True)
def rates(A, V, y, k, ck, St):
    """Time derivatives ``(A', V', y', F)`` of the LAT model, ``y = ln(S + A)``."""
    h = math.exp(y)
    F = k * max(A, 0.0) ** 1.5
    g = h + (1.0 - ck) * A
    den = ck * h * g + (1.0 - ck) ** 2 * A * A
    dy = ((1.0 - ck) * V * g - F * h * h) / den
    return V + h * dy, -F / St, dy, F


def _rhs(t, u, k, ck, St, A_end=0.0):
    A, V, y, _ = u
    dA, dV, dy, F = rates(A, V, y, k, ck, St)
    return [dA, dV, dy, F * (V - dA)]


def _jac(t, u, k, ck, St, A_end=0.0):
    """Analytic Jacobian of :func:`_rhs` in ``(A, V, y, D)``."""
    A, V, y, _ = u
    h = math.exp(y)
    Ap = max(A, 0.0)
    F = k * Ap**1.5
    FA = 1.5 * k * math.sqrt(Ap)
    c = 1.0 - ck
    g = h + c * A
    num = c * V * g - F * h * h
    den = ck * h * g + c * c * A * A
    dy = num / den
    # partial derivatives of num and den (g_A = c, g_y = h, h_y = h)
    num_A = c * V * c - FA * h * h
    num_V = c * g
    num_y = c * V * h - 2.0 * F * h * h
    den_A = ck * h * c + 2.0 * c * c * A
    den_y = ck * (h * g + h * h)
    dy_A = (num_A - dy * den_A) / den
    dy_V = num_V / den
    dy_y = (num_y - dy * den_y) / den
    # A' = V + h dy
    dA_A, dA_V, dA_y = h * dy_A, 1.0 + h * dy_V, h * dy + h * dy_y
    dA = V + h * dy
    # D' = F (V - A')
    return [
        [dA_A, dA_V, dA_y, 0.0],
        [-FA / St, 0.0, 0.0, 0.0],
        [dy_A, dy_V, dy_y, 0.0],
        [FA * (V - dA) - F * dA_A, F * (1.0 - dA_V), -F * dA_y, 0.0],
    ]


#: The integration ends when ``alpha`` has relaxed to this fraction of
#: ``alpha0``. The velocity still to be gained is below
#: ``k alpha^(5/2) / (St |v|)``, about 1e-20 alpha0/St; going
#: on to ``alpha = 0`` exactly would run into a singular point when the
#: undeformed surfaces still overlap (``S < 0``): there ``h``, ``alpha`` and
#: ``S`` vanish together and ``d ln h/dt ~ v/alpha`` diverges.
RELAXED = 1e-8


def _velocity_left(A, V, k, St):
    """Bound on the velocity still to be gained while ``alpha`` relaxes from ``A``."""
    return k * max(A, 0.0) ** 2.5 / (St * abs(V))


def _relaxed(t, u, k, ck, St, A_end):
    return u[0] - A_end


_relaxed.terminal = True
_relaxed.direction = -1


def solve(St: float, eps: float, ck: float = DEFAULT_CK, rtol: float = 1e-10) -> Collision:
    """Integrate the LAT model for one collision.

    Parameters
    ----------
    St, eps : float
        Stokes number (eq. 28) and elasticity parameter (eq. 29).
    ck : float
        Outer-deformation coefficient of eq. (18), ``0 < ck <= 0.5``.
    rtol : float
        Relative tolerance of the implicit (Radau IIA, order 5) integration;
        the absolute tolerances scale with ``alpha0``.

    Returns
    -------
    Collision
        The history until the deformation is back to zero, followed by the
        closed-form rigid motion (with suction) until ``S = 1`` or until the
        separating motion stops. ``extra["dissipated"]`` is the work done on
        the film, ``extra["elastic_energy"]`` the stored elastic energy, both
        in units of ``F0 S0`` (the kinetic energy is ``St v^2 / 2`` there).
    """
    k = stiffness(eps)
    A0 = initial_deformation(eps)
    u0 = [A0, 1.0, math.log(1.0 + A0), 0.0]
    # The collision lasts a few S0/v0 at large St and ~St ln(1/alpha) at small;
    # the bound is generous and reaching it is reported.
    t_max = 1e3 * (1.0 + 1.0 / St)
    atol = [1e-12 * A0, 1e-12, 1e-12, 1e-12 * (1.0 + St)]
    sol = solve_ivp(
        _rhs, (0.0, t_max), u0, method="Radau", rtol=rtol, atol=atol,
        jac=_jac, events=_relaxed, args=(k, ck, St, RELAXED * A0), dense_output=False,
    )
    t, (A, V, y, D) = sol.t, sol.y
    status = "ok"
    if sol.status == 1:  # deformation relaxed: end exactly on the event
        t = np.append(t, sol.t_events[0][0])
        A, V, y, D = (np.append(a, b) for a, b in zip((A, V, y, D), sol.y_events[0][0]))
    elif sol.status < 0 and V[-1] < 0 and _velocity_left(A[-1], V[-1], k, St) < 1e-12:
        # The step size collapsed on the singular approach to alpha = 0 (see
        # RELAXED) after the rebound velocity had converged: accept the state.
        pass
    elif sol.status < 0:
        raise RuntimeError(f"LAT integration failed for St={St}, eps={eps}: {sol.message}")
    else:
        status = f"the deformation had not relaxed by t = {t_max:g} S0/v0"
    h = np.exp(y)
    S = h - A
    F = k * np.maximum(A, 0.0) ** 1.5
    We = 0.4 * k * np.maximum(A, 0.0) ** 2.5
    restitution_at_S0 = None
    warnings = []
    if status == "ok" and S[-1] <= 0.0:
        # Singular end (see RELAXED): the film closes with the deformation.
        warnings.append(
            f"the film closes as the deformation relaxes (S + alpha = {h[-1]:.1e} S0 "
            "while the undeformed surfaces still overlap): min_gap is an upper bound, "
            "and the rigid suction from a closed film holds the spheres, so there is "
            "no restitution_at_S0 (it would depend on a roughness cut-off)"
        )
    elif status == "ok" and V[-1] < 0.0:
        # The rigid phase (eq. 7, with suction) starts from the film left.
        S[-1] = h[-1]
        v_at_1 = rigid.velocity(1.0, St, S[-1], V[-1])
        escaped = v_at_1 < 0.0
        restitution_at_S0 = float(-v_at_1) if escaped else None
        V_end = float(v_at_1) if escaped else -rigid.REST_SPEED
        if S[-1] < 1.0:
            Tr, Sr, Vr, Fr = rigid.segment(St, S[-1], V[-1], t[-1], V_end)
            # Dissipation in the rigid phase, D' = F V = -(V/S) dS/dT, in closed
            # form along V = V1 + L/St with L = ln(S/S1).
            L = np.log(Sr / S[-1])
            Dr = D[-1] - V[-1] * L - L**2 / (2.0 * St)
            t, S, V, F = (np.concatenate([a, b[1:]]) for a, b in ((t, Tr), (S, Sr), (V, Vr), (F, Fr)))
            n = len(Sr) - 1
            A = np.concatenate([A, np.zeros(n)])
            h = np.concatenate([h, Sr[1:]])
            We = np.concatenate([We, np.zeros(n)])
            D = np.concatenate([D, Dr[1:]])
    return Collision(
        model="lat", St=St, eps=eps, options={"ck": ck},
        t=t, S=S, v=V, force=F, alpha=A, film=h,
        restitution_at_S0=restitution_at_S0, status=status, warnings=warnings,
        extra={"dissipated": D, "elastic_energy": We},
    )
