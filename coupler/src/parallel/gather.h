// Whole fields on one process from the blocks of all processes, and back: what restart files
// and VTK snapshots need, so that a file written on N processes reads on M. A field of each
// process is a box of the whole index space (its block's cells, or the faces of its block
// along one axis: the block grown by one along that axis), ncomp values per entry, x fastest;
// boxes of different processes may overlap (a face shared by two blocks) and then carry the
// same values.
#ifndef CFDDEM_PARALLEL_GATHER_H
#define CFDDEM_PARALLEL_GATHER_H

#include "flow/box.h"

#include <mpi.h>

#include <vector>

namespace cfddem {
namespace parallel {

// root gets whole (whole.size() * ncomp values, resized; other processes: left empty) from
// every process's box mine with its values. Collective.
void gather_to_root(MPI_Comm comm, const flow::Box &mine, const double *values, int ncomp, const flow::Box &whole,
                    std::vector<double> &out, int root = 0);

// Every process gets the values of its box mine from root's whole field (only root reads
// field). Collective.
void scatter_from_root(MPI_Comm comm, const flow::Box &mine, double *values, int ncomp, const flow::Box &whole,
                       const std::vector<double> &field, int root = 0);

// The faces along axis a of a block of cells (a face box: one more entry along a).
inline flow::Box face_box(const flow::Box &cells, int a)
{
  flow::Box b = cells;
  ++b.n[a];
  return b;
}

}    // namespace parallel
}    // namespace cfddem

#endif
