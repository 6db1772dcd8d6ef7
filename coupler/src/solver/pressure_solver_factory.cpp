// Run-time selection of the pressure solvers by name.
#include "cfddem/pressure_solver.h"

#include "solver/pcg_solvers.h"

#include "cfddem/errors.h"

#include <cmath>

namespace cfddem {

std::vector<std::string> pressure_solver_names() { return {"fft", "jacobi", "eigen-ic", "mg"}; }

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string &name, const SolverOptions &options)
{
  CFDDEM_CHECK(std::isfinite(options.tol) && options.tol > 0 && options.tol < 1, ConfigError,
               "pressure solver: tol must be in (0, 1), got " << options.tol);
  CFDDEM_CHECK(options.maxiter >= 1, ConfigError, "pressure solver: maxiter must be >= 1, got " << options.maxiter);
  CFDDEM_CHECK(options.deflation_block >= 0, ConfigError,
               "pressure solver: deflation_block must be >= 0 (0: off), got " << options.deflation_block);
  // Deflation pairs with the diagonal scaling (pcg_solvers.h): with the constant one the
  // block vectors removed no iterations (README).
  if (name == "fft")
    return std::make_unique<FftPcgSolver>(options, options.deflation_block > 0 ? FftPcgSolver::Scaling::Diagonal
                                                                               : FftPcgSolver::Scaling::Constant);
  if (name == "jacobi") return std::make_unique<JacobiPcgSolver>(options);
  if (name == "mg") return std::make_unique<MultigridPcgSolver>(options);
  if (name == "eigen-ic") return make_eigen_ic_solver(options);
  throw ConfigError("unknown pressure solver '" + name + "' (use " + join_names(pressure_solver_names()) + ")");
}

}    // namespace cfddem
