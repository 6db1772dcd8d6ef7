#include "solver/pcg_solvers.h"

#include "solver/krylov.h"
#include "solver/pcg_solve.h"
#include "solver/pressure_internal.h"

#include "cfddem/errors.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cfddem {

using solver_detail::dot;

// The pressure operator for krylov::conjugate_gradient: the stencil passes fused with the
// direction updates (pressure_internal.h), the derived class's preconditioner, and with the
// constant null space (all-Neumann) z kept at zero mean like x.
struct PcgPressureSolver::PressureSystem {
  PcgPressureSolver &solver;
  const PressureProblem &A;
  std::size_t n;
  const double *b;

  std::size_t size() const { return n; }
  double residual(const double *x, double *r)
  {
    apply_pressure_operator(A, x, r);
    for (std::size_t c = 0; c < n; ++c) r[c] = b[c] - r[c];
    return std::sqrt(solver_detail::dot(r, r, n));
  }
  double precondition(const double *r, double *z)
  {
    const double rz = solver.precondition(r, z);
    if (!solver.singular_) return rz;
    const double mean = solver_detail::blocked_sum(n, [z](std::size_t c) { return z[c]; }) / static_cast<double>(n);
    for (std::size_t c = 0; c < n; ++c) z[c] -= mean;
    return solver_detail::dot(r, z, n);
  }
  double first_direction(const double *z, double *p, double *q)
  {
    return solver_detail::copy_apply_operator_dot(A, z, p, q);
  }
  double next_direction(double alpha, double *x, const double *z, double beta, double *p, double *q)
  {
    return solver_detail::step_apply_operator_dot(A, alpha, x, z, beta, p, q);
  }
  double residual_step(double alpha, const double *q, double *r) { return solver_detail::residual_step(alpha, q, r, n); }
  void add_scaled(double alpha, const double *p, double *x) { solver_detail::add_scaled(alpha, p, x, n); }
  double dot(const double *u, const double *v) const { return solver_detail::dot(u, v, n); }
  bool correct_start(const double *r, double *x) { return solver.correct_start(r, x); }
  bool flexible() const { return solver.flexible(); }
};

void PcgPressureSolver::set_operator(const PressureProblem &problem)
{
  const bool first = !problem_.has_value();
  if (!first)
    CFDDEM_CHECK(solver_detail::same_layout(*problem_, problem), ConfigError,
                 "pressure solver " << name() << ": grid and boundary conditions are fixed by the first set_operator call");
  solver_detail::check_problem(problem);
  problem_ = problem;
  if (first) {
    const std::size_t n = problem.grid.cells();
    singular_ = solver_detail::all_neumann(problem);
    diag_.resize(n);
    for (auto *v : {&b_, &r_, &z_, &p_, &q_}) v->resize(n);
  }
  solver_detail::operator_diagonal(*problem_, diag_.data());
  prepare(first);
}

SolveStats PcgPressureSolver::solve(const std::vector<double> &b, std::vector<double> &x)
{
  const auto start = std::chrono::steady_clock::now();
  CFDDEM_CHECK(problem_.has_value(), ConfigError, "pressure solver " << name() << ": solve before set_operator");
  const PressureProblem &A = *problem_;
  const std::size_t n = A.grid.cells();
  CFDDEM_CHECK(b.size() == n, ConfigError, "pressure solver " << name() << ": b has " << b.size() << " values, grid has " << n << " cells");
  if (x.empty()) x.assign(n, 0.0);
  CFDDEM_CHECK(x.size() == n, ConfigError, "pressure solver " << name() << ": x has " << x.size() << " values, grid has " << n << " cells");
  solver_detail::check_finite(name().c_str(), "b", b.data(), n);
  solver_detail::check_finite(name().c_str(), "initial x", x.data(), n);

  return solver_detail::projected_pcg_solve(
      b, x, b_, singular_, [n](const double *u, const double *v) { return dot(u, v, n); },
      [](std::vector<double> &v) { solver_detail::project_zero_mean(v); },
      [&](const double *rhs) { return PressureSystem{*this, A, n, rhs}; }, {r_.data(), z_.data(), p_.data(), q_.data()},
      options_, "pressure solver " + name(), start);
}

void JacobiPcgSolver::prepare(bool)
{
  inverse_diag_.resize(diag_.size());
  for (std::size_t c = 0; c < diag_.size(); ++c) inverse_diag_[c] = 1.0 / diag_[c];
}

double JacobiPcgSolver::precondition(const double *r, double *z)
{
  const double *id = inverse_diag_.data();
  double rz = 0;
  for (std::size_t c = 0; c < diag_.size(); ++c) {
    z[c] = id[c] * r[c];
    rz += r[c] * z[c];
  }
  return rz;
}

void FftPcgSolver::prepare(bool first_call)
{
  const std::size_t n = diag_.size();
  if (first_call) {
    poisson_ = std::make_unique<FftPoisson>(*problem_, planner_flags_, mode_,
                                            options_.fft_precision == FftPrecision::Single
                                                ? FftPoisson::Precision::Single
                                                : FftPoisson::Precision::Double,
                                            transforms_);
    unit_diag_.resize(n);
    solver_detail::unit_operator_diagonal(*problem_, unit_diag_.data());
    if (scaling_ == Scaling::Diagonal) scale_.resize(n);
    if (options_.deflation_block > 0) {
      deflation_ = std::make_unique<BlockDeflation>(*problem_, options_.deflation_block);
      az_.resize(n);
      qr_.resize(n);
      pr_.resize(n);
    }
  }
  if (deflation_) deflation_->set_coefficients(*problem_);
  if (scaling_ == Scaling::Diagonal) {
    for (std::size_t c = 0; c < n; ++c) scale_[c] = std::sqrt(unit_diag_[c] / diag_[c]);
  } else {
    double log_mean = 0;
    for (std::size_t c = 0; c < n; ++c) log_mean += std::log(diag_[c] / unit_diag_[c]);
    inverse_cbar_ = std::exp(-log_mean / static_cast<double>(n));
  }
}

double FftPcgSolver::smooth(const double *in, double *out)
{
  if (scaling_ == Scaling::Diagonal) return poisson_->apply_scaled(scale_.data(), in, out);
  return poisson_->apply(in, out, inverse_cbar_);
}

double FftPcgSolver::precondition(const double *r, double *z)
{
  if (!deflation_) return smooth(r, z);
  // Balancing form z = Q r + P^T M^-1 P r (P = I - A Q): symmetric positive definite for any
  // SPD M, so CG stays safe under round-off (the cheaper A-DEF2 form broke down on two-valued
  // fields at contrast 1e4, README).
  const std::size_t n = az_.size();
  double *q = qr_.data(), *t = az_.data(), *s = pr_.data();
  std::fill(qr_.begin(), qr_.end(), 0.0);
  deflation_->add_coarse_correction(r, q);
  apply_pressure_operator(*problem_, q, t);
  for (std::size_t c = 0; c < n; ++c) t[c] = r[c] - t[c];
  smooth(t, s);
  apply_pressure_operator(*problem_, s, t);
  for (std::size_t c = 0; c < n; ++c) {
    z[c] = q[c] + s[c];
    t[c] = -t[c];
  }
  deflation_->add_coarse_correction(t, z);
  return dot(r, z, n);
}

bool FftPcgSolver::correct_start(const double *r, double *x)
{
  if (!deflation_) return false;
  deflation_->add_coarse_correction(r, x);
  return true;
}

void MultigridPcgSolver::prepare(bool first_call)
{
  if (first_call) mg_ = std::make_unique<AggregationMultigrid>(*problem_, box_levels_, smoothing_);
  mg_->set_coefficients(*problem_);
}

double MultigridPcgSolver::precondition(const double *r, double *z)
{
  mg_->apply(r, z);
  return dot(r, z, diag_.size());
}

}    // namespace cfddem
