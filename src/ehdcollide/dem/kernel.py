"""The compiled pair step of the wet contact law (:mod:`ehdcollide.dem.law`), SI units.

:func:`step_pairs` advances all pairs of one DEM step: per pair the reduced
radius, mass and modulus of eq. (11) from the particles' inverses, then the
phases OUT -> LAT -> RIGID / SOLID of :mod:`ehdcollide.dem.law` within the
step: the film with the RODAS core (:mod:`ehdcollide.solvers.rodas` on the
systems of :mod:`ehdcollide.solvers.systems`), the solid contact with
:func:`ehdcollide.dem.solid.integrate`. The state rows are those of
:mod:`ehdcollide.dem.pairs`, updated in place. A film pair that changes
slowly over the step (suction, or an approaching film whose deformation is
small against its gap) is first offered to the fast path
(:func:`ehdcollide.dem.fast_path.fast_step`), one step of the rigid film (an
approaching one with the LAT corrections to second order) with error bounds
(docs/contact.md, the fast path).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

import ehdcollide.core.jit_cache  # noqa: F401 (the cache's stamp covers imported modules)
from ehdcollide.core import outcome
from ehdcollide.core.scaling import RELAXED, elasticity, initial_deformation, stiffness, stokes
from ehdcollide.dem import solid
from ehdcollide.dem.batch import END_TOL
from ehdcollide.dem.fast_path import fast_step
from ehdcollide.dem.pairs import LAT, OUT, RIGID, SOLID
from ehdcollide.models.ck_auto import CK_FLOOR, CK_MAX, CS_MIN
from ehdcollide.solvers import rodas, systems

#: Status: the stage at the end of the step (``status & STAGE_MASK``).
OUT_OF_RANGE, FILM_APPROACH, FILM_REBOUND, SUCTION, SOLID_CONTACT = 0, 1, 2, 3, 4
STAGE_MASK = 0xFF
#: Status flags (bits of :mod:`ehdcollide.core.outcome`).
SUBSTEP_LIMIT = outcome.FAILED_STEP_LIMIT
NONFINITE = outcome.FAILED_NONFINITE
#: A film pair's force is flagged :data:`UNRESOLVED` when the rigid force of eq. (7) at its gap,
#: ``6 pi eta R*^2 |v| / S``, gives in a step a velocity change below this fraction of ``|v|``.
RESOLUTION = 1e-12
#: Status flag (beyond the stage byte and the failure bits): the film force is beyond the step's
#: resolution (:data:`RESOLUTION`; e.g. a mass of 1e300 kg): the velocity change it would give is
#: lost to rounding, and the force returned may be 0. Not a failure: it changes no DEM motion.
UNRESOLVED = 1 << 16
STAGES = {OUT_OF_RANGE: "out of range", FILM_APPROACH: "film, approach", FILM_REBOUND: "film, rebound",
          SUCTION: "suction (rigid film, separating)", SOLID_CONTACT: "solid contact"}

assert (LAT, RIGID) == (systems.LAT, systems.RIGID)


@njit(cache=True, inline="always", error_model="numpy")
def _event(phase, x0, x1, x2, f0, k, St, Aref, ya):
    """The event at a sub-step's end (``x``, ``f0 = x0'``): 0 none, 1 the deformation has
    relaxed (LAT), 2 out of range (RIGID), 3 the film at the roughness (LAT)."""
    if phase == LAT and x2 <= ya + 1e-6:  # (within 1e-6 of h_a)
        return 3
    if phase == LAT and f0 < 0.0:
        A = max(x0, 0.0)
        if A <= RELAXED * Aref:
            return 1
        if x1 < 0.0 and k * A * A * math.sqrt(A) / (2.5 * St * -f0) < END_TOL:
            return 1
    if phase == RIGID and x0 >= 0.0:
        return 2
    return 0


@njit(cache=True, error_model="numpy")
def _integrate(phase, X0, X1, X2, T, hsub, k, ck, cs, St, ssw, w, pic, Aref, ya, rtol, max_sub):
    """Advance the film ``(X0, X1, X2)`` over dimensionless time ``T`` in ``phase``.

    The RODAS core (:func:`ehdcollide.solvers.rodas.attempt_one`) on the
    system ``phase`` of :mod:`ehdcollide.solvers.systems` (``pic``: the
    cavitation floor of RIGID, ``-inf`` none). First one step over
    all of ``T`` (the fast path of a film that changes slowly over the DEM
    step): kept when its error estimate is within the tolerance and no event
    falls at its end; otherwise it is discarded (counted as a sub-step) and
    the sub-steps go on from ``hsub`` under the step control. Stops early on
    an event: the deformation has relaxed (LAT, 1), the pair has left the
    range ``S >= 1`` (RIGID, 2), the film has thinned to the roughness
    ``ln h = ya`` (LAT, 3; located by a secant on the sub-step). Returns
    ``(time advanced, event, next sub-step, sub-steps, X0, X1, X2)``; event -1:
    the sub-step limit.
    """
    fl = Aref if phase == LAT else 1.0
    F0, F1, F2 = systems.rates_cs(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2)
    J = systems.jacobian_cs(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2)  # at X (fresh: a retry from X keeps it)
    fresh = True
    n = 0
    if T > hsub and (phase == RIGID or T <= 4.0 * hsub) and max_sub > 1:  # the whole step at once
        n += 1
        N0, N1, N2, err = rodas.attempt_with(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2, F0, F1, F2, J, T, fl, rtol)
        if err <= 1.0 and not (phase == LAT and N2 < ya + 1e-6):
            f0, _, _ = systems.rates_cs(phase, k, ck, cs, St, ssw, w, pic, N0, N1, N2)
            if _event(phase, N0, N1, N2, f0, k, St, Aref, ya) == 0:
                return T, 0, hsub, n, N0, N1, N2
    t = 0.0
    accepted = 0
    rejected = False
    dt_prev, err_prev = hsub, 1.0
    land = 0.0  # > 0: the sub-step aimed at the roughness
    while n < max_sub:
        n += 1
        if land > 0.0:
            dt, last = land, False
        else:
            last = hsub >= T - t
            dt = T - t if last else hsub
        if not fresh:
            J = systems.jacobian_cs(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2)
            fresh = True
        N0, N1, N2, err = rodas.attempt_with(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2, F0, F1, F2, J, dt, fl, rtol)
        if not err <= 1.0:
            hsub = rodas.retry_step(dt, err)
            rejected = True
            land = 0.0
            continue
        if phase == LAT and N2 < ya - 1e-6:  # past the roughness: aim at it
            land = dt * (X2 - ya) / (X2 - N2)
            continue
        accepted += 1
        X0, X1, X2 = N0, N1, N2
        F0, F1, F2 = systems.rates_cs(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2)
        fresh = False
        t += dt
        if not last and land <= 0.0:  # keep the controller's step, not a shortened one
            hsub, err_prev = rodas.next_step(dt, err, dt_prev, err_prev, accepted > 1, rejected)
            dt_prev = dt
        rejected = False
        land = 0.0
        event = _event(phase, X0, X1, X2, F0, k, St, Aref, ya)
        if event == 1 and Aref * RELAXED < max(X0, 0.0):  # the velocity the remaining deformation gives
            A = max(X0, 0.0)
            X1 -= k * A * A * math.sqrt(A) / (2.5 * St * -F0)
        if event or last:
            return (T if last and not event else t), event, hsub, n, X0, X1, X2
    return t, -1, hsub, n, X0, X1, X2


#: eq. (29) compiled with ``afn`` (``R^1.5``, ``S0^2.5`` by ``sqrt``), for :func:`_numbers`.
elasticity_afn = njit(cache=True, error_model="numpy", fastmath={"afn"})(elasticity)


@njit(cache=True, inline="always", error_model="numpy")
def _numbers(m, v0, eta, R, E, Sc):
    """``(St, k, alpha0)`` of a pair at ``v0`` (eqs. 28, 10, 29), once per pair-step."""
    St = stokes(m, v0, eta, R)
    eps = elasticity_afn(eta, v0, R, E, Sc)  # (sqrt, not pow)
    return St, stiffness(eps), initial_deformation(eps)


@njit(cache=True, inline="always", error_model="numpy")
def _bilinear(lnS, lnE, grid, x, y, lo, hi):
    """``grid`` (``len(lnS) x len(lnE)``) bilinear at ``(x, y)`` clamped to the grid, then to ``[lo, hi]``
    (:func:`ehdcollide.models.ck_auto.interpolate`)."""
    x = min(max(x, lnS[0]), lnS[-1])
    y = min(max(y, lnE[0]), lnE[-1])
    i = min(max(np.searchsorted(lnS, x) - 1, 0), lnS.size - 2)
    j = min(max(np.searchsorted(lnE, y) - 1, 0), lnE.size - 2)
    t = (x - lnS[i]) / (lnS[i + 1] - lnS[i])
    u = (y - lnE[j]) / (lnE[j + 1] - lnE[j])
    f = ((1.0 - t) * (1.0 - u) * grid[i, j] + t * (1.0 - u) * grid[i + 1, j]
         + (1.0 - t) * u * grid[i, j + 1] + t * u * grid[i + 1, j + 1])
    return min(max(f, lo), hi)


@njit(cache=True, inline="always", error_model="numpy")
def closure(m, v0, eta, R, E, Sc, ck, lnS, lnE, table):
    """``(ck, cs)`` of a pair: ``(ck, 1)`` (eq. 27 as written) for an empty table; else ``ck = "auto"``, the
    calibration's ``(ck, cs)`` at the pair's own ``St``, ``eps`` at its ``v0`` (eqs. 28, 29, ``S0 = S_c``;
    ``table[0]``, ``table[1]``: the ``ck`` and ``cs`` grids over ``ln St x ln eps``;
    :mod:`ehdcollide.models.ck_auto`)."""
    if lnS.size == 0:
        return ck, 1.0
    x = math.log(stokes(m, v0, eta, R))
    y = math.log(elasticity_afn(eta, v0, R, E, Sc))
    return (_bilinear(lnS, lnE, table[0], x, y, CK_FLOOR, CK_MAX),
            _bilinear(lnS, lnE, table[1], x, y, CS_MIN, 1.0))


@njit(cache=True, error_model="numpy")
def _follow_deformation(h, A, v_end, v, corr, dt, hsub, Sc, ck, cs, v0, rtol, k, St, Aref):
    """``(dA, hsub)``: the deformation's share (m) of a DEM shift of a film pair (LAT, ``follow``).

    Over the step the DEM has moved the surfaces by ``corr`` from where the
    law had them and changed their approach speed from the film's ``v_end``
    to ``v``, gradually. The deformation relaxes towards the film's load at
    the rate ``lam = -dA'/dA`` at fixed ``S`` (``A' = V + h'``, eq. 27 with
    ``h = S + A``): where ``lam dt >> 1`` it has followed and sits where its
    rate ``A'`` is what it was at ``(A, v_end, h)`` (one Newton step from
    ``A`` at ``(v, h + corr)``); where ``lam dt << 1`` it has not moved
    (``dA = 0``, the film takes the shift). In between, the share that a
    relaxation of rate ``lam`` follows of a change spread evenly over the
    step, ``f = 1 - (1 - exp(-lam dt)) / (lam dt)``. Where the projection is
    large against the tolerance, the sub-step starts at ``2/lam`` (what it
    leaves relaxes over ``1/lam``). Without it the film alone took every
    shift and the sub-steps resolved the relaxation that followed at each DEM
    step (docs/contact.md, cost). ``k``, ``St``, ``Aref = alpha0``: the pair's
    numbers at ``v0`` (:func:`_numbers`); ``ck``, ``cs``: its closure (:func:`closure`).
    """
    hd = (h + corr) / Sc
    y = math.log(hd)
    G0, _, _, _ = systems.lat_rates(A / Sc, v_end / v0, math.log(h / Sc), k, ck, St, cs)
    G, _, _, _ = systems.lat_rates(A / Sc, v / v0, y, k, ck, St, cs)
    G -= G0
    JAA, _, JAy, _, _, _, _ = systems.lat_jacobian(A / Sc, v / v0, y, k, ck, St, cs)
    dAdA = JAA + JAy / hd  # d A'/d A at fixed S (dy/dA = 1/h)
    lamT = -dAdA * dt * v0 / Sc  # the step in units t0 = S_c / v0
    if not lamT > 1e-3:
        return 0.0, hsub
    f = 1.0 - (1.0 - math.exp(-lamT)) / lamT
    dA = f * max(-G / dAdA * Sc, -A)
    if lamT > 1.0 and abs(dA) > 10.0 * rtol * (A + Aref * Sc):
        hsub = min(hsub, 2.0 * dt / lamT)  # what the projection leaves relaxes over 1/lam
    return dA, hsub


@njit(cache=True, inline="always", error_model="numpy")
def _keep_film(row, phase, gap, S0, S, A, V, v, dt, im, v0, ssw, hsub, onset):
    """Write the row of a film pair stepped by :func:`fast_step`; ``(force, status, 1)``."""
    if phase == LAT:
        ssw = V  # the film's approach speed at the end of the step (for follow)
    row[0], row[1], row[2], row[3] = phase, S + A, A, v0
    row[4], row[5], row[6] = ssw, hsub, onset
    row[7] = gap + (S - S0)
    return (v - V) / (im * dt), (FILM_APPROACH if phase == LAT else SUCTION), 1


@njit(cache=True, error_model="numpy")
def _separation(phase, h, A, ha):
    """``S`` of the undeformed surfaces from a state (m)."""
    return ha - A if phase == SOLID else h - A


@njit(cache=True, inline="always", error_model="numpy")
def _unresolved(status, gap, v, dt, iR, im, eta, hmin):
    """:data:`UNRESOLVED` for a pair in the film at the end of the step (``status``), moving (``v != 0``), whose
    rigid force at ``S = max(gap, hmin)`` (eq. 7) cannot change its speed in ``dt``:
    ``6 pi eta R*^2/S dt < RESOLUTION m*``, multiplied out by ``1/R*^2``, ``1/m*`` and ``S``; else 0."""
    stage = status & STAGE_MASK
    if (stage == FILM_APPROACH or stage == FILM_REBOUND or stage == SUCTION) and v != 0.0 and (
            6.0 * math.pi * eta * dt * im < RESOLUTION * (iR * iR) * max(gap, hmin)):
        return UNRESOLVED
    return 0


@njit(cache=True, inline="always", error_model="numpy")
def pair_step(row, gap, v, dt, iR, im, cp, eta, Sc, ha, hmin, pcav, ck, w, rtol, rigid_tol, cdamp, follow,
              max_sub, lnS, lnE, table):
    """One pair over one DEM step (SI); updates its state ``row`` (:mod:`ehdcollide.dem.pairs`) in place.
    Returns ``(force, status, sub-steps)``. ``iR, im, cp``: the pair's ``1/R*``, ``1/m*``, ``1/E*`` (eq. 11).

    ``pcav`` (Pa, ``-inf``: none): the cavitation pressure, made dimensionless with the pair's own
    scales, ``Pi_cav = p_cav S_c^2/(eta v0 R*)`` (the ``S0 = S_c`` of the law's start).

    ``lnS, lnE, table``: the calibration of ``ck = "auto"`` (:func:`closure`; empty: ``ck`` for every pair).
    The fast path's LAT manifold has ``cs = 1``: a film pair whose closure has ``cs < 1`` takes the full step.

    Inlined into its caller (``inline="always"``): a pair that stays out or takes the fast path
    (:func:`fast_step`) costs no call with the row as argument (a call took about as long as the
    fast path itself, ``benchmarks/bench_law_dense.py``); the others go on in :func:`_full_step`."""
    phase = int(row[0])
    if phase == OUT and gap > Sc and (v <= 0.0 or gap - v * dt >= Sc):  # stays out: no force
        row[1], row[2] = gap, 0.0
        return 0.0, OUT_OF_RANGE, 0
    cs = 1.0
    if lnS.size and phase != OUT:
        ck, cs = closure(1.0 / im, row[3], eta, 1.0 / iR, 1.0 / cp, Sc, ck, lnS, lnE, table)
    if phase == RIGID or (phase == LAT and cs == 1.0):  # the fast path
        A, v0 = row[2], row[3]
        shift = gap - row[7] if follow else 0.0
        S = row[1] - A + shift
        ok, Se, Ae, Ve = fast_step(phase, S, A, v, dt, iR, im, cp, eta, Sc, ha, ck, w, v0, row[4], pcav, rtol,
                                    rigid_tol, follow, shift)
        if ok:
            return _keep_film(row, phase, gap, S, Se, Ae, Ve, v, dt, im, v0, row[4], row[5], row[6])
    return _full_step(row, gap, v, dt, 1.0 / iR, 1.0 / im, 1.0 / cp, eta, Sc, ha, hmin, pcav, ck, w, rtol, cdamp,
                      follow, max_sub, lnS, lnE, table)


@njit(cache=True, error_model="numpy")
def _full_step(row, gap, v, dt, R, m, E, eta, Sc, ha, hmin, pcav, ck, w, rtol, cdamp, follow, max_sub, lnS, lnE,
               table):
    """:func:`pair_step` of a pair that does not take the fast path: the phases within the step."""
    phase = int(row[0])
    h, A, v0, ssw = row[1], row[2], row[3], row[4]
    hsub, onset, gnext = row[5], row[6], row[7]
    V = v  # m/s, approach velocity
    t_left = dt
    subs = 0
    flag = 0
    Kh = 4.0 / 3.0 * E * math.sqrt(R)  # Hertz, F = Kh delta^1.5 (eq. 10)
    St = k = Aref = 0.0
    ck0, cs = ck, 1.0
    if phase != OUT:  # eqs. (28, 10, 29): the pair's numbers at its v0 (anew where v0 is set anew, below)
        St, k, Aref = _numbers(m, v0, eta, R, E, Sc)
        ck, cs = closure(m, v0, eta, R, E, Sc, ck0, lnS, lnE, table)
    if phase != OUT and follow:  # move the pair with the DEM positions
        corr = gap - gnext
        if phase == SOLID:
            A -= corr
        elif phase == LAT:
            dA, hsub = _follow_deformation(h, A, ssw, v, corr, dt, hsub, Sc, ck, cs, v0, rtol, k, St, Aref)
            A += dA
            h += corr + dA
        else:
            h += corr
        S = _separation(phase, h, A, ha)
        if phase == SOLID and A <= 0.0 and V < 0.0:  # parted
            phase, A, h, ssw = RIGID, 0.0, max(S, hmin), max(ha, hmin)
        if S >= Sc and phase != SOLID:
            phase = OUT
        elif phase != SOLID and h <= ha:
            phase, A, onset, h = SOLID, ha - S, ha - S, ha
    S_start = gap if phase == OUT else _separation(phase, h, A, ha)
    if phase == OUT:
        h, A = gap, 0.0
        if gap > Sc:
            if v <= 0.0 or gap - v * dt >= Sc:
                row[0], row[1], row[2] = OUT, gap, 0.0
                return 0.0, OUT_OF_RANGE, 0
            t_left -= (gap - Sc) / v
            h = Sc
        v0 = abs(v) if v != 0.0 else 1e-9 * Sc / dt
        St, k, Aref = _numbers(m, v0, eta, R, E, Sc)
        ck, cs = closure(m, v0, eta, R, E, Sc, ck0, lnS, lnE, table)
        hsub = 1e-3 * Sc / v0 * min(1.0, St)
        if h <= ha:
            phase, A, onset, h = SOLID, ha - h, 0.0, ha
    t0 = Sc / v0
    ya = math.log(ha / Sc) if ha > 0.0 else -math.inf
    pic = pcav * Sc * Sc / (eta * v0 * R)  # eq. (C2)'s Pi_cav in the pair's scales
    if phase == OUT:
        if v > 0.0:
            phase = LAT
            A = Sc * ((V / v0) / (h / Sc) / k) ** (2.0 / 3.0)  # F_e(alpha) = eq. (7)
            h = h + A
        else:
            phase, ssw = RIGID, h
    event = 0
    for _ in range(16):  # phase changes within one DEM step
        if t_left <= 1e-12 * dt or phase == OUT:  # (what is left is round-off)
            break
        if phase == SOLID:
            dsc, vsc = solid.scales(max(A, 0.0), V, m, Kh)
            dsc = max(dsc, 1e-9 * hmin)
            vsc = max(vsc, 1e-9 * hmin / dt)
            hs = min(hsub, 0.02 * dsc / vsc)
            d, V, used, event, hsub, n = solid.integrate(
                A, V, t_left, hs, m, Kh, cdamp * math.sqrt(m * Kh), onset, rtol, dsc, vsc, max_sub - subs)
            subs += n
            t_left -= used
            A = d
            if event == 1:  # parted: the film's rigid phase, suction from h_a
                phase, A = RIGID, 0.0
                h = ssw = max(ha, hmin)
            if event < 0:
                break
            continue
        if phase == RIGID and V > 0.0:  # approaching again: LAT, same force
            S = h
            F = (V / v0) * (Sc / S) * (1.0 - ssw / S)
            A = Sc * (max(F, 0.0) / k) ** (2.0 / 3.0)
            h = S + A
            phase = LAT
        if phase == LAT:
            X0, X1, X2 = A / Sc, V / v0, math.log(h / Sc)
        else:
            X0, X1, X2 = math.log(h / Sc), V / v0, 0.0
        used, event, hs, n, X0, X1, X2 = _integrate(
            phase, X0, X1, X2, t_left / t0, hsub / t0, k, ck, cs, St, ssw / Sc, w, pic, Aref, ya, rtol, max_sub - subs)
        subs += n
        hsub = hs * t0
        t_left -= used * t0
        V = X1 * v0
        if phase == LAT:
            A, h = X0 * Sc, math.exp(X2) * Sc
            if h - A >= Sc and V < 0.0:  # left the range still deformed
                h = h - A - V * t_left
                phase, A = OUT, 0.0
                t_left = 0.0
            elif event == 3:  # the film has thinned to the roughness: solid contact
                phase, A, onset = SOLID, ha - (h - A), ha - (h - A)
                h = ha
            elif event == 1:
                phase, A = RIGID, 0.0
                h = max(h, hmin)
                ssw = h
        else:
            h = math.exp(X0) * Sc
            if event == 2:
                phase = OUT
                h -= V * t_left  # free flight for the rest of the step
                t_left = 0.0
        if event < 0:
            break
    if event < 0:
        flag |= SUBSTEP_LIMIT  # the rest of the step was not integrated
    force = m * (v - V) / dt
    S_end = h if phase == OUT else _separation(phase, h, A, ha)
    if not (math.isfinite(force) and math.isfinite(S_end) and math.isfinite(A)):
        row[0], row[1], row[2] = OUT, gap, 0.0
        return 0.0, OUT_OF_RANGE | flag | NONFINITE, subs
    if phase == LAT:
        ssw = V  # the film's approach speed at the end of the step (for follow)
    row[0], row[1], row[2], row[3] = phase, h, A, v0
    row[4], row[5], row[6] = ssw, hsub, onset
    row[7] = gap + (S_end - S_start)
    if phase == OUT:
        stage = OUT_OF_RANGE
    elif phase == LAT:
        stage = FILM_APPROACH if V > 0.0 else FILM_REBOUND
    elif phase == RIGID:
        stage = SUCTION
    else:
        stage = SOLID_CONTACT
    return force, stage | flag, subs


@njit(cache=True, inline="always", error_model="numpy")
def reduced_inverses(a, b, inv_R, inv_m, comp, wall_inv_m, wall_comp):
    """``(1/R*, 1/m*, 1/E*)`` of the pair ``(a, b)`` (eq. 11) from the particles' inverses (``b < 0``: the wall)."""
    iR, im, cp = inv_R[a], inv_m[a], comp[a]
    if b >= 0:
        return iR + inv_R[b], im + inv_m[b], cp + comp[b]
    return iR, im + wall_inv_m, cp + wall_comp


def step_pairs(data, i, j, gap, v, dt, inv_R, inv_m, comp, wall_inv_m, wall_comp,
                eta, Sc, ha, hmin, pcav, ck, w, rtol, rigid_tol, cdamp, follow, max_sub, lnS, lnE, table, force,
                status, subs):
    """All pairs of one DEM step: the reduced quantities (eq. 11), `pair_step` (``lnS, lnE, table``: its
    ``ck = "auto"``, empty for none) and :func:`_unresolved` of its status (the C++ ``ehd::pair_step`` flags it
    itself)."""
    for p in prange(data.shape[0]):
        iR, im, cp = reduced_inverses(i[p], j[p], inv_R, inv_m, comp, wall_inv_m, wall_comp)
        force[p], s, subs[p] = pair_step(
            data[p], gap[p], v[p], dt, iR, im, cp,
            eta, Sc, ha, hmin, pcav, ck, w, rtol, rigid_tol, cdamp, follow, max_sub, lnS, lnE, table)
        status[p] = s | _unresolved(s, gap[p], v[p], dt, iR, im, eta, hmin)


#: :func:`step_pairs` compiled parallel (``prange`` over the pairs) and serial.
step_parallel = njit(parallel=True, cache=True, error_model="numpy")(step_pairs)
step_serial = njit(cache=True, error_model="numpy")(step_pairs)


def dry_pairs(data, i, j, gap, v, inv_R, inv_m, comp, wall_inv_m, wall_comp, cdamp, force, status):
    """:func:`step_pairs` of the dry limit (``film=False``): per pair :func:`ehdcollide.dem.solid.dry_step`."""
    for p in prange(data.shape[0]):
        iR, im, cp = reduced_inverses(i[p], j[p], inv_R, inv_m, comp, wall_inv_m, wall_comp)
        f, touch = solid.dry_step(data[p], gap[p], v[p], iR, im, cp, cdamp)
        force[p] = f
        status[p] = SOLID_CONTACT if touch else OUT_OF_RANGE


#: :func:`dry_pairs` compiled serial (its work per pair is a few operations).
dry_serial = njit(cache=True, error_model="numpy")(dry_pairs)
