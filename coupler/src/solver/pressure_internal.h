// Helpers shared by the pressure solvers (not part of the public API).
#ifndef CFDDEM_SOLVER_PRESSURE_INTERNAL_H
#define CFDDEM_SOLVER_PRESSURE_INTERNAL_H

#include "cfddem/pressure_solver.h"

#include <cstddef>
#include <vector>

namespace cfddem {
namespace solver_detail {

// Sizes of cx, cy, cz (ConfigError if wrong) and finite, positive coefficients on every face
// the operator uses (SolverError otherwise: they come from the evolving flow state).
void check_problem(const PressureProblem &problem);

// True if the operator has the constant null space (no Dirichlet face in use).
bool all_neumann(const PressureProblem &problem);

// Same grid and boundary conditions (coefficients may differ).
bool same_layout(const PressureProblem &a, const PressureProblem &b);

// y = A x (as apply_pressure_operator) and returns x.y from the same pass.
double apply_operator_dot(const PressureProblem &problem, const double *x, double *y);

// diag(A), grid.cells() values.
void operator_diagonal(const PressureProblem &problem, double *diag);

// Diagonal of the unit-coefficient operator (c = 1 everywhere) with the same conditions.
void unit_operator_diagonal(const PressureProblem &problem, double *diag);

// Throws SolverError naming what if any of the n values is NaN or infinite.
void check_finite(const char *solver, const char *what, const double *v, std::size_t n);

// v -= mean(v).
void project_zero_mean(std::vector<double> &v);

double dot(const double *a, const double *b, std::size_t n);

}    // namespace solver_detail
}    // namespace cfddem

#endif
