#include "pair_ehd_wet.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_ehd_contacts.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;

namespace {

constexpr bigint NONE = std::numeric_limits<bigint>::max();

// the coefficients of one pair_coeff (both bodies of its material): friction, rolling, twisting, damp_t, rolling_k
ehd::TangentialCoeffs coeffs_of(double E, double nu, double mu, double mu_r, double mu_t, double damp_t, double kr)
{
  ehd::TangentialCoeffs c{};
  c.mu = mu;
  c.mu_r = mu_r;
  c.mu_t = mu_t;
  c.kt = ehd::wet_mindlin_kt(E, nu, E, nu);
  c.damp_t = damp_t;
  c.kr = kr;    // < 0: sds's default stiffness (tangential.h)
  c.gamma_r = 0.0;
  c.estar = 1.0 / (2.0 * (1.0 - nu * nu) / E);
  return c;
}

// a pair of atoms as one number (tags below 2^31), so that a reduction finds the lowest pair on any rank
bigint pair_key(tagint a, tagint b) { return (static_cast<bigint>(a) << 32) | static_cast<bigint>(b); }

double positive(const char *what, const char *arg, LAMMPS *lmp)
{
  const double x = utils::numeric(FLERR, arg, false, lmp);
  if (!(x > 0.0) || !std::isfinite(x))
    lmp->error->all(FLERR, "Pair ehd/wet: {} must be a positive number, got {}", what, arg);
  return x;
}

}    // namespace

PairEhdWet::PairEhdWet(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 1;
  single_extra = 4;    // force on i (N, 3), the normal law's phase
  svector = new double[single_extra];
  restartinfo = 1;
  nextra = 2;    // compute pair ehd/wet: the number of bridges, the liquid they hold (m^3)
  pvector = bridge_vector_;
  no_virial_fdotr_compute = 1;    // forces go to owned atoms only (newton-off list): tallied pair by pair
}

PairEhdWet::~PairEhdWet()
{
  delete[] svector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  if (!contacts_ || !modify->get_fix_by_id(FixEhdContacts::ID)) return;
  // another pair style (or clear): the bridges' liquid goes back to their atoms, half to each (B3), before their
  // records go with the fix (each side of a contact holds it: each atom takes its half)
  const int liquid = bridge_ ? liquid_index(atom) : -1;
  if (liquid >= 0)
    for (int i = 0; i < atom->nlocal; ++i) {
      const std::vector<double> &c = contacts_->held(i);
      for (std::size_t k = 0; k < c.size(); k += contacts_->width)
        atom->dvector[liquid][i] += 0.5 * c[k + 1 + ehd::REC_BRIDGE];
    }
  modify->delete_fix(FixEhdContacts::ID);
}

void PairEhdWet::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) setflag[i][j] = 0;
  youngs_.assign(n, 0.0);
  poisson_.assign(n, 0.0);
  cp_.assign(n, std::vector<double>(n, 0.0));
  maxrad_.assign(n, 0.0);
  given_.assign(n, ehd::TangentialCoeffs{});
  tc_.assign(n, std::vector<ehd::TangentialCoeffs>(n, ehd::TangentialCoeffs{}));
}

void PairEhdWet::settings(int narg, char **arg)
{
  if (strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "Pair ehd/wet needs units si (the law is in SI), got units {}", update->unit_style);
  if (narg < 2) error->all(FLERR, "Pair ehd/wet: give VISCOSITY (Pa s) and CUTOFF (m)");
  ehd::NormalParams &p = settings_.normal;
  p.eta = positive("VISCOSITY (Pa s)", arg[0], lmp);
  cutoff_ = p.Sc = positive("CUTOFF (m)", arg[1], lmp);
  double roughness = 1e-3 * cutoff_;
  p.pcav = -std::numeric_limits<double>::infinity();
  p.ck = 0.25;
  p.ck_auto = nullptr;
  p.w = 0.02;
  p.rtol = 1e-6;
  p.rigid_tol = 1e-3;
  p.follow = true;
  p.max_sub = 100000;
  e_dry_ = 1.0;
  settings_.tangential = true;
  settings_.fluid.film = true;
  bridge_ = false;
  bridge_params_ = {0.0, 0.0};
  for (int k = 2; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) error->all(FLERR, "Pair ehd/wet: keyword {} needs a value", key);
    const char *val = arg[k + 1];
    if (key == "ck") {
      if (strcmp(val, "auto") == 0) {    // per pair the calibrated (ck, cs) at its own St, eps (ck_table.cpp)
        p.ck_auto = &ehd::CK_AUTO_TABLE;
      } else {
        p.ck_auto = nullptr;
        p.ck = utils::numeric(FLERR, val, false, lmp);
        if (!(p.ck > 0.0 && p.ck <= 0.5)) error->all(FLERR, "Pair ehd/wet: ck must lie in (0, 0.5], got {}", val);
      }
    } else if (key == "roughness") {
      roughness = utils::numeric(FLERR, val, false, lmp);
      if (!(roughness >= 0.0 && roughness < cutoff_))
        error->all(FLERR, "Pair ehd/wet: roughness must lie in [0, CUTOFF), got {}", val);
    } else if (key == "ramp") {
      p.w = utils::numeric(FLERR, val, false, lmp);
      if (!(p.w >= 0.0 && p.w < 1.0)) error->all(FLERR, "Pair ehd/wet: ramp must lie in [0, 1), got {}", val);
    } else if (key == "e_dry") {
      e_dry_ = utils::numeric(FLERR, val, false, lmp);
      if (!(e_dry_ > 0.0 && e_dry_ <= 1.0)) error->all(FLERR, "Pair ehd/wet: e_dry must lie in (0, 1], got {}", val);
    } else if (key == "tangential") {
      settings_.tangential = utils::logical(FLERR, val, false, lmp) != 0;
    } else if (key == "film") {
      settings_.fluid.film = utils::logical(FLERR, val, false, lmp) != 0;    // no: the dry limit (dry_step)
    } else if (key == "follow") {
      p.follow = utils::logical(FLERR, val, false, lmp) != 0;
    } else if (key == "rigid_tol") {
      p.rigid_tol = utils::numeric(FLERR, val, false, lmp);
      if (!(p.rigid_tol >= 0.0 && p.rigid_tol < 1.0))
        error->all(FLERR, "Pair ehd/wet: rigid_tol must lie in [0, 1), got {}", val);
    } else if (key == "bridge") {
      bridge_ = utils::logical(FLERR, val, false, lmp) != 0;
    } else if (key == "surface_tension") {
      bridge_params_.gamma = positive("surface_tension (N/m)", val, lmp);
    } else if (key == "contact_angle") {
      const double deg = utils::numeric(FLERR, val, false, lmp);
      if (!(deg >= 0.0 && deg < 90.0))
        error->all(FLERR, "Pair ehd/wet: contact_angle must lie in [0, 90) degrees, got {}", val);
      bridge_params_.theta = deg * M_PI / 180.0;
    } else {
      error->all(FLERR, "Pair ehd/wet: unknown keyword {}", key);
    }
  }
  if (bridge_ && !(bridge_params_.gamma > 0.0))
    error->all(FLERR, "Pair ehd/wet: bridge yes needs surface_tension GAMMA (N/m)");
  p.ha = roughness;
  p.hmin = roughness > 0.0 ? roughness : 1e-3 * cutoff_;    // WetContact's min_film
  p.cdamp = ehd::damping_for(e_dry_);
  settings_.fluid.eta = p.eta;
  settings_.fluid.hmin = p.hmin;
}

void PairEhdWet::coeff(int narg, char **arg)
{
  if (narg < 4 || narg % 2)
    error->all(FLERR, "Pair ehd/wet: pair_coeff I J YOUNGS POISSON [friction MU] [rolling MU_R] [twisting MU_T] "
                      "[damp_t D] [rolling_k K]");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double E = positive("YOUNGS (Pa)", arg[2], lmp);
  const double nu = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(nu > -1.0 && nu < 0.5)) error->all(FLERR, "Pair ehd/wet: POISSON must lie in (-1, 0.5), got {}", arg[3]);
  double mu = 0.5, mu_r = 0.0, mu_t = 0.0, damp_t = 0.0, kr = -1.0;    // WetContact's defaults
  for (int k = 4; k < narg; k += 2) {
    const std::string key = arg[k];
    const double x = utils::numeric(FLERR, arg[k + 1], false, lmp);
    if (!(x >= 0.0) || !std::isfinite(x))
      error->all(FLERR, "Pair ehd/wet: pair_coeff {} must be a number >= 0, got {}", key, arg[k + 1]);
    if (key == "friction")
      mu = x;
    else if (key == "rolling")
      mu_r = x;
    else if (key == "twisting")
      mu_t = x;
    else if (key == "damp_t")
      damp_t = x;
    else if (key == "rolling_k")    // sds's rolling stiffness (N/m), as pair_style granular takes it
      kr = x;
    else
      error->all(FLERR, "Pair ehd/wet: unknown pair_coeff keyword {}", key);
  }
  const ehd::TangentialCoeffs c = coeffs_of(E, nu, mu, mu_r, mu_t, damp_t, kr);
  int count = 0;
  for (int i = ilo; i <= ihi; ++i)
    for (int j = std::max(jlo, i); j <= jhi; ++j) {
      if (i == j) {
        youngs_[i] = E;
        poisson_[i] = nu;
        given_[i] = c;
      }
      tc_[i][j] = c;
      cp_[i][j] = 2.0 * (1.0 - nu * nu) / E;    // both bodies of this material (eq. 11)
      setflag[i][j] = 1;
      ++count;
    }
  if (count == 0) error->all(FLERR, "Pair ehd/wet: pair_coeff {} {} names no pair of types", arg[0], arg[1]);
}

ehd::TangentialCoeffs PairEhdWet::wall_coeffs(int t, double E, double nu) const
{
  ehd::TangentialCoeffs c = given_[t];
  c.kt = ehd::wet_mindlin_kt(youngs_[t], poisson_[t], E, nu);
  c.estar = 1.0 / (compliance(t) + (1.0 - nu * nu) / E);
  return c;
}

double PairEhdWet::compliance(int type) const
{
  return youngs_[type] > 0.0 ? (1.0 - poisson_[type] * poisson_[type]) / youngs_[type] : -1.0;
}

void PairEhdWet::init_style()
{
  if (strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "Pair ehd/wet needs units si (the law is in SI), got units {}", update->unit_style);
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Pair ehd/wet needs atom_style sphere (radius, mass, omega, torque), got atom_style {}",
               atom->atom_style);
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair ehd/wet needs the velocities of ghost atoms: add comm_modify vel yes");
  neighbor->add_request(this, NeighConst::REQ_NEWTON_OFF);
  warned_unresolved_ = false;

  // the largest radius of each type here and on every rank: the types' cut-offs, R_i + R_j + S_c
  std::vector<double> mine(atom->ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; ++i) mine[atom->type[i]] = std::max(mine[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(mine.data(), maxrad_.data(), atom->ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  if (!contacts_ || !modify->get_fix_by_id(FixEhdContacts::ID)) {
    auto *fix = modify->get_fix_by_id(FixEhdContacts::ID);
    if (!fix) fix = modify->add_fix(fmt::format("{} all ehd/contacts", FixEhdContacts::ID));
    contacts_ = dynamic_cast<FixEhdContacts *>(fix);
    if (!contacts_) error->all(FLERR, "Pair ehd/wet: fix {} is not fix ehd/contacts", FixEhdContacts::ID);
  }
  init_bridges();
}

double PairEhdWet::init_one(int i, int j)
{
  if (!setflag[i][j]) {    // mixed by eq. (11): 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
    if (youngs_[i] <= 0.0 || youngs_[j] <= 0.0)
      error->all(FLERR, "Pair ehd/wet: no pair_coeff for types {} {}, and not both pair_coeff {} {} and {} {} to "
                        "mix from", i, j, i, i, j, j);
    cp_[i][j] = compliance(i) + compliance(j);
    const ehd::TangentialCoeffs &ci = given_[i], &cj = given_[j];
    ehd::TangentialCoeffs &c = tc_[i][j];
    c.mu = std::sqrt(ci.mu * cj.mu);
    c.mu_r = std::sqrt(ci.mu_r * cj.mu_r);
    c.mu_t = std::sqrt(ci.mu_t * cj.mu_t);
    c.damp_t = std::sqrt(ci.damp_t * cj.damp_t);
    c.kt = ehd::wet_mindlin_kt(youngs_[i], poisson_[i], youngs_[j], poisson_[j]);
    c.kr = ci.kr >= 0.0 && cj.kr >= 0.0 ? std::sqrt(ci.kr * cj.kr) : -1.0;
    c.gamma_r = 0.0;
    c.estar = 1.0 / cp_[i][j];
  }
  cp_[j][i] = cp_[i][j];
  tc_[j][i] = tc_[i][j];
  return maxrad_[i] + maxrad_[j] + std::max(cutoff_, bridge_reach_);
}

void PairEhdWet::check_atoms(bigint &bad_atom, bigint &too_large) const
{
  for (int i = 0; i < atom->nlocal; ++i) {
    double s = atom->radius[i] + atom->rmass[i];
    for (int d = 0; d < 3; ++d) s += atom->x[i][d] + atom->v[i][d] + atom->omega[i][d];
    if (!std::isfinite(s) || !(atom->radius[i] > 0.0) || !(atom->rmass[i] > 0.0))
      bad_atom = std::min<bigint>(bad_atom, atom->tag[i]);
    if (atom->radius[i] > maxrad_[atom->type[i]]) too_large = std::min<bigint>(too_large, atom->tag[i]);
  }
}

void PairEhdWet::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bool replay = update->setupflag != 0;    // the setup of a run: no time passes, the last forces again
  const double dt = update->dt;
  // the lowest tag of an atom that is not finite, the lowest failed pair, (negated) the most doubles an atom
  // can hold (fix ehd/contacts's bound), the lowest tag of an atom larger than the cut-offs took its type's atoms
  // at init, the lowest pair whose film force the step cannot resolve (UNRESOLVED)
  bigint bad[5] = {NONE, NONE, 0, NONE, NONE};
  check_atoms(bad[0], bad[3]);
  bigint too_long = NONE;
  double *liquid = begin_bridges(too_long);    // bridge yes: the atoms' liquid (else nullptr)

  // the records, one slot per pair of the list in its order (fix ehd/contacts), stepped in place
  contacts_->use_table(list);
  unsigned char *in_use = contacts_->in_use();

  // A stepped pair's record kept or not, its bridge counted, its forces added to its atoms (and the virial).
  auto finish = [&](double *rec, std::size_t k, int i, int j, bool i_first) {
    in_use[k] = ehd::worth_keeping(rec);
    if (!in_use[k]) return;
    if (rec[ehd::REC_BRIDGE] > 0.0) {    // a pair across ranks (or periodic images) is here twice
      const double w = j < nlocal ? 1.0 : 0.5;
      bridge_vector_[0] += w;
      bridge_vector_[1] += w * rec[ehd::REC_BRIDGE];
    }
    const double sgn = i_first ? 1.0 : -1.0;
    const double *ti = rec + (i_first ? ehd::REC_TORQUE_A : ehd::REC_TORQUE_B);
    const double *tj = rec + (i_first ? ehd::REC_TORQUE_B : ehd::REC_TORQUE_A);
    double fi[3];
    for (int d = 0; d < 3; ++d) {
      fi[d] = sgn * rec[ehd::REC_FORCE + d];
      f[i][d] += fi[d];
      torque[i][d] += ti[d];
      if (j < nlocal) {
        f[j][d] -= fi[d];
        torque[j][d] += tj[d];
      }
    }
    if (evflag)
      ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fi[0], fi[1], fi[2], x[i][0] - x[j][0], x[i][1] - x[j][1],
                   x[i][2] - x[j][2]);
  };

  // The pairs in range are stepped in blocks (ehd::step_contacts: the film pairs' tangential lubrication in
  // vector lanes), then finished one by one in the list's order: the same arithmetic as one pair at a time.
  constexpr int BLOCK = 32;
  struct Pending {
    std::size_t k;
    int i, j, a, b;
    bool i_first;
  };
  Pending pending[BLOCK];
  ehd::Bodies bodies[BLOCK];
  double *recs[BLOCK];
  const ehd::TangentialCoeffs *coeffs[BLOCK];
  long status[BLOCK];
  int m = 0;
  auto step_block = [&]() {
    ehd::step_contacts(m, recs, bodies, dt, settings_, coeffs, status);
    for (int q = 0; q < m; ++q) {
      const Pending &c = pending[q];
      if (status[q] & (ehd::SUBSTEP_LIMIT | ehd::NONFINITE)) bad[1] = std::min(bad[1], pair_key(tag[c.a], tag[c.b]));
      if (status[q] & ehd::UNRESOLVED) bad[4] = std::min(bad[4], pair_key(tag[c.a], tag[c.b]));
      if (liquid) step_bridge(recs[q], bodies[q], c.a, c.b, liquid, too_long);
      finish(recs[q], c.k, c.i, c.j, c.i_first);
    }
    m = 0;
  };

  const int inum = list->inum;
  std::size_t k = 0;
  for (int ii = 0; ii < inum; ++ii) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; ++jj, ++k) {
      const int j = jlist[jj] & NEIGHMASK;
      const bool i_first = tag[i] < tag[j];
      const int a = i_first ? i : j, b = i_first ? j : i;
      const bool old = in_use[k] != 0;
      if (replay && !old) continue;
      // a new contact's range: the film's, or that of two liquid layers that touch (B1, bridge.h)
      const double range = old ? 0.0 : liquid ? std::max(cutoff_, layer0_[a] + layer0_[b]) : cutoff_;
      const double dx[3] = {x[b][0] - x[a][0], x[b][1] - x[a][1], x[b][2] - x[a][2]};
      const double rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
      if (!old) {    // out of range and staying out, whatever the direction of the relative velocity
        const double dv[3] = {v[a][0] - v[b][0], v[a][1] - v[b][1], v[a][2] - v[b][2]};
        const double reach = radius[a] + radius[b] + range +
            1.5 * dt * std::sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
        if (rsq > reach * reach) continue;
      }
      const double r = std::sqrt(rsq);
      ehd::Bodies &p = bodies[m];
      double u = 0.0;
      for (int d = 0; d < 3; ++d) {
        p.n[d] = dx[d] / r;
        p.v[d] = v[a][d] - v[b][d];
        u += p.v[d] * p.n[d];
      }
      // the positions are half a step ahead of the velocities (velocity Verlet): the film takes the gap at their
      // time; film no the gap at the positions, as LAMMPS's dry styles do
      p.gap = r - radius[a] - radius[b] + (settings_.fluid.film ? 0.5 * u * dt : 0.0);
      p.u = u;
      if (!old && !(p.gap <= range + std::fabs(u) * dt)) continue;    // out of range, and stays out
      double *rec = contacts_->slot(k) + 1;
      if (!old) ehd::clear_record(rec);
      if (replay) {    // no time passes: the forces of the last step again
        finish(rec, k, i, j, i_first);
        continue;
      }
      for (int d = 0; d < 3; ++d) {
        p.wa[d] = omega[a][d];
        p.wb[d] = omega[b][d];
      }
      p.ra = radius[a];
      p.rb = radius[b];
      p.iR = 1.0 / radius[a] + 1.0 / radius[b];
      p.im = 1.0 / rmass[a] + 1.0 / rmass[b];
      p.cp = cp_[type[a]][type[b]];
      pending[m] = {k, i, j, a, b, i_first};
      recs[m] = rec;
      coeffs[m] = &tc_[type[a]][type[b]];
      if (++m == BLOCK) step_block();
    }
  }
  if (m > 0) step_block();
  bad[2] = -static_cast<bigint>(contacts_->table_bound());
  MPI_Allreduce(MPI_IN_PLACE, bad, 5, MPI_LMP_BIGINT, MPI_MIN, world);
  contacts_->note_largest(static_cast<std::size_t>(-bad[2]));
  finish_bridges(too_long);
  if (bad[0] != NONE)
    error->all(FLERR, "Pair ehd/wet: atom {} has a position, velocity, angular velocity, radius or mass that is "
                      "not finite, or a radius or mass <= 0", bad[0]);
  if (bad[3] != NONE)
    error->all(FLERR, "Pair ehd/wet: atom {} is larger than the atoms of its type were when the run started (the "
                      "neighbour cut-offs are R_i + R_j + CUTOFF from them): start a new run after changing radii",
               bad[3]);
  if (bad[1] != NONE)
    error->all(FLERR, "Pair ehd/wet: the law could not step the pair of atoms {} and {} over the timestep "
                      "(sub-step limit or a state that is not finite): use a shorter timestep",
               bad[1] >> 32, bad[1] & 0xFFFFFFFF);
  if (bad[4] != NONE && !warned_unresolved_ && comm->me == 0)    // once a run: not a failure, a caveat
    error->warning(FLERR, "Pair ehd/wet: the film force between atoms {} and {} (and perhaps others) changes their "
                          "velocity by less than {:g} of itself in a step: lost to rounding, it may be given as 0 "
                          "(masses far beyond the film's resistance, or a timestep far too short)",
                   bad[4] >> 32, bad[4] & 0xFFFFFFFF, ehd::RESOLUTION);
  if (bad[4] != NONE) warned_unresolved_ = true;
}

double PairEhdWet::single(int i, int j, int, int, double, double, double, double &fforce)
{
  // the force of the last step (compute pair/local runs after it): nothing is stepped here
  const double *rec = contacts_->record(i, j);
  fforce = 0.0;
  for (int k = 0; k < single_extra; ++k) svector[k] = 0.0;
  if (!rec) return 0.0;
  const double sgn = atom->tag[i] < atom->tag[j] ? 1.0 : -1.0;
  double dot = 0.0, rsq = 0.0;
  for (int d = 0; d < 3; ++d) {
    svector[d] = sgn * rec[ehd::REC_FORCE + d];
    const double del = atom->x[i][d] - atom->x[j][d];
    dot += svector[d] * del;
    rsq += del * del;
  }
  svector[3] = rec[ehd::REC_NORMAL];
  fforce = dot / rsq;    // the central part, as pair styles give it (F = fforce * del)
  return 0.0;
}

void PairEhdWet::write_restart_settings(FILE *fp)
{
  const ehd::NormalParams &p = settings_.normal;
  const double d[] = {p.eta, p.Sc, p.ha, p.hmin, p.pcav, p.ck, p.w, p.rtol, p.rigid_tol, e_dry_,
                      p.follow ? 1.0 : 0.0, static_cast<double>(p.max_sub), settings_.tangential ? 1.0 : 0.0,
                      settings_.fluid.film ? 1.0 : 0.0, p.ck_auto ? 1.0 : 0.0,
                      bridge_ ? 1.0 : 0.0, bridge_params_.gamma, bridge_params_.theta};
  fwrite(d, sizeof(double), sizeof(d) / sizeof(double), fp);
}

void PairEhdWet::read_restart_settings(FILE *fp)
{
  double d[18];
  if (comm->me == 0) utils::sfread(FLERR, d, sizeof(double), 18, fp, nullptr, error);
  MPI_Bcast(d, 18, MPI_DOUBLE, 0, world);
  ehd::NormalParams &p = settings_.normal;
  p.eta = d[0];
  cutoff_ = p.Sc = d[1];
  p.ha = d[2];
  p.hmin = d[3];
  p.pcav = d[4];
  p.ck = d[5];
  p.ck_auto = d[14] != 0.0 ? &ehd::CK_AUTO_TABLE : nullptr;
  p.w = d[6];
  p.rtol = d[7];
  p.rigid_tol = d[8];
  e_dry_ = d[9];
  p.follow = d[10] != 0.0;
  p.max_sub = static_cast<long>(d[11]);
  settings_.tangential = d[12] != 0.0;
  bridge_ = d[15] != 0.0;
  bridge_params_ = {d[16], d[17]};
  p.cdamp = ehd::damping_for(e_dry_);
  settings_.fluid = {p.eta, p.hmin, d[13] != 0.0};
}

void PairEhdWet::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  const int n = atom->ntypes;
  for (int i = 1; i <= n; ++i) {
    const double m[2] = {youngs_[i], poisson_[i]};
    fwrite(m, sizeof(double), 2, fp);
    fwrite(&given_[i], sizeof(ehd::TangentialCoeffs), 1, fp);
    for (int j = i; j <= n; ++j) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&cp_[i][j], sizeof(double), 1, fp);
        fwrite(&tc_[i][j], sizeof(ehd::TangentialCoeffs), 1, fp);
      }
    }
  }
}

void PairEhdWet::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int n = atom->ntypes;
  const bool me = comm->me == 0;
  for (int i = 1; i <= n; ++i) {
    double m[2];
    if (me) utils::sfread(FLERR, m, sizeof(double), 2, fp, nullptr, error);
    MPI_Bcast(m, 2, MPI_DOUBLE, 0, world);
    youngs_[i] = m[0];
    poisson_[i] = m[1];
    if (me) utils::sfread(FLERR, &given_[i], sizeof(ehd::TangentialCoeffs), 1, fp, nullptr, error);
    MPI_Bcast(&given_[i], sizeof(ehd::TangentialCoeffs), MPI_BYTE, 0, world);
    for (int j = i; j <= n; ++j) {
      if (me) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me) utils::sfread(FLERR, &cp_[i][j], sizeof(double), 1, fp, nullptr, error);
        MPI_Bcast(&cp_[i][j], 1, MPI_DOUBLE, 0, world);
        if (me) utils::sfread(FLERR, &tc_[i][j], sizeof(ehd::TangentialCoeffs), 1, fp, nullptr, error);
        MPI_Bcast(&tc_[i][j], sizeof(ehd::TangentialCoeffs), MPI_BYTE, 0, world);
      }
    }
  }
}
