// compute ID group gran/bonds: bond statistics of pair gran/jkr/bond.
// Global vector: [1] intact bonds, [2] bonds broken so far (totals over all ranks, each pair
// once). Per-atom vector: bonds broken so far per atom (atoms in the group; 0 elsewhere).
#ifndef CFDDEM_COMPUTE_GRAN_BONDS_H
#define CFDDEM_COMPUTE_GRAN_BONDS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeGranBonds : public Compute {
 public:
  ComputeGranBonds(class LAMMPS *, int, char **);
  ~ComputeGranBonds() override;
  void init() override;
  void compute_vector() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  class PairGranJKRBond *pair = nullptr;
  double *per_atom = nullptr;
  int nmax = 0;
};

}    // namespace LAMMPS_NS

#endif
