// Coefficient-following coarse levels for the pressure PCG: aggregation multigrid.
//
// Level 0 is the pressure operator A. Level l+1 aggregates the cells of level l in boxes of
// 2 x 2 (x 2 in 3D; 1 along an axis of one cell, a partial box at an odd end) and takes the
// Galerkin operator A_{l+1} = P^T A_l P with P the piecewise-constant (0/1) prolongation.
// For a 5/7-point operator that is again a 5/7-point operator on the box grid: the faces
// between two boxes couple them with the sum of their weights, and a box's diagonal is the sum
// of its cells' diagonals minus twice its internal weights (Dirichlet terms carry over). The
// coarse operators therefore follow the coefficients exactly (a box over a jump sees the
// harmonic-like series/parallel sum of its faces), with no interpolation across jumps.
// Coarsening stops at kCoarsest unknowns; that level is solved exactly (dense Cholesky,
// factorised at every set_coefficients). With no Dirichlet face every level has the constant
// null space; the coarsest solve then pins its last unknown (a consistent right-hand side,
// which P^T of a zero-sum residual is, keeps that exact).
//
// One preconditioner application is a K-cycle (Notay & Vassilevski 2008): on level l,
// red-black Gauss-Seidel pre-smoothing, restriction of the residual, on level l+1 two steps
// of flexible CG preconditioned by the cycle of level l+1 (exact solve on the coarsest),
// prolongation, and post-smoothing in the reverse colour order. Piecewise-constant
// aggregation alone gives a V-cycle whose rate degrades with the number of levels; the inner
// Krylov steps restore a level-independent rate at the price of a nonlinear preconditioner,
// so the outer iteration must be flexible CG.
#ifndef CFDDEM_SOLVER_MULTIGRID_H
#define CFDDEM_SOLVER_MULTIGRID_H

#include "cfddem/pressure_solver.h"

#include <Eigen/Dense>

#include <array>
#include <vector>

namespace cfddem {

class AggregationMultigrid {
 public:
  static constexpr std::size_t kCoarsest = 64;

  // Builds the level grids (sizes only). smoothing: red-black sweeps before and after the
  // coarse correction on every level (>= 1).
  AggregationMultigrid(const PressureProblem &problem, int smoothing = 1);
  // Galerkin operators of all levels from the problem's (new) coefficients.
  void set_coefficients(const PressureProblem &problem);
  // z = B r, one cycle from z = 0 (r, z: grid.cells() values, must not alias).
  void apply(const double *r, double *z);

  int levels() const { return static_cast<int>(levels_.size()); }
  std::size_t level_cells(int l) const { return levels_[l].n; }
  // y = A_l x on level l (unpadded arrays of level_cells(l) values); for tests.
  void apply_level(int l, const double *x, double *y);

 private:
  // Level operator: (A x)_c = d_c x_c - sum over neighbours nb of w(c, nb) x_nb, with
  // wx[c] the weight between c and c+1 (0 on the last column), wy[c] between c and c+nx,
  // wz[c] between c and c+nx*ny. Every array carries pad zeros before and after the cells,
  // so the stencils read neighbours without branches.
  struct Level {
    int nx = 1, ny = 1, nz = 1;
    std::size_t n = 0, pad = 0;
    std::vector<double> d, inv_d, wx, wy, wz;
    // work vectors (padded like the weights)
    std::vector<double> b, x, v, w, r2, v2, w2;
    double *at(std::vector<double> &v) { return v.data() + pad; }
  };

  void build_coarse(const Level &f, Level &c) const;
  void cycle(int l, const double *b, double *x);
  template <bool ThreeD> void apply_impl(Level &L, const double *x, double *y);
  template <bool ThreeD> void sweep(Level &L, const double *b, double *x, int first, bool from_zero);
  template <bool ThreeD> void restrict_residual(Level &L, const double *b, const double *x, Level &C, double *cb);
  void op(Level &L, const double *x, double *y);
  void smooth_pass(Level &L, const double *b, double *x, bool forward, bool from_zero);

  bool three_d_ = false;
  bool singular_ = false;
  int smoothing_ = 1;
  std::vector<Level> levels_;
  Eigen::LLT<Eigen::MatrixXd> coarse_llt_;
  Eigen::VectorXd coarse_rhs_;
};

}    // namespace cfddem

#endif
