#include "solver_research.h"

#include "solver/pressure_internal.h"

#include <cmath>

namespace cfddem {

void ReciprocalFftPcgSolver::prepare(bool first_call)
{
  FftPcgSolver::prepare(first_call);
  if (first_call) {
    reciprocal_ = *problem_;
    sandwich_in_.resize(diag_.size());
    sandwich_mid_.resize(diag_.size());
  }
  // Neumann boundary entries enter the stencil with a zero factor and may hold anything
  // (zero included): 1 there, so that 0 * (1/0) cannot make a NaN.
  // (cz may be empty or full in 2D and may change between calls: sized from the source.)
  auto invert = [](const std::vector<double> &from, std::vector<double> &to) {
    to.resize(from.size());
    for (std::size_t f = 0; f < from.size(); ++f) to[f] = from[f] > 0 && std::isfinite(from[f]) ? 1.0 / from[f] : 1.0;
  };
  invert(problem_->cx, reciprocal_.cx);
  invert(problem_->cy, reciprocal_.cy);
  invert(problem_->cz, reciprocal_.cz);
}

double ReciprocalFftPcgSolver::smooth(const double *in, double *out)
{
  // in.out = (L^-1 in).A(1/c)(L^-1 in) since L^-1 is symmetric (exactly in double; to float
  // rounding with the float preconditioner, where CG uses the flexible beta): the stencil's dot.
  double *w = sandwich_in_.data(), *v = sandwich_mid_.data();
  poisson_->apply(in, w);
  const double rz = solver_detail::apply_operator_dot(reciprocal_, w, v);
  poisson_->apply(v, out);
  return rz;
}

}    // namespace cfddem
