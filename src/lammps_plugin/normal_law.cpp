// The normal pair step of the wet contact law: a port of ehdcollide.dem.kernel (pair_step, _full_step,
// _integrate, _event, _follow_deformation), the same arithmetic in the same order, and of
// ehdcollide.dem.solid.damping_for. docs/contact.md describes the law.
// No FMA contraction whatever the build's flags (GCC in its GNU modes, -std=gnu++17, contracts by default
// where the target has FMA): a fused multiply-add rounds once where the reference rounds twice.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif
// The law relies on IEEE arithmetic: infinities (no cavitation floor: -inf), NaN tests (a failed sub-step).
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "normal_law.cpp must not be built with -ffast-math, -Ofast or -ffinite-math-only"
#endif

#include "normal_law.h"

#include <algorithm>
#include <cmath>

#include "law_fast_path.h"
#include "law_rodas.h"
#include "law_solid.h"
#include "law_systems.h"

namespace ehd {
namespace {

using namespace law;

constexpr double RELAXED = 1e-8;  // ehdcollide.core.scaling.RELAXED
constexpr double END_TOL = 1e-6;  // ehdcollide.dem.batch.END_TOL

// kernel._event: 0 none, 1 the deformation has relaxed (LAT), 2 out of range (RIGID), 3 the film at
// the roughness (LAT).
EHD_INLINE int event_of(int phase, double x0, double x1, double x2, double f0, double k, double St, double Aref,
                        double ya) {
    if (phase == LAT && x2 <= ya + 1e-6) return 3;
    if (phase == LAT && f0 < 0.0) {
        double A = pmax(x0, 0.0);
        if (A <= RELAXED * Aref) return 1;
        if (x1 < 0.0 && k * A * A * std::sqrt(A) / (2.5 * St * -f0) < END_TOL) return 1;
    }
    if (phase == RIGID && x0 >= 0.0) return 2;
    return 0;
}

struct Integrated { double used; int event; double hsub; long n; double X0, X1, X2; };

// kernel._integrate: advance the film (X0, X1, X2) over dimensionless time T in phase.
EHD_NOINLINE Integrated integrate(int phase, double X0, double X1, double X2, double T, double hsub, double k,
                                  double ck, double cs, double St, double ssw, double w, double pic, double Aref,
                                  double ya,
                                  double rtol, long max_sub) {
    double fl = phase == LAT ? Aref : 1.0;
    V3 F = rates_of(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2);
    M9 J = jacobian_of(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2);  // at X (fresh: a retry from X keeps it)
    bool fresh = true;
    long n = 0;
    if (T > hsub && (phase == RIGID || T <= 4.0 * hsub) && max_sub > 1) {  // the whole step at once
        n += 1;
        Step4 s = attempt_with(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2, F.a, F.b, F.c, J, T, fl, rtol);
        if (s.err <= 1.0 && !(phase == LAT && s.x2 < ya + 1e-6)) {
            V3 f = rates_of(phase, k, ck, cs, St, ssw, w, pic, s.x0, s.x1, s.x2);
            if (event_of(phase, s.x0, s.x1, s.x2, f.a, k, St, Aref, ya) == 0)
                return {T, 0, hsub, n, s.x0, s.x1, s.x2};
        }
    }
    double t = 0.0;
    long accepted = 0;
    bool rejected = false;
    double dt_prev = hsub, err_prev = 1.0;
    double land = 0.0;  // > 0: the sub-step aimed at the roughness
    while (n < max_sub) {
        n += 1;
        double dt;
        bool last;
        if (land > 0.0) {
            dt = land;
            last = false;
        } else {
            last = hsub >= T - t;
            dt = last ? T - t : hsub;
        }
        if (!fresh) {
            J = jacobian_of(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2);
            fresh = true;
        }
        Step4 s = attempt_with(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2, F.a, F.b, F.c, J, dt, fl, rtol);
        if (!(s.err <= 1.0)) {
            hsub = retry_step(dt, s.err);
            rejected = true;
            land = 0.0;
            continue;
        }
        if (phase == LAT && s.x2 < ya - 1e-6) {  // past the roughness: aim at it
            land = dt * (X2 - ya) / (X2 - s.x2);
            continue;
        }
        accepted += 1;
        X0 = s.x0;
        X1 = s.x1;
        X2 = s.x2;
        F = rates_of(phase, k, ck, cs, St, ssw, w, pic, X0, X1, X2);
        fresh = false;
        t += dt;
        if (!last && land <= 0.0) {  // keep the controller's step, not a shortened one
            hsub = next_step(dt, s.err, dt_prev, err_prev, accepted > 1, rejected);
            dt_prev = dt;
        }
        rejected = false;
        land = 0.0;
        int event = event_of(phase, X0, X1, X2, F.a, k, St, Aref, ya);
        if (event == 1 && Aref * RELAXED < pmax(X0, 0.0)) {  // the velocity the remaining deformation gives
            double A = pmax(X0, 0.0);
            X1 -= k * A * A * std::sqrt(A) / (2.5 * St * -F.a);
        }
        if (event || last) return {(last && !event) ? T : t, event, hsub, n, X0, X1, X2};
    }
    return {t, -1, hsub, n, X0, X1, X2};
}

// kernel._numbers: (St, k, alpha0) of a pair at v0 (eqs. 28, 10, 29); eq. (29) as compiled with afn.
EHD_INLINE void numbers(double m, double v0, double eta, double R, double E, double Sc, double& St, double& k,
                        double& Aref) {
    St = m * v0 / (6.0 * PI * eta * R * R);
    double eps = 4.0 * eta * v0 * (R * std::sqrt(R)) / (PI * E * ((Sc * Sc) * std::sqrt(Sc)));
    k = 8.0 / (9.0 * (PI * PI) * eps);
    Aref = std::pow(k, -2.0 / 3.0);  // initial_deformation: stiffness(eps)^(-2/3)
}

// kernel._bilinear: grid (ns x ne, row-major) bilinear at (x, y) clamped to the grid, then to [lo, hi].
EHD_INLINE double bilinear(const ClosureTable& t, const double* grid, double x, double y, double lo, double hi) {
    x = pmin(pmax(x, t.lnS[0]), t.lnS[t.ns - 1]);
    y = pmin(pmax(y, t.lnE[0]), t.lnE[t.ne - 1]);
    long i = static_cast<long>(std::lower_bound(t.lnS, t.lnS + t.ns, x) - t.lnS) - 1;  // np.searchsorted - 1
    long j = static_cast<long>(std::lower_bound(t.lnE, t.lnE + t.ne, y) - t.lnE) - 1;
    i = i < 0 ? 0 : (i > t.ns - 2 ? t.ns - 2 : i);
    j = j < 0 ? 0 : (j > t.ne - 2 ? t.ne - 2 : j);
    double tt = (x - t.lnS[i]) / (t.lnS[i + 1] - t.lnS[i]);
    double u = (y - t.lnE[j]) / (t.lnE[j + 1] - t.lnE[j]);
    const double *g0 = grid + i * t.ne, *g1 = grid + (i + 1) * t.ne;
    double f = (1.0 - tt) * (1.0 - u) * g0[j] + tt * (1.0 - u) * g1[j] + (1.0 - tt) * u * g0[j + 1] + tt * u * g1[j + 1];
    return pmin(pmax(f, lo), hi);
}

// kernel.closure: (ck, cs) of a pair, the calibration's at its St, eps at v0 (ck auto) or (p.ck, 1).
EHD_INLINE void closure(double m, double v0, double eta, double R, double E, double Sc, const NormalParams& p,
                        double& ck, double& cs) {
    if (!p.ck_auto) {
        ck = p.ck;
        cs = 1.0;
        return;
    }
    double x = std::log(m * v0 / (6.0 * PI * eta * R * R));
    double y = std::log(4.0 * eta * v0 * (R * std::sqrt(R)) / (PI * E * ((Sc * Sc) * std::sqrt(Sc))));
    const ClosureTable& t = *p.ck_auto;
    ck = bilinear(t, t.ck, x, y, CK_FLOOR, CK_MAX);
    cs = bilinear(t, t.cs, x, y, CS_MIN, 1.0);
}

// kernel._follow_deformation: the deformation's share dA (m) of a DEM shift of a film pair; may set hsub.
EHD_NOINLINE double follow_deformation(double h, double A, double v_end, double v, double corr, double dt,
                                       double& hsub, double Sc, double ck, double cs, double v0, double rtol,
                                       double k, double St, double Aref) {
    double hd = (h + corr) / Sc;
    double y = std::log(hd);
    double G0 = lat_rates(A / Sc, v_end / v0, std::log(h / Sc), k, ck, St, cs).dA;
    double G = lat_rates(A / Sc, v / v0, y, k, ck, St, cs).dA;
    G -= G0;
    Jac7 J = lat_jacobian(A / Sc, v / v0, y, k, ck, St, cs);
    double dAdA = J.JAA + J.JAy / hd;  // d A'/d A at fixed S
    double lamT = -dAdA * dt * v0 / Sc;
    if (!(lamT > 1e-3)) return 0.0;
    double f = 1.0 - (1.0 - std::exp(-lamT)) / lamT;
    double dA = f * pmax(-G / dAdA * Sc, -A);
    if (lamT > 1.0 && std::fabs(dA) > 10.0 * rtol * (A + Aref * Sc)) hsub = pmin(hsub, 2.0 * dt / lamT);
    return dA;
}

// kernel._separation: S of the undeformed surfaces from a state (m).
EHD_INLINE double separation(int phase, double h, double A, double ha) { return phase == SOLID ? ha - A : h - A; }

// kernel._keep_film: write the row of a film pair stepped by the fast path.
EHD_INLINE NormalResult keep_film(double* row, int phase, double gap, double S0, double S, double A, double V, double v,
                                  double dt, double im, double v0, double ssw, double hsub, double onset) {
    if (phase == LAT) ssw = V;
    row[0] = phase;
    row[1] = S + A;
    row[2] = A;
    row[3] = v0;
    row[4] = ssw;
    row[5] = hsub;
    row[6] = onset;
    row[7] = gap + (S - S0);
    return {(v - V) / (im * dt), phase == LAT ? FILM_APPROACH : SUCTION, 1};
}

// Whether a status is a film stage (at the end of the step), where kernel._unresolved may flag UNRESOLVED.
EHD_INLINE bool in_film(long status) {
    long stage = status & STAGE_MASK;
    return stage == FILM_APPROACH || stage == FILM_REBOUND || stage == SUCTION;
}

// kernel._full_step: the pair step of a pair that does not take the fast path.
EHD_NOINLINE NormalResult full_step(double* row, double gap, double v, double dt, double R, double m, double E,
                                    const NormalParams& p) {
    const double eta = p.eta, Sc = p.Sc, ha = p.ha, hmin = p.hmin, pcav = p.pcav, w = p.w,
                 rtol = p.rtol, cdamp = p.cdamp;
    const bool follow = p.follow;
    const long max_sub = p.max_sub;
    int phase = static_cast<int>(row[0]);
    double h = row[1], A = row[2], v0 = row[3], ssw = row[4];
    double hsub = row[5], onset = row[6], gnext = row[7];
    double V = v;
    double t_left = dt;
    long subs = 0;
    long flag = 0;
    double Kh = 4.0 / 3.0 * E * std::sqrt(R);  // Hertz, F = Kh delta^1.5 (eq. 10)
    double St = 0.0, k = 0.0, Aref = 0.0;
    double ck = p.ck, cs = 1.0;
    if (phase != OUT) {
        numbers(m, v0, eta, R, E, Sc, St, k, Aref);
        closure(m, v0, eta, R, E, Sc, p, ck, cs);
    }
    if (phase != OUT && follow) {  // move the pair with the DEM positions
        double corr = gap - gnext;
        if (phase == SOLID) {
            A -= corr;
        } else if (phase == LAT) {
            double dA = follow_deformation(h, A, ssw, v, corr, dt, hsub, Sc, ck, cs, v0, rtol, k, St, Aref);
            A += dA;
            h += corr + dA;
        } else {
            h += corr;
        }
        double S = separation(phase, h, A, ha);
        if (phase == SOLID && A <= 0.0 && V < 0.0) {  // parted
            phase = RIGID;
            A = 0.0;
            h = pmax(S, hmin);
            ssw = pmax(ha, hmin);
        }
        if (S >= Sc && phase != SOLID) {
            phase = OUT;
        } else if (phase != SOLID && h <= ha) {
            phase = SOLID;
            A = ha - S;
            onset = ha - S;
            h = ha;
        }
    }
    double S_start = phase == OUT ? gap : separation(phase, h, A, ha);
    if (phase == OUT) {
        h = gap;
        A = 0.0;
        if (gap > Sc) {
            if (v <= 0.0 || gap - v * dt >= Sc) {
                row[0] = OUT;
                row[1] = gap;
                row[2] = 0.0;
                return {0.0, OUT_OF_RANGE, 0};
            }
            t_left -= (gap - Sc) / v;
            h = Sc;
        }
        v0 = v != 0.0 ? std::fabs(v) : 1e-9 * Sc / dt;
        numbers(m, v0, eta, R, E, Sc, St, k, Aref);
        closure(m, v0, eta, R, E, Sc, p, ck, cs);
        hsub = 1e-3 * Sc / v0 * pmin(1.0, St);
        if (h <= ha) {
            phase = SOLID;
            A = ha - h;
            onset = 0.0;
            h = ha;
        }
    }
    double t0 = Sc / v0;
    double ya = ha > 0.0 ? std::log(ha / Sc) : -INF;
    double pic = pcav * Sc * Sc / (eta * v0 * R);  // eq. (C2)'s Pi_cav in the pair's scales
    if (phase == OUT) {
        if (v > 0.0) {
            phase = LAT;
            A = Sc * std::pow((V / v0) / (h / Sc) / k, 2.0 / 3.0);  // F_e(alpha) = eq. (7)
            h = h + A;
        } else {
            phase = RIGID;
            ssw = h;
        }
    }
    int event = 0;
    for (int it = 0; it < 16; ++it) {  // phase changes within one DEM step
        if (t_left <= 1e-12 * dt || phase == OUT) break;
        if (phase == SOLID) {
            double dsc, vsc;
            solid_scales(pmax(A, 0.0), V, m, Kh, dsc, vsc);
            dsc = pmax(dsc, 1e-9 * hmin);
            vsc = pmax(vsc, 1e-9 * hmin / dt);
            double hs = pmin(hsub, 0.02 * dsc / vsc);
            SolidOut s = solid_integrate(A, V, t_left, hs, m, Kh, cdamp * std::sqrt(m * Kh), onset, rtol, dsc, vsc,
                                         max_sub - subs);
            V = s.V;
            event = s.event;
            hsub = s.hsub;
            subs += s.n;
            t_left -= s.used;
            A = s.d;
            if (event == 1) {  // parted: the film's rigid phase, suction from h_a
                phase = RIGID;
                A = 0.0;
                h = ssw = pmax(ha, hmin);
            }
            if (event < 0) break;
            continue;
        }
        if (phase == RIGID && V > 0.0) {  // approaching again: LAT, same force
            double S = h;
            double F = (V / v0) * (Sc / S) * (1.0 - ssw / S);
            A = Sc * std::pow(pmax(F, 0.0) / k, 2.0 / 3.0);
            h = S + A;
            phase = LAT;
        }
        double X0, X1, X2;
        if (phase == LAT) {
            X0 = A / Sc;
            X1 = V / v0;
            X2 = std::log(h / Sc);
        } else {
            X0 = std::log(h / Sc);
            X1 = V / v0;
            X2 = 0.0;
        }
        Integrated r = integrate(phase, X0, X1, X2, t_left / t0, hsub / t0, k, ck, cs, St, ssw / Sc, w, pic, Aref, ya,
                                 rtol, max_sub - subs);
        event = r.event;
        subs += r.n;
        hsub = r.hsub * t0;
        t_left -= r.used * t0;
        V = r.X1 * v0;
        if (phase == LAT) {
            A = r.X0 * Sc;
            h = std::exp(r.X2) * Sc;
            if (h - A >= Sc && V < 0.0) {  // left the range still deformed
                h = h - A - V * t_left;
                phase = OUT;
                A = 0.0;
                t_left = 0.0;
            } else if (event == 3) {  // the film has thinned to the roughness: solid contact
                onset = ha - (h - A);
                A = ha - (h - A);
                phase = SOLID;
                h = ha;
            } else if (event == 1) {
                phase = RIGID;
                A = 0.0;
                h = pmax(h, hmin);
                ssw = h;
            }
        } else {
            h = std::exp(r.X0) * Sc;
            if (event == 2) {
                phase = OUT;
                h -= V * t_left;  // free flight for the rest of the step
                t_left = 0.0;
            }
        }
        if (event < 0) break;
    }
    if (event < 0) flag |= SUBSTEP_LIMIT;  // the rest of the step was not integrated
    double force = m * (v - V) / dt;
    double S_end = phase == OUT ? h : separation(phase, h, A, ha);
    if (!(std::isfinite(force) && std::isfinite(S_end) && std::isfinite(A))) {
        row[0] = OUT;
        row[1] = gap;
        row[2] = 0.0;
        return {0.0, OUT_OF_RANGE | flag | NONFINITE, subs};
    }
    if (phase == LAT) ssw = V;  // the film's approach speed at the end of the step (for follow)
    row[0] = phase;
    row[1] = h;
    row[2] = A;
    row[3] = v0;
    row[4] = ssw;
    row[5] = hsub;
    row[6] = onset;
    row[7] = gap + (S_end - S_start);
    long stage;
    if (phase == OUT)
        stage = OUT_OF_RANGE;
    else if (phase == LAT)
        stage = V > 0.0 ? FILM_APPROACH : FILM_REBOUND;
    else if (phase == RIGID)
        stage = SUCTION;
    else
        stage = SOLID_CONTACT;
    return {force, stage | flag, subs};
}

// The restitution of a dry Hertz impact with damping c (solid.dry_restitution): in the units of the solid
// contact's module docstring (m = K = 1) the solid phase itself, from X = 1e-14, X' = 1 to the parting,
// at a tight tolerance (solid_integrate: Dormand-Prince 5(4), the parting located on the sub-step).
double dry_restitution(double c) {
    SolidOut s = solid_integrate(1e-14, 1.0, 100.0, 1e-3, 1.0, 1.0, c, 0.0, 1e-12, 1.0, 1.0, 10000000);
    return s.event == 1 ? -s.V : 0.0;  // (not parted: a damping far beyond any restitution)
}

}  // namespace

NormalResult pair_step(double row[NCOL], double gap, double v, double dt, double iR, double im, double cp,
                       const NormalParams& p) {
    int phase = static_cast<int>(row[0]);
    if (phase == OUT && gap > p.Sc && (v <= 0.0 || gap - v * dt >= p.Sc)) {  // stays out: no force
        row[1] = gap;
        row[2] = 0.0;
        return {0.0, OUT_OF_RANGE, 0};
    }
    // kernel._unresolved's test (normal_law.h), multiplied out by 1/R*^2, 1/m* and S, taken before the step: one
    // flag kept through it, not its six numbers (measured: 4 % of the fast path's time the other way)
    const long lost =
        v != 0.0 && 6.0 * PI * p.eta * dt * im < RESOLUTION * (iR * iR) * pmax(gap, p.hmin) ? UNRESOLVED : 0;
    double ck = p.ck, cs = 1.0;
    if (p.ck_auto && phase != OUT) closure(1.0 / im, row[3], p.eta, 1.0 / iR, 1.0 / cp, p.Sc, p, ck, cs);
    if (phase == RIGID || (phase == LAT && cs == 1.0)) {  // the fast path (its LAT manifold has cs = 1)
        double A = row[2], v0 = row[3];
        double shift = p.follow ? gap - row[7] : 0.0;
        double S = row[1] - A + shift;
        Fast f = fast_step(phase, S, A, v, dt, iR, im, cp, p.eta, p.Sc, p.ha, ck, p.w, v0, row[4], p.pcav, p.rtol,
                           p.rigid_tol, p.follow, shift);
        if (f.ok) {
            NormalResult r = keep_film(row, phase, gap, S, f.S, f.A, f.V, v, dt, im, v0, row[4], row[5], row[6]);
            r.status |= lost;  // (a film stage)
            return r;
        }
    }
    NormalResult r = full_step(row, gap, v, dt, 1.0 / iR, 1.0 / im, 1.0 / cp, p);
    if (in_film(r.status)) r.status |= lost;
    return r;
}

double damping_for(double e_dry) {
    if (e_dry >= 1.0) return 0.0;
    double lo = 0.0, hi = 1.0;
    while (dry_restitution(hi) > e_dry) hi *= 2.0;
    for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; ++i) {  // the restitution falls with c: bisection
        double mid = 0.5 * (lo + hi);
        (dry_restitution(mid) > e_dry ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

NormalResult dry_step(double row[NCOL], double gap, double v, double iR, double im, double cp, double cdamp)
{
    row[3] = 1.0;
    row[4] = row[5] = row[6] = 0.0;
    row[7] = gap;
    const double d = -gap;
    if (!(d > 0.0)) {
        row[0] = OUT;
        row[1] = gap;
        row[2] = 0.0;
        return {0.0, OUT_OF_RANGE, 0};
    }
    const double R = 1.0 / iR, m = 1.0 / im;
    const double K = 4.0 / 3.0 * (1.0 / cp) * std::sqrt(R);
    row[0] = SOLID;
    row[1] = 0.0;
    row[2] = d;
    return {law::solid_force(d, v, K, cdamp * std::sqrt(m * K), 0.0), SOLID_CONTACT, 0};
}

}  // namespace ehd
