"""The LAT law as a normal pair interaction for DEM codes (SI units).

A :class:`ContactLaw` is built from the two bodies (radii, masses or
densities, elastic constants; a wall has infinite radius and mass), the
fluid viscosity, a cut-off distance ``S_c`` and a minimum film ``delta``. It
holds no per-pair data: that lives in a :class:`PairState` of arrays, and
:meth:`ContactLaw.step` advances ``N`` pairs over one DEM step ``dt`` given
their gaps and approach velocities and returns their normal forces.

Phases of a pair (``PairState.phase``)
--------------------------------------
``OUT`` (``S > S_c``)
    No force. The gap the DEM code passes is taken as ``S``.
``LAT``
    Entered when the pair comes within ``S_c`` approaching, with the
    deformation ``alpha`` for which the Hertz force (eq. 10) equals the rigid
    force (eq. 7) there: the paper's start, with ``S0 = S_c`` and ``v0`` the
    approach speed at entry (kept as the pair's velocity scale). The
    interaction is then the LAT model (eqs. 10, 21-27; the right-hand side is
    :func:`ehdcollide.models.lat.rates`), force ``F_e = (4/3) E* R*^0.5
    alpha^1.5 >= 0``.
``RIGID``
    Entered when the deformation has relaxed on the rebound (the end test of
    :mod:`ehdcollide.batch`): eq. (7) with its suction, from the separation
    ``S_sw = max(film, delta)`` left by the LAT phase, with a continuous onset::

        F = 6 pi eta R*^2 v / S * (1 - S_sw / S)

    A pair that approaches again (``v > 0``) goes back to ``LAT`` with the
    ``alpha`` whose Hertz force equals this force; one that reaches ``S_c``
    goes ``OUT``.

Continuity
----------
The LAT force tends to zero as ``alpha`` relaxes while the rigid force of
eq. (7) at that moment is ``v/S`` with ``v < 0``: a jump, and an unbounded one
at large ``St``, where the LAT film closes together with the deformation (the
singular end described in ``lat``/``closure``: ``S``, ``alpha`` and the film
vanish together). The onset factor ``1 - S_sw/S`` makes the force start from
zero at the switch and become eq. (7) once the film has opened well beyond
``S_sw`` (within 1% at ``S = 100 S_sw``); ``delta`` (a roughness height, the
smallest film the rigid phase starts from) bounds the suction. The force is
therefore continuous in time at LAT -> RIGID and at RIGID -> LAT (equal by
construction). At the cut-off itself the paper's start would jump from 0 to
the rigid force ``6 pi eta R*^2 v / S_c``; the force on the bodies is instead
``phi(S)`` times the model's force, a smoothstep from 0 at ``S_c`` to 1 at
``(1 - ramp) S_c`` (``ramp`` 2 % by default; the film's own state, ``F_v =
F_e``, is that of the model). That makes the force continuous at entry and at
exit, and moves the restitution by less than 1e-3 ``v0`` (measured: +2.3e-4
at ``St = 22``, +3e-5 at ``St = 4.4``). ``ramp = 0`` restores the jump.

Time stepping
-------------
Inside a DEM step each pair is integrated as a two-body problem with the
reduced mass ``m*`` and the velocity the DEM code passes at the start of the
step (operator splitting: the other forces on the bodies are the DEM code's),
with the RODAS Rosenbrock method of :mod:`ehdcollide.solvers.rodas` and an adaptive
sub-step that is kept between DEM steps. The force returned is the mean over
the step, ``m* (v_start - v_end) / dt``: for an isolated pair a DEM code that
updates ``v += -F dt / m*`` reproduces the integrated collision for any
``dt``, and the force can never reverse the pair's relative motion within a
step however stiff the film (the viscous time ``m* S / (6 pi eta R*^2)`` can
be far below ``dt``). Positions: the state keeps its own ``S`` while in range
(the film can be 1e-10 of ``S_c`` thick; a gap recomputed from the DEM
positions could not resolve it), so the DEM code's gap is read only when the
pair is out of range.

Restitution table: :mod:`ehdcollide.restitution_table`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ehdcollide.core.outcome import FAILED_NONFINITE, FAILED_STEP_LIMIT, describe
from ehdcollide.core.scaling import RELAXED, elasticity, force_scale, initial_deformation, stiffness, stokes
from ehdcollide.dem.batch import END_TOL
from ehdcollide.models.lat import DEFAULT_CK
from ehdcollide.solvers import rodas, systems
from ehdcollide.solvers.systems import NPAR, P_CK, P_K, P_SSW, P_ST, P_SYSTEM, P_W

OUT, LAT, RIGID = 0, systems.LAT, systems.RIGID

#: Relative tolerance of the sub-steps.
RTOL = 1e-6
#: Default onset of the force: the outer 2 % of the cut-off (see ContactLaw).
RAMP = 0.02
#: Sub-steps allowed per pair and DEM step.
MAX_SUBSTEPS = 10_000


@njit(cache=True, error_model="numpy")
def _integrate(phase, x, T, hsub, k, ck, St, ssw, w, Aref, rtol):
    """Advance ``x`` (in place) over dimensionless time ``T`` in ``phase``.

    The RODAS core (:func:`ehdcollide.solvers.rodas.attempt`, one lane) on the
    system ``phase`` of :mod:`ehdcollide.solvers.systems`. Stops early when the
    deformation has relaxed (LAT; event 1) or the pair has left the range
    ``S >= 1`` (RIGID; event 2). Returns ``(time advanced, event, next
    sub-step, sub-steps)``.
    """
    a, c = rodas.tableau()
    K = np.empty((1, 6, 3))
    Minv = np.empty((1, 10))
    XN = np.empty((1, 3))
    ERR = np.empty(1)
    P = np.empty((1, NPAR))
    X = np.empty((1, 3))
    F = np.empty((1, 3))
    DT = np.empty(1)
    FLOOR = np.empty((1, 3))
    RT = np.empty(1)
    active = np.ones(1, dtype=np.bool_)
    P[0, P_SYSTEM], P[0, P_K], P[0, P_CK], P[0, P_ST] = phase, k, ck, St
    P[0, P_SSW], P[0, P_W] = ssw, w
    FLOOR[0, 0] = Aref if phase == LAT else 1.0
    FLOOR[0, 1], FLOOR[0, 2] = 1.0, 1.0
    RT[0] = rtol
    X[0, 0], X[0, 1], X[0, 2] = x[0], x[1], x[2]
    F[0, 0], F[0, 1], F[0, 2] = systems.rates(P, 0, x[0], x[1], x[2])
    t = 0.0
    n = 0
    accepted = 0
    rejected = False
    dt_prev, err_prev = hsub, 1.0
    while n < MAX_SUBSTEPS:
        n += 1
        last = hsub >= T - t
        dt = T - t if last else hsub
        DT[0] = dt
        rodas.attempt(active, P, X, F, DT, FLOOR, RT, a, c, K, Minv, XN, ERR)
        err = ERR[0]
        if not err <= 1.0:
            hsub = rodas.retry_step(dt, err)
            rejected = True
            continue
        accepted += 1
        X[0, 0], X[0, 1], X[0, 2] = XN[0, 0], XN[0, 1], XN[0, 2]
        f0, f1, f2 = systems.rates(P, 0, X[0, 0], X[0, 1], X[0, 2])
        F[0, 0], F[0, 1], F[0, 2] = f0, f1, f2
        t += dt
        if not last:  # keep the controller's step, not a shortened final one
            hsub, err_prev = rodas.next_step(dt, err, dt_prev, err_prev, accepted > 1, rejected)
            dt_prev = dt
        rejected = False
        event = 0
        if phase == LAT and f0 < 0.0:
            A = max(X[0, 0], 0.0)
            if A <= RELAXED * Aref:
                event = 1
            elif X[0, 1] < 0.0:
                rest = k * A * A * math.sqrt(A) / (2.5 * St * -f0)
                if rest < END_TOL:
                    X[0, 1] -= rest  # the velocity the remaining deformation gives
                    event = 1
        elif phase == RIGID and X[0, 0] >= 0.0:
            event = 2
        if event or last:
            x[0], x[1], x[2] = X[0, 0], X[0, 1], X[0, 2]
            return t, event, hsub, n
    x[0], x[1], x[2] = X[0, 0], X[0, 1], X[0, 2]
    return t, -1, hsub, n


@njit(cache=True, error_model="numpy")
def _pair_step(phase, h, A, v0, ssw, hsub, gap, v, dt, R, m, E, eta, Sc, delta, ck, w, rtol):
    """One pair over one DEM step (SI). Returns the new state and the mean force."""
    x = np.empty(3)
    V = v  # m/s, approach velocity
    t_left = dt
    subs = 0
    if phase == OUT:
        h, A = gap, 0.0
        if gap > Sc:
            if v <= 0.0 or gap - v * dt >= Sc:
                return phase, h, A, v0, ssw, hsub, 0.0, 0, 0
            t_left -= (gap - Sc) / v
            h = Sc
        v0 = abs(v) if v != 0.0 else 1e-9 * Sc / dt
        hsub = 1e-3 * Sc / v0 * min(1.0, stokes(m, v0, eta, R))
    t0 = Sc / v0
    St = stokes(m, v0, eta, R)  # eq. (28)
    eps = elasticity(eta, v0, R, E, Sc)  # eq. (29)
    k = stiffness(eps)  # F_e = k alpha^1.5, dimensionless (eq. 10)
    Aref = initial_deformation(eps)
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
            phase, x, t_left / t0, hsub / t0, k, ck, St, ssw / Sc, w, Aref, rtol)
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
    code = FAILED_STEP_LIMIT if event < 0 else 0  # the rest of the step was not integrated
    if not math.isfinite(force):
        code |= FAILED_NONFINITE
    return phase, h, A, v0, ssw, hsub, force, subs, code


@njit(parallel=True, cache=True, error_model="numpy")
def _step_kernel(phase, h, A, v0, ssw, hsub, gap, v, dt, R, m, E, eta, Sc, delta, ck, w, rtol, force, subs,
                 status):
    for i in prange(phase.shape[0]):
        (phase[i], h[i], A[i], v0[i], ssw[i], hsub[i], force[i], subs[i], status[i]) = _pair_step(
            phase[i], h[i], A[i], v0[i], ssw[i], hsub[i], gap[i], v[i], dt,
            R, m, E, eta, Sc, delta, ck, w, rtol)


@dataclass
class PairState:
    """Per-pair state, arrays of length N (SI).

    ``phase`` (OUT, LAT, RIGID), ``film`` the central film ``S + alpha`` (m;
    kept instead of ``S``, which it determines to the film's own precision),
    ``alpha`` the deformation (m), ``v0`` the approach speed at entry (m/s,
    the pair's velocity scale), ``s_switch`` the separation the rigid phase
    started from (m), ``substep`` the integrator's last sub-step (s).
    """

    phase: np.ndarray
    film: np.ndarray
    alpha: np.ndarray
    v0: np.ndarray
    s_switch: np.ndarray
    substep: np.ndarray

    @classmethod
    def empty(cls, n, gap=np.inf):
        gap = np.broadcast_to(np.asarray(gap, dtype=float), (n,)).copy()
        return cls(np.zeros(n, dtype=np.int64), gap, np.zeros(n), np.ones(n), np.zeros(n), np.zeros(n))

    @property
    def S(self):
        """Separation of the undeformed surfaces (m)."""
        return self.film - self.alpha


def _positive(name, x, allow_inf=False):
    """``x`` as a float if it is a finite positive number (``inf`` allowed with ``allow_inf``:
    a wall), else a ValueError; the test of ``io.params.positive``."""
    x = float(x)
    if not (x > 0.0 and (math.isfinite(x) or (allow_inf and x == math.inf))):
        raise ValueError(f"{name} must be a {'positive number or inf' if allow_inf else 'finite positive number'}"
                         f", got {x!r}")
    return x


class ContactLaw:
    """Normal LAT contact between two bodies in a viscous fluid (SI units).

    Parameters
    ----------
    R1, R2 : float
        Radii (m); ``R2 = inf`` for a plane wall. ``1/R* = 1/R1 + 1/R2``.
    E1, nu1, E2, nu2 : float
        Young's moduli (Pa) and Poisson ratios; ``E2 = inf`` for a rigid
        body. ``1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2`` (eq. 11).
    eta : float
        Viscosity (Pa s).
    cutoff : float
        ``S_c`` (m): no force beyond it; the LAT start happens there.
    min_film : float
        ``delta`` (m), roughness: the rigid phase starts from a film no
        thinner than this (default ``1e-3 cutoff``).
    m1, m2 : float, optional
        Masses (kg); ``m2 = inf`` for a wall. ``1/m* = 1/m1 + 1/m2``.
    rho1, rho2 : float, optional
        Densities (kg/m^3), used for a mass not given (spheres).
    ck : float
        The LAT coefficient of eq. (18), default 0.25.
    ramp : float
        Fraction of the cut-off over which the force sets in (default
        :data:`RAMP`): the force on the bodies is ``phi(S)`` times the model's,
        a smoothstep from 0 at ``S_c`` to 1 at ``(1 - ramp) S_c``, so that it
        is continuous at the cut-off. ``0`` gives the paper's start exactly
        (a jump to the rigid force at ``S_c``).
    """

    def __init__(self, R1, R2, E1, nu1, E2, nu2, eta, cutoff, *, min_film=None,
                 m1=None, m2=None, rho1=None, rho2=None, ck=DEFAULT_CK, ramp=RAMP, rtol=RTOL):
        R1 = _positive("R1", R1)
        R2 = _positive("R2", R2, allow_inf=True)
        E1 = _positive("E1", E1)
        E2 = _positive("E2", E2, allow_inf=True)
        for name, nu in (("nu1", nu1), ("nu2", nu2)):
            if not (math.isfinite(float(nu)) and -1.0 < float(nu) < 0.5):  # as io/params.py
                raise ValueError(f"{name} (Poisson ratio) must lie in (-1, 0.5), got {nu}")
        masses = []
        for name, mi, rho, Ri in (("1", m1, rho1, R1), ("2", m2, rho2, R2)):
            if mi is None:
                if rho is None:
                    raise ValueError(f"give m{name} or rho{name}")
                mi = _positive(f"rho{name}", rho) * 4.0 / 3.0 * math.pi * Ri**3
            masses.append(_positive(f"m{name}", mi, allow_inf=True))
        self.eta = _positive("eta", eta)
        self.cutoff = _positive("cutoff", cutoff)
        self.min_film = _positive("min_film", 1e-3 * self.cutoff if min_film is None else min_film)
        if self.min_film >= self.cutoff:
            raise ValueError("min_film must be smaller than cutoff")
        if not 0.0 < ck <= 0.5:
            raise ValueError("ck must satisfy 0 < ck <= 0.5")
        self.ck = float(ck)
        if not (math.isfinite(ramp) and 0.0 <= ramp < 1.0):
            raise ValueError(f"ramp must be in [0, 1), got {ramp}")
        self.ramp = float(ramp)
        self.rtol = float(rtol)
        self.R = 1.0 / (1.0 / R1 + 1.0 / R2)
        self.m = 1.0 / (1.0 / masses[0] + 1.0 / masses[1])
        self.E = 1.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)
        if not math.isfinite(self.m):
            raise ValueError("at least one body needs a finite mass")

    # -- the collision's dimensionless numbers ------------------------------
    def stokes(self, v):
        """``St = m* v / (6 pi eta R*^2)`` (eq. 28) at impact speed ``v`` (m/s)."""
        return stokes(self.m, np.asarray(v, dtype=float), self.eta, self.R)

    def elasticity(self, v):
        """``eps = 4 eta v R*^1.5 / (pi E* S_c^2.5)`` (eq. 29) with ``S0 = S_c``."""
        return elasticity(self.eta, np.asarray(v, dtype=float), self.R, self.E, self.cutoff)

    def force_scale(self, v):
        """``F0 = 6 pi eta v R*^2 / S_c`` (N), the rigid force at the cut-off."""
        return force_scale(self.eta, np.asarray(v, dtype=float), self.R, self.cutoff)

    def restitution(self, v):
        """Restitution at impact speed ``v`` from the table (interpolated)."""
        from ehdcollide.dem.table import restitution

        return restitution(self.stokes(v), self.elasticity(v), ck=self.ck)

    # -- time stepping -------------------------------------------------------
    def new_state(self, n, gap=np.inf) -> PairState:
        """State of ``n`` pairs out of range (``gap``: initial gaps, m)."""
        return PairState.empty(n, gap)

    def step(self, state: PairState, gap, v, dt, *, return_info=False):
        """Advance the pairs over ``dt`` (s); return the mean normal forces (N).

        ``gap`` (m): surface gaps from the DEM positions at the start of the
        step (read only for pairs out of range); ``v`` (m/s): approach
        velocities ``-dS/dt`` at the start of the step. A positive force pushes
        the bodies apart. Updates ``state`` in place. With ``return_info``
        returns ``(force, {"substeps": ..., "status": ...})``: the RODAS
        sub-steps per pair of this call (also kept, for existing scripts, as
        ``last_substeps``; that attribute is shared by all callers of this
        law) and a status code per pair (:mod:`ehdcollide.core.outcome`): 0,
        or ``FAILED_STEP_LIMIT`` when the sub-step limit :data:`MAX_SUBSTEPS`
        stopped the integration before the end of the step (the force is then
        the mean over the part integrated), ``FAILED_NONFINITE`` for a
        non-finite force. Without ``return_info`` such pairs raise a
        ``RuntimeError``: a truncated step is never passed off silently.
        """
        n = state.phase.shape[0]
        gap = np.ascontiguousarray(np.broadcast_to(np.asarray(gap, dtype=float), (n,)))
        v = np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=float), (n,)))
        dt = float(dt)
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError("dt must be finite and > 0")
        if not np.all(np.isfinite(v)):
            raise ValueError("v must be finite")
        if np.any(np.isnan(gap)):
            raise ValueError("gap must not be NaN")
        force = np.empty(n)
        subs = np.empty(n, dtype=np.int64)
        status = np.empty(n, dtype=np.int64)
        _step_kernel(state.phase, state.film, state.alpha, state.v0, state.s_switch, state.substep,
                     gap, v, dt, self.R, self.m, self.E, self.eta, self.cutoff, self.min_film,
                     self.ck, self.ramp, self.rtol, force, subs, status)
        self.last_substeps = subs
        if return_info:
            return force, {"substeps": subs, "status": status}
        bad = np.flatnonzero(status)
        if bad.size:
            raise RuntimeError(f"contact law: {bad.size} pair(s) not integrated over the step "
                               f"(first: pair {bad[0]}, {'; '.join(describe(status[bad[0]]))}); "
                               "use a shorter dt, or step(..., return_info=True) to handle them")
        return force
