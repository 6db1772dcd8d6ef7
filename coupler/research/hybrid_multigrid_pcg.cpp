#include "solver_research.h"

#include "solver/pressure_internal.h"

#include <algorithm>
#include <cmath>

namespace cfddem {

namespace {

// Largest conductance of a face the operator uses (interior faces, Dirichlet boundary faces).
double largest_face_coefficient(const PressureProblem &p)
{
  const Grid &g = p.grid;
  const int n[3] = {g.nx(), g.ny(), g.nz()};
  double largest = 0;
  for (int a = 0; a < (g.is2d() ? 2 : 3); ++a) {
    const std::vector<double> &c = a == 0 ? p.cx : a == 1 ? p.cy : p.cz;
    int m[3] = {n[0], n[1], n[2]};
    ++m[a];
    const bool lo = p.bc[2 * a] == PressureBC::Dirichlet, hi = p.bc[2 * a + 1] == PressureBC::Dirichlet;
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const int f = a == 0 ? i : a == 1 ? j : k;
          if ((f == 0 && !lo) || (f == n[a] && !hi)) continue;
          largest = std::max(largest, c[i + static_cast<std::size_t>(m[0]) * (j + static_cast<std::size_t>(m[1]) * k)]);
        }
  }
  return largest;
}

}    // namespace

void HybridMultigridPcgSolver::prepare(bool first_call)
{
  MultigridPcgSolver::prepare(first_call);
  const std::size_t n = diag_.size();
  if (first_call) {
    if (uses_fft()) {
      poisson_ = std::make_unique<FftPoisson>(*problem_, FFTW_MEASURE, FftPoisson::Mode::Tridiagonal);
      unit_diag_.resize(n);
      solver_detail::unit_operator_diagonal(*problem_, unit_diag_.data());
    }
    t_.resize(n);
    u_.resize(n);
  }
  if (hybrid_ == Hybrid::FftConstant) {
    double log_mean = 0;
    for (std::size_t c = 0; c < n; ++c) log_mean += std::log(diag_[c] / unit_diag_[c]);
    fft_factor_ = std::exp(-log_mean / static_cast<double>(n));
  } else if (hybrid_ == Hybrid::FftBounded) {
    fft_factor_ = 1.0 / largest_face_coefficient(*problem_);
  }
}

double HybridMultigridPcgSolver::precondition(const double *r, double *z)
{
  const std::size_t n = diag_.size();
  mg_->apply(r, z);
  double *t = t_.data(), *u = u_.data();
  auto residual = [&]() {
    apply_pressure_operator(*problem_, z, t);
    for (std::size_t c = 0; c < n; ++c) t[c] = r[c] - t[c];
  };
  if (uses_fft()) {
    residual();
    poisson_->apply(t, u, fft_factor_);
    for (std::size_t c = 0; c < n; ++c) z[c] += u[c];
  }
  residual();
  mg_->apply(t, u);
  for (std::size_t c = 0; c < n; ++c) z[c] += u[c];
  return solver_detail::dot(r, z, n);
}

}    // namespace cfddem
