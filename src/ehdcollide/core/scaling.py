"""The nondimensionalisation, once (docs/models.md; the paper's eqs. 7, 10, 28, 29).

Lengths in ``S0``, time in ``S0/v0``, velocity in ``v0``, force in
``F0 = 6 pi eta v0 R*^2 / S0`` (the rigid force of eq. 7 at ``S0``)::

    St    = m* v0 / (6 pi eta R*^2)                  (eq. 28)
    eps   = 4 eta v0 R*^(3/2) / (pi E* S0^(5/2))      (eq. 29)
    F_e   = k alpha^(3/2),  k = 8 / (9 pi^2 eps)      (eq. 10, dimensionless)
    alpha0 = k^(-2/3)   with F_e(alpha0) = 1, the rigid force at S0 (the paper's start)

Every function is plain arithmetic on floats or NumPy arrays. A compiled
kernel wraps the same function with ``numba.njit`` where it needs it, so that
this module (and ``import ehdcollide``) does not load numba.
"""

from __future__ import annotations

import math

#: The deformation counts as relaxed at this fraction of ``alpha0``. The
#: velocity still to be gained is below ``k alpha^(5/2) / (St |v|)``, about
#: 1e-20 alpha0/St; going on to ``alpha = 0`` exactly runs into a singular point
#: when the undeformed surfaces still overlap (``S < 0``): there ``h``,
#: ``alpha`` and ``S`` vanish together and ``d ln h/dt ~ v/alpha`` diverges.
RELAXED = 1e-8


def stokes(m, v0, eta, R):
    """``St = m* v0 / (6 pi eta R*^2)`` (eq. 28), SI inputs."""
    return m * v0 / (6.0 * math.pi * eta * R * R)


def elasticity(eta, v0, R, E, S0):
    """``eps = 4 eta v0 R*^1.5 / (pi E* S0^2.5)`` (eq. 29), SI inputs."""
    return 4.0 * eta * v0 * R**1.5 / (math.pi * E * S0**2.5)


def force_scale(eta, v0, R, S0):
    """``F0 = 6 pi eta v0 R*^2 / S0`` (N), the rigid force of eq. (7) at ``S0``."""
    return 6.0 * math.pi * eta * v0 * R * R / S0


def stiffness(eps):
    """``k`` in the dimensionless Hertz force ``F_e = k alpha^(3/2)`` (eq. 10)."""
    return 8.0 / (9.0 * math.pi**2 * eps)


def initial_deformation(eps):
    """``alpha0 = k^(-2/3)``: ``F_e(alpha0) = 1``, the rigid force at ``S0`` (eq. 7)."""
    return stiffness(eps) ** (-2.0 / 3.0)
