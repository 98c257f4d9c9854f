#include "fix_ehd_contacts.h"

#include "atom.h"
#include "error.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "wet_contact.h"

#include <algorithm>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// the record held for partner tag t among an atom's contacts (width doubles each), or nullptr. The search
// starts at `from` and wraps around; a match leaves `from` after it: the table is built in about the order
// the contacts were written back in, so that most lookups match at once
const double *find_record(const std::vector<double> &held, tagint t, int width, std::size_t &from)
{
  const std::size_t n = held.size();
  if (from >= n) from = 0;
  for (std::size_t k = from; k < n; k += width)
    if (static_cast<tagint>(held[k]) == t) {
      from = k + width;
      return held.data() + k + 1;
    }
  for (std::size_t k = 0; k < from; k += width)
    if (static_cast<tagint>(held[k]) == t) {
      from = k + width;
      return held.data() + k + 1;
    }
  return nullptr;
}

}    // namespace

FixEhdContacts::FixEhdContacts(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), width(1 + ehd::RECORD)
{
  if (narg != 3) error->all(FLERR, "fix ehd/contacts takes no arguments (pair_style ehd/wet creates it)");
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange_dynamic = 1;
  maxexchange = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixEhdContacts::~FixEhdContacts()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

int FixEhdContacts::setmask() { return PRE_EXCHANGE | MIN_PRE_EXCHANGE; }

void FixEhdContacts::grow_arrays(int nmax) { held_.resize(nmax); }

void FixEhdContacts::copy_arrays(int i, int j, int)
{
  changing();
  held_[j] = held_[i];
}

void FixEhdContacts::set_arrays(int i)
{
  changing();
  held_[i].clear();
}

const std::vector<double> &FixEhdContacts::held(int i)
{
  sync();
  return held_[i];
}

const double *FixEhdContacts::record(int i, int j)
{
  sync();
  std::size_t from = 0;
  const double *rec = find_record(held_[i], atom->tag[j], width, from);
  from = 0;
  if (!rec && j < atom->nlocal) rec = find_record(held_[j], atom->tag[i], width, from);
  return rec;
}

void FixEhdContacts::use_table(NeighList *list)
{
  if (stale_ || list != list_ || neighbor->ncalls != built_at_) {
    sync();    // (a list rebuilt with no exchange: the table's indices are still the atoms')
    const tagint *tag = atom->tag;
    const int inum = list->inum;
    nlocal_ = atom->nlocal;
    first_.resize(inum + 1);
    first_[0] = 0;
    for (int ii = 0; ii < inum; ++ii) first_[ii + 1] = first_[ii] + list->numneigh[list->ilist[ii]];
    const std::size_t n = first_[inum];
    slots_.resize(n * width);
    in_use_.assign(n, 0);
    partner_.resize(n);
    row_atom_.resize(inum);
    row_tag_.resize(inum);
    std::vector<std::size_t> cursor(nlocal_, 0), count(nlocal_, 0);
    for (int ii = 0; ii < inum; ++ii) {
      const int i = list->ilist[ii];
      const int *jlist = list->firstneigh[i];
      row_atom_[ii] = i;
      row_tag_[ii] = static_cast<double>(tag[i]);
      for (std::size_t k = first_[ii]; k < first_[ii + 1]; ++k) {
        const int j = jlist[k - first_[ii]] & NEIGHMASK;
        double *s = slot(k);
        s[0] = static_cast<double>(tag[j]);
        partner_[k] = j < nlocal_ ? j : -1;
        const double *old = find_record(held_[i], tag[j], width, cursor[i]);
        if (!old && j < nlocal_) old = find_record(held_[j], tag[i], width, cursor[j]);
        if (old) {
          std::copy(old, old + ehd::RECORD, s + 1);
          in_use_[k] = 1;
        }
        ++count[i];
        if (j < nlocal_) ++count[j];
      }
    }
    bound_ = width * (count.empty() ? 0 : *std::max_element(count.begin(), count.end()));
    list_ = list;
    built_at_ = neighbor->ncalls;
    stale_ = false;
  }
  newer_ = true;
}

void FixEhdContacts::sync()
{
  if (!newer_) return;
  newer_ = false;
  for (int i = 0; i < nlocal_; ++i) held_[i].clear();
  const std::size_t rows = row_atom_.size();
  for (std::size_t ii = 0; ii < rows; ++ii)
    for (std::size_t k = first_[ii]; k < first_[ii + 1]; ++k) {
      if (!in_use_[k]) continue;
      const double *s = slot(k);
      auto &mine = held_[row_atom_[ii]];
      mine.insert(mine.end(), s, s + width);
      if (partner_[k] >= 0) {
        auto &theirs = held_[partner_[k]];
        theirs.push_back(row_tag_[ii]);
        theirs.insert(theirs.end(), s + 1, s + width);
      }
    }
}

void FixEhdContacts::note_largest(std::size_t on_any_rank)
{
  largest_ = on_any_rank;
  maxexchange = std::max(maxexchange, 1 + static_cast<int>(largest_));
}

int FixEhdContacts::pack_exchange(int i, double *buf)
{
  changing();    // the atom leaves
  const auto &c = held_[i];
  buf[0] = static_cast<double>(c.size() / width);
  std::copy(c.begin(), c.end(), buf + 1);
  return 1 + static_cast<int>(c.size());
}

int FixEhdContacts::unpack_exchange(int nlocal, double *buf)
{
  changing();
  const int n = static_cast<int>(buf[0]) * width;
  held_[nlocal].assign(buf + 1, buf + 1 + n);
  return 1 + n;
}

int FixEhdContacts::pack_restart(int i, double *buf)
{
  sync();
  const auto &c = held_[i];
  buf[0] = static_cast<double>(2 + c.size());  // values of this fix for the atom, this one included
  buf[1] = static_cast<double>(c.size() / width);
  std::copy(c.begin(), c.end(), buf + 2);
  return 2 + static_cast<int>(c.size());
}

void FixEhdContacts::unpack_restart(int nlocal, int nth)
{
  changing();
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m + 1]) * width;
  held_[nlocal].assign(extra[nlocal] + m + 2, extra[nlocal] + m + 2 + n);
}

int FixEhdContacts::size_restart(int i)
{
  sync();
  return 2 + static_cast<int>(held_[i].size());
}

int FixEhdContacts::maxsize_restart()
{
  sync();
  std::size_t most = largest_;
  for (int i = 0; i < atom->nlocal; ++i) most = std::max(most, held_[i].size());
  return 2 + static_cast<int>(most);
}

double FixEhdContacts::memory_usage()
{
  sync();
  double bytes = static_cast<double>(held_.capacity() * sizeof(std::vector<double>));
  for (const auto &c : held_) bytes += static_cast<double>(c.capacity() * sizeof(double));
  bytes += static_cast<double>((slots_.capacity() + row_tag_.capacity()) * sizeof(double) + in_use_.capacity() +
                               first_.capacity() * sizeof(std::size_t) +
                               (row_atom_.capacity() + partner_.capacity()) * sizeof(int));
  return bytes;
}
