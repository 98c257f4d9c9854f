#include "wet_contact.h"

#include <algorithm>
#include <cstring>

namespace ehd {

namespace {
struct Cleared {
    double rec[RECORD];
};
constexpr Cleared cleared()
{
    Cleared c{};
    c.rec[REC_NORMAL + 3] = 1.0;  // v0
    return c;
}
constexpr Cleared CLEARED = cleared();  // copied: a loop of stores became a rep stos, slow to start
}  // namespace

void clear_record(double *rec) { std::memcpy(rec, CLEARED.rec, sizeof CLEARED.rec); }

bool worth_keeping(const double *rec)
{
    if (rec[REC_NORMAL] != OUT) return true;
    for (int c = REC_FORCE; c < RECORD; ++c)  // the forces and the bridge
        if (rec[c] != 0.0) return true;
    return false;
}

namespace {

// The normal law's step of a contact, and what its tangential parts take from it (as WetContact.step_contacts
// passes them: tangential.h) into t.
NormalResult normal_part(double *rec, const Bodies &b, double dt, const Settings &s, TangentialPair &t)
{
    double *row = rec + REC_NORMAL;
    const NormalResult r = s.fluid.film ? pair_step(row, b.gap, b.u, dt, b.iR, b.im, b.cp, s.normal)
                                        : dry_step(row, b.gap, b.u, b.iR, b.im, b.cp, s.normal.cdamp);
    if (!s.tangential) {
        for (int k = 0; k < TANG_NHIST; ++k) rec[REC_TANG + k] = 0.0;
        return r;
    }
    for (int d = 0; d < 3; ++d) {  // (each field set: a zeroed struct first took a rep stos a pair)
        t.n[d] = b.n[d];
        t.v[d] = b.v[d];
        t.wi[d] = b.wa[d];
        t.wj[d] = b.wb[d];
    }
    t.ri = b.ra;
    t.rj = b.rb;
    t.phase = static_cast<int>(row[0]);
    t.film = row[1];
    t.fn = r.force;
    t.overlap = t.damp_n = 0.0;
    if (t.phase == SOLID) {
        t.overlap = std::max(row[2], 0.0);
        t.damp_n = wet_damping_prefactor(s.normal.cdamp, 1.0 / b.im, 1.0 / b.cp, 1.0 / b.iR, row[2], row[6]);
    }
    return r;
}

// The forces of the step into the record: the normal force (> 0 pushes apart, on a along -n) and t's parts.
void write_forces(double *rec, const Bodies &b, double force, const TangentialOut &t)
{
    for (int d = 0; d < 3; ++d) {
        rec[REC_FORCE + d] = -force * b.n[d] + t.f[d];
        rec[REC_TORQUE_A + d] = t.ti[d];
        rec[REC_TORQUE_B + d] = t.tj[d];
    }
}

}  // namespace

long step_contact(double *rec, const Bodies &b, double dt, const Settings &s, const TangentialCoeffs &c)
{
    TangentialPair p;
    const NormalResult r = normal_part(rec, b, dt, s, p);
    TangentialOut t{};
    if (s.tangential) tangential_step(c, s.fluid, p, dt, rec + REC_TANG, t);
    write_forces(rec, b, r.force, t);
    return r.status;
}

void step_contacts(int n, double *const rec[], const Bodies b[], double dt, const Settings &s,
                   const TangentialCoeffs *const c[], long status[])
{
    constexpr int CHUNK = 32;
    TangentialPair p[CHUNK];
    TangentialOut t[CHUNK];
    double *hist[CHUNK];
    double force[CHUNK];
    for (int k0 = 0; k0 < n; k0 += CHUNK) {
        const int m = std::min(CHUNK, n - k0);
        for (int k = 0; k < m; ++k) {
            const NormalResult r = normal_part(rec[k0 + k], b[k0 + k], dt, s, p[k]);
            force[k] = r.force;
            status[k0 + k] = r.status;
            hist[k] = rec[k0 + k] + REC_TANG;
            t[k] = TangentialOut{};
        }
        if (s.tangential) tangential_steps(m, c + k0, s.fluid, p, dt, hist, t);
        for (int k = 0; k < m; ++k) write_forces(rec[k0 + k], b[k0 + k], force[k], t[k]);
    }
}

}  // namespace ehd
