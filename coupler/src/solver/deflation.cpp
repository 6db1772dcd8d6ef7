#include "solver/deflation.h"

#include "solver/pressure_internal.h"
#include "solver/pressure_kernels.h"

#include "cfddem/errors.h"

#include <algorithm>

namespace cfddem {

BlockDeflation::BlockDeflation(const PressureProblem &problem, int block)
{
  CFDDEM_CHECK(block >= 1, ConfigError, "pressure solver: deflation_block must be >= 1 (0: off), got " << block);
  const Grid &g = problem.grid;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int bx = (nx + block - 1) / block, by = (ny + block - 1) / block, bz = (nz + block - 1) / block;
  block_of_cell_.resize(g.cells());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        block_of_cell_[g.index(i, j, k)] = i / block + bx * (j / block + by * (k / block));
  coarse_.assign(static_cast<std::size_t>(bx) * by * bz, 0.0);
  // With the null space, dropping the last block removes the constant from span(Z).
  unknowns_ = static_cast<int>(coarse_.size()) - (solver_detail::all_neumann(problem) ? 1 : 0);
  rhs_.resize(unknowns_);
  sol_.resize(unknowns_);
  matrix_.resize(unknowns_, unknowns_);
}

void BlockDeflation::set_coefficients(const PressureProblem &p)
{
  if (unknowns_ == 0) return;    // one block, all Neumann: span(Z) = null space, nothing to do
  const Grid &g = p.grid;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int dims = g.is2d() ? 2 : 3;
  const int n[3] = {nx, ny, nz};
  std::vector<double> diag(unknowns_, 0.0);
  triplets_.clear();
  auto add_diag = [&](int I, double w) {
    if (I < unknowns_) diag[I] += w;
  };
  // Couple blocks I and J through a face of weight w (only pairs in different blocks matter:
  // inside a block the face's contributions cancel in Z^T A Z).
  auto couple = [&](int I, int J, double w) {
    if (I == J) return;
    add_diag(I, w);
    add_diag(J, w);
    if (I < unknowns_ && J < unknowns_) {
      triplets_.emplace_back(I, J, -w);
      triplets_.emplace_back(J, I, -w);
    }
  };
  for (int a = 0; a < dims; ++a) {
    const double ih2 = 1.0 / (g.h(a) * g.h(a));
    const double flo = solver_kernels::boundary_face_factor(p.bc[2 * a]);
    const double fhi = solver_kernels::boundary_face_factor(p.bc[2 * a + 1]);
    const std::vector<double> &c = a == 0 ? p.cx : a == 1 ? p.cy : p.cz;
    int m[3] = {nx, ny, nz};
    m[a] += 1;    // faces along axis a
    const std::size_t stride = a == 0 ? 1 : a == 1 ? static_cast<std::size_t>(nx) : static_cast<std::size_t>(nx) * ny;
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const int idx[3] = {i, j, k};
          const int f = idx[a];
          const double w = c[i + static_cast<std::size_t>(m[0]) * (j + static_cast<std::size_t>(m[1]) * k)] * ih2;
          int lo[3] = {i, j, k};
          if (f == 0) {
            if (flo > 0) add_diag(block_of_cell_[g.index(i, j, k)], flo * w);
          } else if (f == n[a]) {
            lo[a] = f - 1;
            if (fhi > 0) add_diag(block_of_cell_[g.index(lo[0], lo[1], lo[2])], fhi * w);
          } else {
            lo[a] = f - 1;
            const std::size_t cl = g.index(lo[0], lo[1], lo[2]);
            couple(block_of_cell_[cl], block_of_cell_[cl + stride], w);
          }
        }
  }
  for (int I = 0; I < unknowns_; ++I) triplets_.emplace_back(I, I, diag[I]);
  matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
  // The pattern (block adjacency) does not depend on the coefficients: analyse it once.
  if (!analysed_) {
    ldlt_.analyzePattern(matrix_);
    analysed_ = true;
  }
  ldlt_.factorize(matrix_);
  CFDDEM_CHECK(ldlt_.info() == Eigen::Success, SolverError,
               "pressure solver fft: factorisation of the " << unknowns_ << "-block deflation operator failed");
}

void BlockDeflation::add_coarse_correction(const double *r, double *x)
{
  if (unknowns_ == 0) return;
  const std::size_t n = block_of_cell_.size();
  std::fill(coarse_.begin(), coarse_.end(), 0.0);
  for (std::size_t c = 0; c < n; ++c) coarse_[block_of_cell_[c]] += r[c];
  for (int I = 0; I < unknowns_; ++I) rhs_[I] = coarse_[I];
  sol_ = ldlt_.solve(rhs_);
  for (int I = 0; I < unknowns_; ++I) coarse_[I] = sol_[I];
  if (unknowns_ < static_cast<int>(coarse_.size())) coarse_.back() = 0.0;
  for (std::size_t c = 0; c < n; ++c) x[c] += coarse_[block_of_cell_[c]];
}

}    // namespace cfddem
