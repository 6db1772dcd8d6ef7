// fix GRAN_JKR_BOND_HISTORY: see the header for why its restart differs from the stock
// neighbor-history fix. Registered into the fix table by pair gran/jkr/bond when it creates it.
#include "fix_gran_jkr_bond_history.h"

#include "pair_gran_jkr_bond.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <algorithm>
#include <cstring>
#include <mpi.h>
#include <utility>

using namespace LAMMPS_NS;

const char *const FixGranJKRBondHistory::style_name = "GRAN_JKR_BOND_HISTORY";

FixGranJKRBondHistory::FixGranJKRBondHistory(LAMMPS *lmp, int narg, char **arg) :
    FixNeighHistory(lmp, narg, arg)
{
}

void FixGranJKRBondHistory::init()
{
  if (pair == nullptr)
    error->all(FLERR, "fix {} holds the history of pair gran/jkr/bond and is created by it; it "
                      "cannot be defined in an input script", style_name);
  FixNeighHistory::init();
}

void FixGranJKRBondHistory::pre_exchange()
{
  static_cast<PairGranJKRBond *>(pair)->sync_contact_history();
  FixNeighHistory::pre_exchange();
}

void FixGranJKRBondHistory::post_neighbor()
{
  static_cast<PairGranJKRBond *>(pair)->neighbor_lists_built();
  FixNeighHistory::post_neighbor();
  list_values_newer = true;
  if (bond_slot >= 0) account_for_lost_bonds();
}

void FixGranJKRBondHistory::warn_renumbered()
{
  if (comm->me == 0)
    error->warning(FLERR, "pair gran/jkr/bond: atom IDs changed since the bonds were recorded "
                          "(delete_atoms with its default 'compress yes', or reset_atom_ids, "
                          "renumbers atoms): the bonds of renumbered atoms are lost, not counted as "
                          "broken; delete atoms with 'compress no' to keep them");
}

namespace {

// The keys of all ranks, sorted.
std::vector<uint64_t> gather_sorted(const std::vector<uint64_t> &mine, MPI_Comm world, int nprocs)
{
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<uint64_t> all(displs[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), count, MPI_UINT64_T, all.data(), counts.data(), displs.data(),
                 MPI_UINT64_T, world);
  std::sort(all.begin(), all.end());
  return all;
}

}    // namespace

/* ----------------------------------------------------------------------
   Every bonded pair is recorded with both of its atoms (the partner records the new lists were
   just filled from; both neighbor-history variants store both ends). Each bonded pair of the
   new lists marks its two records: the one of atom i, and the one of j when j is owned here.
   With newton on, a pair whose j is a ghost is in the lists of one rank only, and the record
   of j (with its owner, maybe another rank) stays unmarked: such pairs are counted as
   "crossing". Nothing is lost when the unmarked bonded records number exactly the crossing
   pairs over all ranks. Otherwise the lost pairs are the unmarked ones that are not crossing:
   one with a record on each of its two existing atoms is broken; one with a single record and
   a partner that no longer exists lost that atom (delete_atoms) and is just removed. Anything
   else (a pair found whose owned partner has no record of it, a record naming its own atom,
   or a single record between two existing atoms) means the atom IDs changed since the records
   were made (delete_atoms compress yes, reset_atom_ids): the records name other atoms, so the
   one-sided pairs found are dropped, nothing is counted as broken, and a warning says so.
------------------------------------------------------------------------- */

void FixGranJKRBondHistory::account_for_lost_bonds()
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  record_start.assign(nlocal + 1, 0);
  for (int i = 0; i < nlocal; i++) record_start[i + 1] = record_start[i] + npartner[i];
  record_matched.assign(record_start[nlocal], 0);
  unmatched_keys.clear();
  crossing_keys.clear();
  auto mark = [&](int i, tagint partner_tag) {
    for (int m = 0; m < npartner[i]; m++)
      if (partner[i][m] == partner_tag) {
        record_matched[record_start[i] + m] = 1;
        return true;
      }
    return false;
  };

  bigint one_sided = 0;
  const NeighList *list = pair->list;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    int *flags = firstflag[i];
    double *values = firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (!flags[jj] || values[dnum * jj + bond_slot] == 0.0) continue;
      const int j = jlist[jj] & NEIGHMASK;
      mark(i, tag[j]);
      if (j < nlocal) {
        if (!mark(j, tag[i])) {
          ++one_sided;
          flags[jj] = 0;
          memcpy(&values[dnum * jj], zeroes, dnumbytes);
        }
      } else if (newton_pair)
        crossing_keys.push_back(PairGranJKRBond::pair_key(tag[i], tag[j]));
      // newton off: the owner of ghost j has the pair in its own lists and marks j's record
    }
  }
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < npartner[i]; m++)
      if (!record_matched[record_start[i] + m] && valuepartner[i][dnum * m + bond_slot] != 0.0)
        unmatched_keys.push_back(PairGranJKRBond::pair_key(tag[i], partner[i][m]));

  bigint mine[3] = {static_cast<bigint>(unmatched_keys.size()),
                    static_cast<bigint>(crossing_keys.size()), one_sided};
  bigint all[3];
  MPI_Allreduce(mine, all, 3, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all[2] > 0) {
    warn_renumbered();
    return;
  }
  if (all[0] == all[1]) return;

  // rare (atoms jumped or were deleted): identify the lost pairs on every rank
  const std::vector<uint64_t> unmatched = gather_sorted(unmatched_keys, world, comm->nprocs);
  const std::vector<uint64_t> crossing = gather_sorted(crossing_keys, world, comm->nprocs);
  std::vector<uint64_t> lost;
  std::vector<int> records;    // per lost pair: how many of its atoms hold a record of it
  for (std::size_t k = 0; k < unmatched.size();) {
    std::size_t end = k;
    while (end < unmatched.size() && unmatched[end] == unmatched[k]) ++end;
    if (!std::binary_search(crossing.begin(), crossing.end(), unmatched[k])) {
      lost.push_back(unmatched[k]);
      records.push_back(static_cast<int>(end - k));
    }
    k = end;
  }
  if (lost.empty()) return;

  // how many of its two atoms each lost pair still has
  std::vector<std::pair<tagint, int>> ends;
  ends.reserve(2 * lost.size());
  for (int k = 0; k < static_cast<int>(lost.size()); k++) {
    ends.emplace_back(static_cast<tagint>(lost[k] >> 32), k);
    ends.emplace_back(static_cast<tagint>(lost[k] & 0xffffffffu), k);
  }
  std::sort(ends.begin(), ends.end());
  std::vector<int> present_mine(lost.size(), 0), present(lost.size(), 0);
  for (int i = 0; i < nlocal; i++) {
    auto range = std::equal_range(ends.begin(), ends.end(), std::make_pair(tag[i], -1),
                                  [](const std::pair<tagint, int> &a,
                                     const std::pair<tagint, int> &b) { return a.first < b.first; });
    for (auto it = range.first; it != range.second; ++it) present_mine[it->second]++;
  }
  MPI_Allreduce(present_mine.data(), present.data(), static_cast<int>(lost.size()), MPI_INT,
                MPI_SUM, world);
  // A lost bond of two existing atoms has a record on each (broken); one whose partner was
  // deleted has the survivor's record only (removed). A record naming its own atom, or an
  // existing partner without a record in return, means the IDs were renumbered.
  std::vector<uint64_t> broken;
  for (std::size_t k = 0; k < lost.size(); k++) {
    const bool self = (lost[k] >> 32) == (lost[k] & 0xffffffffu);
    if (self || records[k] != present[k]) {
      warn_renumbered();
      return;
    }
    if (present[k] == 2) broken.push_back(lost[k]);
  }
  if (broken.empty()) return;
  static_cast<PairGranJKRBond *>(pair)->add_broken_pairs(broken);
  if (comm->me == 0)
    error->warning(FLERR, "pair gran/jkr/bond: {} bonded pair(s) left the neighbor list at once "
                          "(atoms moved by more than the neighbor skin, e.g. by displace_atoms, "
                          "set or change_box); counted as broken (first: atoms {} {})",
                   broken.size(), broken[0] >> 32, broken[0] & 0xffffffffu);
}

void FixGranJKRBondHistory::post_run()
{
  FixNeighHistory::post_run();
  list_values_newer = false;
}

void FixGranJKRBondHistory::write_restart(FILE *fp)
{
  if (list_values_newer) {
    // Within a run: fine when the lists index the atoms as they are (the restart command
    // writes on a step whose lists were just built). A write_restart command issued from inside
    // a time step would find atoms re-ordered; the counts catch migration and new ghosts.
    int stale = atom->nlocal != nlocal_neigh || atom->nlocal + atom->nghost != nall_neigh;
    int any = 0;
    MPI_Allreduce(&stale, &any, 1, MPI_INT, MPI_MAX, world);
    if (any)
      error->all(FLERR, "pair gran/jkr/bond: cannot save the contact history here: the atoms "
                        "changed since the last neighbor list build (write restart files between "
                        "runs, or with the restart command)");
    pre_exchange();
  }
  // the global record of this fix is empty (its data is per atom)
  if (comm->me == 0) {
    const int size = 0;
    fwrite(&size, sizeof(int), 1, fp);
  }
}
