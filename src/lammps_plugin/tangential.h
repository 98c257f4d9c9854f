// The wet contact law's tangential, rolling and twisting parts in C++17: a port of
// ehdcollide.dem.tangential.pair_tangential (the Python/numba reference), the same arithmetic in the
// same order, so that both agree to round-off. Standalone (no LAMMPS headers), SI units, plain
// structs and double[3] vectors. Build with -std=c++17 -O2 -ffp-contract=off (no FMA contraction,
// no fast-math: the reference has neither). docs/contact.md ("Tangential, rolling and twisting")
// gives every formula with its source.
//
// What one call computes, for one pair over one DEM step (the normal force is the normal law's,
// normal_law.h, and is not part of this):
//   * film (phase LAT, RIGID, SOLID; lubrication on): the lubrication resistance to relative
//     sliding, rolling and twisting at the gap h = max(film, hmin) (Goldman, Cox & Brenner 1967 at a
//     wall, Jeffrey & Onishi 1984 for two spheres); velocity-dependent, no history.
//   * solid contact (phase SOLID): the Mindlin spring with a Coulomb limit, the rolling
//     spring-dashpot-slider and the twisting model of Marshall (2009), computed exactly as LAMMPS's
//     pair_style granular ... tangential mindlin NULL <damp_t> <mu> rolling sds <kr> <gamma_r> <mu_r>
//     twisting marshall (the tangential displacement kept per contact, rotated into the current
//     tangent plane each step and rescaled when sliding). The history is zeroed in any other phase.
// Newton's third law is exact: the force on j is -f; ti, tj are the torques about each centre.
#pragma once

namespace ehd {

// The per-contact history: tangential displacement xi_t (3, m), rolling displacement xi_r (3, m),
// twisting angle theta (1, rad), in this order (LAMMPS's mindlin, sds and marshall histories).
// It is that of the ordered pair (i, j): seen from j (i and j swapped, n -> -n, v -> -v) it is
// (-xi_t, xi_r, theta), and the step then gives -f and the torques exchanged (test_tangential.py).
constexpr int TANG_NHIST = 7;

// Per pair of particle types.
struct TangentialCoeffs {
    double mu;       // sliding friction: Coulomb limit mu |Fn| of the Mindlin force
    double mu_r;     // rolling friction: limit mu_r |Fn| of the sds rolling force (0: no rolling spring)
    double mu_t;     // twisting friction: limit (2/3) mu_t a |Fn| (= marshall's with mu_t = mu)
    double kt;       // Mindlin coefficient 8 G* (Pa): stiffness k_t = kt a (mindlin_kt below)
    double damp_t;   // LAMMPS's tangential <damp>: damping eta_t = damp_t * damp_n (N s/m), >= 0
    double kr;       // sds rolling stiffness (N/m); < 0: 2.25 mu_r^2 (2 estar a) (Ai et al. 2011)
    double gamma_r;  // sds rolling damping (N s/m), >= 0
    double estar;    // E* (Pa): only for the kr < 0 default
};

// Of the whole law.
struct TangentialFluid {
    double eta;      // viscosity (Pa s)
    double hmin;     // floor of the lubrication gap (m, > 0): WetContact.min_film
    bool film;       // lubrication on (false: the dry limit, LAMMPS's granular forces alone)
};

// One pair at the start of the step. rj = 0: a plane wall (at rest: wj is not read).
struct TangentialPair {
    double n[3];     // unit normal from i to j
    double v[3];     // v_i - v_j, the centres' relative velocity (m/s)
    double wi[3];    // angular velocity of i (rad/s)
    double wj[3];    // angular velocity of j (rad/s)
    double ri;       // radius of i (m)
    double rj;       // radius of j (m); 0: plane wall
    int phase;       // the normal law's phase after its step: 0 OUT, 1 LAT, 2 RIGID, 3 SOLID
    double film;     // the normal law's film h (m, its state column 1; SOLID: the roughness)
    double overlap;  // SOLID: the overlap delta (m; its state column 2); contact radius a = sqrt(R* delta)
    double fn;       // SOLID: the normal force of the contact (N) that the Coulomb limits take
    double damp_n;   // SOLID: the normal damping prefactor (N s/m) the tangential damping scales
};

struct TangentialOut {
    double f[3];     // force on i (N); on j: -f
    double ti[3];    // torque on i about its centre (N m)
    double tj[3];    // torque on j about its centre (N m; a wall: 0)
};

// One pair over one DEM step dt (s); updates hist[TANG_NHIST] in place.
void tangential_step(const TangentialCoeffs& c, const TangentialFluid& fl, const TangentialPair& p, double dt,
                     double hist[TANG_NHIST], TangentialOut& out);

// n pairs at once: the same results, bit for bit, as tangential_step(*c[k], fl, p[k], dt, hist[k], out[k]) for
// k = 0 .. n-1, and faster (the film pairs' lubrication in blocks of 8, two pairs per vector, the same operations
// in the same order per pair; tangential.cpp). The pairs' hist and out must not overlap. Keeps no state between
// calls (thread-safe); the more film pairs per call, the fewer the padded lanes (at most one per call).
void tangential_steps(int n, const TangentialCoeffs* const c[], const TangentialFluid& fl, const TangentialPair p[],
                      double dt, double* const hist[], TangentialOut out[]);

// The lubrication part alone (no solid part, no history) at the gap h (m, > 0; no floor applied):
// what tangential_step adds with fl.film at h = max(p.film, fl.hmin). out is overwritten.
void lubrication(double eta, double h, const TangentialPair& p, TangentialOut& out);

// Mindlin's 8 G* as LAMMPS's tangential mindlin NULL takes it from hertz/material's E and nu:
// pair_coeff I I (the same material): 8 / (2 * 2 (2 - nu)(1 + nu) / E); a mixed pair I J: the same
// formula of the mixed E* = 1/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j) and nu = sqrt(nu_i nu_j) (LAMMPS's
// mixing, kept for comparison); a wall (fix wall/gran): 8 E / (4 (2 - nu)(1 + nu)).
double mindlin_kt_same(double E, double nu);
double mindlin_kt_mixed(double Ei, double nui, double Ej, double nuj);
double mindlin_kt_wall(double E, double nu);

// What ehdcollide.dem.WetContact.step_contacts passes, the same arithmetic (so that a caller of
// tangential_step reproduces it to round-off):
//   kt:     Mindlin's 8 G*, 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j (a wall: its own E, nu; E = inf: rigid);
//   damp_n: the solid contact's normal damping prefactor cdamp sqrt(m* K) delta^(1/4) phi, K = (4/3) E* sqrt(R*),
//           phi = min(1, max(0, (delta - onset)/onset)) (1 when onset = 0), with the normal law's cdamp, its
//           state's overlap delta (column 2) and onset (column 6), and R*, m*, E* = 1/(sum of the inverses);
//   fn:     the normal law's force of the step (NormalResult.force); overlap, film: its state's columns 2, 1.
double wet_mindlin_kt(double Ei, double nui, double Ej, double nuj);
double wet_damping_prefactor(double cdamp, double m, double E, double R, double overlap, double onset);

}  // namespace ehd
