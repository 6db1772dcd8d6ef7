// Coefficient-following coarse levels for the pressure PCG: aggregation multigrid.
//
// Level 0 is the pressure operator A (5/7-point stencil). Level l+1 groups the unknowns of
// level l into aggregates and takes the Galerkin operator A_{l+1} = P^T A_l P with P the
// piecewise-constant (0/1) prolongation: a coarse entry is the sum of the fine entries
// between two aggregates, a coarse diagonal the sum of its unknowns' diagonals minus twice
// the internal couplings (Dirichlet terms carry over), so the coarse operators follow the
// coefficients exactly and nothing is interpolated across a jump.
// Aggregates come from the coefficients (double pairwise matching, after Notay 2010): each
// unknown is paired with its unaggregated neighbour of strongest coupling (at least a
// quarter of its strongest one), and the pairs are paired again on their Galerkin operator,
// giving aggregates of up to 4 unknowns. A high-conductance island is thus never glued to
// its neighbour through a low-conductance channel, which fixed aggregates (2 x 2 boxes) do
// whenever the coefficient jumps do not fall on box edges (measured: README).
// Coarsening stops at kCoarsest unknowns (or when a level no longer shrinks by 1/4); that
// level is solved exactly (sparse LDL^T, factorised at every set_coefficients). With no
// Dirichlet face every level has the constant null space; the coarsest solve then pins its
// last unknown (a consistent right-hand side, which P^T of a zero-sum residual is, keeps
// that exact).
//
// One preconditioner application is a K-cycle (Notay & Vassilevski 2008): on level l,
// Gauss-Seidel pre-smoothing (red-black on the level-0 stencil, lexicographic on the
// coarse levels), restriction of the residual, on level l+1 two steps of flexible CG
// preconditioned by the cycle of level l+1 (exact solve on the coarsest), prolongation, and
// post-smoothing in the reverse order. Piecewise-constant aggregation alone gives a V-cycle
// whose rate degrades with the number of levels; the inner Krylov steps restore a
// level-independent rate at the price of a nonlinear preconditioner, so the outer iteration
// must be flexible CG.
#ifndef CFDDEM_SOLVER_MULTIGRID_H
#define CFDDEM_SOLVER_MULTIGRID_H

#include "cfddem/pressure_solver.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <vector>

namespace cfddem {

class AggregationMultigrid {
 public:
  static constexpr int kCoarsest = 200;
  static constexpr int kAllBoxLevels = 1 << 20;

  // box_levels: coarsenings by fixed 2 x 2 (x 2) boxes before the coefficient-following
  // pairwise ones (README: boxes are cheaper, pairs follow jumps that miss box edges);
  // smoothing: Gauss-Seidel sweeps before and after the coarse correction on every level.
  AggregationMultigrid(const PressureProblem &problem, int box_levels = kAllBoxLevels, int smoothing = 1);
  // Aggregates and Galerkin operators of all levels from the problem's (new) coefficients.
  void set_coefficients(const PressureProblem &problem);
  // z = B r, one cycle from z = 0 (r, z: grid.cells() values, must not alias).
  void apply(const double *r, double *z);

  int levels() const { return static_cast<int>(levels_.size()); }
  int level_unknowns(int l) const { return levels_[l].n; }
  // y = A_l x on level l (level_unknowns(l) values; level 0 is A itself); for tests.
  void apply_level(int l, const double *x, double *y);
  // Aggregate (unknown of level l+1) of each unknown of level l.
  const std::vector<int> &aggregates(int l) const { return levels_[l].agg; }

 private:
  // Operator of a level: (A x)_i = d_i x_i - sum_j w_ij x_j, w_ij > 0. Box levels keep the
  // stencil form (wx[c]: weight between c and c+1, 0 on the last column; wy to c+nx, wz to
  // c+nx*ny) and carry pad zeros before and after their arrays, so the stencils read
  // neighbours without branches; the other levels are CSR (off-diagonal part), pad 0.
  struct Level {
    bool stencil = false;
    int n = 0, nx = 1, ny = 1, nz = 1;
    std::size_t pad = 0;
    std::vector<double> d, inv_d, wx, wy, wz;
    std::vector<int> row, col;
    std::vector<double> w;
    std::vector<int> agg;    // aggregate on the next level, or empty on the coarsest
    std::vector<double> b, x, v, q, r2, v2, q2;
    double *at(std::vector<double> &a) { return a.data() + pad; }
    const double *at(const std::vector<double> &a) const { return a.data() + pad; }
  };

  bool boxes_follow_coefficients(const Level &L) const;
  void boxes(Level &F, Level &C) const;
  void stencil_to_csr(Level &L) const;
  void pair_up(const Level &L, std::vector<int> &agg, int &groups);
  void galerkin(const Level &F, const std::vector<int> &agg, int groups, Level &C);
  void cycle(int l, const double *b, double *x);
  void coarse_solve(const double *b, double *x);
  void op(int l, const double *x, double *y);
  template <bool ThreeD> void stencil_op(const Level &L, const double *x, double *y) const;
  template <bool ThreeD> void stencil_sweep(const Level &L, const double *b, double *x, int first, bool from_zero) const;
  template <bool ThreeD> void stencil_restrict(const Level &L, const double *b, const double *x, double *cb) const;
  void smooth(int l, const double *b, double *x, bool forward, bool from_zero);
  void restrict_residual(int l, const double *b, const double *x, double *cb);

  bool three_d_ = false;
  bool singular_ = false;
  int box_levels_ = 2;
  int smoothing_ = 1;
  std::vector<Level> levels_;
  Level scratch_[2];
  std::vector<double> inv_sqrt_d_;
  std::vector<int> start_, members_, marker_;    // galerkin's scratch
  int coarse_unknowns_ = 0;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> coarse_matrix_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> coarse_ldlt_;
  Eigen::VectorXd coarse_rhs_, coarse_sol_;
};

}    // namespace cfddem

#endif
