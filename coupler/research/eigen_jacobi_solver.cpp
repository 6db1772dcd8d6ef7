#include "solver_research.h"

#include "solver/eigen_pcg.h"

namespace cfddem {

std::unique_ptr<PressureSolver> make_eigen_jacobi_solver(const SolverOptions &options)
{
  return std::make_unique<solver_detail::EigenPcgSolver<Eigen::DiagonalPreconditioner<double>>>(options,
                                                                                               "eigen-jacobi");
}

}    // namespace cfddem
