#include "fix_ehd_wall.h"

#include "atom.h"
#include "bridge.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_ehd_wet.h"
#include "update.h"
#include "utils.h"
#include "wet_contact.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr int WIDTH = 2 * ehd::RECORD;    // the records of one atom
constexpr bigint NONE = std::numeric_limits<bigint>::max();
}

FixEhdWall::FixEhdWall(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 8 && !(narg == 10 && strcmp(arg[8], "friction") == 0))
    error->all(FLERR, "fix ehd/wall: fix ID GROUP ehd/wall zplane LO HI YOUNGS POISSON [friction MU]");
  const std::string plane = arg[3];
  if (plane == "xplane")
    dim_ = 0;
  else if (plane == "yplane")
    dim_ = 1;
  else if (plane == "zplane")
    dim_ = 2;
  else
    error->all(FLERR, "fix ehd/wall: the wall is xplane, yplane or zplane, got {}", plane);
  for (int s = 0; s < 2; ++s) {
    has_[s] = strcmp(arg[4 + s], "NULL") != 0;
    at_[s] = has_[s] ? utils::numeric(FLERR, arg[4 + s], false, lmp) : 0.0;
    if (has_[s] && !std::isfinite(at_[s])) error->all(FLERR, "fix ehd/wall: {} must be finite", s ? "HI" : "LO");
  }
  if (!has_[0] && !has_[1]) error->all(FLERR, "fix ehd/wall: LO and HI are both NULL: no wall");
  if (has_[0] && has_[1] && !(at_[0] < at_[1])) error->all(FLERR, "fix ehd/wall: LO must be below HI");
  // YOUNGS inf: a rigid wall
  const double E = strcmp(arg[6], "inf") == 0 ? std::numeric_limits<double>::infinity()
                                              : utils::numeric(FLERR, arg[6], false, lmp);
  const double nu = utils::numeric(FLERR, arg[7], false, lmp);
  if (!(E > 0.0)) error->all(FLERR, "fix ehd/wall: YOUNGS must be a positive number or inf, got {}", arg[6]);
  if (!(nu > -1.0 && nu < 0.5)) error->all(FLERR, "fix ehd/wall: POISSON must lie in (-1, 0.5), got {}", arg[7]);
  compliance_ = (1.0 - nu * nu) / E;
  youngs_ = E;
  poisson_ = nu;
  if (narg == 10) {
    friction_ = utils::numeric(FLERR, arg[9], false, lmp);
    if (!(friction_ >= 0.0) || !std::isfinite(friction_))
      error->all(FLERR, "fix ehd/wall: friction must be a number >= 0, got {}", arg[9]);
  }

  restart_peratom = 1;
  create_attribute = 1;
  vector_flag = 1;    // the wall bridges, their liquid
  size_vector = 2;
  global_freq = 1;
  extvector = 0;
  virial_global_flag = virial_peratom_flag = 1;
  thermo_virial = 1;
  maxexchange = WIDTH;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; ++i) set_arrays(i);
}

FixEhdWall::~FixEhdWall()
{
  // unfix (or a redefinition): the wall bridges' liquid goes back to their atoms, as when a bridge breaks (B3)
  const int liquid = records_ ? PairEhdWet::liquid_index(atom) : -1;
  if (liquid >= 0)
    for (int i = 0; i < atom->nlocal; ++i)
      for (int s = 0; s < 2; ++s) atom->dvector[liquid][i] += records_[i][s * ehd::RECORD + ehd::REC_BRIDGE];
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(records_);
  memory->destroy(kept_);
}

int FixEhdWall::setmask() { return POST_FORCE; }

void FixEhdWall::init()
{
  pair_ = dynamic_cast<PairEhdWet *>(force->pair_match("ehd/wet", 1));
  if (!pair_) error->all(FLERR, "fix ehd/wall needs pair_style ehd/wet (the walls take its fluid and cut-off)");
  warned_unresolved_ = false;
  std::vector<int> mine(atom->ntypes + 1, 0), all(atom->ntypes + 1, 0);
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) mine[atom->type[i]] = 1;
  MPI_Allreduce(mine.data(), all.data(), atom->ntypes + 1, MPI_INT, MPI_MAX, world);
  for (int t = 1; t <= atom->ntypes; ++t)
    if (all[t] && pair_->compliance(t) < 0.0)
      error->all(FLERR, "fix ehd/wall: atom type {} touches the wall but has no material: give pair_coeff {} {}",
                 t, t, t);
  coeffs_.assign(atom->ntypes + 1, ehd::TangentialCoeffs{});
  for (int t = 1; t <= atom->ntypes; ++t) {
    if (pair_->compliance(t) < 0.0) continue;
    coeffs_[t] = pair_->wall_coeffs(t, youngs_, poisson_);
    if (friction_ >= 0.0) coeffs_[t].mu = friction_;
  }
}

void FixEhdWall::setup(int vflag) { post_force(vflag); }

void FixEhdWall::post_force(int vflag)
{
  v_init(vflag);
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask, *type = atom->type;
  const bool replay = update->setupflag != 0;    // no time passes: the last forces again
  const double dt = update->dt;
  const ehd::Settings &law = pair_->law();
  const double Sc = law.normal.Sc;
  // the lowest tag of an atom whose contact the law could not step, and of one whose film force it cannot resolve
  bigint bad[2] = {NONE, NONE};
  double *liquid = pair_->liquid();    // bridge yes: the atoms' liquid
  bridges_[0] = bridges_[1] = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int s = 0; s < 2; ++s) {
      if (!has_[s]) continue;
      double *rec = records_[i] + s * ehd::RECORD;
      const bool kept = (kept_[i] >> s) & 1;
      const double sgn = s == 0 ? -1.0 : 1.0;    // the normal from the atom to the wall
      const double gap = sgn * (at_[s] - x[i][dim_]) - radius[i];
      const double u = sgn * v[i][dim_];
      if (!replay) {
        // the film: the gap at the time of the velocities (velocity Verlet); film no: at the positions, as dry styles
        const double film_gap = law.fluid.film ? gap + 0.5 * u * dt : gap;
        if (!kept && !(film_gap <= Sc + std::fabs(u) * dt) &&
            !(liquid && film_gap <= ehd::layer_thickness(liquid[i], radius[i]) + std::fabs(u) * dt))
          continue;    // out of range, and stays out (its record is a cleared one)
        ehd::Bodies p;    // (each field set: zeroing the struct took a rep stos, 40 % of this loop when per atom)
        p.gap = film_gap;
        p.u = u;
        for (int d = 0; d < 3; ++d) {
          p.n[d] = d == dim_ ? sgn : 0.0;
          p.v[d] = v[i][d];
          p.wa[d] = omega[i][d];
          p.wb[d] = 0.0;
        }
        p.ra = radius[i];
        p.rb = 0.0;
        p.iR = 1.0 / radius[i];
        p.im = 1.0 / rmass[i];
        p.cp = pair_->compliance(type[i]) + compliance_;
        const long status = ehd::step_contact(rec, p, dt, law, coeffs_[type[i]]);
        if (status & (ehd::SUBSTEP_LIMIT | ehd::NONFINITE)) bad[0] = std::min<bigint>(bad[0], atom->tag[i]);
        if (status & ehd::UNRESOLVED) bad[1] = std::min<bigint>(bad[1], atom->tag[i]);
        if (liquid) {    // the liquid after the pairs' step: one rank steps a wall contact
          double da, db;
          const double pull = ehd::bridge_step(rec + ehd::REC_BRIDGE, p.gap, p.ra, 0.0, liquid[i], 0.0,
                                               pair_->bridge_params(), da, db);
          liquid[i] += da;
          for (int d = 0; d < 3; ++d) rec[ehd::REC_FORCE + d] += pull * p.n[d];
        }
        if (!ehd::worth_keeping(rec)) {    // the contact has ended: a cleared record from now
          ehd::clear_record(rec);
          kept_[i] &= ~(1 << s);
          continue;
        }
        kept_[i] |= 1 << s;
      } else if (!kept) {
        continue;
      }
      if (rec[ehd::REC_BRIDGE] > 0.0) {
        bridges_[0] += 1.0;
        bridges_[1] += rec[ehd::REC_BRIDGE];
      }
      const double *F = rec + ehd::REC_FORCE, *T = rec + ehd::REC_TORQUE_A;
      for (int d = 0; d < 3; ++d) {
        f[i][d] += F[d];
        torque[i][d] += T[d];
      }
      if (evflag) {    // the branch from the wall to the atom's centre, along the normal
        double del[3] = {0.0, 0.0, 0.0};
        del[dim_] = -sgn * (gap + radius[i]);
        double vir[6] = {del[0] * F[0], del[1] * F[1], del[2] * F[2], del[0] * F[1], del[0] * F[2], del[1] * F[2]};
        v_tally(i, vir);
      }
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, bad, 2, MPI_LMP_BIGINT, MPI_MIN, world);
  if (bad[0] != NONE)
    error->all(FLERR, "fix ehd/wall: the law could not step the contact of atom {} with the wall over the "
                      "timestep (sub-step limit or a state that is not finite): use a shorter timestep", bad[0]);
  if (bad[1] != NONE && !warned_unresolved_ && comm->me == 0)    // once a run: not a failure, a caveat
    error->warning(FLERR, "fix ehd/wall: the film force between atom {} and the wall (and perhaps others) changes "
                          "its velocity by less than {:g} of itself in a step: lost to rounding, it may be given as "
                          "0 (masses far beyond the film's resistance, or a timestep far too short)",
                   bad[1], ehd::RESOLUTION);
  if (bad[1] != NONE) warned_unresolved_ = true;
}

void FixEhdWall::grow_arrays(int nmax)
{
  memory->grow(records_, nmax, WIDTH, "ehd/wall:records");
  memory->grow(kept_, nmax, "ehd/wall:kept");
}

void FixEhdWall::copy_arrays(int i, int j, int)
{
  std::copy(records_[i], records_[i] + WIDTH, records_[j]);
  kept_[j] = kept_[i];
}

void FixEhdWall::set_arrays(int i)
{
  ehd::clear_record(records_[i]);
  ehd::clear_record(records_[i] + ehd::RECORD);
  kept_[i] = 0;
}

// kept_[i] from atom i's records (that came from another rank or a restart file), clearing those not kept
void FixEhdWall::note_kept(int i)
{
  kept_[i] = 0;
  for (int s = 0; s < 2; ++s) {
    double *rec = records_[i] + s * ehd::RECORD;
    if (ehd::worth_keeping(rec))
      kept_[i] |= 1 << s;
    else
      ehd::clear_record(rec);
  }
}

int FixEhdWall::pack_exchange(int i, double *buf)
{
  std::copy(records_[i], records_[i] + WIDTH, buf);
  return WIDTH;
}

int FixEhdWall::unpack_exchange(int nlocal, double *buf)
{
  std::copy(buf, buf + WIDTH, records_[nlocal]);
  note_kept(nlocal);
  return WIDTH;
}

int FixEhdWall::pack_restart(int i, double *buf)
{
  buf[0] = WIDTH + 1;
  std::copy(records_[i], records_[i] + WIDTH, buf + 1);
  return WIDTH + 1;
}

void FixEhdWall::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  std::copy(extra[nlocal] + m + 1, extra[nlocal] + m + 1 + WIDTH, records_[nlocal]);
  note_kept(nlocal);
}

int FixEhdWall::size_restart(int) { return WIDTH + 1; }

int FixEhdWall::maxsize_restart() { return WIDTH + 1; }

double FixEhdWall::compute_vector(int n)
{
  double all[2];
  MPI_Allreduce(bridges_, all, 2, MPI_DOUBLE, MPI_SUM, world);
  return all[n];
}

double FixEhdWall::memory_usage() { return static_cast<double>(atom->nmax) * (WIDTH * sizeof(double) + 1); }
