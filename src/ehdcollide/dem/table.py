"""Restitution table e(St, eps) of the LAT model, for codes that take a coefficient.

The table is computed at first use with :func:`ehdcollide.batch.collide_many`
(``rtol = 1e-6``) on a grid uniform in ``(ln St, ln eps)``: 161 x 121 points
over St in [0.1, 1000] and eps in [1e-7, 1] (about 0.5 s on one core), and is
interpolated with scipy's cubic ``RegularGridInterpolator`` in
``(ln St, ln eps)``. It is kept in memory for the session (no file is shipped).

Accuracy (measured on 4000 log-uniform random off-grid points against
``collide_many``): largest absolute error in ``e`` 1.1e-4 (99th percentile
1.5e-5); the worst points lie at the edge of the stick region (St ~ 6,
eps ~ 1e-7, where ``e`` turns from ~0 to its rebound branch) and at
eps ~ 1. :data:`STATED_ERROR` is the bound the tests check. Outside the
grid a ``ValueError`` is raised (no extrapolation).

``e`` here is the paper's restitution, the largest separating speed over the
impact speed with ``S0`` the start (in the contact law: the cut-off
``S_c``). It does not include the slowing of the separation by the rigid
suction afterwards (see :mod:`ehdcollide.contact`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from ehdcollide.dem.batch import collide_many
from ehdcollide.models.lat import DEFAULT_CK

ST_RANGE = (0.1, 1000.0)
EPS_RANGE = (1e-7, 1.0)
SHAPE = (161, 121)
#: Bound on the interpolation error in ``e`` (measured 1.1e-4, see above).
STATED_ERROR = 2e-4


@lru_cache(maxsize=8)
def table(ck: float = DEFAULT_CK) -> RegularGridInterpolator:
    """The interpolant of ``e`` in ``(ln St, ln eps)`` (built once per ``ck``)."""
    lS = np.linspace(math.log(ST_RANGE[0]), math.log(ST_RANGE[1]), SHAPE[0])
    le = np.linspace(math.log(EPS_RANGE[0]), math.log(EPS_RANGE[1]), SHAPE[1])
    e = collide_many(np.exp(lS)[:, None], np.exp(le)[None, :], ck, rtol=1e-6).restitution
    return RegularGridInterpolator((lS, le), e, method="cubic", bounds_error=True)


def restitution(St, eps, ck: float = DEFAULT_CK):
    """Interpolated restitution ``e(St, eps)`` (arrays broadcast)."""
    St, eps = np.broadcast_arrays(np.asarray(St, dtype=float), np.asarray(eps, dtype=float))
    for name, x, (lo, hi) in (("St", St, ST_RANGE), ("eps", eps, EPS_RANGE)):
        if not np.all((x >= lo) & (x <= hi)):
            raise ValueError(f"{name} must lie in the table's range [{lo:g}, {hi:g}]")
    pts = np.stack([np.log(St).ravel(), np.log(eps).ravel()], axis=-1)
    return table(float(ck))(pts).reshape(St.shape)
