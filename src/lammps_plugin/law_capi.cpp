// A C ABI over the normal law for tests and benchmarks (tests/test_law_cxx.py,
// benchmarks/bench_law_cxx.py): ehd_step_pairs takes the arguments of ehdcollide.dem.kernel.step_pairs
// and loops over the pairs serially, the reduced inverses of eq. (11) formed as there; ck_auto != 0: ck auto
// (the compiled table, ck_table.cpp; ck not read). ehd_step_contacts: whole contacts through
// ehd::step_contacts, as the pair style steps them.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "normal_law.h"
#include "wet_contact.h"

namespace {
// (1/R*, 1/m*, 1/E*) of the pair (a, b) (eq. 11; b < 0: the wall), as ehdcollide.dem.kernel.reduced_inverses
void reduced_inverses(int64_t a, int64_t b, const double* inv_R, const double* inv_m, const double* comp,
                      double wall_inv_m, double wall_comp, double& iR, double& im, double& cp) {
    iR = inv_R[a];
    im = inv_m[a];
    cp = comp[a];
    if (b >= 0) {
        iR = iR + inv_R[b];
        im = im + inv_m[b];
        cp = cp + comp[b];
    } else {
        im = im + wall_inv_m;
        cp = cp + wall_comp;
    }
}
}  // namespace

extern "C" {

// Pairs (i[p], j[p]) of particles (j < 0: the wall) over one DEM step dt (s); state: n rows of
// ehd::NCOL, updated in place; inv_R, inv_m, comp: the particles' 1/R, 1/m, (1 - nu^2)/E.
void ehd_step_pairs(double* state, int64_t n, const int64_t* i, const int64_t* j, const double* gap,
                    const double* v, double dt, const double* inv_R, const double* inv_m, const double* comp,
                    double wall_inv_m, double wall_comp, double eta, double Sc, double ha, double hmin, double pcav,
                    double ck, double w, double rtol, double rigid_tol, double cdamp, int follow, int64_t max_sub,
                    int ck_auto, double* force, int64_t* status, int64_t* subs) {
    const ehd::NormalParams prm{eta, Sc, ha, hmin, pcav, ck, w, rtol, rigid_tol, cdamp, follow != 0,
                                static_cast<long>(max_sub), ck_auto ? &ehd::CK_AUTO_TABLE : nullptr};
    for (int64_t p = 0; p < n; ++p) {
        double iR, im, cp;
        reduced_inverses(i[p], j[p], inv_R, inv_m, comp, wall_inv_m, wall_comp, iR, im, cp);
        const ehd::NormalResult r = ehd::pair_step(state + p * ehd::NCOL, gap[p], v[p], dt, iR, im, cp, prm);
        force[p] = r.force;
        status[p] = r.status;
        subs[p] = r.subs;
    }
}

// The dry limit (ehdcollide.dem.kernel.dry_pairs): the same pairs through ehd::dry_step.
void ehd_dry_pairs(double* state, int64_t n, const int64_t* i, const int64_t* j, const double* gap, const double* v,
                   const double* inv_R, const double* inv_m, const double* comp, double wall_inv_m, double wall_comp,
                   double cdamp, double* force, int64_t* status) {
    for (int64_t p = 0; p < n; ++p) {
        double iR, im, cp;
        reduced_inverses(i[p], j[p], inv_R, inv_m, comp, wall_inv_m, wall_comp, iR, im, cp);
        const ehd::NormalResult r = ehd::dry_step(state + p * ehd::NCOL, gap[p], v[p], iR, im, cp, cdamp);
        force[p] = r.force;
        status[p] = r.status;
    }
}

// Contacts through ehd::step_contacts (the normal law, then the tangential parts: what pair_style ehd/wet does
// with the pairs of its list) over one step dt (s), the film on: records n x ehd::RECORD, updated in place;
// bodies n x BODY: the fields of ehd::Bodies in their order; coeffs: the fields of ehd::TangentialCoeffs, one set
// for every contact; tangential = 0: normal forces only. status: the normal law's.
constexpr int BODY = 19;
static_assert(sizeof(ehd::Bodies) == BODY * sizeof(double), "ehd::Bodies: doubles only");
static_assert(sizeof(ehd::TangentialCoeffs) == 8 * sizeof(double), "ehd::TangentialCoeffs: doubles only");

void ehd_step_contacts(double* rec, int64_t n, const double* bodies, double dt, double eta, double Sc, double ha,
                       double hmin, double pcav, double ck, double w, double rtol, double rigid_tol, double cdamp,
                       int follow, int64_t max_sub, int tangential, const double* coeffs, int64_t* status) {
    ehd::Settings s{{eta, Sc, ha, hmin, pcav, ck, w, rtol, rigid_tol, cdamp, follow != 0, static_cast<long>(max_sub)},
                    {eta, hmin, true},
                    tangential != 0};
    ehd::TangentialCoeffs c;
    std::memcpy(&c, coeffs, sizeof c);
    const auto* b = reinterpret_cast<const ehd::Bodies*>(bodies);  // (doubles only, in order: the static_assert)
    constexpr int CHUNK = 32;
    double* r[CHUNK];
    const ehd::TangentialCoeffs* cs[CHUNK];
    long st[CHUNK];
    for (int64_t p0 = 0; p0 < n; p0 += CHUNK) {
        const int m = static_cast<int>(std::min<int64_t>(CHUNK, n - p0));
        for (int k = 0; k < m; ++k) {
            r[k] = rec + (p0 + k) * ehd::RECORD;
            cs[k] = &c;
        }
        ehd::step_contacts(m, r, b + p0, dt, s, cs, st);
        for (int k = 0; k < m; ++k) status[p0 + k] = st[k];
    }
}

double ehd_damping_for(double e_dry) { return ehd::damping_for(e_dry); }
}
