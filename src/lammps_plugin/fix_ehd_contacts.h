// fix ehd/contacts: the per-contact records of pair_style ehd/wet. Created by the pair style (not by input
// scripts). A record lives in one of two places:
// - per atom (held): each owned atom holds the records of its contacts in range, each as [partner tag, record]
//   (wet_contact.h); a contact of two owned atoms is held by both, one across ranks by the owned atom on each
//   side. LAMMPS carries these when the atom moves to another rank (pack/unpack_exchange), when it sorts its
//   atoms (copy_arrays) and in restart files (pack/unpack_restart).
// - between re-neighbourings, in a table aligned with the pair style's half neighbour list: a slot of the same
//   [partner tag, record] per pair (ii, jj) of the list, and whether it holds a contact; the pair style steps the
//   records there in place. The table is built from held when the list was rebuilt or LAMMPS changed held
//   (exchange, sorting, new atoms, a restart); it is written back to held (sync) before LAMMPS re-neighbours
//   (pre_exchange) and before any other use of held (each hook below, the pair style's single, the bridges).
//   The table keeps the local indices and tags it was built with, so that a sync needs nothing of the atoms'
//   present state: LAMMPS's first hook call comes before any local index changes.
#pragma once

#include "fix.h"

#include <cstddef>
#include <vector>

namespace LAMMPS_NS {

class FixEhdContacts : public Fix {
 public:
  static constexpr const char *ID = "EHD_WET_CONTACTS";
  FixEhdContacts(class LAMMPS *, int, char **);
  ~FixEhdContacts() override;
  int setmask() override;
  void setup_pre_exchange() override { sync(); }
  void pre_exchange() override { sync(); }
  void min_pre_exchange() override { sync(); }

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

  // doubles per contact: the partner's tag and the record
  const int width;
  // local atom i's contacts, width doubles each (synced from the table first)
  const std::vector<double> &held(int i);
  // the record of the contact of local atoms i and j (j owned or a ghost) in held, or nullptr
  const double *record(int i, int j);

  // The table for the pair style's list, (re)built from held if the list or held changed since; its slot k =
  // (offset of row ii) + jj. The caller steps the records in place: the table is newer than held from then.
  void use_table(class NeighList *list);
  double *slot(std::size_t k) { return slots_.data() + k * width; }
  unsigned char *in_use() { return in_use_.data(); }
  // the most doubles an atom here can hold until the table is rebuilt (a contact in each of its slots), and that
  // bound over every rank after the pair style's step: maxsize_restart runs on rank 0 alone (restart files), and
  // must bound every rank's atoms
  std::size_t table_bound() const { return bound_; }
  void note_largest(std::size_t on_any_rank);

 private:
  std::vector<std::vector<double>> held_;    // per local atom
  std::size_t largest_ = 0, bound_ = 0;

  std::vector<double> slots_;             // width doubles per slot: [partner tag, record]
  std::vector<unsigned char> in_use_;     // per slot: holds a contact
  std::vector<std::size_t> first_;        // per row ii: its first slot; one more: the number of slots
  std::vector<int> row_atom_;             // per row: the local index i of its atom
  std::vector<double> row_tag_;           // per row: that atom's tag
  std::vector<int> partner_;              // per slot: the partner's local index if it is owned, else -1
  int nlocal_ = 0;                        // the owned atoms then
  const class NeighList *list_ = nullptr;    // the list the table was built for, and neighbor->ncalls then
  bigint built_at_ = -1;
  bool stale_ = true;    // held changed since the table was built
  bool newer_ = false;   // the table has records that held lacks

  void sync();
  void changing() { sync(); stale_ = true; }    // before LAMMPS changes held
};

}    // namespace LAMMPS_NS
