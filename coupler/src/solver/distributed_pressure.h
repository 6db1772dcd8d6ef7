// The pressure equation of cfddem/pressure_solver.h on a grid divided into blocks
// (parallel/block_layout.h), one per process of a communicator, behind the PressureSolver
// interface: every process calls set_operator and solve together with its own block.
//
// The PressureProblem a process passes holds the whole grid (geometry, the face conditions of
// the box) and the face conductances of its own block only: with (bx, by, bz) its cells,
// cx has (bx+1) by bz values, index i + (bx+1) (j + by k) in block coordinates, cy bx (by+1) bz,
// cz bx by (bz+1) (empty in 2D); a face on a block side inside the grid is the face between
// this block's cell and the neighbour's, so both processes hold its value (the same one).
// b and x are the block's cells (index i + bx (j + by k)).
//
// The CG loop is krylov::conjugate_gradient; the operator fills a one-cell halo of its input
// (parallel/halo.h) and the dot products are sums over the processes, so the iterates are
// those of the whole-grid solver up to the order of the sums.
//   "jacobi" the diagonal preconditioner.
//   "fft"    the constant-coefficient fast-Poisson preconditioner of FftPcgSolver (scaling by
//            the geometric mean cbar over the whole grid) applied to the whole residual:
//            the blocks are redistributed to FFTW's slabs along the slowest axis (y in 2D, z in
//            3D), transformed by FFTW's MPI r2r transforms (the kinds of fft_poisson.h per
//            pair of face conditions along every axis), divided by the eigenvalues and
//            transformed and redistributed back (distributed_fft_poisson.h); or, on a grid
//            of at most SolverOptions::fft_gather_cells cells, the whole-grid FftPoisson on
//            the residual gathered on every process (one MPI_Allgatherv per iteration instead
//            of the slabs' four redistributions; the gathered residual also gives r.r, and
//            the plans are rank 0's, so every process computes the same z and r.z and the
//            iteration needs no other sum than p.Ap).
// Other names throw ConfigError naming the solver and the ones that run distributed.
#ifndef CFDDEM_SOLVER_DISTRIBUTED_PRESSURE_H
#define CFDDEM_SOLVER_DISTRIBUTED_PRESSURE_H

#include "cfddem/pressure_solver.h"
#include "parallel/block_layout.h"

#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

namespace cfddem {

// {"fft", "jacobi"}.
std::vector<std::string> distributed_pressure_solver_names();

// comm: the processes of layout (rank r owns layout.block(r)); the layout is copied.
std::unique_ptr<PressureSolver> make_distributed_pressure_solver(const std::string &name,
                                                                 const SolverOptions &options,
                                                                 const parallel::BlockLayout &layout, MPI_Comm comm);

// y = A x on the block (x, y: the block's cells; every process calls it together: the halo
// of x comes from the neighbours).
void apply_distributed_pressure_operator(const PressureProblem &block_problem, const parallel::BlockLayout &layout,
                                         MPI_Comm comm, const double *x, double *y);

// The block of process rank cut out of a whole-grid problem (the conductances of its faces).
PressureProblem block_problem(const PressureProblem &whole, const parallel::BlockLayout &layout, int rank);

}    // namespace cfddem

#endif
