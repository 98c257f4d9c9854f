"""The C++ port of the normal law (src/lammps_plugin/normal_law.cpp) against the Python kernel, pair step by
pair step on recorded histories.

Each history is driven as a DEM code drives the law (``v -= F dt/m*`` plus random pushes, ``gap -= v dt``)
by the Python kernel (``kernel.step_serial``); every pair-step's state row before it, gap and speed are
recorded with the kernel's rows, force, status and sub-steps after it. The C++ law, built here with g++
(:data:`FLAGS`) and loaded through its C shim (``law_capi.cpp``), takes the same rows and inputs: its
rows, forces, statuses and sub-step counts must equal the kernel's to 1e-12 relative.
"""

from __future__ import annotations

import ctypes
import math
import os
import pathlib
import shlex
import shutil
import subprocess

import numpy as np
import pytest

from ehdcollide.dem import Particles, WetContact, kernel
from ehdcollide.dem.pairs import LAT, OUT, RIGID, SOLID, PairState

PLUGIN = pathlib.Path(__file__).resolve().parents[1] / "src" / "lammps_plugin"
SOURCES = ("normal_law.cpp", "law_capi.cpp", "ck_table.cpp", "wet_contact.cpp", "tangential.cpp")
#: No FMA contraction, no fast-math (the reference has neither); no errno from sqrt, no FP traps (as LLVM assumes;
#: neither changes a result, both let the compiler keep the law's arithmetic inline: 5-8 % faster).
FLAGS = ("-O2", "-std=c++17", "-ffp-contract=off", "-fno-math-errno", "-fno-trapping-math", "-shared", "-fPIC")
RTOL = 1e-12
GLASS = dict(E=63e9, nu=0.2, density=2500.0)


def build(out_dir, extra=()):
    """The shim as a shared library in ``out_dir`` (``None``: no C++ compiler); ``extra``: more compiler flags."""
    cxx = shlex.split(os.environ.get("CXX", "")) or [c for c in (shutil.which("g++") or shutil.which("c++"),) if c]
    if not cxx:
        return None
    lib = pathlib.Path(out_dir) / "libehd_law.so"
    subprocess.run([*cxx, *FLAGS, *extra, "-o", str(lib), *(str(PLUGIN / s) for s in SOURCES)], check=True,
                   capture_output=True)
    return lib


def load(lib):
    """The shim (``ehd_step_pairs``, ``ehd_dry_pairs``, ``ehd_step_contacts``, ``ehd_damping_for``) with its argument
    types (ctypes)."""
    so = ctypes.CDLL(str(lib))
    dp, ip = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int64)
    d, i64 = ctypes.c_double, ctypes.c_int64
    f = so.ehd_step_pairs
    f.argtypes = [dp, i64, ip, ip, dp, dp, d, dp, dp, dp, d, d, d, d, d, d, d, d, d, d, d, d, ctypes.c_int, i64,
                  ctypes.c_int, dp, ip, ip]
    f.restype = None
    so.ehd_damping_for.argtypes, so.ehd_damping_for.restype = [d], d
    so.ehd_dry_pairs.argtypes = [dp, i64, ip, ip, dp, dp, dp, dp, dp, d, d, d, dp, ip]
    so.ehd_dry_pairs.restype = None
    so.ehd_step_contacts.argtypes = [dp, i64, dp, d, d, d, d, d, d, d, d, d, d, d, ctypes.c_int, i64, ctypes.c_int,
                                     dp, ip]
    so.ehd_step_contacts.restype = None
    return so


def law_args(law):
    """The scalar arguments of ``kernel.step_pairs`` after the particle arrays, as ``WetContact.step`` passes them."""
    w_im, w_cp = law._wall()
    pcav = -math.inf if law.cavitation_pressure is None else law.cavitation_pressure
    return (w_im, w_cp, law.eta, law.cutoff, law.roughness, law.min_film, pcav, law.kernel_ck()[0], law.ramp,
            law.rtol, law.rigid_tol, law.damping, law.follow_gap, law.max_substeps)


def python_step(law, rows, i, j, gap, v, dt):
    """One DEM step of the Python kernel (serial): ``(force, status, subs)``; ``rows`` updated in place."""
    n = rows.shape[0]
    force, status, subs = np.empty(n), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    p = law.particles
    kernel.step_serial(rows, i, j, gap, v, dt, p.inv_radius, p.inv_mass, p.compliance, *law_args(law),
                       *law.kernel_ck()[1:], force, status, subs)
    return force, status, subs


def cxx_step(so, law, rows, i, j, gap, v, dt):
    """The same through the C++ shim."""
    n = rows.shape[0]
    force, status, subs = np.empty(n), np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    p = law.particles
    dp = lambda a: np.ascontiguousarray(a, dtype=np.float64).ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    ip = lambda a: np.ascontiguousarray(a, dtype=np.int64).ctypes.data_as(ctypes.POINTER(ctypes.c_int64))
    assert rows.flags.c_contiguous and rows.dtype == np.float64
    *scal, follow, max_sub = law_args(law)
    so.ehd_step_pairs(dp(rows), n, ip(i), ip(j), dp(gap), dp(v), dt, dp(p.inv_radius), dp(p.inv_mass),
                      dp(p.compliance), *scal, int(follow), max_sub, int(law.ck == "auto"), dp(force), ip(status),
                      ip(subs))
    return force, status, subs


def reduced_inv_mass(law, i, j):
    p = law.particles
    return p.inv_mass[i] + np.where(j >= 0, p.inv_mass[np.maximum(j, 0)], law._wall()[0])


def record(law, kind, n, steps, dt, seed, wall_share=0.0):
    """A history of ``n`` pairs over ``steps`` DEM steps: ``(i, j, rows before, gap, v, rows after, force, status,
    subs)``, stacked over the steps (``steps * n`` pair-steps).

    ``approach``: pairs entering the range at 0.02-1 m/s (a few already at an overlap), colliding; ``resting``:
    pairs in the film at small random speeds, each step pushed by their neighbours (random velocity kicks);
    ``kicked``: the same with kicks of 0.02 m/s and jolts of the gap (0.005 cut-off), from overlaps to beyond
    the range."""
    rng = np.random.default_rng(seed)
    npart = len(law.particles)
    i = rng.integers(0, npart, n)
    j = (i + 1 + rng.integers(0, npart - 1, n)) % npart
    j[rng.random(n) < wall_share] = -1
    Sc = law.cutoff
    if kind == "approach":
        v = rng.uniform(0.02, 1.0, n)
        gap = Sc * (1.0 + rng.uniform(0.0, 4.0, n))
        at = rng.random(n) < 0.05  # at an overlap, either way
        gap[at], v[at] = -rng.uniform(0.0, 2e-8, at.sum()), rng.normal(0.0, 0.3, at.sum())
        push = jitter = 0.0
    elif kind == "resting":
        gap, v, push, jitter = rng.uniform(0.02, 0.95, n) * Sc, rng.normal(0.0, 0.01, n), 1e-3, 0.0
    else:  # kicked: strong pushes and jolts of the positions, from overlaps to beyond the range
        gap, v, push, jitter = rng.uniform(-0.002, 1.05, n) * Sc, rng.normal(0.0, 0.05, n), 0.02, 0.005 * Sc
    im = reduced_inv_mass(law, i, j)
    rows = law.new_state(n).data
    hist = {k: [] for k in ("before", "gap", "v", "after", "force", "status", "subs")}
    for _ in range(steps):
        hist["before"].append(rows.copy())
        hist["gap"].append(gap.copy())
        hist["v"].append(v.copy())
        force, status, subs = python_step(law, rows, i, j, gap, v, dt)
        for k, x in (("after", rows.copy()), ("force", force), ("status", status), ("subs", subs)):
            hist[k].append(x)
        v = v - force * im * dt + (rng.normal(0.0, push, n) if push else 0.0)
        gap = gap - v * dt + (rng.normal(0.0, jitter, n) if jitter else 0.0)
    cat = {k: np.concatenate(x) for k, x in hist.items()}
    return (np.tile(i, steps), np.tile(j, steps), cat["before"], cat["gap"], cat["v"], cat["after"], cat["force"],
            cat["status"], cat["subs"])


def random_rows(law, n, seed):
    """``n`` pairs in random states of every phase, off the histories (deformations off the film's balance,
    speeds either way, gaps off what the law expects): ``(i, j, rows, gap, v)`` for one step."""
    rng = np.random.default_rng(seed)
    npart, Sc, ha = len(law.particles), law.cutoff, law.roughness
    i = rng.integers(0, npart, n)
    j = (i + 1 + rng.integers(0, npart - 1, n)) % npart
    j[rng.random(n) < 0.25] = -1
    phase = rng.integers(0, 4, n)
    S = rng.uniform(-0.05, 1.05, n) * Sc
    A = Sc * 10.0 ** rng.uniform(-7.0, -0.5, n)
    v0 = 10.0 ** rng.uniform(-3.0, 0.3, n)
    rows = np.zeros((n, 8))
    rows[:, 0] = phase
    rows[:, 1] = np.where(phase == LAT, np.abs(S) + A, np.maximum(np.abs(S), law.min_film))
    rows[:, 2] = np.where(phase == LAT, A, 0.0)
    solid = phase == SOLID
    rows[solid, 1] = ha
    rows[solid, 2] = rng.uniform(0.0, 1.0, solid.sum()) * max(ha, 1e-3 * Sc)
    if law.max_substeps < 10:  # v0 = 0 in 1 %: not a state the law leaves; non-finite (each to the sub-step limit)
        v0[rng.random(n) < 0.01] = 0.0
    rows[:, 3] = v0
    rows[:, 4] = np.where(phase == RIGID, rng.uniform(0.0, 1.0, n) * rows[:, 1], v0 * rng.normal(0.0, 1.0, n))
    rows[:, 5] = 10.0 ** rng.uniform(-12.0, -7.0, n)
    rows[:, 6] = np.where(solid & (rng.random(n) < 0.5), rows[:, 2] * rng.uniform(0.0, 1.0, n), 0.0)
    sep = np.where(solid, ha - rows[:, 2], rows[:, 1] - rows[:, 2])
    rows[:, 7] = sep + rng.normal(0.0, 0.02, n) * Sc
    rows[phase == OUT] = 0.0
    gap = np.where(phase == OUT, S, sep + rng.normal(0.0, 0.02, n) * Sc)
    v = rng.normal(0.0, 0.3, n) * (10.0 ** rng.uniform(-2.0, 0.5, n))
    return i, j, rows, gap, v


def hertz_dt(law, v=0.2):
    """A twentieth of the Hertz time of the first two particles at ``v``."""
    R, m, E = (float(x[0]) for x in law.reduced([0], [1]))
    return 2.87 * (m * m / (R * E * E * v)) ** 0.2 / 20


def glass_law(E=GLASS["E"], **kw):
    """Glass beads (or beads of modulus ``E``) of radii 0.5-2 mm in a 50 mPa s oil, cut-off 20 um (keywords:
    WetContact's)."""
    args = dict(viscosity=0.05, cutoff=20e-6, wall=dict(E=200e9, nu=0.3), e_dry=0.7)
    args.update(kw)
    return WetContact(Particles(radius=[0.5e-3, 1e-3, 1.5e-3, 2e-3, 1e-3], **{**GLASS, "E": E}), **args)


#: (name, law keywords, history kind, steps, share of wall pairs): roughness 0 and > 0, ramp 0 and 0.02,
#: rigid_tol 0 and the default, cavitation off and finite, follow_gap off and on, rigid and steel walls.
CASES = [
    ("approach", {}, "approach", 260, 0.25),
    ("approach smooth, no ramp, no fast path, rigid wall",
     dict(roughness=0.0, ramp=0.0, rigid_tol=0.0, wall=dict(E=math.inf, nu=0.3)), "approach", 260, 0.25),
    ("approach follow, cavitation", dict(follow_gap=True, cavitation_pressure=-1e5), "approach", 260, 0.25),
    ("approach follow, cavitation 0, no ramp", dict(follow_gap=True, cavitation_pressure=0.0, ramp=0.0),
     "approach", 200, 0.25),
    ("approach, soft beads (E = 5 MPa)", dict(E=5e6), "approach", 200, 0.25),
    ("approach, sub-step limit", dict(max_substeps=6), "approach", 120, 0.25),
    ("resting follow", dict(follow_gap=True), "resting", 80, 0.25),
    ("resting follow, no fast path, smooth, rigid wall",
     dict(follow_gap=True, rigid_tol=0.0, roughness=0.0, wall=dict(E=math.inf, nu=0.3)), "resting", 60, 0.25),
    ("resting follow, cavitation, tight rigid_tol", dict(follow_gap=True, cavitation_pressure=-1e4, rigid_tol=3e-5),
     "resting", 60, 0.25),
    ("kicked follow", dict(follow_gap=True), "kicked", 60, 0.25),
    ("kicked follow, smooth, no ramp, sub-step limit", dict(follow_gap=True, roughness=0.0, ramp=0.0, max_substeps=8),
     "kicked", 60, 0.25),
    ("approach ck auto", dict(ck="auto"), "approach", 260, 0.25),
    ("approach ck auto, soft beads (E = 5 MPa: cs < 1)", dict(ck="auto", E=5e6), "approach", 200, 0.25),
    ("resting follow ck auto", dict(ck="auto", follow_gap=True), "resting", 60, 0.25),
]


def compare(py, cx):
    """``(largest relative difference, share bit-identical)`` of two arrays (exact where either is not finite)."""
    py, cx = np.asarray(py, dtype=float), np.asarray(cx, dtype=float)
    same = (py == cx) | (np.isnan(py) & np.isnan(cx))
    fin = np.isfinite(py) & np.isfinite(cx)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(same, 0.0, np.abs(py - cx) / np.maximum(np.abs(py), np.abs(cx)))
    rel = np.where(fin | same, rel, np.inf)
    return float(rel.max(initial=0.0)), float(same.mean()) if same.size else 1.0


@pytest.fixture(scope="module")
def shim(tmp_path_factory):
    lib = build(tmp_path_factory.mktemp("law_cxx"))
    if lib is None:
        if os.environ.get("CI"):
            pytest.fail("no C++ compiler (g++ or c++) on PATH: the C++ law cannot be checked")
        pytest.skip("no C++ compiler (g++ or c++) on PATH")
    return load(lib)


def replay(so, kw, kind, steps, walls, seed):
    """A case of :data:`CASES` recorded by the Python kernel and replayed through the C++ law:
    ``(law, history, C++ rows, forces, statuses, sub-steps)``."""
    law = glass_law(**kw)
    dt = hertz_dt(law)
    hist = record(law, kind, 120, steps, dt, seed, walls)
    i, j, before, gap, v = hist[:5]
    rows = before.copy()
    return (law, hist, rows, *cxx_step(so, law, rows, i, j, gap, v, dt))


@pytest.mark.parametrize("name, kw, kind, steps, walls", CASES, ids=[c[0] for c in CASES])
def test_cxx_pair_steps_equal_the_python_kernel(shim, name, kw, kind, steps, walls):
    law, (i, j, before, gap, v, after, force, status, subs), rows, f_c, s_c, n_c = replay(
        shim, kw, kind, steps, walls, seed=len(name))
    np.testing.assert_array_equal(s_c, status)
    np.testing.assert_array_equal(n_c, subs)
    for what, a, b in (("force", force, f_c), ("rows", after, rows)):
        rel, _ = compare(a, b)
        assert rel <= RTOL, f"{name}: {what} differ by {rel:.3g} relative"
    # the history covers what it is meant to (the phases it passes through, the fast path, walls, the flags)
    in_film = np.isin(after[:, 0], (LAT, RIGID))
    assert in_film.any() and (in_film & (j < 0)).any()
    if kind == "approach":  # (soft beads rebound in the film)
        assert ({OUT, LAT, RIGID} if kw.get("E") else {OUT, LAT, RIGID, SOLID}) <= set(after[:, 0].astype(int))
    if law.rigid_tol > 0.0:
        assert ((subs == 1) & in_film).any()
    if law.max_substeps < 10:
        assert (status & kernel.SUBSTEP_LIMIT).any()


@pytest.mark.parametrize("kw", [dict(follow_gap=True), dict(roughness=0.0, ramp=0.0, cavitation_pressure=-1e5),
                                dict(follow_gap=True, rigid_tol=3e-5, cavitation_pressure=-1e4, max_substeps=4)])
def test_cxx_random_states_equal_the_python_kernel(shim, kw):
    # one step from random states of every phase (the branches that histories reach rarely)
    law = glass_law(**kw)
    dt = hertz_dt(law)
    i, j, rows, gap, v = random_rows(law, 3000, seed=7)
    py = rows.copy()
    force, status, subs = python_step(law, py, i, j, gap, v, dt)
    f_c, s_c, n_c = cxx_step(shim, law, rows, i, j, gap, v, dt)
    np.testing.assert_array_equal(s_c, status)
    np.testing.assert_array_equal(n_c, subs)
    assert compare(force, f_c)[0] <= RTOL and compare(py, rows)[0] <= RTOL
    assert len(np.unique(status & kernel.STAGE_MASK)) == 5
    if law.max_substeps < 10:
        assert (status & kernel.NONFINITE).any() and (status & kernel.SUBSTEP_LIMIT).any()


@pytest.mark.parametrize("e_dry", [1.0, 0.7])
def test_cxx_dry_limit_equals_the_python_kernel(shim, e_dry):
    # film=False (pair style film no): the same rows, forces and statuses, bit for bit, from random states
    law = glass_law(film=False, e_dry=e_dry)
    i, j, rows, gap, v = random_rows(law, 3000, seed=11)
    gap = np.where(np.random.default_rng(3).random(gap.size) < 0.5, -np.abs(gap) * 1e-3, gap)  # half overlapping
    py = rows.copy()
    force, status = law.step(i, j, gap, v, 1e-7, PairState(py))
    n = rows.shape[0]
    f_c, s_c = np.empty(n), np.empty(n, dtype=np.int64)
    dp = lambda a: np.ascontiguousarray(a, dtype=np.float64).ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    ip = lambda a: np.ascontiguousarray(a, dtype=np.int64).ctypes.data_as(ctypes.POINTER(ctypes.c_int64))
    p = law.particles
    w_im, w_cp = law._wall()
    shim.ehd_dry_pairs(dp(rows), n, ip(i), ip(j), dp(gap), dp(v), dp(p.inv_radius), dp(p.inv_mass), dp(p.compliance),
                       w_im, w_cp, law.damping, dp(f_c), ip(s_c))
    np.testing.assert_array_equal(s_c, status)
    np.testing.assert_array_equal(f_c, force)
    np.testing.assert_array_equal(rows, py)
    touch = gap < 0
    assert (status[touch] == kernel.SOLID_CONTACT).all() and (status[~touch] == kernel.OUT_OF_RANGE).all()
    assert (force[touch] > 0).any() and (force[~touch] == 0).all()
    if e_dry < 1.0:  # the damping acts: separating overlaps pull less than Hertz alone
        assert (force[touch & (v < 0)] == 0).any()


def test_cxx_flags_unresolved_forces_as_the_python_kernel(shim):
    # UNRESOLVED in the pair step, kernel and C++ alike: a moving film pair whose rigid force at max(gap, min_film)
    # changes its speed in dt by less than RESOLUTION of itself (the masses, 1e2-1e10 kg, straddle that)
    rng = np.random.default_rng(5)
    npart, n, dt = 40, 3000, 1e-7
    p = Particles(radius=rng.uniform(0.5e-3, 2e-3, npart), E=63e9, nu=0.2, mass=10.0 ** rng.uniform(2, 10, npart))
    law = WetContact(p, 0.05, 20e-6, wall=dict(E=200e9, nu=0.3))
    i = rng.integers(0, npart, n)
    j = np.where(rng.random(n) < 0.25, -1, (i + 1 + rng.integers(0, npart - 1, n)) % npart)
    gap = rng.uniform(-0.02, 1.1, n) * law.cutoff
    v = np.where(rng.random(n) < 0.1, 0.0, rng.normal(0.0, 0.1, n))
    py, cx = law.new_state(n).data, law.new_state(n).data
    for _ in range(2):  # entering the film (the full step), then on in it (the fast path)
        force, status, subs = python_step(law, py, i, j, gap, v, dt)
        f_c, s_c, _ = cxx_step(shim, law, cx, i, j, gap, v, dt)
        np.testing.assert_array_equal(s_c, status)
        assert compare(force, f_c)[0] <= RTOL
        stage = status & kernel.STAGE_MASK
        film = np.isin(stage, (kernel.FILM_APPROACH, kernel.FILM_REBOUND, kernel.SUCTION)) & (v != 0.0)
        R, m, _ = law.reduced(i, j)
        lost = 6.0 * math.pi * law.eta * R * R / np.maximum(gap, law.min_film) * dt < kernel.RESOLUTION * m
        np.testing.assert_array_equal((status & kernel.UNRESOLVED) != 0, film & lost)
        assert (film & lost).sum() > 100 and (film & ~lost).sum() > 100 and (~film & lost).any()
        gap = gap - v * dt


def test_ck_table_cpp_is_the_calibration():
    # the C++ law's ck auto table is what tools/gen_ck_table.py writes from the JSON (the numbers exact)
    import importlib.util

    spec = importlib.util.spec_from_file_location("gen_ck_table", PLUGIN / "tools" / "gen_ck_table.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert (PLUGIN / "ck_table.cpp").read_text(encoding="utf-8") == gen.source()


def test_cxx_damping_for_matches_python(shim):
    from ehdcollide.dem.solid import damping_for

    # the same equation, another integrator (measured: 1.1e-9 relative at e_dry 0.9, 3e-10 at 0.5 and 0.1, 8e-9
    # at 0.99, where the Python's c rebounds with 0.99 - 9e-11, the C++'s with 0.99 - 1e-11)
    assert shim.ehd_damping_for(1.0) == 0.0
    for e in (0.5,):
        c_py, c_cx = damping_for(e), shim.ehd_damping_for(e)
        assert abs(c_cx - c_py) <= 1e-8 * c_py, (e, c_py, c_cx)


def summary(so):
    """Per case and in all: pair-steps compared, the largest relative difference, the share bit-identical."""
    total, worst, same = 0, 0.0, 0
    for name, kw, kind, steps, walls in CASES:
        _, hist, rows, f_c, s_c, n_c = replay(so, kw, kind, steps, walls, seed=len(name))
        after, force, status, subs = hist[5:]
        rel = max(compare(force, f_c)[0], compare(after, rows)[0])
        ident = (f_c == force) & (s_c == status) & (n_c == subs) & (rows == after).all(axis=1)
        print(f"{name:55s} {force.size:6d} pair-steps, largest relative difference {rel:.2e}, "
              f"bit-identical {ident.mean():.4%}, sub-steps per pair-step {subs.mean():.2f}")
        total, worst, same = total + force.size, max(worst, rel), same + int(ident.sum())
    print(f"all: {total} pair-steps, largest relative difference {worst:.3g}, bit-identical {same / total:.4%}")


if __name__ == "__main__":
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        summary(load(build(d)))
