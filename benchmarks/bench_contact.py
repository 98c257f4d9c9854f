"""Throughput of the contact law (ContactLaw.step) against the previous kernel, and its accuracy.

One pair per DEM loop, glass beads in oil (as tests/test_contact.py); many
identical pairs stepped together. Prints the time per pair-step of the current
``ContactLaw.step`` and of the previous kernel (``_previous_kernels.py``, the
baseline, run in this process) on 1 and all threads, their ratio, and the
restitution of one DEM collision against ``lat.solve``.

Usage: python benchmarks/bench_contact.py [n_pairs]
"""

from __future__ import annotations

import sys
import time

import numba
import numpy as np
from _previous_kernels import contact_step_previous  # the baseline

from ehdcollide.dem.contact import ContactLaw
from ehdcollide.models import lat


def law():
    return ContactLaw(2e-3, 2e-3, 63e9, 0.2, 63e9, 0.2, eta=0.05, cutoff=20e-6, rho1=2500.0, rho2=2500.0,
                      min_film=2e-7)


def run(step, c, n, v_imp=0.5, dt_fraction=20):
    tH = 2.87 * (c.m**2 / (c.R * c.E**2 * v_imp)) ** 0.2
    dt = tH / dt_fraction
    st = c.new_state(n)
    gap, v = np.full(n, 1.001 * c.cutoff), np.full(n, v_imp)
    vmin = v_imp
    t0 = time.perf_counter()
    for _ in range(400):
        F = step(c, st, gap, v, dt)
        v = v - F * dt / c.m
        gap = gap - v * dt
        vmin = min(vmin, v[0])
    return time.perf_counter() - t0, -vmin / v_imp


def main(n=2000):
    c = law()
    new = lambda c, st, gap, v, dt: c.step(st, gap, v, dt)  # noqa: E731
    run(new, c, 4)
    run(contact_step_previous, c, 4)
    n_all = numba.get_num_threads()
    for th in (1, n_all):
        numba.set_num_threads(th)
        tn, e_new = min(run(new, c, n) for _ in range(3))
        tp, e_old = min(run(contact_step_previous, c, n) for _ in range(3))
        print(f"{th} thread(s): new {tn / (400 * n) * 1e9:.0f} ns/pair-step, previous "
              f"{tp / (400 * n) * 1e9:.0f}; throughput new/previous {tp / tn:.2f}")
    ref = lat.solve(float(c.stokes(0.5)), float(c.elasticity(0.5)))
    print(f"restitution of one DEM collision: new {e_new:.6f}, previous {e_old:.6f}, "
          f"lat.solve {ref.restitution:.6f}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:2]))
