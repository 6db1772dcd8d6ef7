// Baseline: Eigen's conjugate gradients with an incomplete Cholesky preconditioner on the
// assembled sparse matrix ("eigen-ic"). The factorisation is redone whenever the
// coefficients change.
#include "solver/pcg_solvers.h"

#include "solver/eigen_pcg.h"

namespace cfddem {

std::unique_ptr<PressureSolver> make_eigen_ic_solver(const SolverOptions &options)
{
  return std::make_unique<solver_detail::EigenPcgSolver<Eigen::IncompleteCholesky<double>>>(options, "eigen-ic");
}

}    // namespace cfddem
