// The C shim through which tests and benchmarks call the tangential parts (not part of the plugin):
// n pairs over one step, through n calls of ehd::tangential_step or one of ehd::tangential_steps.
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <vector>

#include "tangential.h"

static_assert(sizeof(ehd::TangentialCoeffs) == 8 * sizeof(double), "ehd::TangentialCoeffs: doubles only");
static_assert(sizeof(ehd::TangentialOut) == 9 * sizeof(double), "ehd::TangentialOut: doubles only");
static_assert(sizeof(ehd::TangentialPair) == 19 * sizeof(double) && offsetof(ehd::TangentialPair, phase) == 112 &&
                  offsetof(ehd::TangentialPair, film) == 120,
              "ehd::TangentialPair: the layout the callers' records assume");

extern "C" {

// coeffs: n x 8 (pair k's ehd::TangentialCoeffs), pairs: n ehd::TangentialPair, hist: n x TANG_NHIST (updated in
// place), out: n x 9 (f, ti, tj); batched != 0: ehd::tangential_steps. Returns the thread's CPU time (s) of the
// steps alone (the pointer tables excluded).
double ehd_tangential_steps(int64_t n, const double* coeffs, double eta, double hmin, int film,
                            const ehd::TangentialPair* pairs, double dt, double* hist, double* out, int batched) {
    std::vector<const ehd::TangentialCoeffs*> c(n);
    std::vector<double*> h(n);
    for (int64_t k = 0; k < n; ++k) {
        c[k] = reinterpret_cast<const ehd::TangentialCoeffs*>(coeffs + 8 * k);
        h[k] = hist + ehd::TANG_NHIST * k;
    }
    const ehd::TangentialFluid fl{eta, hmin, film != 0};
    auto* o = reinterpret_cast<ehd::TangentialOut*>(out);
    timespec t0, t1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    if (batched) {
        ehd::tangential_steps(static_cast<int>(n), c.data(), fl, pairs, dt, h.data(), o);
    } else {
        for (int64_t k = 0; k < n; ++k) ehd::tangential_step(*c[k], fl, pairs[k], dt, h[k], o[k]);
    }
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    return (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
}
}
