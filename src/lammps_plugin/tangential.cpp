// The tangential, rolling and twisting parts of the wet contact law: the port of
// ehdcollide.dem.tangential (same operations in the same order; see tangential.h and that module's
// docstrings for the formulas and their sources).
#include "tangential.h"

#include <algorithm>
#include <cmath>

namespace ehd {

namespace {

// Goldman, Cox & Brenner (1967), the asymptotes for delta/a -> 0, and the modes' O(1) terms (tangential.py).
constexpr double F_T0 = 0.9588, F_R0 = 0.2526, T_R0 = 0.3817;
constexpr double KA = F_T0 / (8.0 / 15.0);
constexpr double B0 = F_R0 - F_T0 / 4.0;
constexpr double KC = (8.0 * T_R0 - 0.375 * F_T0 - 3.0 * B0) / 3.0;
constexpr double PI = 3.14159265358979323846;
constexpr double ZETA3 = 1.2020569031595942;
constexpr double EPSILON = 1e-10;  // LAMMPS's tangential/rolling tolerance

struct V3 {
    double x, y, z;
};

inline V3 cross(double a0, double a1, double a2, double b0, double b1, double b2) {
    return {a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0};
}

double hurwitz_zeta3(double q) {
    double s = 0.0;
    for (int k = 0; k < 8; ++k) {
        double z = k + q;
        s += 1.0 / (z * z * z);
    }
    double u = 1.0 / (8.0 + q);
    double u2 = u * u;
    return s + u2 * (0.5 + u * (0.5 + u * (0.25 + u2 * (-1.0 / 12.0 + u2 * (1.0 / 12.0 + u2 * (-0.15 + u2 * (
                                                                                              5.0 / 12.0)))))));
}

// hurwitz_zeta3 of the q of the last call, kept: the pairs of a packing share few radii ratios (one when
// monodisperse), and the same q gives the same value, so this changes no bit of the result
double hurwitz_zeta3_kept(double q) {
    thread_local double last_q = -1.0, last_z = 0.0;
    if (q != last_q) {
        last_z = hurwitz_zeta3(q);
        last_q = q;
    }
    return last_z;
}

struct Resist {
    double A, B, C, K, li, lj;
};

Resist resistances(double eta, double h, double ri, double rj) {
    bool wall = rj <= 0.0;
    double isum = wall ? 0.0 : 1.0 / (ri + rj);
    double x = ri * isum;
    double Rs = ri * (1.0 - x);
    double L = std::max(0.0, std::log(Rs / h));
    double p = 3.0 * x * x - 3.0 * x + 2.0;
    double ip = 1.0 / p;
    Resist r;
    r.A = 6.0 * PI * eta * Rs * (4.0 / 15.0) * p * (L + KA);
    r.B = 6.0 * PI * eta * Rs * Rs * B0 * (1.0 - 2.0 * x);
    r.C = PI * eta * ri * ri * ri * (1.0 - x) * (16.0 / 5.0 - 0.4 * (1.0 + 3.0 * x) * (1.0 + 3.0 * x) * ip) * (L + KC);
    double stretch = 0.5 * ip * (1.0 + h * isum);
    r.li = ri * (1.0 + 3.0 * x) * stretch;
    r.lj = 0.0;
    if (!wall) r.lj = rj * (4.0 - 3.0 * x) * stretch;
    double xs = std::min(x, 1.0 - x);
    double a_s = (wall || ri <= rj) ? ri : rj;
    double ys = 1.0 - xs;
    double z3 = wall ? ZETA3 : hurwitz_zeta3_kept(ys);
    r.K = 8.0 * PI * eta * a_s * a_s * a_s * std::max(0.0, ys * ys * (ys * z3 - 0.5 * h / a_s * L));
    return r;
}

void add_lubrication(double eta, double h, const TangentialPair& p, TangentialOut& out) {
    Resist R = resistances(eta, h, p.ri, p.rj);
    bool wall = p.rj <= 0.0;
    const double* n = p.n;
    const double* v = p.v;
    const double* wi = p.wi;
    const double* wj = p.wj;
    double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    double m0 = R.li * wi[0];
    double m1 = R.li * wi[1];
    double m2 = R.li * wi[2];
    double r0 = wi[0], r1 = wi[1], r2 = wi[2];
    if (!wall) {
        m0 += R.lj * wj[0];
        m1 += R.lj * wj[1];
        m2 += R.lj * wj[2];
        r0 -= wj[0];
        r1 -= wj[1];
        r2 -= wj[2];
    }
    V3 c = cross(m0, m1, m2, n[0], n[1], n[2]);
    double w0 = v[0] - vn * n[0] + c.x;
    double w1 = v[1] - vn * n[1] + c.y;
    double w2 = v[2] - vn * n[2] + c.z;
    V3 q = cross(r0, r1, r2, n[0], n[1], n[2]);
    double g0 = R.A * w0 + R.B * q.x, g1 = R.A * w1 + R.B * q.y, g2 = R.A * w2 + R.B * q.z;
    double e0 = R.B * w0 + R.C * q.x, e1 = R.B * w1 + R.C * q.y, e2 = R.B * w2 + R.C * q.z;
    V3 ng = cross(n[0], n[1], n[2], g0, g1, g2);
    V3 nh = cross(n[0], n[1], n[2], e0, e1, e2);
    double tw = R.K * (r0 * n[0] + r1 * n[1] + r2 * n[2]);
    out.f[0] -= g0;
    out.f[1] -= g1;
    out.f[2] -= g2;
    out.ti[0] -= R.li * ng.x + nh.x + tw * n[0];
    out.ti[1] -= R.li * ng.y + nh.y + tw * n[1];
    out.ti[2] -= R.li * ng.z + nh.z + tw * n[2];
    if (!wall) {
        out.tj[0] -= R.lj * ng.x - nh.x - tw * n[0];
        out.tj[1] -= R.lj * ng.y - nh.y - tw * n[1];
        out.tj[2] -= R.lj * ng.z - nh.z - tw * n[2];
    }
}

// LAMMPS's rotate_rescale_vec of h[0..2]: into the plane normal to nx, the same length.
void rotate_rescale(double* h, double nx0, double nx1, double nx2) {
    double h0 = h[0], h1 = h[1], h2 = h[2];
    double rsht = h0 * nx0 + h1 * nx1 + h2 * nx2;
    double shrmag = std::sqrt(h0 * h0 + h1 * h1 + h2 * h2);
    h0 -= rsht * nx0;
    h1 -= rsht * nx1;
    h2 -= rsht * nx2;
    double prjmag = std::sqrt(h0 * h0 + h1 * h1 + h2 * h2);
    double scale = prjmag > 0.0 ? shrmag / prjmag : 0.0;
    h[0] = scale * h0;
    h[1] = scale * h1;
    h[2] = scale * h2;
}

void solid(const TangentialCoeffs& cf, const TangentialPair& p, double dt, double* hist, TangentialOut& out) {
    bool wall = p.rj <= 0.0;
    const double* v = p.v;
    const double* wi = p.wi;
    const double* wj = p.wj;
    double ri = p.ri, rj = p.rj;
    double nx0 = -p.n[0], nx1 = -p.n[1], nx2 = -p.n[2];
    double Reff = wall ? ri : ri * rj / (ri + rj);
    double a = std::sqrt(p.overlap * Reff);
    double Fncrit = std::fabs(p.fn);
    double vnnr = v[0] * nx0 + v[1] * nx1 + v[2] * nx2;
    double vt0 = v[0] - vnnr * nx0, vt1 = v[1] - vnnr * nx1, vt2 = v[2] - vnnr * nx2;
    double wr0, wr1, wr2;
    if (wall) {
        wr0 = ri * wi[0];
        wr1 = ri * wi[1];
        wr2 = ri * wi[2];
    } else {
        wr0 = ri * wi[0] + rj * wj[0];
        wr1 = ri * wi[1] + rj * wj[1];
        wr2 = ri * wi[2] + rj * wj[2];
    }
    V3 t = cross(wr0, wr1, wr2, nx0, nx1, nx2);
    double vtr0 = vt0 - t.x, vtr1 = vt1 - t.y, vtr2 = vt2 - t.z;
    // Mindlin
    double damp = cf.damp_t * p.damp_n;
    double Fscrit = Fncrit * cf.mu;
    double k_scaled = cf.kt * a;
    double rsht = hist[0] * nx0 + hist[1] * nx1 + hist[2] * nx2;
    if (std::fabs(rsht) * k_scaled > EPSILON * Fscrit) rotate_rescale(hist, nx0, nx1, nx2);
    hist[0] += dt * vtr0;
    hist[1] += dt * vtr1;
    hist[2] += dt * vtr2;
    double fd0 = -damp * vtr0, fd1 = -damp * vtr1, fd2 = -damp * vtr2;
    double fs0 = -k_scaled * hist[0] + fd0;
    double fs1 = -k_scaled * hist[1] + fd1;
    double fs2 = -k_scaled * hist[2] + fd2;
    double magfs = std::sqrt(fs0 * fs0 + fs1 * fs1 + fs2 * fs2);
    if (magfs > Fscrit) {
        double shrmag = std::sqrt(hist[0] * hist[0] + hist[1] * hist[1] + hist[2] * hist[2]);
        if (shrmag != 0.0) {
            double s = Fscrit / magfs;
            fs0 = s * fs0;
            fs1 = s * fs1;
            fs2 = s * fs2;
            double kinv = -1.0 / k_scaled;
            hist[0] = (fs0 - fd0) * kinv;
            hist[1] = (fs1 - fd1) * kinv;
            hist[2] = (fs2 - fd2) * kinv;
        } else {
            fs0 = fs1 = fs2 = 0.0;
        }
    }
    out.f[0] = fs0;
    out.f[1] = fs1;
    out.f[2] = fs2;
    V3 c = cross(nx0, nx1, nx2, fs0, fs1, fs2);
    double delta = p.overlap - p.film;
    double di = wall ? ri : ri - 0.5 * delta;
    out.ti[0] = -c.x * di;
    out.ti[1] = -c.y * di;
    out.ti[2] = -c.z * di;
    if (wall) {
        out.tj[0] = out.tj[1] = out.tj[2] = 0.0;
    } else {
        double dj = rj - 0.5 * delta;
        out.tj[0] = -c.x * dj;
        out.tj[1] = -c.y * dj;
        out.tj[2] = -c.z * dj;
    }
    double rr0, rr1, rr2;
    if (wall) {
        rr0 = wi[0];
        rr1 = wi[1];
        rr2 = wi[2];
    } else {
        rr0 = wi[0] - wj[0];
        rr1 = wi[1] - wj[1];
        rr2 = wi[2] - wj[2];
    }
    if (cf.mu_r > 0.0) {  // rolling sds
        double vrl0 = Reff * (rr1 * nx2 - rr2 * nx1);
        double vrl1 = Reff * (rr2 * nx0 - rr0 * nx2);
        double vrl2 = Reff * (rr0 * nx1 - rr1 * nx0);
        double k = cf.kr >= 0.0 ? cf.kr : 2.25 * cf.mu_r * cf.mu_r * (2.0 * cf.estar * a);
        double Frcrit = cf.mu_r * Fncrit;
        double rolldotn = hist[3] * nx0 + hist[4] * nx1 + hist[5] * nx2;
        if (std::fabs(rolldotn) * k > EPSILON * Frcrit) rotate_rescale(hist + 3, nx0, nx1, nx2);
        hist[3] += dt * vrl0;
        hist[4] += dt * vrl1;
        hist[5] += dt * vrl2;
        double fr0 = -k * hist[3] + -cf.gamma_r * vrl0;
        double fr1 = -k * hist[4] + -cf.gamma_r * vrl1;
        double fr2 = -k * hist[5] + -cf.gamma_r * vrl2;
        double magfr = std::sqrt(fr0 * fr0 + fr1 * fr1 + fr2 * fr2);
        if (magfr > Frcrit) {
            double rollmag = std::sqrt(hist[3] * hist[3] + hist[4] * hist[4] + hist[5] * hist[5]);
            if (rollmag != 0.0) {
                double k_inv = 1.0 / k;
                double magfr_inv = 1.0 / magfr;
                double s = -Frcrit * k_inv * magfr_inv;
                double g = -cf.gamma_r * k_inv;
                hist[3] = s * fr0 + g * vrl0;
                hist[4] = s * fr1 + g * vrl1;
                hist[5] = s * fr2 + g * vrl2;
                s = Frcrit * magfr_inv;
                fr0 = s * fr0;
                fr1 = s * fr1;
                fr2 = s * fr2;
            } else {
                fr0 = fr1 = fr2 = 0.0;
            }
        }
        V3 cr = cross(nx0, nx1, nx2, fr0, fr1, fr2);
        double c0 = Reff * cr.x, c1 = Reff * cr.y, c2 = Reff * cr.z;
        out.ti[0] += c0;
        out.ti[1] += c1;
        out.ti[2] += c2;
        if (!wall) {
            out.tj[0] -= c0;
            out.tj[1] -= c1;
            out.tj[2] -= c2;
        }
    }
    if (cf.mu_t > 0.0) {  // twisting marshall
        double magtwist = rr0 * nx0 + rr1 * nx1 + rr2 * nx2;
        double k = 0.5 * cf.kt * a * a;
        double dtw = 0.5 * damp * a * a;
        double mut = 2.0 / 3.0 * cf.mu_t * a;
        hist[6] += magtwist * dt;
        double mt = -k * hist[6] - dtw * magtwist;
        double sign = magtwist > 0.0 ? 1.0 : (magtwist < 0.0 ? -1.0 : 0.0);
        double Mtcrit = mut * Fncrit;
        if (std::fabs(mt) > Mtcrit) {
            hist[6] = (Mtcrit * sign - dtw * magtwist) / k;
            mt = -Mtcrit * sign;
        }
        out.ti[0] += mt * nx0;
        out.ti[1] += mt * nx1;
        out.ti[2] += mt * nx2;
        if (!wall) {
            out.tj[0] -= mt * nx0;
            out.tj[1] -= mt * nx1;
            out.tj[2] -= mt * nx2;
        }
    }
}

}  // namespace

void lubrication(double eta, double h, const TangentialPair& p, TangentialOut& out) {
    for (int k = 0; k < 3; ++k) out.f[k] = out.ti[k] = out.tj[k] = 0.0;
    add_lubrication(eta, h, p, out);
}

void tangential_step(const TangentialCoeffs& c, const TangentialFluid& fl, const TangentialPair& p, double dt,
                     double hist[TANG_NHIST], TangentialOut& out) {
    if (p.phase == 3 && p.overlap > 0.0) {
        solid(c, p, dt, hist, out);
    } else {
        for (int k = 0; k < TANG_NHIST; ++k) hist[k] = 0.0;
        for (int k = 0; k < 3; ++k) out.f[k] = out.ti[k] = out.tj[k] = 0.0;
    }
    if (fl.film && p.phase != 0) add_lubrication(fl.eta, std::max(p.film, fl.hmin), p, out);
}

double mindlin_kt_same(double E, double nu) { return 8.0 * (1.0 / (2.0 * (2.0 - nu) * (1.0 + nu) / E * 2.0)); }

double mindlin_kt_mixed(double Ei, double nui, double Ej, double nuj) {
    double Em = 1.0 / ((1.0 - nui * nui) / Ei + (1.0 - nuj * nuj) / Ej);
    double nu = std::sqrt(nui * nuj);
    return mindlin_kt_same(Em, nu);
}

double mindlin_kt_wall(double E, double nu) { return 8.0 * (E / (4.0 * (2.0 - nu) * (1.0 + nu))); }

double wet_mindlin_kt(double Ei, double nui, double Ej, double nuj) {
    double gi = 2.0 * (2.0 - nui) * (1.0 + nui) / Ei;
    double gj = 2.0 * (2.0 - nuj) * (1.0 + nuj) / Ej;
    return 8.0 / (gi + gj);
}

double wet_damping_prefactor(double cdamp, double m, double E, double R, double overlap, double onset) {
    double d = std::max(overlap, 0.0);
    double phi = onset > 0.0 ? std::min(std::max((d - onset) / onset, 0.0), 1.0) : 1.0;
    double c = cdamp * std::sqrt(m * 4.0 / 3.0 * E * std::sqrt(R)) * std::sqrt(std::sqrt(d)) * phi;
    return std::isfinite(c) ? c : 0.0;
}

}  // namespace ehd
