// Run-time selection of the pressure solvers by name.
#include "cfddem/pressure_solver.h"

#include "cfddem/errors.h"

namespace cfddem {

std::vector<std::string> pressure_solver_names() { return {"fft", "jacobi", "eigen-ic"}; }

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string &name, const SolverOptions &)
{
  throw ConfigError("unknown pressure solver '" + name + "' (use " + join_names(pressure_solver_names()) + ")");
}

void apply_pressure_operator(const PressureProblem &, const double *, double *) {}

}    // namespace cfddem
