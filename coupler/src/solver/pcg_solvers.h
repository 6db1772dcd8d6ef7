// The matrix-free PCG pressure solvers ("fft", "jacobi") and the Eigen baseline ("eigen-ic").
#ifndef CFDDEM_SOLVER_PCG_SOLVERS_H
#define CFDDEM_SOLVER_PCG_SOLVERS_H

#include "cfddem/pressure_solver.h"

#include "solver/fft_poisson.h"

#include <memory>
#include <optional>
#include <vector>

namespace cfddem {

// Preconditioned conjugate gradients on A = -div(c grad .), matrix-free; the derived classes
// supply the preconditioner z = M^-1 r (symmetric positive definite).
class PcgPressureSolver : public PressureSolver {
 public:
  explicit PcgPressureSolver(const SolverOptions &options) : options_(options) {}
  void set_operator(const PressureProblem &problem) override;
  SolveStats solve(const std::vector<double> &b, std::vector<double> &x) override;

 protected:
  // Called by set_operator after the checks; diag_ holds diag(A).
  virtual void prepare(bool first_call) = 0;
  virtual void precondition(const double *r, double *z) = 0;

  SolverOptions options_;
  std::optional<PressureProblem> problem_;
  bool singular_ = false;    // all-Neumann: constant null space
  std::vector<double> diag_;

 private:
  std::vector<double> b_, r_, z_, p_, q_;
};

class JacobiPcgSolver : public PcgPressureSolver {
 public:
  using PcgPressureSolver::PcgPressureSolver;
  std::string name() const override { return "jacobi"; }

 protected:
  void prepare(bool first_call) override;
  void precondition(const double *r, double *z) override;

 private:
  std::vector<double> inverse_diag_;
};

// M^-1 = S L^-1 S with L the unit-coefficient Laplacian (FFT, same boundary conditions).
//   Scaling::Diagonal: S = (D / D_L)^-1/2, D = diag(A), D_L = diag(L): the symmetrically
//     scaled operator S A S has the diagonal of L, so L^-1 only has to absorb the
//     neighbour couplings (the default, fewest iterations at high contrast: see README).
//   Scaling::Constant: S = cbar^-1/2 with cbar the geometric mean of D / D_L, i.e. the
//     constant-coefficient Laplacian alone (kappa <= c_max / c_min).
// Both are exact (one iteration) for constant coefficients.
class FftPcgSolver : public PcgPressureSolver {
 public:
  enum class Scaling { Diagonal, Constant };
  explicit FftPcgSolver(const SolverOptions &options, Scaling scaling = Scaling::Diagonal,
                        unsigned planner_flags = FFTW_MEASURE)
      : PcgPressureSolver(options), scaling_(scaling), planner_flags_(planner_flags)
  {
  }
  std::string name() const override { return "fft"; }
  FftPoisson &poisson() { return *poisson_; }

 protected:
  void prepare(bool first_call) override;
  void precondition(const double *r, double *z) override;

 private:
  Scaling scaling_;
  unsigned planner_flags_;
  std::unique_ptr<FftPoisson> poisson_;
  std::vector<double> unit_diag_, scale_;
};

std::unique_ptr<PressureSolver> make_eigen_ic_solver(const SolverOptions &options);

}    // namespace cfddem

#endif
