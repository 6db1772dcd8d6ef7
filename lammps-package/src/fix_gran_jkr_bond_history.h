// fix GRAN_JKR_BOND_HISTORY: the contact/bond history of pair gran/jkr/bond, created by the
// pair style (not by input scripts). It is LAMMPS's neighbor-history fix with one change: when
// a restart file is written, the per-atom copy of the history is refreshed from the neighbor
// lists only if the lists hold newer values and still index the atoms as they are.
//
// Why: the write_restart command re-wraps atoms into a periodic box, migrates them between
// ranks and rebuilds the ghost atoms before it asks fixes for their restart data, while the
// neighbor list of the last run still refers to the old local and ghost indices. Copying the
// history from that list then pairs values with whichever atoms now sit at the old indices
// (and zeroes all of it when no list was ever built, e.g. right after read_restart). Between
// runs the per-atom copy is already current: it is refreshed at the end of every run and
// carried along with migrating atoms. During a run, a restart written by the restart command
// comes on a step where the lists were just rebuilt, so refreshing from them is right.
//
// Second change: pair gran/jkr/bond's batched kernel keeps the pair history in its own contact
// list between neighbor list builds; before this fix reads the per-neighbor values (its
// pre_exchange, which the end of a run, minimization and restart files go through too) it
// has the pair style write them back.
//
// Third change: after each neighbor list build it checks that every bond recorded with the
// atoms (the per-atom partner records the new lists were filled from) was found again. A
// bonded pair that left the list in one jump (displace_atoms, set, change_box remap, a
// restart of such a state) is otherwise dropped without a trace; here it is handed to the
// pair style as broken. The check is a pass over the flagged pairs of the new list and one
// MPI_Allreduce; the bonds are identified (an MPI_Allgatherv) only when some are missing.
#ifndef CFDDEM_FIX_GRAN_JKR_BOND_HISTORY_H
#define CFDDEM_FIX_GRAN_JKR_BOND_HISTORY_H

#include "fix_neigh_history.h"

#include <cstdint>
#include <vector>

namespace LAMMPS_NS {

class FixGranJKRBondHistory : public FixNeighHistory {
 public:
  static const char *const style_name;    // "GRAN_JKR_BOND_HISTORY"

  FixGranJKRBondHistory(class LAMMPS *, int, char **);
  void init() override;
  void pre_exchange() override;
  void post_neighbor() override;
  void post_run() override;
  void write_restart(FILE *) override;

  // index of the bond state in a pair's history; < 0 disables the lost-bond check
  void set_bond_slot(int slot) { bond_slot = slot; }

 private:
  void account_for_lost_bonds();
  void warn_renumbered();

  int bond_slot = -1;
  std::vector<int> record_start;          // per local atom, its first partner record
  std::vector<char> record_matched;       // per partner record: found in the new lists
  std::vector<uint64_t> unmatched_keys;   // bonded records not found on this rank
  std::vector<uint64_t> crossing_keys;    // bonded pairs found here whose partner record
                                          // sits with another rank's atom (newton on)

  // The per-neighbor values (updated by every force call) are newer than the per-atom copy:
  // true from a neighbor list build until the end of the run.
  bool list_values_newer = false;
};

}    // namespace LAMMPS_NS

#endif
