"""Elastic operator: the axisymmetric Boussinesq integral, eq. (1) of the paper.

For the two half-spaces together (``1/E* = sum (1-nu_i^2)/E_i``) the surface
displacement under an axisymmetric pressure is

    w(r) = 4/(pi E*) Int_0^inf p(xi) xi/(xi+r) K(4 r xi/(r+xi)^2) dxi,

``K(m)`` the complete elliptic integral of the first kind with parameter ``m``.
The prefactor is ``4/(pi E*)``, not the scan's ``2/E*``: far from the load
``K -> pi/2`` and the integral becomes the point-load (Boussinesq) result
``w = P/(pi E* r)``; the Hertz pressure then gives exactly the Hertz
displacement (12)-(13) (``tests/test_ehd_kernel.py``). With ``rho = r/sqrt(R* S0)``,
``Pi = p S0^2/(eta v0 R*)`` and ``w`` in ``S0`` this is

    w(rho) = eps Int_0^inf Pi(z) z/(z+rho) K(4 rho z/(rho+z)^2) dz,
    eps = 4 eta v0 R*^(3/2) / (pi E* S0^(5/2))          (eq. 29).

Discretisation (product integration): ``Pi`` is piecewise linear on the grid.
On every cell the kernel ``G(rho, z) = z/(z+rho) K`` is integrated against the
two hat functions with Gauss-Legendre points; on the (at most two) cells that
end at the collocation node ``rho_i`` the log singularity
``K ~ -ln|z - rho| + ln(4 (z+rho))`` is split off,

    G = -z/(z+rho) ln|z-rho| + R,    R = z/(z+rho) (K + ln|z-rho|),

the first part integrated with a Gauss rule for the weight ``-ln t`` (exact
for polynomials of degree < 2n), the continuous remainder ``R`` (it behaves
like ``(z-rho)^2 ln|z-rho|``) with Gauss-Legendre. ``K`` is evaluated from
``1 - m = ((rho-z)/(rho+z))^2`` with :func:`scipy.special.ellipkm1`, so no
digits are lost near the singularity.

Beyond the last node ``rho_N`` the pressure is continued by the far-field tail
``Pi_N (rho_N/z)^4`` (the rigid far field ``3V/H^2 ~ 12 V/z^4``); its
displacement is added to the last column of the matrix.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.integrate import quad
from scipy.special import ellipkm1

__all__ = ["gauss_log_rule", "elastic_matrix", "hertz_displacement", "hertz_pressure"]


@cache
def gauss_log_rule(n: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the n-point Gauss rule for ``Int_0^1 f(t) (-ln t) dt``.

    Modified Chebyshev algorithm (Gautschi) with modified moments on the monic
    shifted Legendre polynomials, which is well conditioned for this weight.
    """
    # monic shifted Legendre on [0, 1]: p_{k+1} = (t - 1/2) p_k - b_k p_{k-1}
    a = np.full(2 * n, 0.5)
    b = np.zeros(2 * n)
    k = np.arange(1, 2 * n)
    b[1:] = 0.25 / (4.0 - 1.0 / k**2)

    def p(kk, t):
        p0, p1 = np.ones_like(t), t - a[0]
        if kk == 0:
            return p0
        for j in range(1, kk):
            p0, p1 = p1, (t - a[j]) * p1 - b[j] * p0
        return p1

    mom = np.array([
        quad(lambda t, kk=kk: p(kk, np.asarray(t)), 0.0, 1.0, weight="alg-loga",
             wvar=(0.0, 0.0), epsabs=1e-15, epsrel=1e-13, limit=200)[0] * -1.0
        for kk in range(2 * n)
    ])
    alpha = np.zeros(n)
    beta = np.zeros(n)
    sig_prev = np.zeros(2 * n)
    sig = mom.copy()
    alpha[0] = a[0] + mom[1] / mom[0]
    beta[0] = mom[0]
    for kk in range(1, n):
        new = np.zeros(2 * n)
        for ll in range(kk, 2 * n - kk):
            new[ll] = (sig[ll + 1] - (alpha[kk - 1] - a[ll]) * sig[ll]
                       - beta[kk - 1] * sig_prev[ll] + b[ll] * sig[ll - 1])
        alpha[kk] = a[kk] + new[kk + 1] / new[kk] - sig[kk] / sig[kk - 1]
        beta[kk] = new[kk] / sig[kk - 1]
        sig_prev, sig = sig, new
    J = np.diag(alpha) + np.diag(np.sqrt(beta[1:]), 1) + np.diag(np.sqrt(beta[1:]), -1)
    x, v = np.linalg.eigh(J)
    return x, beta[0] * v[0] ** 2


def _kernel(rho, z):
    """``G(rho, z) = z/(z+rho) K(m)`` and the regular part ``G + z/(z+rho) ln|z-rho|``."""
    s = z + rho
    p = ((rho - z) / s) ** 2  # 1 - m
    K = ellipkm1(p)
    f = z / s
    return f * K, f * (K + np.log(np.abs(z - rho)))


def elastic_matrix(rho: np.ndarray, n_gauss: int = 8, tail: bool = True) -> np.ndarray:
    """Matrix ``E`` with ``Int_0^inf Pi(z) G(rho_i, z) dz = (E @ Pi)_i``.

    ``Pi`` piecewise linear on the nodes ``rho`` (``rho[0] = 0``); with ``tail``
    the far-field continuation ``Pi_N (rho_N/z)^4`` is included in column N.
    Multiply by ``eps`` for the displacement ``w`` in units of ``S0``.
    """
    rho = np.asarray(rho, float)
    n = rho.size
    xg, wg = np.polynomial.legendre.leggauss(n_gauss)
    xg, wg = 0.5 * (xg + 1.0), 0.5 * wg  # on [0, 1]
    xl, wl = gauss_log_rule(n_gauss)
    a, b = rho[:-1], rho[1:]
    h = b - a
    E = np.zeros((n, n))
    # regular cells: Gauss-Legendre on G times the hat functions
    z = a[None, :, None] + h[None, :, None] * xg[None, None, :]  # (1, cells, q)
    r = rho[:, None, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        G, Rg = _kernel(r, z)
    phib = xg[None, None, :]  # hat of the right node
    # product integration on every cell; the singular cells are replaced below
    Ia = np.sum(G * (1 - phib) * wg, axis=2) * h  # (nodes, cells)
    Ib = np.sum(G * phib * wg, axis=2) * h
    # singular cells: node i is the left end (cell i) or the right end (cell i-1)
    for side in ("left", "right"):
        if side == "left":
            i = np.arange(0, n - 1)
            c = i
        else:
            i = np.arange(1, n)
            c = i - 1
        ri, ac, hc = rho[i][:, None], a[c][:, None], h[c][:, None]
        # t measured from the singular end
        zt_g = ac + hc * (xg if side == "left" else 1 - xg)[None, :]
        zt_l = ac + hc * (xl if side == "left" else 1 - xl)[None, :]
        _, Rr = _kernel(ri, zt_g)
        f_l = zt_l / (zt_l + ri)
        f_g = zt_g / (zt_g + ri)
        # hat of the cell's right node, as a function of the points
        hb_g = (zt_g - ac) / hc
        hb_l = (zt_l - ac) / hc
        # -f ln|z-rho| = -f (ln h + ln t); Int g(t) (-ln t) dt = sum wl g(xl)
        def sing(hat_g, hat_l):
            reg = np.sum(Rr * hat_g * wg, axis=1)
            lnh = -np.log(hc[:, 0]) * np.sum(f_g * hat_g * wg, axis=1)
            lg = np.sum(f_l * hat_l * wl, axis=1)
            return hc[:, 0] * (reg + lnh + lg)
        Ia[i, c] = sing(1 - hb_g, 1 - hb_l)
        Ib[i, c] = sing(hb_g, hb_l)
    # centre node: K(0) = pi/2 exactly, G = pi/2 for z > 0
    Ia[0] = 0.5 * np.pi * h / 2
    Ib[0] = 0.5 * np.pi * h / 2
    E[:, :-1] += Ia
    E[:, 1:] += Ib
    if tail:
        E[:, -1] += _tail_column(rho)
    return E


def _tail_column(rho: np.ndarray, n_pts: int = 48) -> np.ndarray:
    """``Int_{rho_N}^inf (rho_N/z)^4 G(rho_i, z) dz`` for every node (``z = rho_N/u``)."""
    rN = rho[-1]
    # substitute z = rN/u, dz = -rN/u^2 du: Int_0^1 u^2 G(rho_i, rN/u) du / rN^... :
    # (rN/z)^4 dz = u^4 * rN/u^2 du = rN u^2 du
    x, w = np.polynomial.legendre.leggauss(n_pts)
    out = np.zeros(rho.size)
    # node N sits on the lower limit (log singularity at u = 1): grade towards u=1
    s = 0.5 * (x + 1.0)
    u = 1.0 - (1.0 - s) ** 3
    du = 3.0 * (1.0 - s) ** 2 * 0.5 * w
    for i, ri in enumerate(rho):
        zz = rN / u
        with np.errstate(divide="ignore", invalid="ignore"):
            G, _ = _kernel(ri, zz)
        out[i] = rN * np.sum(u**2 * G * du)
    return out


def hertz_pressure(rho: np.ndarray, A: float, eps: float) -> np.ndarray:
    """Dimensionless Hertz pressure (eq. 9) of contact radius ``A`` (units sqrt(R* S0)).

    ``p0 = 2 a E*/(pi R*)`` gives ``eps Pi0 = 8 A/pi^2``.
    """
    Pi0 = 8.0 * A / (np.pi**2 * eps)
    return Pi0 * np.sqrt(np.clip(1.0 - (np.asarray(rho) / A) ** 2, 0.0, None))


def hertz_displacement(rho: np.ndarray, A: float) -> np.ndarray:
    """Hertz displacement in ``S0`` (eqs. 12-13): ``A^2 - rho^2/2`` inside, and
    ``(1/pi)[A sqrt(rho^2-A^2) + (2A^2-rho^2) arcsin(A/rho)]`` outside."""
    rho = np.asarray(rho, float)
    out = A**2 - 0.5 * rho**2
    o = rho > A
    ro = rho[o]
    out[o] = (A * np.sqrt(ro**2 - A**2) + (2 * A**2 - ro**2) * np.arcsin(A / ro)) / np.pi
    return out
