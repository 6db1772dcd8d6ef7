// Pressure-solver variants that only the solver benchmark (tools/bench/bench_solver) and the
// solver tests use: comparisons kept so that the measurements in coupler/src/solver/README.md
// can be repeated. Not part of the shipped library (static library cfddem_coupler_research,
// never installed); users reach the solvers of cfddem/pressure_solver.h.
#ifndef CFDDEM_RESEARCH_SOLVER_RESEARCH_H
#define CFDDEM_RESEARCH_SOLVER_RESEARCH_H

#include "solver/pcg_solvers.h"

#include <memory>
#include <vector>

namespace cfddem {

// The reciprocal sandwich: M^-1 = L^-1 A(1/c) L^-1, A(1/c) the operator with the reciprocal
// face coefficients (same boundary conditions), L the unit-coefficient Laplacian. Exact for
// constant c (A(1/c) = L/c); 2.2-2.9x fewer iterations than fft's constant scaling, iterations
// growing slowly with the grid, but two FFT solves and a stencil per application: about as fast
// at 512^2 (solver README, "The reciprocal sandwich"). With options.deflation_block > 0 the
// sandwich is the smoother of the balancing form, as fft's scaling is.
class ReciprocalFftPcgSolver : public FftPcgSolver {
 public:
  explicit ReciprocalFftPcgSolver(const SolverOptions &options, unsigned planner_flags = FFTW_MEASURE)
      : FftPcgSolver(options, Scaling::Constant, planner_flags)
  {
  }

 protected:
  void prepare(bool first_call) override;
  double smooth(const double *in, double *out) override;

 private:
  PressureProblem reciprocal_;    // the problem with the face coefficients 1/c
  std::vector<double> sandwich_in_, sandwich_mid_;    // L^-1 r, A(1/c) L^-1 r
};

// Multigrid with a second correction (solver README, "FFT with a coefficient-following coarse
// correction"): z = B r, z += H (r - A z), z += B (r - A z), B one K-cycle, with
//   Hybrid::FftConstant  H = (cbar L)^-1, fft's scaling: over-corrects the high-conductance
//                        regions by up to c_max / cbar
//   Hybrid::FftBounded   H = (c_max L)^-1, c_max the largest conductance of a used face: since
//                        A <= c_max L, the step never increases the A-norm of the error
//   Hybrid::SecondCycle  H = 0: two cycles per application, what FftBounded is measured against
// (L: the unit-coefficient Laplacian inverted by FftPoisson).
class HybridMultigridPcgSolver : public MultigridPcgSolver {
 public:
  enum class Hybrid { FftConstant, FftBounded, SecondCycle };
  HybridMultigridPcgSolver(const SolverOptions &options, int box_levels, int smoothing, Hybrid hybrid)
      : MultigridPcgSolver(options, box_levels, smoothing), hybrid_(hybrid)
  {
  }

 protected:
  void prepare(bool first_call) override;
  double precondition(const double *r, double *z) override;

 private:
  bool uses_fft() const { return hybrid_ != Hybrid::SecondCycle; }

  Hybrid hybrid_;
  std::unique_ptr<FftPoisson> poisson_;
  double fft_factor_ = 1;
  std::vector<double> unit_diag_, t_, u_;
};

// Eigen::ConjugateGradient with its DiagonalPreconditioner on the assembled matrix: the
// Jacobi baseline of the solver benchmark.
std::unique_ptr<PressureSolver> make_eigen_jacobi_solver(const SolverOptions &options);

}    // namespace cfddem

#endif
