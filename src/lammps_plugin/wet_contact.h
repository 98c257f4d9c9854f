// One wet contact between a sphere and a sphere or a wall over one LAMMPS step: what the pair style and
// fix ehd/wall share. A contact's record is all it keeps between steps (doubles, so that LAMMPS can carry
// it with its atoms and in restart files): the normal law's state row (normal_law.h), the tangential
// history (tangential.h), and the forces of the last step, which the setup of a run applies again (no
// time passes there).
#pragma once

#include "normal_law.h"
#include "tangential.h"

namespace ehd {

constexpr int REC_NORMAL = 0;                        // the normal law's state row, NCOL doubles
constexpr int REC_TANG = NCOL;                       // the tangential history, TANG_NHIST doubles
constexpr int REC_FORCE = REC_TANG + TANG_NHIST;     // the last force on body a (N, 3)
constexpr int REC_TORQUE_A = REC_FORCE + 3;          // the last torques on a and b (N m, 3 each)
constexpr int REC_TORQUE_B = REC_FORCE + 6;
constexpr int REC_BRIDGE = REC_FORCE + 9;            // the liquid bridge's volume (m^3; 0: none; bridge.h)
constexpr int RECORD = REC_BRIDGE + 1;

// The law's settings, one set for every pair (the materials are per pair).
struct Settings {
    NormalParams normal;
    TangentialFluid fluid;
    bool tangential;     // the tangential, rolling and twisting parts (false: normal forces only)
};

// Body a and body b (a plane wall: rb = 0, wb not read) at the start of the step.
struct Bodies {
    double n[3];         // unit normal from a to b
    double gap;          // surface gap (m) at the time of the velocities
    double u;            // normal approach speed (v_a - v_b).n (m/s)
    double v[3];         // v_a - v_b (m/s)
    double wa[3], wb[3]; // angular velocities (rad/s)
    double ra, rb;       // radii (m)
    double iR, im, cp;   // the pair's 1/R*, 1/m*, 1/E* (eq. 11)
};

// A record out of range (ehdcollide.dem.pairs.PairState.empty: zeros, v0 = 1; no history, no force).
void clear_record(double *rec);

// Whether a record holds anything to keep: a pair in range, the forces of its last step, or a bridge.
bool worth_keeping(const double *rec);

// Steps the record over dt (s) and writes the forces into it; returns the normal law's status.
long step_contact(double *rec, const Bodies &b, double dt, const Settings &s, const TangentialCoeffs &c);

// step_contact of n contacts (records rec[k], bodies b[k], coefficients c[k]), the statuses into status[k]: the
// same records and statuses bit for bit, the film pairs' tangential lubrication in vector lanes (tangential_steps).
void step_contacts(int n, double *const rec[], const Bodies b[], double dt, const Settings &s,
                   const TangentialCoeffs *const c[], long status[]);

}  // namespace ehd
