// fix ID GROUP ehd/wall zplane LO HI YOUNGS POISSON [friction MU]   (also xplane, yplane; LO or HI may be NULL)
//
// Plane walls at x, y or z = LO (below the atoms) and = HI (above them), of material YOUNGS (Pa; inf: a
// rigid wall), POISSON, in the fluid of pair_style ehd/wet (its viscosity, cut-off and settings): the same wet contact
// between each atom of the group and each wall, a wall being a body of infinite radius and mass. Each
// atom keeps one record per wall (wet_contact.h), carried with it between ranks and in restart files
// (a deck that re-specifies this fix with the same ID after read_restart continues its contacts). The
// walls' share of the virial is tallied (fix_modify virial no leaves it out of compute pressure). With
// pair_style ehd/wet ... bridge yes, liquid bridges form with the walls (dry walls, bridge.h); the fix's
// global vector: the number of wall bridges and the liquid they hold (m^3).
#pragma once

#include "fix.h"
#include "tangential.h"

#include <vector>

namespace LAMMPS_NS {

class FixEhdWall : public Fix {
 public:
  FixEhdWall(class LAMMPS *, int, char **);
  ~FixEhdWall() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;
  double compute_vector(int) override;

 private:
  int dim_;                  // 0, 1, 2: the walls' normal is x, y or z
  bool has_[2];              // the walls at LO and HI
  double at_[2];             // their positions (m)
  double compliance_;        // the walls' (1 - nu^2)/E
  double youngs_, poisson_;
  double friction_ = -1.0;   // the walls' sliding friction (< 0: each type's own)
  std::vector<ehd::TangentialCoeffs> coeffs_;    // per atom type, against the walls
  class PairEhdWet *pair_ = nullptr;
  double **records_ = nullptr;    // per atom: the records of its contact with LO, then HI
  // per atom: bit s set when record s is worth keeping (wet_contact.h); a record whose bit is clear is a cleared
  // one, so that post_force skips an atom out of range of both walls without reading its records
  unsigned char *kept_ = nullptr;
  void note_kept(int i);
  bool warned_unresolved_ = false;    // this run has warned of an UNRESOLVED film force
  double bridges_[2] = {0.0, 0.0};    // this rank's wall bridges and their liquid (m^3), of the last step
};

}    // namespace LAMMPS_NS
