// The tangential, rolling and twisting parts of the wet contact law: the port of
// ehdcollide.dem.tangential (same operations in the same order; see tangential.h and that module's
// docstrings for the formulas and their sources).
// No FMA contraction whatever the build's flags (as normal_law.cpp: a fused multiply-add rounds once where the
// reference rounds twice).
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif
#if defined(__FAST_MATH__)
#error "tangential.cpp must not be built with -ffast-math or -Ofast"
#endif
#include "tangential.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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

// add_lubrication of up to BLOCK film pairs at once, each pair's operations those of add_lubrication in its
// order, so that each result is add_lubrication's bit for bit: in vector lanes (GCC/Clang vector extensions,
// W = 2 doubles, SSE2's width: +, -, *, / IEEE per lane, the selects exact), the logs one per pair (std::log)
// in a loop of their own, which keeps the calls apart from the vector code and lets them overlap. What depends
// on the radii alone (Radii) is computed once for a run of lanes of the same radii (a monodisperse packing: once).
constexpr int W = 2;
constexpr int BLOCK = 8;
typedef double vd __attribute__((vector_size(W * sizeof(double))));
typedef long long vl __attribute__((vector_size(W * sizeof(double))));

inline vd load(const double* a) {
    vd v;
    std::memcpy(&v, a, sizeof v);
    return v;
}

inline void store(double* a, vd v) { std::memcpy(a, &v, sizeof v); }

inline vd positive(vd a) { return 0.0 < a ? a : vd{}; }  // std::max(0.0, a) per lane

// resistances' factors of W pairs that depend on their radii alone: the leading factors of its products, in its
// order (A = A0 (L + KA), C = C0 (L + KC), stretch = hip (1 + h isum), li = li0 stretch, lj = lj0 stretch,
// K = K0 max(0, ys2 (ysz3 - 0.5 h / a_s L))).
struct Radii {
    vd ri, rj, isum, Rs, A0, B, C0, hip, li0, lj0, a_s, ys2, ysz3, K0;

    bool same(vd ri_, vd rj_) const {
        vl eq = (ri == ri_) & (rj == rj_);
        for (int e = 0; e < W; ++e)
            if (!eq[e]) return false;
        return true;
    }

    void set(vd ri_, vd rj_, double eta, double& zq, double& zz) {
        ri = ri_, rj = rj_;
        vl wall = rj <= 0.0;
        isum = wall ? vd{} : 1.0 / (ri + rj);
        vd x = ri * isum;
        Rs = ri * (1.0 - x);
        vd pp = 3.0 * x * x - 3.0 * x + 2.0;
        vd ip = 1.0 / pp;
        A0 = 6.0 * PI * eta * Rs * (4.0 / 15.0) * pp;
        B = 6.0 * PI * eta * Rs * Rs * B0 * (1.0 - 2.0 * x);
        C0 = PI * eta * ri * ri * ri * (1.0 - x) * (16.0 / 5.0 - 0.4 * (1.0 + 3.0 * x) * (1.0 + 3.0 * x) * ip);
        hip = 0.5 * ip;
        li0 = ri * (1.0 + 3.0 * x);
        lj0 = rj * (4.0 - 3.0 * x);
        vd x1 = 1.0 - x;
        vd xs = x1 < x ? x1 : x;
        a_s = (wall | (ri <= rj)) ? ri : rj;
        vd ys = 1.0 - xs, z3{};
        for (int e = 0; e < W; ++e) {
            if (wall[e]) {
                z3[e] = ZETA3;
            } else {
                if (ys[e] != zq) zz = hurwitz_zeta3(ys[e]), zq = ys[e];
                z3[e] = zz;
            }
        }
        ys2 = ys * ys;
        ysz3 = ys * z3;
        K0 = 8.0 * PI * eta * a_s * a_s * a_s;
    }
};

struct FilmBlock {
    int m = 0;                              // pairs waiting
    double ri[BLOCK], rj[BLOCK], h[BLOCK];  // their radii and lubrication gaps
    const TangentialPair* q[BLOCK];
    TangentialOut* o[BLOCK];
    TangentialOut pad{};                    // the output of a lane that pads m to a multiple of W
    double zq = -1.0, zz = 0.0;             // hurwitz_zeta3 of the last q (as hurwitz_zeta3_kept, local)
    Radii radii[BLOCK / W + 1];             // computed for lanes l in slot l / W; the last block's last: BLOCK / W
    const Radii* of[BLOCK / W];             // lanes l's: of[l / W]
    bool any = false;                       // whether slot BLOCK / W holds any

    void add(const TangentialPair* p, double hp, TangentialOut* out) {
        ri[m] = p->ri;
        rj[m] = p->rj;
        h[m] = hp;
        q[m] = p;
        o[m] = out;
        ++m;
    }

    void run(double eta);
    template <bool WALLS>
    void lanes(int l, const double L_[]);
};

// Lanes l .. l+W-1 of run's last stage, their logs L_[l..]; WALLS: whether any of them is at a wall (false: no
// selects).
template <bool WALLS>
void FilmBlock::lanes(int l, const double L_[]) {
    const Radii& r = *of[l / W];
    vd rj = load(this->rj + l), h = load(this->h + l), L = positive(load(L_ + l));
    vl wall = rj <= 0.0;
    auto sel = [&](vd walls, vd spheres) { return WALLS ? (wall ? walls : spheres) : spheres; };
    vd A = r.A0 * (L + KA);
    vd B = r.B;
    vd C = r.C0 * (L + KC);
    vd stretch = r.hip * (1.0 + h * r.isum);
    vd li = r.li0 * stretch;
    vd lj = sel(vd{}, r.lj0 * stretch);
    vd K = r.K0 * positive(r.ys2 * (r.ysz3 - 0.5 * h / r.a_s * L));
    vd n0, n1, n2, v0, v1, v2, wi0, wi1, wi2, wj0, wj1, wj2;
    for (int e = 0; e < W; ++e) {
        const TangentialPair& p = *q[l + e];
        n0[e] = p.n[0], n1[e] = p.n[1], n2[e] = p.n[2];
        v0[e] = p.v[0], v1[e] = p.v[1], v2[e] = p.v[2];
        wi0[e] = p.wi[0], wi1[e] = p.wi[1], wi2[e] = p.wi[2];
        wj0[e] = p.wj[0], wj1[e] = p.wj[1], wj2[e] = p.wj[2];
    }
    vd vn = v0 * n0 + v1 * n1 + v2 * n2;
    vd m0 = sel(li * wi0, li * wi0 + lj * wj0);
    vd m1 = sel(li * wi1, li * wi1 + lj * wj1);
    vd m2 = sel(li * wi2, li * wi2 + lj * wj2);
    vd r0 = sel(wi0, wi0 - wj0);
    vd r1 = sel(wi1, wi1 - wj1);
    vd r2 = sel(wi2, wi2 - wj2);
    vd w0 = v0 - vn * n0 + (m1 * n2 - m2 * n1);
    vd w1 = v1 - vn * n1 + (m2 * n0 - m0 * n2);
    vd w2 = v2 - vn * n2 + (m0 * n1 - m1 * n0);
    vd qx = r1 * n2 - r2 * n1, qy = r2 * n0 - r0 * n2, qz = r0 * n1 - r1 * n0;
    vd g0 = A * w0 + B * qx, g1 = A * w1 + B * qy, g2 = A * w2 + B * qz;
    vd e0 = B * w0 + C * qx, e1 = B * w1 + C * qy, e2 = B * w2 + C * qz;
    vd ngx = n1 * g2 - n2 * g1, ngy = n2 * g0 - n0 * g2, ngz = n0 * g1 - n1 * g0;
    vd nhx = n1 * e2 - n2 * e1, nhy = n2 * e0 - n0 * e2, nhz = n0 * e1 - n1 * e0;
    vd tw = K * (r0 * n0 + r1 * n1 + r2 * n2);
    vd ti0 = li * ngx + nhx + tw * n0, ti1 = li * ngy + nhy + tw * n1, ti2 = li * ngz + nhz + tw * n2;
    vd tj0 = lj * ngx - nhx - tw * n0, tj1 = lj * ngy - nhy - tw * n1, tj2 = lj * ngz - nhz - tw * n2;
    for (int e = 0; e < W; ++e) {
        TangentialOut& out = *o[l + e];
        out.f[0] -= g0[e];
        out.f[1] -= g1[e];
        out.f[2] -= g2[e];
        out.ti[0] -= ti0[e];
        out.ti[1] -= ti1[e];
        out.ti[2] -= ti2[e];
        if (!WALLS || !wall[e]) {
            out.tj[0] -= tj0[e];
            out.tj[1] -= tj1[e];
            out.tj[2] -= tj2[e];
        }
    }
}

void FilmBlock::run(double eta) {
    if (m == 0) return;
    while (m % W) add(q[m - 1], h[m - 1], &pad);  // pad lanes: the last pair again, its result dropped
    double t_[BLOCK], L_[BLOCK];
    const Radii* last = any ? &radii[BLOCK / W] : nullptr;
    for (int l = 0; l < m; l += W) {  // the radii's factors, the log's argument
        vd ri = load(this->ri + l), rj = load(this->rj + l);
        if (!last || !last->same(ri, rj)) {
            radii[l / W].set(ri, rj, eta, zq, zz);
            last = &radii[l / W];
        }
        of[l / W] = last;
        store(t_ + l, last->Rs / load(h + l));
    }
    for (int l = 0; l < m; ++l) L_[l] = std::log(t_[l]);
    for (int l = 0; l < m; l += W) {
        bool walls = false;
        for (int e = 0; e < W; ++e) walls |= rj[l + e] <= 0.0;
        walls ? lanes<true>(l, L_) : lanes<false>(l, L_);
    }
    if (last != &radii[BLOCK / W]) radii[BLOCK / W] = *last;
    any = true;
    m = 0;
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

// The solid part of a pair in solid contact; any other: no force, the history zeroed. Lubrication adds to out.
void solid_or_none(const TangentialCoeffs& c, const TangentialPair& p, double dt, double* hist, TangentialOut& out) {
    if (p.phase == 3 && p.overlap > 0.0) {
        solid(c, p, dt, hist, out);
    } else {
        for (int k = 0; k < TANG_NHIST; ++k) hist[k] = 0.0;
        for (int k = 0; k < 3; ++k) out.f[k] = out.ti[k] = out.tj[k] = 0.0;
    }
}

}  // namespace

void lubrication(double eta, double h, const TangentialPair& p, TangentialOut& out) {
    for (int k = 0; k < 3; ++k) out.f[k] = out.ti[k] = out.tj[k] = 0.0;
    add_lubrication(eta, h, p, out);
}

void tangential_step(const TangentialCoeffs& c, const TangentialFluid& fl, const TangentialPair& p, double dt,
                     double hist[TANG_NHIST], TangentialOut& out) {
    solid_or_none(c, p, dt, hist, out);
    if (fl.film && p.phase != 0) add_lubrication(fl.eta, std::max(p.film, fl.hmin), p, out);
}

void tangential_steps(int n, const TangentialCoeffs* const c[], const TangentialFluid& fl, const TangentialPair p[],
                      double dt, double* const hist[], TangentialOut out[]) {
    FilmBlock film;
    for (int k = 0; k < n; ++k) {
        solid_or_none(*c[k], p[k], dt, hist[k], out[k]);
        if (fl.film && p[k].phase != 0) {
            film.add(p + k, std::max(p[k].film, fl.hmin), out + k);
            if (film.m == BLOCK) film.run(fl.eta);
        }
    }
    film.run(fl.eta);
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
