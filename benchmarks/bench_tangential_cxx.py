"""The tangential parts in C++ (src/lammps_plugin/tangential.cpp) on the bed: scalar against batched, one process.

    python benchmarks/bench_tangential_cxx.py [--pairs 30000] [--steps 40] [--rounds 5] [--mixed]

The bed of ``bench_law_cxx.py`` (``bed``: film pairs of glass beads in 10 cSt silicone oil, sliding and
spinning) recorded once through the C++ ``step_contact``; each step's tangential inputs (the bodies, the normal
law's phase and film after its step) replayed through ``ehd::tangential_step`` once per pair and through
``ehd::tangential_steps`` over all pairs (the shim ``tangential_capi.cpp``, built with the flags of
``tests/test_law_cxx.py``), alternately, timed inside the shim by the thread's CPU time. Prints ns per contact
of each (best of the rounds), their ratio, and whether both gave the same forces, torques and histories bit for
bit. ``--mixed``: the pairs' radii replaced by 0.4, 0.5 or 0.6 mm at random (the gaps and speeds kept), where the
monodisperse bed's have one.
"""

from __future__ import annotations

import argparse
import ctypes
import pathlib
import sys
import tempfile

import numpy as np
from bench_law_cxx import RECORD, bed, contacts
from bench_law_dense import setup

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from test_law_cxx import FLAGS, build, load  # noqa: E402  (the law shim, its flags)
from test_tangential_batch import PAIR, build_shim  # noqa: E402


def steps(so, pairs, coeffs, eta, hmin, dt, hist, batched):
    """One step of ``pairs`` through the shim: ``(seconds, out)``; ``hist`` updated in place."""
    dp = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    out = np.empty((len(pairs), 9))
    t = so.ehd_tangential_steps(len(pairs), dp(coeffs), eta, hmin, 1, pairs.ctypes.data, dt, dp(hist), dp(out),
                                int(batched))
    return t, out


def bed_pairs(so_law, law, v_t, dt, n, nsteps):
    """The bed's tangential inputs per step (``PAIR`` arrays) and the coefficients ``step_contacts`` passes."""
    bodies, start, _, _ = bed(so_law, law, v_t, dt, n, nsteps)
    rec, out = start.copy(), []
    for body in bodies:
        contacts(so_law, law, rec, body, dt, True)
        p = np.zeros(n, PAIR)
        p["n"], p["v"], p["wi"], p["wj"] = body[:, 0:3], body[:, 5:8], body[:, 8:11], body[:, 11:14]
        p["ri"], p["rj"], p["phase"], p["film"] = body[:, 14], body[:, 15], rec[:, 0], rec[:, 1]
        assert (p["phase"] != 3).all(), "the bed's pairs stay in the film"
        out.append(p)
    assert rec.shape[1] == RECORD
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=30_000)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=5, help="alternating timed replays of each")
    ap.add_argument("--mixed", action="store_true", help="radii 0.4, 0.5 or 0.6 mm at random")
    ap.add_argument("--cxxflags", default="", help="more compiler flags (e.g. '-O3 -march=native')")
    args = ap.parse_args(argv)
    law, v_t, _, dt = setup()
    from bench_law_cxx import E_STAR, KT
    coeffs = np.tile([0.3, 0.01, 0.01, KT, 1.0, -1.0, 0.0, E_STAR], (args.pairs, 1))
    with tempfile.TemporaryDirectory() as d:
        so_law = load(build(d))
        so = build_shim(d, "g++", args.cxxflags.split())
        per_step = bed_pairs(so_law, law, v_t, dt, args.pairs, args.steps)
        if args.mixed:
            rng = np.random.default_rng(3)
            for p in per_step:
                p["ri"], p["rj"] = (rng.choice([4e-4, 5e-4, 6e-4], args.pairs) for _ in range(2))
        phases = np.bincount(np.concatenate([p["phase"] for p in per_step]), minlength=4)
        best, outs = {}, {}
        for _ in range(args.rounds):
            for name in ("scalar", "batched"):
                hist, seconds, got = np.zeros((args.pairs, 7)), 0.0, []
                for p in per_step:
                    t, out = steps(so, p, coeffs, law.eta, law.min_film, dt, hist, name == "batched")
                    seconds += t
                    got.append(out)
                best[name] = min(best.get(name, np.inf), seconds)
                outs[name] = (np.stack(got), hist)
        same = all((a.view(np.uint64) == b.view(np.uint64)).all() for a, b in zip(outs["scalar"], outs["batched"]))
    per = {k: v / (args.pairs * args.steps) * 1e9 for k, v in best.items()}
    name = "bed (radii mixed)" if args.mixed else "bed"
    print(f"{name}: {args.pairs} contacts, {args.steps} steps, phases OUT/LAT/RIGID/SOLID {phases.tolist()}; "
          f"flags {' '.join(FLAGS + tuple(args.cxxflags.split()))}")
    print(f"tangential_step per pair {per['scalar']:6.1f} ns/contact, tangential_steps {per['batched']:6.1f} "
          f"ns/contact, ratio {per['scalar'] / per['batched']:.2f}; bit-identical: {same}")


if __name__ == "__main__":
    main()
