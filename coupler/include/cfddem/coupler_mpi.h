// The communicator of a fluid grid divided among MPI processes (CouplerConfig::grid_division
// "distributed"): include this header (it needs mpi.h) to construct such a Coupler,
//   cfddem::Coupler fluid(cfg, cfddem::CouplerComm{MPI_COMM_WORLD});
// The Coupler duplicates the communicator (its messages stay apart from the caller's).
#ifndef CFDDEM_COUPLER_MPI_H
#define CFDDEM_COUPLER_MPI_H

#include "cfddem/coupler.h"

#include <mpi.h>

namespace cfddem {

struct CouplerComm {
  MPI_Comm comm = MPI_COMM_WORLD;
};

}    // namespace cfddem

#endif
