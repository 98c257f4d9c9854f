// pair_style ehd/wet's liquid bridges (bridge yes): the per-atom liquid d_liquid, read at the start of each
// step on owned and ghost atoms alike (a forward communication), so that both ranks of a pair across ranks
// form the same bridge; each rank changes the liquid of its own atoms only. bridge.h has the law.
#include "pair_ehd_wet.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_ehd_contacts.h"

#include <algorithm>
#include <limits>

using namespace LAMMPS_NS;

double *PairEhdWet::liquid() const { return bridge_ ? atom->dvector[liquid_] : nullptr; }

int PairEhdWet::liquid_index(Atom *atom)
{
  int flag = -1, cols = -1;
  const int k = atom->find_custom("liquid", flag, cols);
  return flag == 1 && cols == 0 ? k : -1;
}

void PairEhdWet::init_bridges()
{
  comm_forward = bridge_ ? 1 : 0;
  if (!bridge_) return;
  liquid_ = liquid_index(atom);
  if (liquid_ < 0)
    error->all(FLERR, "Pair ehd/wet: bridge yes needs the per-atom liquid volume d_liquid (m^3): "
                      "fix ID all property/atom d_liquid, then set ... d_liquid V");
  // the longest reach of a bridge: rupture (W3) of twice the most liquid an atom or a bridge holds, forming
  // (B1) at twice the thickest layer; a step that finds one beyond stops the run (finish_bridges)
  const double *l = atom->dvector[liquid_];
  double most[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; ++i) {
    most[0] = std::max(most[0], l[i]);
    most[1] = std::max(most[1], ehd::layer_thickness(l[i], atom->radius[i]));
    const auto &c = contacts_->held(i);
    for (std::size_t k = 0; k < c.size(); k += contacts_->width) most[0] = std::max(most[0], c[k + 1 + ehd::REC_BRIDGE]);
  }
  MPI_Allreduce(MPI_IN_PLACE, most, 2, MPI_DOUBLE, MPI_MAX, world);
  bridge_reach_ = std::max(ehd::rupture_distance(2.0 * most[0], bridge_params_.theta), 4.0 * most[1]);
}

double *PairEhdWet::begin_bridges(bigint &too_long)
{
  bridge_vector_[0] = bridge_vector_[1] = 0.0;
  if (!bridge_) return nullptr;
  double *l = atom->dvector[liquid_];
  comm->forward_comm(this);
  const int nall = atom->nlocal + atom->nghost;
  liquid0_.assign(l, l + nall);
  layer0_.resize(nall);
  for (int i = 0; i < nall; ++i) layer0_[i] = ehd::layer_thickness(l[i], atom->radius[i]);
  for (int i = 0; i < atom->nlocal; ++i)
    if (2.0 * layer0_[i] > bridge_reach_) too_long = std::min<bigint>(too_long, atom->tag[i]);
  return l;
}

void PairEhdWet::step_bridge(double *rec, const ehd::Bodies &p, int a, int b, double *liquid, bigint &too_long)
{
  double da, db;
  const double pull = ehd::bridge_step(rec + ehd::REC_BRIDGE, p.gap, p.ra, p.rb, liquid0_[a], liquid0_[b],
                                       bridge_params_, da, db);
  if (a < atom->nlocal) liquid[a] += da;
  if (b < atom->nlocal) liquid[b] += db;
  for (int d = 0; d < 3; ++d) rec[ehd::REC_FORCE + d] += pull * p.n[d];    // on a, towards b
  const bool formed = da < 0.0 || db < 0.0;    // a bridge's volume is fixed from then: its reach too
  if (formed && ehd::rupture_distance(rec[ehd::REC_BRIDGE], bridge_params_.theta) > bridge_reach_)
    too_long = std::min<bigint>(too_long, std::min(atom->tag[a], atom->tag[b]));
}

void PairEhdWet::finish_bridges(bigint too_long)
{
  if (!bridge_) return;
  MPI_Allreduce(MPI_IN_PLACE, &too_long, 1, MPI_LMP_BIGINT, MPI_MIN, world);
  if (too_long != std::numeric_limits<bigint>::max())
    error->all(FLERR, "Pair ehd/wet: a bridge or liquid layer of atom {} reaches beyond the neighbour cut-offs "
                      "set at the start of the run (from the liquid then): start a new run", too_long);
}

int PairEhdWet::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  const double *l = atom->dvector[liquid_];
  for (int k = 0; k < n; ++k) buf[k] = l[list[k]];
  return n;
}

void PairEhdWet::unpack_forward_comm(int n, int first, double *buf)
{
  double *l = atom->dvector[liquid_];
  for (int k = 0; k < n; ++k) l[first + k] = buf[k];
}
