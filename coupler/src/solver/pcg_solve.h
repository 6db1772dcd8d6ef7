// The part of a PCG pressure solve that the whole-grid and the distributed solvers share,
// after each has checked its input: the right-hand side copied (and, for an all-Neumann
// operator, b and x projected onto zero mean), the zero right-hand side answered at once, the
// CG loop of krylov.h to tol |b|, the projection of the result, the statistics and the error
// when it did not converge. The caller gives its dot product and projection (summed over the
// processes for the distributed solver) and makes its krylov System from the copied b.
#ifndef CFDDEM_SOLVER_PCG_SOLVE_H
#define CFDDEM_SOLVER_PCG_SOLVE_H

#include "cfddem/errors.h"
#include "cfddem/pressure_solver.h"

#include "solver/krylov.h"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace cfddem {
namespace solver_detail {

template <class Dot, class Project, class MakeSystem>
SolveStats projected_pcg_solve(const std::vector<double> &b, std::vector<double> &x, std::vector<double> &b_copy,
                               bool singular, const Dot &dot, const Project &project, const MakeSystem &make_system,
                               krylov::Work work, const SolverOptions &options, const std::string &who,
                               std::chrono::steady_clock::time_point start)
{
  b_copy = b;
  if (singular) {
    project(b_copy);
    project(x);
  }
  SolveStats stats;
  const double bnorm = std::sqrt(dot(b_copy.data(), b_copy.data()));
  if (bnorm == 0.0) {
    x.assign(x.size(), 0.0);
    stats.converged = true;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
  }
  const double tol = options.tol, target = tol * bnorm;
  auto system = make_system(b_copy.data());
  const krylov::Result res = krylov::conjugate_gradient(system, x.data(), work, target, options.maxiter, who, tol, bnorm);
  if (singular) project(x);
  stats.iterations = res.iterations;
  stats.residual = res.residual / bnorm;
  stats.converged = res.converged;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CFDDEM_CHECK(stats.converged, SolverError,
               who << ": no convergence after " << stats.iterations << " iterations, residual " << stats.residual
                   << " > tol " << tol);
  return stats;
}

}    // namespace solver_detail
}    // namespace cfddem

#endif
