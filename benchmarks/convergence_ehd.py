"""Convergence study of the full EHD model (printed as markdown tables).

For (St=5, eps=0.01) and (St=20, eps=1e-3): restitution e, minimum film and
maximum centre-line deformation against the grid size ``n_grid``, the time
tolerance ``rtol`` and the truncation radius ``rho_max`` (each varied alone,
the others at their defaults), plus the energy-balance error and wall time.

    python benchmarks/convergence_ehd.py
"""

from __future__ import annotations

import time
import warnings

from threadpoolctl import threadpool_limits

from ehdcollide.models.ehd import DEFAULTS, solve

CASES = [(5.0, 0.01), (20.0, 1e-3)]
STUDIES = [
    ("n_grid", [80, 160, 320, 640, 1280]),
    ("rtol", [1e-4, 1e-5, 1e-6, 1e-7]),
    ("rho_max", [10.0, 20.0, 40.0]),
]


def row(St, eps, **kw):
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        t0 = time.perf_counter()
        c = solve(St, eps, **kw)
        dt = time.perf_counter() - t0
    flag = " (warned)" if w else ""
    return c, dt, flag


def main():
    with threadpool_limits(1):
        for St, eps in CASES:
            print(f"\n### St = {St:g}, eps = {eps:g}\n")
            print("| setting | value | e | min film | max deformation | energy error | "
                  "steps | time [s] |")
            print("| --- | --- | --- | --- | --- | --- | --- | --- |")
            for name, values in STUDIES:
                for v in values:
                    c, dt, flag = row(St, eps, **{name: v})
                    mark = " (default)" if v == DEFAULTS[name] else ""
                    print(f"| {name} | {v:g}{mark} | {c.restitution:.6f}{flag} | {c.min_gap:.5f} | "
                          f"{c.max_deformation:.5f} | {c.extra['energy_error']:.1e} | "
                          f"{c.extra['stats']['steps']} | {dt:.2f} |", flush=True)


if __name__ == "__main__":
    main()
