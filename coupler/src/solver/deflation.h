// Coarse space of the deflated ("fft" with SolverOptions::deflation_block > 0) PCG: one
// piecewise-constant vector per block of B x B (x B in 3D) cells, Z the cells-by-blocks 0/1
// matrix, and the Galerkin coarse operator E = Z^T A Z, which for piecewise-constant vectors
// is again a 5/7-point matrix on the block grid: the faces between two blocks couple them
// with the sum of their weights c_f / h^2, Dirichlet box faces add 2 c_f / h^2 to the diagonal.
// E is assembled and factorised (sparse LDL^T, pattern analysed once) at every set_operator.
// With no Dirichlet face, sum of all block vectors = the null vector of A, so E is singular:
// the last block's vector is dropped (its coarse value fixed at 0), which leaves E SPD and
// still spans the same space modulo the constant.
//
// Used in the balancing (BNN) two-level preconditioner z = Q r + P^T M^-1 P r, Q = Z E^-1 Z^T,
// P = I - A Q, of Tang, Nabben, Vuik & Erlangga (2009; deflation after Tang & Vuik 2007):
// SPD for any SPD M, started from x0 = x + Q (b - A x). The cheaper A-DEF2 form
// z = M^-1 r + Q (r - A M^-1 r) broke down (r.z < 0) on two-valued fields at contrast 1e4.
#ifndef CFDDEM_SOLVER_DEFLATION_H
#define CFDDEM_SOLVER_DEFLATION_H

#include "cfddem/pressure_solver.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <vector>

namespace cfddem {

class BlockDeflation {
 public:
  // block: B >= 1 cells per block edge along every axis (clipped to the grid's extent).
  BlockDeflation(const PressureProblem &problem, int block);
  // Assemble E from the problem's (new) coefficients and factorise it.
  void set_coefficients(const PressureProblem &problem);
  // x += Q r  (Q = Z E^-1 Z^T); r and x hold grid.cells() values and may alias only if equal.
  void add_coarse_correction(const double *r, double *x);

  int blocks() const { return static_cast<int>(coarse_.size()); }
  // Size of the factorised system (blocks, or blocks - 1 with the null space).
  int unknowns() const { return unknowns_; }
  const Eigen::SparseMatrix<double> &coarse_operator() const { return matrix_; }

 private:
  std::vector<int> block_of_cell_;
  std::vector<double> coarse_;
  int unknowns_ = 0;
  bool analysed_ = false;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> matrix_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  Eigen::VectorXd rhs_, sol_;
};

}    // namespace cfddem

#endif
