// Run-time selection of the pressure solvers by name.
#include "cfddem/pressure_solver.h"

#include "solver/pcg_solvers.h"

#include "cfddem/errors.h"

#include <cmath>

namespace cfddem {

namespace {

// tol and maxiter, which every solver takes (SolverOptions; defaults from there).
std::vector<ParameterInfo> common_parameters()
{
  const SolverOptions defaults;
  ParameterInfo tol{"tol", "T", "", ValueRange::between(0, 1, true, true), false, true, defaults.tol,
                    "relative residual to reach"};
  ParameterInfo maxiter{"maxiter", "M", "", ValueRange::between(1, 2147483647, false, false), true, true,
                        static_cast<double>(defaults.maxiter), "iteration limit"};
  return {tol, maxiter};
}

}    // namespace

const std::vector<ModelInfo> &pressure_solver_models()
{
  static const std::vector<ModelInfo> models = {
      {"fft", "PCG with an FFT fast-Poisson preconditioner (iterations flat in the grid size)", common_parameters(), 0},
      {"jacobi", "PCG with the diagonal as preconditioner", common_parameters(), 0},
      {"eigen-ic", "Eigen's CG with an incomplete Cholesky preconditioner (baseline)", common_parameters(), 0},
      {"mg", "flexible PCG with an aggregation-multigrid K-cycle (iterations nearly independent of grid and contrast)",
       common_parameters(), 0},
  };
  return models;
}

std::vector<std::string> pressure_solver_names() { return model_names(pressure_solver_models()); }

void set_solver_option(SolverOptions &options, const std::string &parameter, double value)
{
  if (parameter == "tol")
    options.tol = value;
  else if (parameter == "maxiter")
    options.maxiter = static_cast<int>(value);
  else
    throw ConfigError("pressure solver: no parameter '" + parameter + "' (use tol or maxiter)");
}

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
