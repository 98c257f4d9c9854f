"""The tangential, rolling and twisting parts of the wet law (ehdcollide.dem.tangential) and their C++ port.

Lubrication against the known asymptotes (Goldman, Cox & Brenner 1967 at a wall; Jeffery's 1915 exact
twisting series; the two-sphere coefficients reduce to the wall's), the balance laws, the solid contact's
Coulomb limit and history rotation, LAMMPS's own pair_style granular / fix wall/gran in the dry limit
(skipped where LAMMPS cannot be imported) and the C++ port on recorded contact histories (skipped
without a C++ compiler unless CI is set).
"""

from __future__ import annotations

import ctypes
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ehdcollide.dem import tangential as T
from plugin_guard import require_cxx

ROOT = Path(__file__).resolve().parents[1]
ZERO = np.zeros(3)
DOWN = np.array([0.0, 0.0, -1.0])  # from a sphere to the wall below it


def _lub(h, n, v, wi, wj, ri, rj, eta=1.0):
    out = np.zeros((3, 3))
    T.lubrication(eta, h, n, v, wi, wj, ri, rj, out)
    return out


# Goldman, Cox & Brenner (1967), delta/a -> 0, L = ln(a/delta): the sphere translating with U along x
# (no rotation), or rotating so that its surface at the gap moves with a Omega along x.
def _gcb(eps):
    L = math.log(1.0 / eps)
    return dict(Ft=-(8 / 15 * L + 0.9588), Tt=1 / 10 * L + 0.1895, Fr=-(2 / 15 * L + 0.2526), Tr=2 / 5 * L + 0.3817)


@pytest.mark.parametrize("eps", [1e-3, 1e-2])
def test_sliding_and_rolling_sphere_at_a_wall_equal_the_gcb_asymptotes(eps):
    a, eta, U, W = 2e-3, 0.3, 0.01, 4.0
    g = _gcb(eps)
    sliding = _lub(eps * a, DOWN, np.array([U, 0, 0]), ZERO, ZERO, a, 0.0, eta)
    spin = np.array([0.0, -W, 0.0])  # the bottom surface moves with +a W along x
    rotating = _lub(eps * a, DOWN, ZERO, spin, ZERO, a, 0.0, eta)
    rolling = _lub(eps * a, DOWN, np.array([a * W, 0, 0]), np.array([0.0, W, 0.0]), ZERO, a, 0.0, eta)
    Ft, Tt = 6 * math.pi * eta * a * U * g["Ft"], 8 * math.pi * eta * a**2 * U * g["Tt"]
    Fr, Tr = 6 * math.pi * eta * a**2 * W * g["Fr"], 8 * math.pi * eta * a**3 * W * g["Tr"]
    assert sliding[0, 0] == pytest.approx(Ft, rel=1e-2) and sliding[1, 1] == pytest.approx(Tt, rel=1e-2)
    assert rotating[0, 0] == pytest.approx(Fr, rel=1e-2) and rotating[1, 1] == pytest.approx(Tr, rel=1e-2)
    # rolling without slip, U = a W, the rotation the opposite of `spin`: the superposition
    F_roll = 6 * math.pi * eta * a * (a * W) * (g["Ft"] - g["Fr"])
    T_roll = 8 * math.pi * eta * a**2 * (a * W) * (g["Tt"] - g["Tr"])
    assert rolling[0, 0] == pytest.approx(F_roll, rel=1e-2) and rolling[1, 1] == pytest.approx(T_roll, rel=1e-2)
    for out in (sliding, rotating, rolling):  # only the components of the motion's plane
        assert np.abs(out[0, 1:]).max() < 1e-12 * abs(out[0, 0]) and abs(out[1, 0]) + abs(out[1, 2]) == 0.0
        assert not out[2].any()  # the wall carries no torque of its own


def _twist_exact(eps):
    """Jeffery (1915): torque/(8 pi eta a^3 Omega) of a sphere spinning about the normal to a wall, gap eps a."""
    mp = pytest.importorskip("mpmath")
    al = mp.acosh(1 + mp.mpf(eps))
    return float(mp.sinh(al) ** 3 * mp.nsum(lambda k: mp.csch(k * al) ** 3, [1, mp.inf]))


@pytest.mark.parametrize("eps", [1e-3, 1e-2])
def test_twisting_at_a_wall_follows_jefferys_exact_series(eps):
    a, eta, W = 1e-3, 0.5, 3.0
    out = _lub(eps * a, DOWN, ZERO, np.array([0, 0, W]), ZERO, a, 0.0, eta)
    assert -out[1, 2] / (8 * math.pi * eta * a**3 * W) == pytest.approx(_twist_exact(eps), rel=5e-3)
    assert not out[0].any()


def _twist_two_spheres(a1, a2, h):
    """Torque/(8 pi eta Omega) on sphere 1 spinning about the line of centres next to sphere 2 at rest: the exact
    bispherical solution of the swirl flow (Jeffery 1915), v_phi = (cosh xi - cos eta)^(1/2) sum (A_k e^(k xi) +
    B_k e^(-k xi)) dP_n(cos eta)/d eta, k = n + 1/2; torque 8 pi eta c^2 sqrt(2) sum n(n+1) A_n (this normalisation
    gives the sphere-plane series above and 8 pi eta a^3 Omega alone)."""
    mp = pytest.importorskip("mpmath")
    d = a1 + a2 + h
    d1 = (d * d + a1 * a1 - a2 * a2) / (2 * d)
    x1, x2, c = mp.acosh(d1 / a1), mp.acosh((d - d1) / a2), mp.sqrt(d1 * d1 - a1 * a1)
    total = mp.mpf(0)
    for n in range(1, 100_000):
        e1, e2 = mp.exp(-(2 * n + 1) * x1), mp.exp(-(2 * n + 1) * x2)
        term = n * (n + 1) * 2 * mp.sqrt(2) * c * e1 / (1 - e1 * e2)
        total += term
        if term < 1e-16 * total:
            break
    return float(c * c * mp.sqrt(2) * total)


@pytest.mark.parametrize("beta", [1.0, 5.0])
def test_twisting_of_two_spheres_follows_the_exact_solution(beta):
    """K, the smaller sphere's resistance to spinning about the line of centres (X^C_11 near contact, Jeffrey &
    Onishi 1984): contact value beta^3 zeta(3, beta/(1+beta))/(1+beta)^3 and its first correction."""
    a, eta, W = 1e-3, 0.5, 3.0
    assert _twist_two_spheres(1.0, 1e-7, 1.0) == pytest.approx(1.0, rel=1e-9)
    assert _twist_two_spheres(1.0, 1e9, 1e-2) == pytest.approx(_twist_exact(1e-2), rel=1e-7)
    n = np.array([1.0, 0.0, 0.0])
    for eps in (1e-3, 1e-2):
        out = _lub(eps * a, n, ZERO, np.array([W, 0, 0]), ZERO, a, beta * a, eta)
        assert -out[1, 0] / (8 * math.pi * eta * a**3 * W) == pytest.approx(_twist_two_spheres(1.0, beta, eps),
                                                                               rel=2e-3)
        assert out[2, 0] == -out[1, 0]


def test_hurwitz_zeta():
    assert T.hurwitz_zeta3(1.0) == pytest.approx(T.ZETA3, rel=1e-13)
    assert T.hurwitz_zeta3(0.5) == pytest.approx(7.0 * T.ZETA3, rel=1e-13)
    q = 0.73
    assert T.hurwitz_zeta3(q) == pytest.approx(sum((k + q) ** -3 for k in range(200_000)) + 0.5 / 200_000**2,
                                               rel=1e-12)


def test_two_sphere_resistances_reduce_to_the_wall_as_one_radius_grows():
    a, h, eta = 1e-3, 2e-6, 0.2
    wall = np.array(T.resistances(eta, h, a, 0.0))
    for rj in (1e4 * a, 1e7 * a):
        big = np.array(T.resistances(eta, h, a, rj))
        # A, B, C, K and the sphere's lever converge like a/rj
        assert np.allclose(big[:5], wall[:5], rtol=30 * a / rj, atol=0)
        assert big[4] + big[5] == pytest.approx(a + rj + h, rel=1e-14)  # l_i + l_j = d
    # the same pair seen from j
    r1, r2 = 1e-3, 0.37e-3
    s, t = T.resistances(eta, h, r1, r2), T.resistances(eta, h, r2, r1)
    assert np.allclose([s[0], -s[1], s[2], s[3]], t[:4], rtol=1e-13)  # B is odd: it couples w (odd) to q (even)
    assert s[4] == pytest.approx(t[5]) and s[5] == pytest.approx(t[4])


def test_equal_spheres_recover_jeffrey_onishi_coupling_of_the_rotations():
    """Y^C_12 of Jeffrey & Onishi (log part (1/20) ln(1/xi) for equal spheres) is not an input: it follows from
    Y^A_11, Y^B_11, Y^C_11 and frame invariance."""
    a, eta, W = 1e-3, 1.0, 1.0
    n = np.array([0.0, 0.0, 1.0])
    t = [_lub(h, n, ZERO, ZERO, np.array([0, W, 0]), a, a, eta)[1, 1] for h in (1e-10, 1e-11)]
    dT_dlog = (t[1] - t[0]) / math.log(10.0)
    assert dT_dlog / (8 * math.pi * eta * a**3 * W) == pytest.approx(-1 / 20, rel=1e-4)  # (the levers' O(h))
    # and Y^C_11 = (1/5) ln(1/xi): the sphere's own rotation
    t = [_lub(h, n, ZERO, np.array([0, W, 0]), ZERO, a, a, eta)[1, 1] for h in (1e-10, 1e-11)]
    assert (t[1] - t[0]) / math.log(10.0) / (8 * math.pi * eta * a**3 * W) == pytest.approx(-1 / 5, rel=1e-4)


def _random_pair(rng, wall=False):
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    ri = rng.uniform(0.5e-3, 2e-3)
    rj = 0.0 if wall else rng.uniform(0.5e-3, 2e-3)
    return n, ri, rj


def test_newton_angular_momentum_and_no_power_for_rigid_motion():
    rng = np.random.default_rng(3)
    for _ in range(50):
        n, ri, rj = _random_pair(rng)
        h = 10.0 ** rng.uniform(-7, -5)
        d = ri + rj + h
        xi, xj = np.zeros(3), d * n
        vi, vj, wi, wj = (rng.normal(size=3) for _ in range(4))
        out = _lub(h, n, vi - vj, wi, wj, ri, rj)
        Fi = out[0]
        # angular momentum about the origin: T_i + T_j + x_j x F_j = 0 (F_j = -F_i)
        L = out[1] + out[2] + np.cross(xj, -Fi)
        scale = np.abs(out[1:]).max() + d * np.abs(Fi).max()
        assert np.abs(L).max() < 1e-13 * scale
        power = Fi @ vi - Fi @ vj + out[1] @ wi + out[2] @ wj
        assert power < 0.0
        # a rigid motion of the pair (velocities V + Om x x: V drops out of v_i - v_j), both spinning with Om
        Om = rng.normal(size=3)
        rigid = _lub(h, n, np.cross(Om, xi) - np.cross(Om, xj), Om, Om, ri, rj)
        assert np.abs(rigid).max() < 1e-12 * np.abs(out).max()


def _solid(hist, n, v, wi, wj, ri, rj, overlap, fn, dt, mu=0.3, mu_r=0.1, mu_t=0.3, kt=5e10, damp_n=0.0, damp_t=0.0,
           kr=1e4, gamma_r=0.0, estar=3e10):
    out = np.empty((3, 3))
    T.pair_tangential(n, v, wi, wj, ri, rj, 3, 0.0, overlap, fn, damp_n, dt, mu, mu_r, mu_t, kt, damp_t, kr, gamma_r,
                      estar, 1.0, 1e-9, False, hist, out)
    return out


def test_coulomb_limit_reached_and_kept():
    hist = np.zeros(7)
    n = np.array([1.0, 0.0, 0.0])
    ri = rj = 1e-3
    v = np.array([0.0, 1e-3, 0.0])  # steady sliding
    fn, mu = 2e-2, 0.3
    mags = []
    for _ in range(400):
        out = _solid(hist, n, v, ZERO, ZERO, ri, rj, 1e-8, fn, 1e-6, mu=mu)
        mags.append(np.linalg.norm(out[0]))
    mags = np.array(mags)
    assert mags[0] < 0.1 * mu * fn  # the spring first
    first = int(np.argmax(mags >= mu * fn * (1 - 1e-12)))
    assert 0 < first < 399 and np.allclose(mags[first:], mu * fn, rtol=1e-12)
    a = math.sqrt(1e-8 * 0.5e-3)
    assert np.linalg.norm(hist[:3]) == pytest.approx(mu * fn / (5e10 * a), rel=1e-12)  # elastic part only
    assert out[0] @ v < 0.0  # opposes the sliding
    # stopped: the spring holds the force (below the limit, no more sliding)
    out = _solid(hist, n, ZERO, ZERO, ZERO, ri, rj, 1e-8, fn, 1e-7, mu=mu)
    assert np.linalg.norm(out[0]) == pytest.approx(mu * fn, rel=1e-12)


def test_history_is_rotated_into_the_new_tangent_plane_with_its_length():
    hist = np.zeros(7)
    ri = rj = 1e-3
    fn = 1.0  # far from the limits
    n0 = np.array([1.0, 0.0, 0.0])
    _solid(hist, n0, np.array([0.0, 1e-3, 2e-4]), np.array([0.0, 0.0, 5.0]), np.array([3.0, -4.0, 0.0]), ri, rj,
           1e-8, fn, 1e-7)
    xi_t, xi_r = hist[:3].copy(), hist[3:6].copy()
    assert abs(xi_t @ n0) < 1e-25 and abs(xi_r @ n0) < 1e-25 and hist[6] != 0.0
    th = 0.1
    n1 = np.array([math.cos(th), math.sin(th), 0.0])
    _solid(hist, n1, ZERO, ZERO, ZERO, ri, rj, 1e-8, fn, 1e-7)  # no motion: only the rotation
    for new, old in ((hist[:3], xi_t), (hist[3:6], xi_r)):
        assert abs(new @ n1) < 1e-12 * np.linalg.norm(old)
        assert np.linalg.norm(new) == pytest.approx(np.linalg.norm(old), rel=1e-12)
    # out of solid contact the history goes
    out = np.empty((3, 3))
    T.pair_tangential(n1, ZERO, ZERO, ZERO, ri, rj, 2, 1e-6, 0.0, 0.0, 0.0, 1e-7, 0.3, 0.1, 0.3, 5e10, 0.0, 1e4, 0.0,
                      3e10, 1.0, 1e-9, False, hist, out)
    assert not hist.any() and not out.any()


def _lammps():
    try:
        from ehdcollide.dem.lammps_plugin import load_mpi

        load_mpi()
        import lammps
    except Exception as err:  # noqa: BLE001 (any failure to load it)
        pytest.skip(f"LAMMPS cannot be imported: {err}")
    return lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


@pytest.mark.parametrize("wall", [False, True])
@pytest.mark.parametrize("damped", [False, True])
def test_dry_limit_equals_lammps_granular(wall, damped):
    """pair_style granular (fix wall/gran) hertz/material ... tangential mindlin NULL ... rolling sds ... twisting
    marshall: the same forces and torques step by step on a prescribed motion of two spheres (a sphere and a
    wall) in contact, the normal turning, through the Coulomb limits."""
    lmp = _lammps()
    E, nu, mu, kr, mur = 7e10, 0.25, 0.4, 2e4, 0.1
    dn, dt_, gr = (0.5, 0.7, 0.3) if damped else (0.0, 0.0, 0.0)
    ri, rj, dt = 1e-3, 0.7e-3, 1e-7
    lmp.commands_string(f"""
units si
atom_style sphere
atom_modify map array sort 0 0
boundary f f f
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
create_box 1 box
comm_modify vel yes
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check no
timestep {dt}
create_atoms 1 single 0 0 {ri}
set atom 1 diameter {2 * ri} density 2500
""")
    g = f"hertz/material {E} {dn} {nu} tangential mindlin NULL {dt_} {mu} rolling sds {kr} {gr} {mur} twisting marshall"
    if wall:
        lmp.commands_string(f"pair_style zero 0.005\npair_coeff * *\nfix w all wall/gran granular {g} zplane 0.0 NULL")
        kt, Estar = 8.0 * (E / (4 * (2 - nu) * (1 + nu))), E / (2 * (1 - nu * nu))
    else:
        lmp.commands_string(f"create_atoms 1 single {ri + rj} 0 {ri}\nset atom 2 diameter {2 * rj} density 2500\n"
                            f"pair_style granular\npair_coeff * * {g}")
        kt, Estar = 8.0 / (2 * 2 * (2 - nu) * (1 + nu) / E), 1.0 / (2 * (1 - nu * nu) / E)
    lmp.command("run 0")
    N = 1 if wall else 2
    mass = lmp.numpy.extract_atom("rmass")[:N].copy()
    rng = np.random.default_rng(1)
    vi, wi, vj, wj = rng.normal(size=3) * 2e-3, rng.normal(size=3) * 3.0, rng.normal(size=3) * 2e-3, rng.normal(size=3)
    if wall:
        vj = wj = ZERO
    hist = np.zeros(7)
    out = np.empty((3, 3))
    worst, limited = 0.0, 0
    for k in range(60):
        squeeze = 1 - 2e-5 * (1 + 0.5 * math.sin(0.3 * k))
        if wall:
            xi, nvec, ov, Reff, meff = np.array([0, 0, ri * squeeze]), DOWN, ri - ri * squeeze, ri, mass[0]
        else:
            th = 0.02 * k
            xi = np.array([0.0, 0.0, ri])
            dx = (ri + rj) * squeeze * np.array([math.cos(th), 0.6 * math.sin(th), 0.8 * math.sin(th)])
            r = np.linalg.norm(dx)
            nvec, ov, Reff, meff = dx / r, ri + rj - r, ri * rj / (ri + rj), mass[0] * mass[1] / mass.sum()
        x, v, om = (lmp.numpy.extract_atom(name) for name in ("x", "v", "omega"))
        x[0], v[0], om[0] = xi, vi, wi
        if not wall:
            x[1], v[1], om[1] = xi + dx, vj, wj
        lmp.command("run 1 pre no post no")
        f, tq = lmp.numpy.extract_atom("f")[:N].copy(), lmp.numpy.extract_atom("torque")[:N].copy()
        a = math.sqrt(ov * Reff)
        damp_n = dn * meff * a  # LAMMPS's default damping, viscoelastic
        Fn = 4.0 / 3.0 * Estar * a * ov + damp_n * ((vi - vj) @ nvec)
        T.pair_tangential(nvec, vi - vj, wi, wj, ri, 0.0 if wall else rj, 3, 0.0, ov, Fn, damp_n, dt, mu, mur, mu,
                          kt, dt_, kr, gr, Estar, 1.0, 1e-9, False, hist, out)
        limited += np.linalg.norm(out[0]) >= mu * abs(Fn) * (1 - 1e-9)
        fi = -Fn * nvec + out[0]
        pairs = [(fi, f[0]), (out[1], tq[0])] + ([] if wall else [(-fi, f[1]), (out[2], tq[1])])
        for ref, got in pairs:
            worst = max(worst, np.abs(ref - got).max() / np.abs(got).max())
    lmp.close()
    assert worst < 1e-9
    assert 0 < limited < 60  # both the spring and the Coulomb limit were exercised


# ---------------------------------------------------------------- the C++ port
_SHIM = r"""
#include "tangential.h"
extern "C" void ehd_tangential_step(const double* c, double eta, double hmin, int film, const double* kin, double ri,
                                    double rj, int phase, double h, double overlap, double fn, double damp_n,
                                    double dt, double* hist, double* out) {
    ehd::TangentialCoeffs cf{c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]};
    ehd::TangentialFluid fl{eta, hmin, film != 0};
    ehd::TangentialPair p;
    for (int k = 0; k < 3; ++k) {
        p.n[k] = kin[k]; p.v[k] = kin[3 + k]; p.wi[k] = kin[6 + k]; p.wj[k] = kin[9 + k];
    }
    p.ri = ri; p.rj = rj; p.phase = phase; p.film = h; p.overlap = overlap; p.fn = fn; p.damp_n = damp_n;
    ehd::TangentialOut o;
    ehd::tangential_step(cf, fl, p, dt, hist, o);
    for (int k = 0; k < 3; ++k) { out[k] = o.f[k]; out[3 + k] = o.ti[k]; out[6 + k] = o.tj[k]; }
}
extern "C" double ehd_kt_same(double E, double nu) { return ehd::mindlin_kt_same(E, nu); }
extern "C" double ehd_kt_mixed(double Ei, double nui, double Ej, double nuj) {
    return ehd::mindlin_kt_mixed(Ei, nui, Ej, nuj);
}
extern "C" double ehd_kt_wall(double E, double nu) { return ehd::mindlin_kt_wall(E, nu); }
extern "C" double ehd_wet_kt(double Ei, double nui, double Ej, double nuj) {
    return ehd::wet_mindlin_kt(Ei, nui, Ej, nuj);
}
extern "C" double ehd_wet_damp(double c, double m, double E, double R, double d, double onset) {
    return ehd::wet_damping_prefactor(c, m, E, R, d, onset);
}
"""


@pytest.fixture(scope="module")
def cxx(tmp_path_factory):
    gxx = require_cxx()
    d = tmp_path_factory.mktemp("tangential_cxx")
    (d / "shim.cpp").write_text(_SHIM)
    src = ROOT / "src" / "lammps_plugin"
    so = d / "libtang.so"
    subprocess.run([gxx, "-std=c++17", "-O2", "-ffp-contract=off", "-fPIC", "-shared", f"-I{src}",
                    str(src / "tangential.cpp"), str(d / "shim.cpp"), "-o", str(so)], check=True)
    lib = ctypes.CDLL(str(so))
    P, D, Int = ctypes.POINTER(ctypes.c_double), ctypes.c_double, ctypes.c_int
    lib.ehd_tangential_step.argtypes = [P, D, D, Int, P, D, D, Int, D, D, D, D, D, P, P]
    for name, nargs in (("ehd_kt_same", 2), ("ehd_kt_mixed", 4), ("ehd_kt_wall", 2), ("ehd_wet_kt", 4),
                        ("ehd_wet_damp", 6)):
        getattr(lib, name).argtypes, getattr(lib, name).restype = [D] * nargs, D
    return lib


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def test_cxx_port_equals_the_reference_on_recorded_histories(cxx):
    """300 contacts (a third at a wall) over 16 steps each: random kinematics, phases in and out of solid contact
    (film, rigid, out), the limits crossed, lubrication on or off: forces, torques and history to 1e-12."""
    rng = np.random.default_rng(11)
    worst, steps, solid_steps = 0.0, 0, 0
    for c in range(300):
        wall = c % 3 == 0
        n, ri, rj = _random_pair(rng, wall)
        coeffs = np.array([rng.uniform(0, 0.6), rng.choice([0.0, rng.uniform(0, 0.2)]), rng.choice([0.0, 0.4]),
                           rng.uniform(1e10, 1e11), rng.uniform(0, 1), rng.choice([-1.0, rng.uniform(1e3, 1e5)]),
                           rng.uniform(0, 1e-3), rng.uniform(1e10, 1e11)])
        eta, hmin, film = rng.uniform(1e-3, 1.0), 1e-8, int(rng.integers(0, 2))
        h_py, h_cx = np.zeros(7), np.zeros(7)
        out_py, out_cx = np.empty((3, 3)), np.empty(9)
        for _ in range(16):
            n = n + rng.normal(size=3) * 0.05
            n /= np.linalg.norm(n)
            v, wi, wj = rng.normal(size=3) * 1e-2, rng.normal(size=3) * 5.0, rng.normal(size=3) * 5.0
            phase = int(rng.choice([0, 1, 2, 3, 3, 3]))
            h = 10.0 ** rng.uniform(-9, -5)
            overlap = rng.uniform(0, 1e-7) if phase == 3 else 0.0
            fn, damp_n, dt = rng.uniform(0, 0.05), rng.uniform(0, 1e-2), 10.0 ** rng.uniform(-8, -6)
            T.pair_tangential(n, v, wi, wj, ri, rj, phase, h, overlap, fn, damp_n, dt, *coeffs, eta, hmin, bool(film),
                              h_py, out_py)
            kin = np.concatenate([n, v, wi, wj])
            cxx.ehd_tangential_step(_ptr(coeffs), eta, hmin, film, _ptr(kin), ri, rj, phase, h, overlap, fn, damp_n,
                                    dt, _ptr(h_cx), _ptr(out_cx))
            for a, b in ((out_py.ravel(), out_cx), (h_py, h_cx)):
                scale = np.abs(a).max()
                if scale > 0:
                    worst = max(worst, np.abs(a - b).max() / scale)
                else:
                    assert not b.any()
            steps += 1
            solid_steps += phase == 3
    assert worst <= 1e-12
    assert steps == 4800 and solid_steps > 1500


def test_wet_contact_step_contacts():
    """tangential=False: the normal law of step() exactly, no torques; tangential=True: the same normal force and
    state, plus the lubrication of the film the state holds after the step."""
    from ehdcollide.dem import Particles, WetContact

    p = Particles(radius=[1e-3, 0.6e-3], E=63e9, nu=0.2, density=2500)
    kw = dict(viscosity=0.1, cutoff=2e-5, wall=dict(E=63e9, nu=0.2))
    i, j = np.array([0, 1]), np.array([1, -1])
    normal = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    vel = np.array([[-0.2, 0.03, -0.01], [0.01, -0.02, -0.3]])
    om = np.array([[10.0, 20.0, 30.0], [-5.0, 4.0, 3.0]])
    gap = np.array([1.5e-5, 1.2e-5])
    v = np.array([(vel[0] - vel[1]) @ normal[0], vel[1] @ normal[1]])
    ref, lawn, lawt = (WetContact(p, **kw), WetContact(p, **kw),
                       WetContact(p, tangential=True, friction=0.3, rolling_friction=0.05, twisting_friction=0.3, **kw))
    s_ref, s_n, s_t = ref.new_state(2), lawn.new_state(2), lawt.new_state(2)
    h_n, h_t = lawn.new_history(2), lawt.new_history(2)
    for _ in range(3):
        F, st = ref.step(i, j, gap, v, 1e-6, s_ref)
        f, ti, tj, st_n = lawn.step_contacts(i, j, normal, gap, vel, om, 1e-6, s_n, h_n)
        assert np.array_equal(f, -F[:, None] * normal) and not ti.any() and not tj.any()
        assert np.array_equal(st, st_n) and np.array_equal(s_ref.data, s_n.data)
        ft, ti, tj, st_t = lawt.step_contacts(i, j, normal, gap, vel, om, 1e-6, s_t, h_t)
        assert np.array_equal(s_t.data, s_ref.data) and np.array_equal(st_t, st)
        assert (st & 0xFF != 0).all() and not h_t.any()  # in the film: no solid history
        for k in range(2):
            lub = np.zeros((3, 3))
            rj = 0.0 if j[k] < 0 else p.radius[j[k]]
            vr = vel[i[k]] - (vel[j[k]] if j[k] >= 0 else 0.0)
            wj = om[j[k]] if j[k] >= 0 else ZERO
            T.lubrication(0.1, max(s_t.data[k, 1], lawt.min_film), normal[k], vr, om[i[k]], wj, p.radius[i[k]], rj, lub)
            assert np.allclose(ft[k] - f[k], lub[0], rtol=1e-13, atol=0) and lub[0].any()
            assert np.array_equal(ti[k], lub[1]) and np.array_equal(tj[k], lub[2])
        gap = gap - v * 1e-6


def test_cxx_mindlin_stiffness_mixes_as_lammps(cxx):
    """mindlin_kt_*: LAMMPS's tangential mindlin NULL for I I, a mixed I J (from the mixed E* and sqrt(nu_i nu_j),
    half the true 8 G* for these materials) and a wall: the tangential force after one step of sliding."""
    E1, n1, E2, n2 = 7e10, 0.25, 2e11, 0.3
    ri, rj, dt, ov, u = 1e-3, 0.7e-3, 1e-7, 1e-7, 1e-3
    a = math.sqrt(ov * ri * rj / (ri + rj))
    for types, kt in (((1, 1), cxx.ehd_kt_same(E1, n1)), ((1, 2), cxx.ehd_kt_mixed(E1, n1, E2, n2))):
        lmp = _lammps()
        lmp.commands_string(f"""
units si
atom_style sphere
atom_modify map array sort 0 0
boundary f f f
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
create_box 2 box
comm_modify vel yes
timestep {dt}
create_atoms {types[0]} single 0 0 0
create_atoms {types[1]} single {ri + rj - ov} 0 0
set atom 1 diameter {2 * ri} density 2500
set atom 2 diameter {2 * rj} density 2500
pair_style granular
pair_coeff 1 1 hertz/material {E1} 0 {n1} tangential mindlin NULL 0 10.0
pair_coeff 2 2 hertz/material {E2} 0 {n2} tangential mindlin NULL 0 10.0
run 0
""")
        lmp.numpy.extract_atom("v")[0] = [0.0, u, 0.0]
        lmp.command("run 1 pre no post no")
        fy = lmp.numpy.extract_atom("f")[0, 1]
        lmp.close()
        assert fy == pytest.approx(-kt * a * u * dt, rel=1e-9)
    true = 8.0 / (2 * (2 - n1) * (1 + n1) / E1 + 2 * (2 - n2) * (1 + n2) / E2)
    assert cxx.ehd_kt_mixed(E1, n1, E2, n2) == pytest.approx(0.536 * true, rel=1e-3)
    assert cxx.ehd_kt_same(E1, n1) == pytest.approx(8.0 / (4 * (2 - n1) * (1 + n1) / E1), rel=1e-15)
    assert cxx.ehd_kt_wall(E1, n1) == pytest.approx(8.0 * E1 / (4 * (2 - n1) * (1 + n1)), rel=1e-15)


def test_step_contacts_bad_input_names_the_parameter():
    from ehdcollide.core.errors import InputError
    from ehdcollide.dem import Particles, WetContact

    law = WetContact(Particles(radius=[1e-3, 1e-3], E=63e9, nu=0.2, density=2500), viscosity=0.1, cutoff=2e-5,
                     tangential=True)
    st, h = law.new_state(1), law.new_history(1)
    args = dict(i=[0], j=[1], normal=[[1.0, 0, 0]], gap=[1e-5], velocity=np.zeros((2, 3)), omega=np.zeros((2, 3)),
                dt=1e-6, state=st, history=h)
    for key, bad, word in (("velocity", np.zeros((3, 3)), "velocity"), ("omega", np.full((2, 3), np.nan), "omega"),
                           ("history", np.zeros((1, 6)), "history"), ("normal", [[np.inf, 0, 0]], "normal")):
        with pytest.raises(InputError, match=word):
            law.step_contacts(**{**args, key: bad})
    with pytest.raises(InputError, match="friction"):
        law.step_contacts(**args, friction=-0.1)
    with pytest.raises(InputError, match="friction"):
        WetContact(law.particles, viscosity=0.1, cutoff=2e-5, friction=-1.0)


def test_cxx_helpers_give_what_step_contacts_passes(cxx):
    """wet_mindlin_kt and wet_damping_prefactor: WetContact.mindlin_kt and tangential.damping_prefactor to the bit."""
    from ehdcollide.dem import Particles, WetContact

    rng = np.random.default_rng(5)
    E, nu = rng.uniform(1e9, 3e11, 6), rng.uniform(0.0, 0.45, 6)
    law = WetContact(Particles(radius=np.full(6, 1e-3), E=E, nu=nu, density=2500), viscosity=0.1, cutoff=2e-5,
                     wall=dict(E=math.inf, nu=0.3))
    i, j = np.array([0, 1, 2, 3, 4]), np.array([5, 2, -1, 0, -1])
    kt = law.mindlin_kt(i, j)
    for k in range(5):
        Ej, nuj = (math.inf, 0.3) if j[k] < 0 else (E[j[k]], nu[j[k]])
        assert cxx.ehd_wet_kt(E[i[k]], nu[i[k]], Ej, nuj) == kt[k]
    args = (0.37, rng.uniform(1e-7, 1e-5, 50), rng.uniform(1e9, 1e11, 50), rng.uniform(1e-4, 1e-3, 50),
            rng.uniform(-1e-9, 1e-7, 50), np.where(rng.random(50) < 0.5, 0.0, rng.uniform(0, 5e-8, 50)))
    ref = T.damping_prefactor(*args)
    got = [cxx.ehd_wet_damp(args[0], *(a[k] for a in args[1:])) for k in range(50)]
    assert np.array_equal(ref, got) and (ref > 0).any() and (ref == 0).any()


def test_the_pair_seen_from_j():
    """Swapping i and j (n -> -n, v -> -v, the spins exchanged) with the history xi_t -> -xi_t (xi_r and theta
    unchanged) gives the same step seen from j: force -f, the torques exchanged, the history transformed alike."""
    rng = np.random.default_rng(8)
    for _ in range(20):
        n, ri, rj = _random_pair(rng)
        ha, hb = np.zeros(7), np.zeros(7)
        oa, ob = np.empty((3, 3)), np.empty((3, 3))
        for _ in range(12):
            v, wi, wj = rng.normal(size=3) * 1e-2, rng.normal(size=3) * 5.0, rng.normal(size=3) * 5.0
            args = (3, 1e-8, rng.uniform(0, 5e-8), 0.02, 1e-3, 1e-6, 0.3, 0.1, 0.3, 5e10, 0.5, -1.0, 1e-4, 3e10, 0.1,
                    1e-8, True)
            T.pair_tangential(n, v, wi, wj, ri, rj, *args, ha, oa)
            T.pair_tangential(-n, -v, wj, wi, rj, ri, *args, hb, ob)
            assert np.allclose(ob[0], -oa[0], rtol=1e-12, atol=1e-12 * np.abs(oa[0]).max())
            for a, b in ((ob[1], oa[2]), (ob[2], oa[1])):
                assert np.allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(oa[1:]).max())
            assert np.allclose(hb, np.concatenate([-ha[:3], ha[3:]]), rtol=1e-10, atol=1e-12 * np.abs(ha).max())
