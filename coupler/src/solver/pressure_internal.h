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

// The PCG's direction updates fused into that product (the stencil's pass updates each row of
// x just before it is first read; x, y, z, w must not alias):
//   copy_apply_operator_dot: x = z, y = A x, returns x.y;
//   step_apply_operator_dot: w += alpha x, x = z + beta x, y = A x, returns x.y.
// The values are those of the separate passes, bit for bit.
double copy_apply_operator_dot(const PressureProblem &problem, const double *z, double *x, double *y);
double step_apply_operator_dot(const PressureProblem &problem, double alpha, double *w, const double *z,
                               double beta, double *x, double *y);

// diag(A), grid.cells() values.
void operator_diagonal(const PressureProblem &problem, double *diag);

// Diagonal of the unit-coefficient operator (c = 1 everywhere) with the same conditions.
void unit_operator_diagonal(const PressureProblem &problem, double *diag);

// Throws SolverError naming what if any of the n values is NaN or infinite.
void check_finite(const char *solver, const char *what, const double *v, std::size_t n);

// v -= mean(v).
void project_zero_mean(std::vector<double> &v);

double dot(const double *a, const double *b, std::size_t n);
// r -= alpha q, returns r.r (the updated r) from the same pass.
double residual_step(double alpha, const double *q, double *r, std::size_t n);
// x += alpha p.
void add_scaled(double alpha, const double *p, double *x, std::size_t n);

// Sum of term(i) for i = 0 .. n-1 (term may also write, e.g. a fused vector update), in eight
// interleaved partial sums: one running sum waits for each add to finish (the add latency
// bounds it, about twice the time of the eight-way form at 512^2, measured); with eight
// independent ones the compiler pipelines and vectorises them. Rounding differs from the
// sequential order only by the usual reassociation error of a sum.
// Always inlined: inside a kernel compiled for AVX2 (target_clones) an out-of-line copy would
// be the baseline build of the loop (this holds for lambdas too: CFDDEM_ALWAYS_INLINE_LAMBDA
// after their parameter list).
#if defined(__GNUC__) || defined(__clang__)
#define CFDDEM_ALWAYS_INLINE __attribute__((always_inline)) inline
#define CFDDEM_ALWAYS_INLINE_LAMBDA __attribute__((always_inline))
#else
#define CFDDEM_ALWAYS_INLINE inline
#define CFDDEM_ALWAYS_INLINE_LAMBDA
#endif
template <class Term> CFDDEM_ALWAYS_INLINE double blocked_sum(std::size_t n, Term &&term)
{
  double s[8] = {};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) s[k] += term(i + k);
  double tail = 0;
  for (; i < n; ++i) tail += term(i);
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7])) + tail;
}

}    // namespace solver_detail
}    // namespace cfddem

#endif
