// compute gran/bonds: reads the bond states and the replicated broken-pair list of
// pair gran/jkr/bond. Counts are exact integers stored as doubles.
#include "compute_gran_bonds.h"

#include "pair_gran_jkr_bond.h"
#include "style_registry.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <unordered_map>

using namespace LAMMPS_NS;

CFDDEM_COMPUTE_STYLE("gran/bonds", ComputeGranBonds,
                     "bond statistics of pair gran/jkr/bond: [1] intact, [2] broken; per-atom "
                     "broken count");

ComputeGranBonds::ComputeGranBonds(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg != 3)
    error->all(FLERR, "compute gran/bonds: takes no arguments after the style name (got {})",
               narg - 3);
  vector_flag = 1;
  size_vector = 2;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  vector = new double[2];
}

ComputeGranBonds::~ComputeGranBonds()
{
  delete[] vector;
  memory->destroy(per_atom);
}

void ComputeGranBonds::init()
{
  pair = dynamic_cast<PairGranJKRBond *>(force->pair_match("gran/jkr/bond", 1, 0));
  if (!pair)
    error->all(FLERR, "compute gran/bonds requires pair_style gran/jkr/bond (current pair "
                      "style: {})", force->pair_style ? force->pair_style : "none");
}

void ComputeGranBonds::compute_vector()
{
  invoked_vector = update->ntimestep;
  const double mine = pair->local_intact_bonds();
  double intact = 0.0;
  MPI_Allreduce(&mine, &intact, 1, MPI_DOUBLE, MPI_SUM, world);
  vector[0] = intact;
  vector[1] = static_cast<double>(pair->broken_pairs().size());
}

void ComputeGranBonds::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(per_atom);
    nmax = atom->nmax;
    memory->create(per_atom, nmax, "gran/bonds:per_atom");
    vector_atom = per_atom;
  }
  const int nlocal = atom->nlocal;
  std::unordered_map<tagint, int> local_of;
  local_of.reserve(nlocal);
  for (int i = 0; i < nlocal; i++) {
    per_atom[i] = 0.0;
    if (atom->mask[i] & groupbit) local_of[atom->tag[i]] = i;
  }
  for (uint64_t key : pair->broken_pairs()) {
    for (tagint t : {static_cast<tagint>(key >> 32), static_cast<tagint>(key & 0xffffffffu)}) {
      auto it = local_of.find(t);
      if (it != local_of.end()) per_atom[it->second] += 1.0;
    }
  }
}

double ComputeGranBonds::memory_usage() { return static_cast<double>(nmax) * sizeof(double); }
