#include "solver/fft_poisson.h"

#include "solver/pressure_internal.h"
#include "solver/pressure_kernels.h"

#include "cfddem/errors.h"

#include <cmath>
#include <type_traits>

namespace cfddem {

namespace {
void transform_kinds(PressureBC lo, PressureBC hi, fftw_r2r_kind &forward, fftw_r2r_kind &inverse)
{
  const bool dlo = lo == PressureBC::Dirichlet, dhi = hi == PressureBC::Dirichlet;
  if (!dlo && !dhi) {
    forward = FFTW_REDFT10;
    inverse = FFTW_REDFT01;
  } else if (dlo && dhi) {
    forward = FFTW_RODFT10;
    inverse = FFTW_RODFT01;
  } else if (dlo) {
    forward = inverse = FFTW_RODFT11;
  } else {
    forward = inverse = FFTW_REDFT11;
  }
}
}    // namespace

FftPoisson::FftPoisson(const PressureProblem &problem, unsigned planner_flags, Mode mode, Precision precision)
    : mode_(mode), precision_(precision)
{
  const Grid &g = problem.grid;
  const int dims = g.is2d() ? 2 : 3;
  cells_ = g.cells();
  singular_ = solver_detail::all_neumann(problem);
  transformed_ = mode == Mode::Transform ? dims : dims - 1;
  // Eigenvalues of the transformed axes; the last axis too in Transform mode.
  std::vector<double> eig[3];
  double normalisation = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (a >= transformed_) {
      eig[a].assign(g.n[a], 0.0);
      continue;
    }
    const PressureBC lo = problem.bc[2 * a], hi = problem.bc[2 * a + 1];
    transform_kinds(lo, hi, forward_[a], inverse_[a]);
    eig[a].resize(g.n[a]);
    for (int k = 0; k < g.n[a]; ++k) eig[a][k] = solver_kernels::laplacian_eigenvalue(lo, hi, k, g.n[a], g.h(a));
    normalisation *= 2.0 * g.n[a];
  }

  factors_.resize(cells_);
  if (mode == Mode::Transform) {
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const double lambda = eig[0][i] + eig[1][j] + eig[2][k];
          // Only the all-Neumann constant mode has lambda == 0: it is the null space.
          factors_[g.index(i, j, k)] = lambda > 0 ? 1.0 / (lambda * normalisation) : 0.0;
        }
  } else {
    // Last axis L: T = (1/h^2) tridiag(-1, 2, -1) with the boundary rows 1 (Neumann) or
    // 3 (Dirichlet at the face), all times N so the transforms' normalisation is absorbed.
    const int last = dims - 1;
    lines_ = g.n[last];
    plane_ = cells_ / lines_;
    const double ih2 = 1.0 / (g.h(last) * g.h(last));
    const double flo = solver_kernels::boundary_face_factor(problem.bc[2 * last]);
    const double fhi = solver_kernels::boundary_face_factor(problem.bc[2 * last + 1]);
    offdiag_ = -normalisation * ih2;
    for (std::size_t q = 0; q < plane_; ++q) {
      const int i = static_cast<int>(q % g.nx()), j = static_cast<int>(q / g.nx());
      const double lambda = eig[0][i] + (dims == 3 ? eig[1][j] : 0.0);
      double w_prev = 0;
      for (int m = 0; m < lines_; ++m) {
        const double lo = m > 0 ? 1.0 : flo, hi = m < lines_ - 1 ? 1.0 : fhi;
        double w = normalisation * (lambda + (lo + hi) * ih2);
        if (m > 0) w -= offdiag_ * offdiag_ / w_prev;
        w_prev = w;
        factors_[q + plane_ * m] = 1.0 / w;
      }
      // The all-Neumann constant mode: the last pivot is zero; pin that value instead.
      if (singular_ && q == 0) factors_[plane_ * (lines_ - 1)] = 0.0;
    }
  }

  // FFTW is row-major: the slowest transformed axis first, x (the contiguous one) last.
  int n[3];
  fftw_r2r_kind fk[3], ik[3];
  for (int a = 0; a < transformed_; ++a) {
    n[a] = g.n[transformed_ - 1 - a];
    fk[a] = forward_[transformed_ - 1 - a];
    ik[a] = inverse_[transformed_ - 1 - a];
  }
  const int howmany = mode == Mode::Transform ? 1 : lines_;
  const int dist = static_cast<int>(mode == Mode::Transform ? cells_ : plane_);
  if (precision == Precision::Double) {
    buffer_ = fftw_alloc_real(cells_);
    CFDDEM_CHECK(buffer_ != nullptr, SolverError, "pressure solver fft: cannot allocate " << cells_ << " doubles");
    forward_plan_ = fftw_plan_many_r2r(transformed_, n, howmany, buffer_, nullptr, 1, dist, buffer_, nullptr, 1, dist,
                                       fk, planner_flags);
    inverse_plan_ = fftw_plan_many_r2r(transformed_, n, howmany, buffer_, nullptr, 1, dist, buffer_, nullptr, 1, dist,
                                       ik, planner_flags);
    CFDDEM_CHECK(forward_plan_ != nullptr && inverse_plan_ != nullptr, SolverError,
                 "pressure solver fft: FFTW could not plan the r2r transforms");
  } else {
    single_factors_.assign(factors_.begin(), factors_.end());
    single_buffer_ = fftwf_alloc_real(cells_);
    CFDDEM_CHECK(single_buffer_ != nullptr, SolverError, "pressure solver fft: cannot allocate " << cells_ << " floats");
    single_forward_plan_ = fftwf_plan_many_r2r(transformed_, n, howmany, single_buffer_, nullptr, 1, dist,
                                               single_buffer_, nullptr, 1, dist, fk, planner_flags);
    single_inverse_plan_ = fftwf_plan_many_r2r(transformed_, n, howmany, single_buffer_, nullptr, 1, dist,
                                               single_buffer_, nullptr, 1, dist, ik, planner_flags);
    CFDDEM_CHECK(single_forward_plan_ != nullptr && single_inverse_plan_ != nullptr, SolverError,
                 "pressure solver fft: FFTW could not plan the single-precision r2r transforms");
  }
}

FftPoisson::~FftPoisson()
{
  if (forward_plan_ != nullptr) fftw_destroy_plan(forward_plan_);
  if (inverse_plan_ != nullptr) fftw_destroy_plan(inverse_plan_);
  if (buffer_ != nullptr) fftw_free(buffer_);
  if (single_forward_plan_ != nullptr) fftwf_destroy_plan(single_forward_plan_);
  if (single_inverse_plan_ != nullptr) fftwf_destroy_plan(single_inverse_plan_);
  if (single_buffer_ != nullptr) fftwf_free(single_buffer_);
}

template <class Real> void FftPoisson::solve_in_buffer(Real *buf, const Real *f, double factor)
{
  execute(forward_plan(buf));
  const Real scale = static_cast<Real>(factor);
  if (mode_ == Mode::Transform) {
    for (std::size_t c = 0; c < cells_; ++c) buf[c] *= scale * f[c];
  } else {
    const std::size_t P = plane_;
    const Real a = static_cast<Real>(offdiag_);
    // The constant mode of the q = 0 line (all-Neumann only): its mean, summed in double.
    auto remove_line_mean = [&]() {
      double mean = 0;
      for (int m = 0; m < lines_; ++m) mean += buf[P * m];
      const Real shift = static_cast<Real>(mean / lines_);
      for (int m = 0; m < lines_; ++m) buf[P * m] -= shift;
    };
    // Drop the constant mode of the right-hand side.
    if (singular_) remove_line_mean();
    // Thomas algorithm along the last axis for all modes at once (inner loop contiguous).
    for (std::size_t q = 0; q < P; ++q) buf[q] *= scale * f[q];
    for (int m = 1; m < lines_; ++m) {
      Real *g = buf + P * m;
      const Real *gp = g - P, *fm = f + P * m;
      for (std::size_t q = 0; q < P; ++q) g[q] = (scale * g[q] - a * gp[q]) * fm[q];
    }
    for (int m = lines_ - 2; m >= 0; --m) {
      Real *u = buf + P * m;
      const Real *un = u + P, *fm = f + P * m;
      for (std::size_t q = 0; q < P; ++q) u[q] -= a * fm[q] * un[q];
    }
    if (singular_) remove_line_mean();
  }
  execute(inverse_plan(buf));
}

template <class Real>
double FftPoisson::apply_impl(Real *buf, const Real *f, const double *scale, const double *r, double *z, double factor)
{
  using solver_detail::blocked_sum;
  const std::size_t n = cells_;
  // Double: the factor goes into the first sweep, as it always did. Single: the float stage
  // sees r scaled by a power of two to unit root-mean-square and the unit-coefficient L, so
  // neither a small residual late in CG nor an extreme coefficient unit under- or overflows
  // the float range; factor and that scaling are applied to the double output.
  double inner = factor, outer = 1.0;
  if (std::is_same<Real, float>::value) {
    const double rr = scale ? blocked_sum(n, [&](std::size_t c) { return (scale[c] * r[c]) * (scale[c] * r[c]); })
                            : blocked_sum(n, [&](std::size_t c) { return r[c] * r[c]; });
    const double rms = std::sqrt(rr / static_cast<double>(n));
    const double to_unit = rms > 0 && std::isfinite(rms) ? std::ldexp(1.0, -std::ilogb(rms)) : 1.0;
    inner = 1.0;
    outer = factor / to_unit;
    if (scale)
      for (std::size_t c = 0; c < n; ++c) buf[c] = static_cast<Real>(to_unit * scale[c] * r[c]);
    else
      for (std::size_t c = 0; c < n; ++c) buf[c] = static_cast<Real>(to_unit * r[c]);
  } else if (scale) {
    for (std::size_t c = 0; c < n; ++c) buf[c] = scale[c] * r[c];
  } else {
    for (std::size_t c = 0; c < n; ++c) buf[c] = r[c];
  }
  solve_in_buffer(buf, f, inner);
  if (scale)
    return blocked_sum(n, [&](std::size_t c) {
      z[c] = scale[c] * (outer * buf[c]);
      return r[c] * z[c];
    });
  if (outer == 1.0)
    return blocked_sum(n, [&](std::size_t c) {
      z[c] = buf[c];
      return r[c] * z[c];
    });
  return blocked_sum(n, [&](std::size_t c) {
    z[c] = outer * buf[c];
    return r[c] * z[c];
  });
}

double FftPoisson::apply(const double *r, double *z, double factor)
{
  return precision_ == Precision::Double ? apply_impl(buffer_, factors_.data(), nullptr, r, z, factor)
                                         : apply_impl(single_buffer_, single_factors_.data(), nullptr, r, z, factor);
}

double FftPoisson::apply_scaled(const double *scale, const double *r, double *z)
{
  return precision_ == Precision::Double ? apply_impl(buffer_, factors_.data(), scale, r, z, 1.0)
                                         : apply_impl(single_buffer_, single_factors_.data(), scale, r, z, 1.0);
}

}    // namespace cfddem
