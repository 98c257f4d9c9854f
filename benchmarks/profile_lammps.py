"""Where the wet step's time goes in the dense case of ``bench_lammps.py``: ms per LAMMPS step by part.

    python benchmarks/profile_lammps.py [--n 10000] [--warm 10] [--steps 30]

The system of ``bench_lammps.py`` (every neighbour in the film), run once with
the native dry step and once with the wet law, in one process. The coupling's
compiled passes (``dem/lammps_pairs.py``, ``dem/lammps_step.py``: ``advance``
holds the geometry and the law's pair steps) are wrapped with timers, so each
line is the wall time per step spent inside that call (the wrappers add about
a microsecond a call); ``callback, rest`` is the callback's own Python and
numpy work (array views, the buffers, the list's key matching).
"""

from __future__ import annotations

import argparse
import collections
import time

import bench_lammps

from ehdcollide.dem import lammps

PARTS = ("find_pairs", "pair_keys", "advance", "store_back", "near_faces", "scan")


def instrument(seconds):
    """Wrap the parts with timers adding to ``seconds``."""
    def wrap(owner, name, key):
        f = getattr(owner, name)

        def timed(*args, **kw):
            t = time.perf_counter()
            out = f(*args, **kw)
            seconds[key] += time.perf_counter() - t
            return out
        setattr(owner, name, timed)

    for name in PARTS:
        wrap(lammps, name, name)
    wrap(lammps.LammpsCoupling, "_callback", "callback")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=10_000)
    p.add_argument("--gap", type=float, default=10e-6)
    p.add_argument("--warm", type=int, default=10)
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--seed", type=int, default=3)
    args = p.parse_args(argv)
    seconds = collections.Counter()
    instrument(seconds)
    for wet in (False, True):
        lmp = lammps.open_lammps()
        coupling = bench_lammps.build(lmp, args.n, args.gap, args.seed, wet)
        lmp.command(f"run {args.warm}")
        seconds.clear()
        p0 = coupling.counters.pair_steps if coupling else 0
        t = time.perf_counter()
        lmp.command(f"run {args.steps}")
        per = (time.perf_counter() - t) / args.steps * 1e3
        if coupling is not None:
            coupling.check()
        print(f"{'wet' if wet else 'native'}: {per:.3f} ms per step")
        if wet:
            pairs = (coupling.counters.pair_steps - p0) / args.steps
            print(f"  {pairs:.0f} pairs per step")
            s = {k: v / args.steps * 1e3 for k, v in seconds.items()}
            s["callback"] -= sum(s.get(k, 0.0) for k in PARTS)
            names = {"advance": "advance (geometry, law)", "callback": "callback, rest"}
            for k, v in sorted(s.items(), key=lambda kv: -kv[1]):
                print(f"  {names.get(k, k):>26}: {v:8.3f} ms per step ({v / per:.0%})")
            print(f"  {'LAMMPS (outside the callback)':>26}: {per - seconds['callback'] / args.steps * 1e3:8.3f} ms")
        lmp.close()


if __name__ == "__main__":
    main()
