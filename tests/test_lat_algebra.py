"""Symbolic checks of the LAT algebra: (4) -> (15), (16)/(22), (24), (25), (26) -> (27)."""

import sympy as sp

r, R, eta, S, al, ald, v, ck, C, h = sp.symbols("r R eta S alpha alphadot v c_k C h", positive=True)


def test_inner_pressure_solves_reynolds():
    # Inner region: h = S + alpha is flat, dh/dt = -v + alphadot; eq. (4).
    hdot = -v + ald
    p15 = C - 3 * eta * (v - ald) * r**2 / (S + al) ** 3
    lhs = r * (S + al) ** 3 * sp.diff(p15, r)
    rhs = 12 * eta * sp.integrate(hdot * r, (r, 0, r))
    assert sp.simplify(lhs - rhs) == 0


def test_lat_force_is_eq27_and_reduces_to_eq7():
    a1sq = 2 * (1 - ck) * al * R  # eq. (21), a^2 = alpha R*
    p_in = C - 3 * eta * (v - ald) * r**2 / (S + al) ** 3  # eq. (15)
    F22 = sp.integrate(2 * sp.pi * r * p_in, (r, 0, sp.sqrt(a1sq)))
    assert sp.simplify(F22 - (2 * sp.pi * (1 - ck) * R * al * C
                              - 6 * sp.pi * (1 - ck) ** 2 * eta * R * (v - ald) * R * al**2 / (S + al) ** 3)) == 0
    # Outer region, eq. (24): p = 3 eta (v - ck alphadot) R / h^2 with h = S + ck alpha + r^2/2R.
    h_out = S + ck * al + r**2 / (2 * R)
    p24 = 3 * eta * (v - ck * ald) * R / h_out**2
    # (24) solves (4) with the outer rate taken over the whole film (the paper's approximation).
    lhs = r * h_out**3 * sp.diff(p24, r)
    rhs = 12 * eta * (-v + ck * ald) * r**2 / 2
    assert sp.simplify(lhs - rhs) == 0
    # Eq. (25): integrate with dh = r dr / R from h(a1) = S + alpha to infinity.
    F25 = 2 * sp.pi * R * sp.integrate(3 * eta * (v - ck * ald) * R / h**2, (h, S + al, sp.oo))
    assert sp.simplify(F25 - 6 * sp.pi * eta * R * (v - ck * ald) * R / (S + al)) == 0
    # Eq. (26): continuity of pressure at a1.
    C26 = sp.solve(sp.Eq(p_in.subs(r, sp.sqrt(a1sq)), p24.subs(r, sp.sqrt(a1sq))), C)[0]
    assert sp.simplify(C26 - (3 * eta * R * (v - ck * ald) / (S + al) ** 2
                              + 6 * eta * al * R * (v - ald) * (1 - ck) / (S + al) ** 3)) == 0
    F27 = 6 * sp.pi * eta * R * ((v - ck * ald) * R * (S + (2 - ck) * al) / (S + al) ** 2
                                 + (v - ald) * R * al**2 * (1 - ck) ** 2 / (S + al) ** 3)
    assert sp.simplify(F22.subs(C, C26) + F25 - F27) == 0
    # No deformation (alpha = 0, alphadot = 0) gives the rigid force, eq. (7).
    assert sp.simplify(F27.subs({al: 0, ald: 0}) - 6 * sp.pi * eta * R**2 * v / S) == 0


def test_dimensionless_hertz_force():
    # F_e / F0 with F0 = 6 pi eta v0 R^2 / S0 and eps of eq. (29) is 8 A^(3/2) / (9 pi^2 eps).
    E, v0, S0, A = sp.symbols("E v0 S0 A", positive=True)
    Fe = sp.Rational(4, 3) * E * sp.sqrt(R) * (A * S0) ** sp.Rational(3, 2)
    F0 = 6 * sp.pi * eta * v0 * R**2 / S0
    eps = 4 * eta * v0 * R ** sp.Rational(3, 2) / (sp.pi * E * S0 ** sp.Rational(5, 2))
    assert sp.simplify(Fe / F0 - 8 * A ** sp.Rational(3, 2) / (9 * sp.pi**2 * eps)) == 0
