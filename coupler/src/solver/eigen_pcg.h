// Eigen's conjugate gradients on the assembled sparse matrix of the pressure operator, with
// a preconditioner of Eigen's: IncompleteCholesky for the shipped "eigen-ic" baseline,
// DiagonalPreconditioner for the benchmark's Jacobi baseline (coupler/research). The
// factorisation is redone whenever the coefficients change.
#ifndef CFDDEM_SOLVER_EIGEN_PCG_H
#define CFDDEM_SOLVER_EIGEN_PCG_H

#include "cfddem/pressure_solver.h"

#include "solver/pressure_internal.h"

#include "cfddem/errors.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cfddem {
namespace solver_detail {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Preconditioner: Eigen::IncompleteCholesky<double> ("eigen-ic") or
// Eigen::DiagonalPreconditioner<double> ("eigen-jacobi", benchmark baseline).
template <class Preconditioner> class EigenPcgSolver : public PressureSolver {
 public:
  EigenPcgSolver(const SolverOptions &options, std::string name) : options_(options), name_(std::move(name)) {}
  std::string name() const override { return name_; }

  void set_operator(const PressureProblem &problem) override
  {
    if (problem_.has_value())
      CFDDEM_CHECK(solver_detail::same_layout(*problem_, problem), ConfigError,
                   "pressure solver " << name_ << ": grid and boundary conditions are fixed by the first set_operator call");
    solver_detail::check_problem(problem);
    problem_ = problem;
    singular_ = solver_detail::all_neumann(problem);
    assemble();
    cg_.setTolerance(options_.tol);
    cg_.setMaxIterations(options_.maxiter);
    cg_.compute(matrix_);
    CFDDEM_CHECK(cg_.info() == Eigen::Success, SolverError,
                 "pressure solver " << name_ << ": preconditioner set-up (incomplete Cholesky or diagonal) failed");
  }

  SolveStats solve(const std::vector<double> &b, std::vector<double> &x) override
  {
    const auto start = std::chrono::steady_clock::now();
    CFDDEM_CHECK(problem_.has_value(), ConfigError, "pressure solver " << name_ << ": solve before set_operator");
    const std::size_t n = problem_->grid.cells();
    CFDDEM_CHECK(b.size() == n, ConfigError, "pressure solver " << name_ << ": b has " << b.size() << " values, grid has " << n << " cells");
    if (x.empty()) x.assign(n, 0.0);
    CFDDEM_CHECK(x.size() == n, ConfigError, "pressure solver " << name_ << ": x has " << x.size() << " values, grid has " << n << " cells");
    solver_detail::check_finite(name_.c_str(), "b", b.data(), n);
    solver_detail::check_finite(name_.c_str(), "initial x", x.data(), n);
    std::vector<double> rhs = b;
    if (singular_) {
      solver_detail::project_zero_mean(rhs);
      solver_detail::project_zero_mean(x);
    }
    SolveStats stats;
    const Eigen::Map<const Eigen::VectorXd> bv(rhs.data(), static_cast<Eigen::Index>(n));
    const double bnorm = bv.norm();
    if (bnorm == 0.0) {
      x.assign(n, 0.0);
      stats.converged = true;
      return stats;
    }
    Eigen::Map<Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(n));
    // Eigen stops on its recursive residual; the true one is checked and, if round-off let
    // it drift above tol, CG continues from the current iterate within the same budget.
    int iterations = 0;
    double residual = 0;
    for (int pass = 0; pass < 3; ++pass) {
      cg_.setMaxIterations(options_.maxiter - iterations);
      Eigen::VectorXd guess = xv;
      xv = cg_.solveWithGuess(bv, guess);
      iterations += static_cast<int>(cg_.iterations());
      residual = (bv - matrix_ * xv).norm() / bnorm;
      CFDDEM_CHECK(std::isfinite(residual), SolverError,
                   "pressure solver " << name_ << ": residual became " << residual << " after " << iterations << " iterations");
      if (residual <= options_.tol || iterations >= options_.maxiter) break;
    }
    if (singular_) solver_detail::project_zero_mean(x);
    stats.iterations = iterations;
    stats.residual = residual;
    stats.converged = residual <= options_.tol;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CFDDEM_CHECK(stats.converged, SolverError,
                 "pressure solver " << name_ << ": no convergence after " << iterations << " iterations, residual "
                                                                  << residual << " > tol " << options_.tol);
    return stats;
  }

 private:
  // Full symmetric storage (both triangles): the matrix-vector product in the residual
  // check and in CG then needs no symmetric-view tricks.
  void assemble()
  {
    const PressureProblem &p = *problem_;
    const Grid &g = p.grid;
    const int nx = g.nx(), ny = g.ny(), nz = g.nz();
    const auto n = static_cast<Eigen::Index>(g.cells());
    std::vector<double> diag(g.cells());
    solver_detail::operator_diagonal(p, diag.data());
    triplets_.clear();
    triplets_.reserve(g.cells() * (g.is2d() ? 5 : 7));
    auto couple = [&](std::size_t a, std::size_t b, double w) {
      triplets_.emplace_back(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b), -w);
      triplets_.emplace_back(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a), -w);
    };
    const double ihx2 = 1.0 / (g.h(0) * g.h(0)), ihy2 = 1.0 / (g.h(1) * g.h(1));
    const double ihz2 = g.is2d() ? 0.0 : 1.0 / (g.h(2) * g.h(2));
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = g.index(i, j, k);
          triplets_.emplace_back(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c), diag[c]);
          if (i > 0) couple(c, c - 1, p.cx[i + static_cast<std::size_t>(nx + 1) * (j + static_cast<std::size_t>(ny) * k)] * ihx2);
          if (j > 0) couple(c, c - nx, p.cy[i + static_cast<std::size_t>(nx) * (j + static_cast<std::size_t>(ny + 1) * k)] * ihy2);
          if (k > 0) couple(c, c - static_cast<std::size_t>(nx) * ny, p.cz[c] * ihz2);
        }
    matrix_.resize(n, n);
    matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
  }

  SolverOptions options_;
  std::string name_;
  std::optional<PressureProblem> problem_;
  bool singular_ = false;
  std::vector<Eigen::Triplet<double>> triplets_;
  SparseMatrix matrix_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

}    // namespace solver_detail
}    // namespace cfddem

#endif
