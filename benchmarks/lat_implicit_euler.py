"""How much numerical damping a first-order implicit scheme adds to the LAT model.

The paper integrated eq. (27) with "an implicit time-stepping scheme" of
unstated order and step. This script integrates the LAT model (St = 5,
eps = 0.01, ck = 0.25, the paper's figure 2) with backward Euler at fixed
steps and prints the restitution against the converged value of
``ehdcollide.collide`` and the full ``ehd`` model. Run:
``python benchmarks/lat_implicit_euler.py`` (about 10 s).
"""

import math
import warnings

import numpy as np
from scipy.optimize import fsolve

from ehdcollide import collide
from ehdcollide.models import lat

St, eps, ck = 5.0, 0.01, 0.25
k = lat.stiffness(eps)


def rates(u):
    dA, dV, dy, _ = lat.rates(u[0], u[1], u[2], k, ck, St)
    return np.array([dA, dV, dy])


def backward_euler(dt):
    A0 = lat.initial_deformation(eps)
    u = np.array([A0, 1.0, math.log(1.0 + A0)])
    v_min = 1.0
    for _ in range(int(20 / dt)):
        u = fsolve(lambda x: x - u - dt * rates(x), u + dt * rates(u), xtol=1e-12)
        v_min = min(v_min, u[1])
        if u[0] < 1e-6 * A0 and u[1] < 0:
            break
    return -v_min


if __name__ == "__main__":
    warnings.simplefilter("ignore", RuntimeWarning)
    print(f"St = {St:g}, eps = {eps:g}, ck = {ck:g}")
    print(f"  converged (Radau, rtol 1e-10): e = {collide(St=St, eps=eps, ck=ck).restitution:.4f}")
    print(f"  full ehd model:                e = {collide(St=St, eps=eps, model='ehd').restitution:.4f}")
    print("  backward Euler, fixed step dt [S0/v0]:")
    for dt in (0.2, 0.1, 0.05, 0.02, 0.01, 0.001):
        print(f"    dt = {dt:<6g} e = {backward_euler(dt):.4f}")
