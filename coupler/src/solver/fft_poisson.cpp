#include "solver/fft_poisson.h"

#include "solver/pressure_kernels.h"

#include "cfddem/errors.h"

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

FftPoisson::FftPoisson(const PressureProblem &problem, unsigned planner_flags)
{
  const Grid &g = problem.grid;
  const int dims = g.is2d() ? 2 : 3;
  cells_ = g.cells();
  std::vector<double> eig[3];
  double normalisation = 1.0;
  for (int a = 0; a < dims; ++a) {
    const PressureBC lo = problem.bc[2 * a], hi = problem.bc[2 * a + 1];
    transform_kinds(lo, hi, forward_[a], inverse_[a]);
    eig[a].resize(g.n[a]);
    for (int k = 0; k < g.n[a]; ++k) eig[a][k] = solver_kernels::laplacian_eigenvalue(lo, hi, k, g.n[a], g.h(a));
    normalisation *= 2.0 * g.n[a];
  }
  if (dims == 2) eig[2].assign(1, 0.0);

  inverse_eigenvalues_.resize(cells_);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double lambda = eig[0][i] + eig[1][j] + eig[2][k];
        // Only the Neumann-Neumann constant mode has lambda == 0: it is the null space.
        inverse_eigenvalues_[g.index(i, j, k)] = lambda > 0 ? 1.0 / (lambda * normalisation) : 0.0;
      }

  buffer_ = fftw_alloc_real(cells_);
  CFDDEM_CHECK(buffer_ != nullptr, SolverError, "pressure solver fft: cannot allocate " << cells_ << " doubles");
  // FFTW is row-major: the slowest axis first, x (the contiguous one) last.
  int n[3];
  fftw_r2r_kind fk[3], ik[3];
  for (int a = 0; a < dims; ++a) {
    n[a] = g.n[dims - 1 - a];
    fk[a] = forward_[dims - 1 - a];
    ik[a] = inverse_[dims - 1 - a];
  }
  forward_plan_ = fftw_plan_r2r(dims, n, buffer_, buffer_, fk, planner_flags);
  inverse_plan_ = fftw_plan_r2r(dims, n, buffer_, buffer_, ik, planner_flags);
  CFDDEM_CHECK(forward_plan_ != nullptr && inverse_plan_ != nullptr, SolverError,
               "pressure solver fft: FFTW could not plan the r2r transforms");
}

FftPoisson::~FftPoisson()
{
  if (forward_plan_ != nullptr) fftw_destroy_plan(forward_plan_);
  if (inverse_plan_ != nullptr) fftw_destroy_plan(inverse_plan_);
  if (buffer_ != nullptr) fftw_free(buffer_);
}

void FftPoisson::apply(const double *r, double *z, double factor)
{
  double *buf = buffer_;
  const std::size_t n = cells_;
  for (std::size_t c = 0; c < n; ++c) buf[c] = r[c];
  fftw_execute(forward_plan_);
  const double *ie = inverse_eigenvalues_.data();
  for (std::size_t c = 0; c < n; ++c) buf[c] *= factor * ie[c];
  fftw_execute(inverse_plan_);
  for (std::size_t c = 0; c < n; ++c) z[c] = buf[c];
}

void FftPoisson::apply_scaled(const double *scale, const double *r, double *z)
{
  double *buf = buffer_;
  const std::size_t n = cells_;
  for (std::size_t c = 0; c < n; ++c) buf[c] = scale[c] * r[c];
  fftw_execute(forward_plan_);
  const double *ie = inverse_eigenvalues_.data();
  for (std::size_t c = 0; c < n; ++c) buf[c] *= ie[c];
  fftw_execute(inverse_plan_);
  for (std::size_t c = 0; c < n; ++c) z[c] = scale[c] * buf[c];
}

}    // namespace cfddem
