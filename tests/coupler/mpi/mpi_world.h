// The size of MPI_COMM_WORLD and this process's rank there, for the coupler's MPI tests.
#ifndef CFDDEM_TESTS_MPI_WORLD_H
#define CFDDEM_TESTS_MPI_WORLD_H

#include <mpi.h>

namespace mpi_test {

inline int world_size()
{
  int n = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

inline int world_rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

}  // namespace mpi_test

#endif
