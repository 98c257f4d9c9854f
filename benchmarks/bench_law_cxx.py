"""The normal law's pair step in C++ (src/lammps_plugin/normal_law.cpp) against the numba kernel, one process.

    python benchmarks/bench_law_cxx.py [--pairs 30000] [--steps 40] [--rounds 3]

The dense recorded steps of ``bench_law_dense.py`` (glass beads of radius 0.5 mm in 10 cSt silicone oil,
cut-off 20 um, ``follow_gap``; ``resting`` pairs pushed by their neighbours and ``approaching`` ones),
replayed from the same start through ``kernel.step_serial`` (numba, one thread) and through the C++ law
(built with g++ and the flags of ``tests/test_law_cxx.py`` and ``--cxxflags``, called over ctypes once per DEM
step, serial),
alternately. Timed by the thread's CPU time (``time.thread_time``: the time in the run queue of a shared
machine left out). Printed per set: ns per pair-step of each (best of the rounds), the ratio C++/numba, the
sub-steps per pair-step, and the share of pair-steps whose forces, statuses and rows are bit-identical.

Then ``bed``, the per-pair work of ``bench_lammps.py``'s bed without LAMMPS: whole contacts (random normals,
sliding and spinning at ``0.2 v_t``, approach speeds ``N(0, 0.2 v_t)``, gaps 0.05-0.9 of the cut-off, pushed by
``N(0, 0.002 v_t)`` a step: film pairs that stay on the fast path) recorded once through the C++
``step_contacts`` (as the pair style steps its pairs) and replayed from the same start: ns per contact-step with
the tangential parts, without them, and of the normal law alone (``ehd_step_pairs``, with its sub-steps per
pair-step). ``--save FILE``: the bed's records after every step (``.npy``), to compare two builds bit for bit.
"""

from __future__ import annotations

import argparse
import ctypes
import pathlib
import sys
import tempfile
import time

import numpy as np
from bench_law_dense import record, setup

from ehdcollide.io.params import material

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
from test_law_cxx import FLAGS, build, cxx_step, law_args, load, python_step  # noqa: E402  (the shim's build, calls)

BODY, RECORD = 19, 25  # law_capi.cpp's BODY (ehd::Bodies), wet_contact.h's RECORD
GLASS = material("glass")  # bench_law_dense.setup's beads: E* and Mindlin's 8 G* of two (tangential.h)
E_STAR, KT = GLASS.E / (2 * (1 - GLASS.nu**2)), 8.0 / (2 * 2 * (2 - GLASS.nu) * (1 + GLASS.nu) / GLASS.E)


def replay(step, law, i, j, start, inputs, dt):
    """``(seconds, forces, statuses, sub-steps, rows per step)`` of ``step`` over the recorded inputs."""
    rows = start.copy()
    seconds, out = 0.0, []
    for gap, v in inputs:
        t = time.thread_time()
        force, status, subs = step(rows, i, j, gap, v, dt)
        seconds += time.thread_time() - t
        out.append((force, status, subs, rows.copy()))
    return (seconds, *(np.concatenate(x) for x in zip(*out)))


def bed(so, law, v_t, dt, n, steps, seed=2):
    """The bed's contacts: ``(bodies per step, the start's records, the pairs' i, j)``, recorded through ``so``."""
    rng = np.random.default_rng(seed)
    p = law.particles
    npart = len(p)
    i = rng.integers(0, npart, n)
    j = (i + 1 + rng.integers(0, npart - 1, n)) % npart
    nrm = rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    slide = rng.normal(0.0, 0.2 * v_t, (n, 3))
    slide -= (slide * nrm).sum(axis=1)[:, None] * nrm
    r = 1.0 / p.inv_radius
    body = np.zeros((n, BODY))
    body[:, 0:3] = nrm
    body[:, 8:11], body[:, 11:14] = (rng.normal(0.0, 0.2 * v_t / r[0], (n, 3)) for _ in range(2))
    body[:, 14], body[:, 15] = r[i], r[j]
    body[:, 16] = p.inv_radius[i] + p.inv_radius[j]
    body[:, 17] = p.inv_mass[i] + p.inv_mass[j]
    body[:, 18] = p.compliance[i] + p.compliance[j]
    gap, u = rng.uniform(0.05, 0.9, n) * law.cutoff, rng.normal(0.0, 0.2 * v_t, n)
    rec = np.zeros((n, RECORD))
    rec[:, 3] = 1.0  # clear_record: v0 = 1
    start, bodies = None, []
    for k in range(steps + 1):  # the first, the pairs' entry into the film, not replayed
        body[:, 3], body[:, 4] = gap, u
        body[:, 5:8] = u[:, None] * nrm + slide
        if k:
            bodies.append(body.copy())
        contacts(so, law, rec, body, dt, True)
        if not k:
            start = rec.copy()
        force = -(rec[:, 15:18] * nrm).sum(axis=1)  # the normal force, > 0 apart
        u = u - force * body[:, 17] * dt + rng.normal(0.0, 0.002 * v_t, n)
        gap = gap - u * dt
    return bodies, start, i, j


def contacts(so, law, rec, body, dt, tangential):
    """One step of the contacts through ``step_contacts``: statuses; ``rec`` updated in place."""
    dp = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    status = np.empty(len(rec), dtype=np.int64)
    *scal, follow, max_sub = law_args(law)[2:]
    coeffs = np.array([0.3, 0.01, 0.01, KT, 1.0, -1.0, 0.0, E_STAR])
    so.ehd_step_contacts(dp(rec), len(rec), dp(body), dt, *scal, int(follow), max_sub, int(tangential), dp(coeffs),
                         status.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)))
    return status


def time_bed(so, law, v_t, dt, n, steps, rounds, save):
    """Prints the bed's ns per contact-step (best of ``rounds``)."""
    bodies, start, i, j = bed(so, law, v_t, dt, n, steps)
    best = {}
    for _ in range(rounds):
        for name in ("contact", "normal contact", "normal law"):
            rec, rows, seconds, subs, saved = start.copy(), start[:, :8].copy(), 0.0, 0, []
            for body in bodies:
                t = time.thread_time()
                if name == "normal law":
                    subs += int(cxx_step(so, law, rows, i, j, body[:, 3], body[:, 4], dt)[2].sum())
                else:
                    contacts(so, law, rec, body, dt, name == "contact")
                seconds += time.thread_time() - t
                saved.append(rec.copy())
            best[name] = min(best.get(name, np.inf), seconds)
            if name == "contact" and save:
                np.save(save, np.stack(saved))
    print(f"bed: {n} contacts, {steps} steps; step_contacts {best['contact'] / (n * steps) * 1e9:6.1f} ns/contact "
          f"(tangential off: {best['normal contact'] / (n * steps) * 1e9:6.1f}), the normal law alone "
          f"{best['normal law'] / (n * steps) * 1e9:6.1f} ns/pair, {subs / (n * steps):.3f} sub-steps per pair-step")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=30_000)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=3, help="alternating timed replays of each")
    ap.add_argument("--cxxflags", default="", help="more compiler flags (e.g. '-O3 -march=native')")
    ap.add_argument("--sets", default="resting,approaching,bed", help="which sets, comma-separated")
    ap.add_argument("--save", default="", help="bed: write its records after every step to this .npy")
    args = ap.parse_args(argv)
    law, v_t, m_star, dt = setup()
    with tempfile.TemporaryDirectory() as d:
        so = load(build(d, args.cxxflags.split()))
        steps = {"numba": lambda *a: python_step(law, *a), "C++": lambda *a: cxx_step(so, law, *a)}
        print(f"{args.pairs} pairs, {args.steps} DEM steps of {dt:.3g} s, serial (one thread each); "
              f"C++ flags {' '.join(FLAGS + tuple(args.cxxflags.split()))}")
        for kind in [k for k in ("resting", "approaching") if k in args.sets.split(",")]:
            i, j, start, inputs = record(law, kind, args.pairs, args.steps, v_t, m_star, dt)
            for step in steps.values():  # load / warm, untimed
                replay(step, law, i, j, start, inputs[:1], dt)
            best = {}
            for _ in range(args.rounds):
                for name, step in steps.items():
                    out = replay(step, law, i, j, start, inputs, dt)
                    if name not in best or out[0] < best[name][0]:
                        best[name] = out
            n = args.pairs * args.steps
            (t_py, f_py, s_py, n_py, r_py), (t_cx, f_cx, s_cx, n_cx, r_cx) = best["numba"], best["C++"]
            same = (f_py == f_cx) & (s_py == s_cx) & (n_py == n_cx) & (r_py == r_cx).all(axis=1)
            print(f"{kind}: numba {t_py / n * 1e9:6.1f} ns/pair, C++ {t_cx / n * 1e9:6.1f} ns/pair, "
                  f"ratio C++/numba {t_cx / t_py:.2f}; {n_py.mean():.2f} sub-steps per pair-step; "
                  f"bit-identical {same.mean():.2%}")
        if "bed" in args.sets.split(","):
            time_bed(so, law, v_t, dt, args.pairs, args.steps, args.rounds, args.save)


if __name__ == "__main__":
    main()
