"""The wet contact law for DEM codes: LAT film, rigid suction, solid contact (SI units).

:class:`WetContact` serves every pair of a polydisperse system: per-particle
radius, mass and material (:class:`~ehdcollide.dem.particles.Particles`),
walls, one fluid. Each DEM step the pairs come as index arrays ``(i, j)``
(``j < 0``: the wall) with their surface gaps and normal approach speeds;
:meth:`WetContact.step` advances them all in one compiled parallel call and
returns the mean normal force over the step and a status per pair. The
per-pair film state is a :class:`~ehdcollide.dem.pairs.PairState` (rows of
floats), kept across neighbour-list rebuilds by a
:class:`~ehdcollide.dem.pairs.PairStore` keyed by the two particle ids.
With ``tangential=True``, :meth:`WetContact.step_contacts` steps full 3-d
contacts: the normal step, then the tangential, rolling and twisting forces
and torques of :mod:`ehdcollide.dem.tangential` (lubrication in the film;
LAMMPS's ``mindlin``, ``sds``, ``marshall`` in solid contact) with a
per-contact history.

Phases of a pair (see docs/contact.md)
--------------------------------------
``OUT`` (``S > S_c``): no force; the DEM gap is the pair's ``S``.
``LAT``: from the cut-off in, the LAT model (eqs. 10, 21-27), started as in
    the paper with ``S0 = S_c`` (:mod:`ehdcollide.dem.contact` documents the
    start, the onset ramp and the mean force over the step).
``RIGID``: once the deformation has relaxed on the rebound, eq. (7) with its
    suction from ``S_sw = max(film, min_film)``; back to ``LAT`` when approaching.
    With ``cavitation_pressure`` the suction's film pressure is floored at
    ``p_cav`` (:mod:`ehdcollide.models.cavitation`, eqs. C2, C3).
``SOLID``: when the film has thinned to the roughness ``h_a`` (or the DEM
    passes a gap ``<= h_a`` for a pair out of range: an overlap), Hertz on the
    overlap ``delta = h_a - S`` with a damping of dry restitution ``e_dry``
    (:mod:`ehdcollide.dem.solid`); its force equals the film's at the switch.
    When the surfaces part (``delta = 0``) the rigid phase follows, with
    suction from ``S_sw = h_a``.

``film=False`` (the dry limit) keeps only the solid contact: Hertz with its
damping on an overlap ``gap < 0`` at the step's start, ``SOLID`` or ``OUT``.

Status per pair (:meth:`WetContact.step`): the stage at the end of the step
(``status & STAGE_MASK``: :data:`OUT_OF_RANGE`, :data:`FILM_APPROACH`,
:data:`FILM_REBOUND`, :data:`SUCTION`, :data:`SOLID_CONTACT`) plus the flags
:data:`SUBSTEP_LIMIT` (the sub-step limit stopped the integration before the
end of the step: the force is the mean over the part integrated) and
:data:`NONFINITE` (non-finite state: force 0, pair reset out of range), the
failure bits of :mod:`ehdcollide.core.outcome`, and :data:`UNRESOLVED` (not a
failure: the film force is below what the step resolves).

Inputs are refused up front (:class:`~ehdcollide.core.errors.InputError`
naming the argument and the first bad pair) where the law cannot represent
them: every number through :mod:`ehdcollide.core.numbers`, a speed outside
``[V_MIN, V_MAX]`` other than 0.
"""

from __future__ import annotations

import math

import numpy as np

from ehdcollide.core.errors import InputError
from ehdcollide.core.numbers import flag, real_array, real_number
from ehdcollide.core.scaling import elasticity, stokes
from ehdcollide.dem import solid, tangential
from ehdcollide.dem.bridge import BridgeLaw
from ehdcollide.dem.kernel import (
    FILM_APPROACH,
    FILM_REBOUND,
    NONFINITE,
    OUT_OF_RANGE,
    RESOLUTION,
    SOLID_CONTACT,
    STAGE_MASK,
    STAGES,
    SUBSTEP_LIMIT,
    SUCTION,
    UNRESOLVED,
    dry_serial,
    step_parallel,
    step_serial,
)
from ehdcollide.dem.pairs import NCOL, SOLID, PairState, pair_key
from ehdcollide.dem.particles import Particles, Wall, positive_number
from ehdcollide.models import ck_auto
from ehdcollide.models.lat import DEFAULT_CK

__all__ = ["WetContact", "OUT_OF_RANGE", "FILM_APPROACH", "FILM_REBOUND", "SUCTION", "SOLID_CONTACT",
           "STAGE_MASK", "STAGES", "SUBSTEP_LIMIT", "NONFINITE", "RTOL", "RAMP", "MAX_SUBSTEPS", "RIGID_TOL",
           "E_DRY_MIN", "V_MIN", "V_MAX", "RESOLUTION", "UNRESOLVED"]

#: Relative tolerance of the sub-steps.
RTOL = 1e-6
#: Default onset of the force: the outer 2 % of the cut-off.
RAMP = 0.02
#: Default relative force error allowed for stepping an approaching film pair as a rigid film
#: (the fast path of :func:`ehdcollide.dem.fast_path.fast_step`; docs/contact.md, cost).
RIGID_TOL = 1e-3
#: Sub-steps allowed per pair and DEM step (all phases together).
MAX_SUBSTEPS = 100_000
#: The largest ``max_substeps`` accepted (the kernel counts in int64).
MAX_SUBSTEPS_LIMIT = 2**62
#: The smallest ``e_dry``: its damping (c = 1118, e ~ 1.25/c^2) keeps a dry impact for ~4c Hertz
#: time units; measured through the DEM loop, the rebound is within 4 % of e_dry at Hertz time / 20.
E_DRY_MIN = 1e-6
#: Speeds (m/s) that the law represents: 0 (at rest) or V_MIN <= |v| <= V_MAX. Below V_MIN (near
#: 1e-115 m/s, whatever the pair) the film's start runs to the sub-step limit; up to 1e50 m/s a pair
#: rebounds within the step with the mean force 2 m* v / dt, at 1e60 m/s the law gave a force 0 with
#: status SUCTION. Both bounds leave a margin of 1e10 or more.
V_MIN = 1e-100
V_MAX = 1e40
#: Fewer pairs than this are stepped on the calling thread: waking the thread
#: pool costs more than they do (tens of ms on a loaded machine).
PARALLEL_FROM = 256

def _aligned(name, x, n):
    """``x`` broadcast to ``n`` values, one per pair, or an InputError."""
    if isinstance(x, np.ma.MaskedArray) or isinstance(x, (str, bytes)):
        raise InputError(f"{name} must be an array of numbers, got {type(x).__name__}")
    try:
        return np.ascontiguousarray(np.broadcast_to(np.asarray(x), (n,)))
    except (ValueError, TypeError):
        raise InputError(f"{name} must have one value per pair ({n}), got shape {np.shape(x)}") from None


def _finite(name, x, n):
    """``x`` as ``n`` finite floats, one per pair (:func:`~ehdcollide.core.numbers.real_array`)."""
    return _aligned(name, real_array(name, x, item="pair"), n)


def _nonnegative(name, x):
    x = float(x)
    if not (math.isfinite(x) and x >= 0.0):
        raise InputError(f"{name} must be a finite number >= 0, got {x!r}")
    return x


def _closure_table(ck):
    """``(lnS, lnE, table)`` of ``ck = "auto"`` (:data:`ehdcollide.models.ck_auto.DATA_FILE`: ``ln St``,
    ``ln eps`` and the ``ck``, ``cs`` grids stacked), empty arrays for a number."""
    if ck != ck_auto.AUTO:
        return np.empty(0), np.empty(0), np.empty((2, 0, 0))
    data = ck_auto.load_calibration()
    if data["choice"] != "table" or "cs" not in data:
        raise InputError("ck: 'auto' per pair needs a table calibration with cs (ehd calibrate --from-table)")
    return (np.log(np.asarray(data["St"], dtype=float)), np.log(np.asarray(data["eps"], dtype=float)),
            np.ascontiguousarray(np.stack([data["ck"], data["cs"]]).astype(float)))


class WetContact:
    """The wet normal contact law for the pairs of a DEM system (SI units).

    Parameters
    ----------
    particles : Particles
        Radius, mass and material of every particle.
    viscosity : float
        ``eta`` (Pa s) of the fluid.
    cutoff : float
        ``S_c`` (m): no force beyond it; the LAT start happens there
        (docs/contact.md: how to choose it).
    roughness : float
        ``h_a`` (m): the film at which the asperities touch (solid contact);
        default ``1e-3 cutoff``. ``0``: smooth surfaces, a solid contact only
        where the DEM passes an overlap (gap ``<= 0``) for a pair out of range.
    min_film : float
        The smallest separation the rigid phase starts from (bounds the
        suction; eq. 7 diverges at ``S = 0``); default ``roughness``, or
        ``1e-3 cutoff`` when that is 0.
    e_dry : float
        Restitution of a dry impact of the solid contact, in [:data:`E_DRY_MIN`, 1].
    ck : float or "auto"
        The LAT coefficient of eq. (18), in (0, 0.5]; ``"auto"``: per pair the
        calibrated closure ``(ck, cs)`` of ``collide(model="lat", ck="auto")``
        (:mod:`ehdcollide.models.ck_auto`) at the pair's own ``St``, ``eps``
        at the cut-off (eqs. 28, 29 at its ``v0``, the speed at which it
        entered the range; :func:`ehdcollide.dem.kernel.closure`).
    wall : dict or Wall or None
        The wall's material, ``dict(E=..., nu=...)`` (``E = inf``: rigid;
        optional ``mass``, default ``inf``); pairs with ``j < 0`` touch it.
    ramp : float
        Fraction of the cut-off over which the force sets in (0: the paper's
        start, a jump at the cut-off).
    follow_gap : bool
        Move a pair in range with the DEM positions: each step the separation
        is shifted by the difference between the gap passed and the gap the
        law predicted. Off (default), the pair keeps its own separation and
        the DEM gap is read only out of range: exact for an isolated pair at
        any ``dt``; on, the pair stays with the positions when other forces
        act (packings, resting contacts), with the DEM integrator's error.
    rigid_tol : float
        The fast path: an approaching film pair whose deformation is small
        against its gap is stepped as a rigid film (eq. 7) in one step when
        the estimated relative error of its force is below ``rigid_tol``
        (default :data:`RIGID_TOL`); ``0``: every film step is the LAT
        integration. The fast path's force error measured within 0.48 of
        ``rigid_tol`` at 1e-3, 1e-4, 3e-5 and 1e-5 (docs/contact.md, the fast
        path). The pairs it declines take the RODAS path at ``rtol``, whose
        force error does not shrink with ``rigid_tol`` (up to 1.4e-4 in the
        onset ramp at the default ``rtol``): below ``rigid_tol = 1e-4``, lower
        ``rtol`` as well.
    cavitation_pressure : float or None
        ``p_cav`` (Pa, gauge, ``<= 0``): the film pressure of the suction
        (``RIGID``, separating) is floored there, the Swift-Stieber floor of
        :mod:`ehdcollide.models.cavitation`: the film force is ``F0 V/H_c``
        (eq. C3) times the onset ``1 - S_sw/S``, with ``H_c`` of eq. (C2) at
        ``Pi_cav = p_cav S_c^2/(eta v0 R*)`` (the pair's scales, ``S`` in
        ``S_c``, ``V`` in ``v0``, ``F0 = 6 pi eta v0 R*^2/S_c``). ``0``: no
        suction; ``None`` (default): no floor.
    tangential : bool
        Add the tangential, rolling and twisting parts in :meth:`step_contacts`
        (:mod:`ehdcollide.dem.tangential`): the film's lubrication resistances
        and, in solid contact, LAMMPS's ``mindlin``, ``sds``, ``marshall``.
        ``False`` (default): :meth:`step_contacts` gives the normal force only,
        that of :meth:`step`.
    friction, rolling_friction, twisting_friction : float
        ``mu``, ``mu_r``, ``mu_t`` (>= 0) of the solid contact's Coulomb limits
        (``mu |Fn|``, ``mu_r |Fn|``, ``(2/3) mu_t a |Fn|``); 0 turns rolling or
        twisting resistance off. Per pair in :meth:`step_contacts`.
    tangential_damping : float
        LAMMPS's tangential ``damp``: the Mindlin damping is this times the
        normal damping prefactor ``C delta^(1/4) phi`` of :mod:`ehdcollide.dem.solid`.
    rolling_stiffness, rolling_damping : float or None
        The ``sds`` rolling spring (N/m; ``None``: ``2.25 mu_r^2 (2 E* a)``,
        Ai et al. 2011) and dashpot (N s/m).
    lubrication : bool
        The film's tangential resistances (``False``: the dry contact alone).
    film : bool
        ``False``: the dry limit, for comparison with dry DEM: no film at all
        (no normal or tangential lubrication, no suction, no roughness), an
        overlap ``gap < 0`` carries the Hertz force with the ``e_dry`` damping
        of :mod:`ehdcollide.dem.solid` at the step's start
        (:func:`ehdcollide.dem.solid.dry_step`, as LAMMPS's
        ``pair_style granular hertz/material`` evaluates it), and
        :meth:`step_contacts` adds the solid contact's tangential, rolling and
        twisting parts. Default ``True``.
    bridge : BridgeLaw or None
        Liquid bridges between particles (:mod:`ehdcollide.dem.bridge`, B1-B3, W1-W3) in
        :meth:`step_contacts`, which then takes each particle's liquid and each pair's bridge volume.
        With the wall: a dry wall (it forms at ``gap <= h``, gives all back).
    """

    def __init__(self, particles: Particles, viscosity, cutoff, *, roughness=None, min_film=None, e_dry=1.0,
                 ck=DEFAULT_CK, wall=None, ramp=RAMP, follow_gap=False, rtol=RTOL, max_substeps=MAX_SUBSTEPS,
                 rigid_tol=RIGID_TOL, cavitation_pressure=None, tangential=False, friction=0.5,
                 rolling_friction=0.0, twisting_friction=0.0, tangential_damping=0.0, rolling_stiffness=None,
                 rolling_damping=0.0, lubrication=True, film=True, bridge=None):
        if not isinstance(particles, Particles):
            raise InputError("particles must be a Particles")
        self.particles = particles
        self.eta = positive_number("viscosity", viscosity)
        self.cutoff = positive_number("cutoff", cutoff)
        self.roughness = 1e-3 * self.cutoff if roughness is None else real_number("roughness", roughness)
        if not 0.0 <= self.roughness < self.cutoff:
            raise InputError(f"roughness must lie in [0, cutoff), got {roughness!r}")
        if min_film is None:
            min_film = self.roughness if self.roughness > 0.0 else 1e-3 * self.cutoff
        self.min_film = positive_number("min_film", min_film)
        if self.min_film >= self.cutoff:
            raise InputError("min_film must be smaller than cutoff")
        e_dry = real_number("e_dry", e_dry)
        if not E_DRY_MIN <= e_dry <= 1.0:
            raise InputError(f"e_dry must lie in [{E_DRY_MIN:g}, 1], got {e_dry!r}")
        self.e_dry = e_dry
        self.damping = solid.damping_for(e_dry)
        if isinstance(ck, str) and ck != ck_auto.AUTO:
            raise InputError(f"ck must be a number in (0, 0.5] or 'auto', got {ck!r}")
        if ck != ck_auto.AUTO:
            ck = real_number("ck", ck)
            if not 0.0 < ck <= 0.5:
                raise InputError(f"ck must satisfy 0 < ck <= 0.5 (or be 'auto'), got {ck!r}")
        self.ck, self._closure = ck, _closure_table(ck)
        if wall is not None and not isinstance(wall, Wall):
            if not isinstance(wall, dict):
                raise InputError(f"wall must be a dict(E=..., nu=...) or a Wall, got {type(wall).__name__}")
            try:
                wall = Wall(**wall)
            except TypeError as exc:
                raise InputError(f"wall: {exc}") from None
        self.wall = wall
        ramp = real_number("ramp", ramp)
        if not 0.0 <= ramp < 1.0:
            raise InputError(f"ramp must be in [0, 1), got {ramp!r}")
        self.ramp = ramp
        self.follow_gap = flag("follow_gap", follow_gap)
        self.rtol = positive_number("rtol", rtol)
        rigid_tol = real_number("rigid_tol", rigid_tol)
        if not 0.0 <= rigid_tol < 1.0:
            raise InputError(f"rigid_tol must be in [0, 1), got {rigid_tol!r}")
        self.rigid_tol = rigid_tol
        self.max_substeps = real_number("max_substeps", max_substeps, integer=True)
        if not 1 <= self.max_substeps <= MAX_SUBSTEPS_LIMIT:
            raise InputError(f"max_substeps must be an integer in [1, {MAX_SUBSTEPS_LIMIT}], got {max_substeps!r}")
        if cavitation_pressure is not None:
            cavitation_pressure = real_number("cavitation_pressure", cavitation_pressure)
            if not cavitation_pressure <= 0.0:
                raise InputError(f"cavitation_pressure must be a finite gauge pressure <= 0 Pa (a tension), "
                                 f"got {cavitation_pressure!r}")
        self.cavitation_pressure = cavitation_pressure
        self.tangential = bool(tangential)
        self.friction = _nonnegative("friction", friction)
        self.rolling_friction = _nonnegative("rolling_friction", rolling_friction)
        self.twisting_friction = _nonnegative("twisting_friction", twisting_friction)
        self.tangential_damping = _nonnegative("tangential_damping", tangential_damping)
        self.rolling_stiffness = -1.0 if rolling_stiffness is None else _nonnegative("rolling_stiffness",
                                                                                     rolling_stiffness)
        self.rolling_damping = _nonnegative("rolling_damping", rolling_damping)
        self.film = bool(film)
        self.lubrication = bool(lubrication) and self.film
        if bridge is not None and not isinstance(bridge, BridgeLaw):
            raise InputError("bridge must be None or a dem.bridge.BridgeLaw")
        self.bridge = bridge

    pair_key = staticmethod(pair_key)

    def kernel_ck(self):
        """``(ck, lnS, lnE, table)`` as the kernel takes them (:func:`ehdcollide.dem.kernel.closure`)."""
        return (math.nan if self.ck == ck_auto.AUTO else self.ck, *self._closure)

    def new_state(self, n) -> PairState:
        """State of ``n`` pairs out of range."""
        n = real_number("n", n, integer=True)
        if n < 0:
            raise InputError(f"n must be >= 0, got {n}")
        return PairState.empty(n, 0.0)

    def _pairs(self, i, j, n):
        """``i``, ``j`` as checked int64 arrays of length ``n``."""
        npart = len(self.particles)
        out = []
        for name, x, lo in (("i", i, 0), ("j", j, None)):
            x = _aligned(name, x, n)
            if x.size and x.dtype.kind not in "iu":
                raise InputError(f"{name} must be an integer index array")
            x = x.astype(np.int64, copy=False)
            if n:
                bad = (x >= npart) | ((x < 0) if lo is not None else False)
                if bad.any():
                    k = int(np.argmax(bad))
                    raise InputError(f"{name}: pair {k} has index {x[k]}, outside the {npart} particles"
                                     + ("" if lo is not None else " (j < 0: the wall)"))
            out.append(x)
        i, j = out
        if n and np.any(i == j):
            raise InputError(f"pair {int(np.argmax(i == j))} joins particle {i[np.argmax(i == j)]} to itself")
        if n and (j < 0).any() and self.wall is None:
            raise InputError(f"pair {int(np.argmax(j < 0))} touches the wall (j < 0), but the law has no wall")
        return i, j

    def _wall(self):
        return (0.0, 0.0) if self.wall is None else (self.wall.inv_mass, self.wall.compliance)

    def reduced(self, i, j):
        """``(R*, m*, E*)`` of the pairs ``(i, j)`` (eq. 11; arrays, SI)."""
        return self._reduced(*self._pairs(i, j, np.broadcast(np.asarray(i), np.asarray(j)).size))

    def _reduced(self, i, j):
        p = self.particles
        w_im, w_cp = self._wall()
        wall = j < 0
        jj = np.where(wall, 0, j)
        iR = p.inv_radius[i] + np.where(wall, 0.0, p.inv_radius[jj])
        im = p.inv_mass[i] + np.where(wall, w_im, p.inv_mass[jj])
        cp = p.compliance[i] + np.where(wall, w_cp, p.compliance[jj])
        with np.errstate(divide="ignore"):
            return 1.0 / iR, 1.0 / im, 1.0 / cp

    def _check_speeds(self, v):
        """Refuse (InputError naming ``v`` and the first bad pair) a speed outside ``[V_MIN, V_MAX]`` but 0."""
        speed = np.abs(v)
        bad = (speed > V_MAX) | ((speed > 0.0) & (speed < V_MIN))
        if bad.any():
            k = int(np.argmax(bad))
            raise InputError(f"v: pair {k} moves at {v[k]:g} m/s, outside the speeds the law represents "
                             f"({V_MIN:g} to {V_MAX:g} m/s, or 0 at rest)")

    def impact_numbers(self, i, j, v):
        """``(St, eps)`` of eqs. (28, 29) for pairs meeting at speed ``v`` (m/s), ``S0 = cutoff``."""
        R, m, E = self.reduced(i, j)
        v = np.asarray(v, dtype=float)
        return stokes(m, v, self.eta, R), elasticity(self.eta, v, R, E, self.cutoff)

    def step(self, i, j, gap, v, dt, state: PairState, *, substeps=False):
        """Advance the pairs ``(i, j)`` over one DEM step ``dt`` (s).

        ``gap`` (m, may be ``<= 0``: an overlap) and ``v`` (m/s, ``> 0``
        approaching) at the start of the step, arrays aligned with ``state``.
        Returns ``(force, status)``: the mean normal force over the step (N,
        ``> 0`` pushes apart; apply ``+F`` along the normal from ``i`` to ``j``
        to ``j`` and ``-F`` to ``i``) and the status per pair (module
        docstring); with ``substeps`` also the sub-steps per pair.
        ``state`` is updated in place.
        """
        if not isinstance(state, PairState):
            raise InputError(f"state must be a PairState (law.new_state(n)), got {type(state).__name__}")
        data = state.data
        if not (isinstance(data, np.ndarray) and data.dtype == np.float64 and data.ndim == 2
                and data.shape[1] == NCOL and data.flags.c_contiguous and data.flags.writeable):
            raise InputError(f"state must hold a writeable C-contiguous (n, {NCOL}) float64 array")
        n = len(state)
        i, j = self._pairs(i, j, n)
        gap = _finite("gap", gap, n)
        v = _finite("v", v, n)
        dt = positive_number("dt", dt)
        p = self.particles
        if n and (p.has_fixed or p.has_rigid):  # (a fixed or rigid wall meets only movable, elastic particles)
            _, m, E = self._reduced(i, j)
            bad = ~np.isfinite(m) | ~np.isfinite(E)
            if bad.any():
                k = int(np.argmax(bad))
                raise InputError(f"pair {k}: two fixed bodies (m* = inf) or two rigid ones (E* = inf)")
        self._check_speeds(v)
        force = np.empty(n)
        status = np.empty(n, dtype=np.int64)
        subs = np.empty(n, dtype=np.int64)
        w_im, w_cp = self._wall()
        if not self.film:
            dry_serial(state.data, i, j, gap, v, p.inv_radius, p.inv_mass, p.compliance, w_im, w_cp, self.damping,
                       force, status)
            subs[:] = 0
            return (force, status, subs) if substeps else (force, status)
        kernel = step_parallel if n >= PARALLEL_FROM else step_serial
        ck, lnS, lnE, table = self.kernel_ck()
        pcav = -math.inf if self.cavitation_pressure is None else self.cavitation_pressure
        kernel(state.data, i, j, gap, v, dt, p.inv_radius, p.inv_mass, p.compliance, w_im, w_cp,
               self.eta, self.cutoff, self.roughness, self.min_film, pcav, ck, self.ramp, self.rtol,
               self.rigid_tol, self.damping, self.follow_gap, self.max_substeps, lnS, lnE, table, force, status, subs)
        return (force, status, subs) if substeps else (force, status)

    def new_history(self, n):
        """The tangential history of ``n`` contacts (:meth:`step_contacts`): zeros, ``(n, 7)`` (m, m, rad)."""
        return np.zeros((int(n), tangential.NHIST))

    def mindlin_kt(self, i, j):
        """Mindlin's ``8 G*`` (Pa) of the pairs: ``1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j``, ``G = E/(2(1 + nu))``
        (Mindlin 1949; a wall: its own material)."""
        p = self.particles
        gc = 2.0 * (2.0 - p.nu) * (1.0 + p.nu) / p.E  # (2 - nu)/G, 0 for E = inf
        i, j = np.asarray(i), np.asarray(j)
        wall = j < 0
        if self.wall is not None:
            w = 2.0 * (2.0 - self.wall.nu) * (1.0 + self.wall.nu) / self.wall.E
        else:
            w = 0.0
        with np.errstate(divide="ignore"):
            return 8.0 / (gc[i] + np.where(wall, w, gc[np.where(wall, 0, j)]))

    def step_contacts(self, i, j, normal, gap, velocity, omega, dt, state, history, *, friction=None,
                      rolling_friction=None, twisting_friction=None, liquid=None, bridges=None):
        """:meth:`step` with the tangential, rolling and twisting parts (``tangential``) for full 3-d contacts.

        ``normal``: ``(n, 3)`` unit vectors from ``i`` to ``j`` (a wall: from the particle towards
        the wall); ``gap`` (m) per pair; ``velocity``, ``omega``: ``(N, 3)`` per particle (m/s, rad/s;
        the wall at rest); ``history``: ``(n, 3 + 3 + 1)`` from :meth:`new_history`, aligned with ``state``,
        updated in place (zeroed out of solid contact). ``friction``, ``rolling_friction``,
        ``twisting_friction``: per pair (default: the law's). Returns ``(force, torque_i, torque_j, status)``:
        the force on ``i`` (``(n, 3)``, N; on ``j`` minus it: the normal force of :meth:`step` along ``-n``
        plus the tangential one), the torques about each centre (N m; 0 for a wall), the status of
        :meth:`step`. The approach speed of :meth:`step` is ``(v_i - v_j).n``.

        With ``bridge`` (a :class:`~ehdcollide.dem.bridge.BridgeLaw`): ``liquid``, the particles' liquid
        (m^3, ``(N,)``), and ``bridges``, the pairs' bridge volumes (m^3, ``(n,)``, aligned with ``state``),
        both updated in place; each pair's bridge (:meth:`BridgeLaw.step`, in pair order, from the liquid
        at the start of the call) adds its pull along ``+n`` to the force on ``i``.
        """
        n = len(state)
        i, j = self._pairs(i, j, n)
        normal = np.ascontiguousarray(np.broadcast_to(np.asarray(normal, dtype=float), (n, 3)))
        if not np.isfinite(normal).all():
            raise InputError("normal must be finite")
        npart = len(self.particles)
        velocity = np.ascontiguousarray(np.asarray(velocity, dtype=float))
        omega = np.ascontiguousarray(np.asarray(omega, dtype=float))
        for name, x in (("velocity", velocity), ("omega", omega)):
            if x.shape != (npart, 3) or not np.isfinite(x).all():
                raise InputError(f"{name} must be a finite ({npart}, 3) array")
        if history.shape != (n, tangential.NHIST) or history.dtype != np.float64 or not history.flags.c_contiguous:
            raise InputError(f"history must be a C-contiguous float ({n}, {tangential.NHIST}) array")
        wall = j < 0
        jj = np.where(wall, 0, j)
        vrel = velocity[i] - np.where(wall[:, None], 0.0, velocity[jj])
        F, status = self.step(i, j, gap, np.einsum("pk,pk->p", vrel, normal), dt, state)
        force = -F[:, None] * normal
        # the bridges' pull, added last (the plugin's order of the sums)
        pull = 0.0 if self.bridge is None else self._bridges(i, j, normal, gap, liquid, bridges)[:, None] * normal
        torque_i = np.zeros((n, 3))
        torque_j = np.zeros((n, 3))
        if not self.tangential or n == 0:
            return force + pull, torque_i, torque_j, status
        R, m, E = self.reduced(i, j)
        rows = state.data
        phase = rows[:, 0].astype(np.int64)
        d = np.where(phase == SOLID, np.maximum(rows[:, 2], 0.0), 0.0)
        damp_n = np.where(phase == SOLID, tangential.damping_prefactor(self.damping, m, E, R, d, rows[:, 6]), 0.0)
        per = (lambda name, x, default: _finite(name, default if x is None else x, n))
        mu = per("friction", friction, self.friction)
        mu_r = per("rolling_friction", rolling_friction, self.rolling_friction)
        mu_t = per("twisting_friction", twisting_friction, self.twisting_friction)
        if (mu < 0).any() or (mu_r < 0).any() or (mu_t < 0).any():
            raise InputError("friction, rolling_friction and twisting_friction must be >= 0")
        ft = np.empty((n, 3))
        tangential.step_pairs(i, j, normal, velocity, omega, self.particles.radius, phase, rows[:, 1].copy(),
                              d, F, damp_n, positive_number("dt", dt), mu, mu_r, mu_t, self.mindlin_kt(i, j),
                              np.full(n, self.tangential_damping), np.full(n, self.rolling_stiffness),
                              np.full(n, self.rolling_damping), E, self.eta, self.min_film, self.lubrication,
                              history, ft, torque_i, torque_j)
        return force + ft + pull, torque_i, torque_j, status

    def _bridges(self, i, j, normal, gap, liquid, bridges):
        """The pull of each pair's bridge (N), stepping ``liquid`` and ``bridges`` (step_contacts)."""
        n = len(i)
        npart = len(self.particles)
        for name, x, size in (("liquid", liquid, npart), ("bridges", bridges, n)):
            if not (isinstance(x, np.ndarray) and x.shape == (size,) and x.dtype == np.float64):
                raise InputError(f"{name} must be a float ({size},) array (the law has a bridge)")
        gap = _finite("gap", gap, n)
        radius = self.particles.radius
        liquid0 = liquid.copy()
        pull = np.zeros(n)
        for p in range(n):
            a, b = int(i[p]), int(j[p])
            pull[p] = self.bridge.step(a, b, float(gap[p]), float(radius[a]), float(radius[b]) if b >= 0 else 0.0,
                                       liquid0, liquid, bridges[p:p + 1])
        return pull
