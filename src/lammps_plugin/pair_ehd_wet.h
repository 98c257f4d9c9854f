// pair_style ehd/wet: the lubricated contact law of ehdcollide (Lian, Adams & Thornton 1996) between
// spheres in a viscous fluid, as a LAMMPS pair style (atom_style sphere, units si).
//
//   pair_style ehd/wet VISCOSITY CUTOFF [ck C|auto] [roughness H] [ramp F] [e_dry E] [tangential yes|no]
//                      [film yes|no] [follow yes|no] [rigid_tol T]
//                      [bridge yes|no] [surface_tension GAMMA] [contact_angle THETA_DEG]
//   pair_coeff I J YOUNGS POISSON [friction MU] [rolling MU_R] [twisting MU_T] [damp_t D] [rolling_k K]
//
// pair_coeff I I gives type I's material; a pair of types not given is mixed (eq. 11 for 1/E*, Mindlin's
// 8 G* from both materials, the geometric mean for the friction coefficients and rolling_k; defaults
// friction 0.5, rolling 0, twisting 0, damp_t 0, rolling_k Ai et al.'s, those of WetContact). film no: the
// dry limit (no film: Hertz with the e_dry damping on overlaps and the solid tangential parts;
// ehd::dry_step). ck auto: per pair the calibrated (ck, cs) at its St, eps at the cut-off (ck_table.cpp).
// Each contact's state (the normal law's row, the tangential history:
// wet_contact.h) is a record of fix ehd/contacts, kept with its atoms and, between re-neighbourings, in a table
// aligned with the neighbour list, where compute steps it in place. The neighbour list is half and
// newton off, with cut-offs R_i,max + R_j,max + CUTOFF per pair of types: a pair across ranks is computed
// on both, each rank applying the forces to its own atom, both from the atom with the lower tag to the
// other, so that the two copies of the record evolve alike. With bridge yes, liquid bridges (bridge.h) between
// atoms carrying the liquid d_liquid (m^3, fix property/atom); compute pair ehd/wet's vector: the number
// of bridges and the liquid they hold (m^3). docs/lammps.md has the whole story.
#pragma once

#include "pair.h"
#include "bridge.h"
#include "wet_contact.h"

#include <vector>

namespace LAMMPS_NS {

class PairEhdWet : public Pair {
 public:
  PairEhdWet(class LAMMPS *);
  ~PairEhdWet() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

  // what fix ehd/wall takes from the pair style: the fluid's law and a type's compliance (1 - nu^2)/E
  const ehd::Settings &law() const { return settings_; }
  double compliance(int type) const;
  double youngs(int type) const { return youngs_[type]; }
  double poisson(int type) const { return poisson_[type]; }
  // the tangential coefficients of type t against a wall of (E, nu): the type's friction, Mindlin's kt
  ehd::TangentialCoeffs wall_coeffs(int t, double E, double nu) const;
  // bridge yes: the atoms' liquid d_liquid (nullptr with bridge no) and the bridges' law
  double *liquid() const;
  // the index of the per-atom d_liquid in atom->dvector, -1 where the deck has none
  static int liquid_index(class Atom *atom);
  const ehd::BridgeParams &bridge_params() const { return bridge_params_; }

 private:
  ehd::Settings settings_{};
  double cutoff_ = 0.0;             // S_c (m)
  double e_dry_ = 1.0;
  std::vector<double> youngs_, poisson_;     // per type, from pair_coeff I I (0: not given)
  std::vector<std::vector<double>> cp_;      // per type pair: 1/E* (eq. 11)
  std::vector<ehd::TangentialCoeffs> given_;              // per type, from pair_coeff I I
  std::vector<std::vector<ehd::TangentialCoeffs>> tc_;   // per type pair
  std::vector<double> maxrad_;               // per type: the largest radius (m), at init
  bool warned_unresolved_ = false;           // this run has warned of an UNRESOLVED film force
  class FixEhdContacts *contacts_ = nullptr;

  // liquid bridges (bridge yes): their law, d_liquid's index, its values at the start of the step (owned and
  // ghost atoms), the range they need beyond the radii (m), compute pair's vector
  bool bridge_ = false;
  ehd::BridgeParams bridge_params_{0.0, 0.0};
  int liquid_ = -1;
  std::vector<double> liquid0_, layer0_;    // and the layers they make (B1), owned and ghost atoms
  double bridge_reach_ = 0.0;
  double bridge_vector_[2] = {0.0, 0.0};
  void init_bridges();
  double *begin_bridges(bigint &too_long);
  void step_bridge(double *rec, const ehd::Bodies &p, int a, int b, double *liquid, bigint &too_long);
  void finish_bridges(bigint too_long);

  void allocate();
  void check_atoms(bigint &bad_atom, bigint &too_large) const;
};

}    // namespace LAMMPS_NS
