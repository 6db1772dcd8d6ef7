// Fast Poisson solver for the unit-coefficient operator L = -laplacian on the cell-centred
// grid, with the problem's Neumann/Dirichlet face conditions, by FFTW real-to-real transforms.
// Per axis, the pair of face conditions picks the transform whose basis functions are the
// eigenvectors of the 1D discrete operator (see laplacian_eigenvalue in pressure_kernels.h):
//   Neumann-Neumann      REDFT10 forward, REDFT01 inverse (DCT-II / DCT-III)
//   Dirichlet-Dirichlet  RODFT10 forward, RODFT01 inverse (DST-II / DST-III)
//   Dirichlet lo, Neumann hi  RODFT11 both ways (DST-IV)
//   Neumann lo, Dirichlet hi  REDFT11 both ways (DCT-IV)
// Each pair multiplies by 2n per axis; the normalisation is folded into the stored inverse
// eigenvalues. With no Dirichlet face the k = 0 mode (the constant) is set to zero.
#ifndef CFDDEM_SOLVER_FFT_POISSON_H
#define CFDDEM_SOLVER_FFT_POISSON_H

#include "cfddem/pressure_solver.h"

#include <fftw3.h>

#include <vector>

namespace cfddem {

class FftPoisson {
 public:
  // planner_flags: FFTW_MEASURE (default; plans once per grid, the fast choice for many solves)
  // or FFTW_ESTIMATE (instant plans, for one-off use).
  explicit FftPoisson(const PressureProblem &problem, unsigned planner_flags = FFTW_MEASURE);
  ~FftPoisson();
  FftPoisson(const FftPoisson &) = delete;
  FftPoisson &operator=(const FftPoisson &) = delete;

  // z = factor L^-1 r. r and z may alias.
  void apply(const double *r, double *z, double factor = 1.0);
  // z = S L^-1 S r with S = diag(scale). r and z may alias.
  void apply_scaled(const double *scale, const double *r, double *z);

  // The r2r kinds used along axis a (forward, inverse).
  fftw_r2r_kind forward_kind(int axis) const { return forward_[axis]; }
  fftw_r2r_kind inverse_kind(int axis) const { return inverse_[axis]; }

 private:
  std::size_t cells_ = 0;
  double *buffer_ = nullptr;        // fftw_malloc'd, aligned for SIMD transforms
  fftw_plan forward_plan_ = nullptr, inverse_plan_ = nullptr;
  std::vector<double> inverse_eigenvalues_;    // 1/(lambda N) per mode, 0 for the null mode
  fftw_r2r_kind forward_[3]{}, inverse_[3]{};
};

}    // namespace cfddem

#endif
