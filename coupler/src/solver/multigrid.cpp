#include "solver/multigrid.h"

#include "solver/pressure_internal.h"

#include "cfddem/errors.h"

#include <algorithm>
#include <cmath>

namespace cfddem {

using solver_detail::dot;

namespace {

// A neighbour qualifies as a partner if its coupling is at least this fraction of the
// unknown's strongest one (Notay 2010 uses the same threshold).
constexpr double kStrong = 0.25;
// Stop coarsening when a double-pairwise pass keeps more than this fraction of the unknowns.
constexpr double kMinShrink = 0.75;

// Strength of the coupling w between unknowns with diagonals di, dj, scaled so that a
// low-conductance cell next to a high-conductance one (larger w to it than to its own kind)
// sees it as weak.
inline double scaled_strength(double w, double di, double dj) { return w / std::sqrt(di * dj); }

}    // namespace

AggregationMultigrid::AggregationMultigrid(const PressureProblem &problem, int box_levels, int smoothing)
    : box_levels_(box_levels), smoothing_(smoothing)
{
  CFDDEM_CHECK(smoothing >= 1, ConfigError, "pressure solver: multigrid smoothing sweeps must be >= 1, got " << smoothing);
  CFDDEM_CHECK(box_levels >= 0, ConfigError, "pressure solver: multigrid box levels must be >= 0, got " << box_levels);
  const Grid &g = problem.grid;
  three_d_ = !g.is2d();
  singular_ = solver_detail::all_neumann(problem);
}

void AggregationMultigrid::pair_up(const Level &L, std::vector<int> &agg, int &groups)
{
  agg.assign(L.n, -1);
  groups = 0;
  // For a fixed i, scaled_strength(w_ij, d_i, d_j) is proportional to w_ij / sqrt(d_j).
  const double *ld = L.at(L.d);
  inv_sqrt_d_.resize(L.n);
  for (int i = 0; i < L.n; ++i) inv_sqrt_d_[i] = 1.0 / std::sqrt(ld[i]);
  const double *isd = inv_sqrt_d_.data();
  const int *row = L.row.data(), *col = L.col.data();
  const double *w = L.w.data();
  for (int i = 0; i < L.n; ++i) {
    if (agg[i] >= 0) continue;
    double strongest = 0;
    for (int k = row[i]; k < row[i + 1]; ++k) strongest = std::max(strongest, w[k] * isd[col[k]]);
    // The first strongest qualifying neighbour (ties: the lowest position in the row).
    int best = -1;
    double best_s = kStrong * strongest;
    for (int k = row[i]; k < row[i + 1]; ++k) {
      const int j = col[k];
      const double s = w[k] * isd[j];
      if (agg[j] < 0 && (best < 0 ? s >= best_s : s > best_s)) {
        best = j;
        best_s = s;
      }
    }
    agg[i] = groups;
    if (best >= 0) agg[best] = groups;
    ++groups;
  }
}

void AggregationMultigrid::galerkin(const Level &F, const std::vector<int> &agg, int groups, Level &C)
{
  // Unknowns of each aggregate (counting sort), then one CSR row per aggregate.
  std::vector<int> &start = start_, &members = members_, &marker = marker_;
  start.assign(groups + 1, 0);
  members.resize(F.n);
  marker.assign(groups, -1);
  for (int i = 0; i < F.n; ++i) ++start[agg[i] + 1];
  for (int I = 0; I < groups; ++I) start[I + 1] += start[I];
  for (int i = 0; i < F.n; ++i) members[start[agg[i]]++] = i;
  for (int I = groups; I > 0; --I) start[I] = start[I - 1];
  start[0] = 0;
  const double *fd = F.at(F.d);
  C.stencil = false;
  C.pad = 0;
  C.n = groups;
  C.d.assign(groups, 0.0);
  C.row.assign(groups + 1, 0);
  C.col.clear();
  C.w.clear();
  C.col.reserve(F.col.size());
  C.w.reserve(F.col.size());
  for (int I = 0; I < groups; ++I) {
    const int row_start = static_cast<int>(C.col.size());
    for (int m = start[I]; m < start[I + 1]; ++m) {
      const int i = members[m];
      C.d[I] += fd[i];
      for (int k = F.row[i]; k < F.row[i + 1]; ++k) {
        const int J = agg[F.col[k]];
        if (J == I) {
          C.d[I] -= F.w[k];    // internal coupling: visited once from each side
        } else if (marker[J] < row_start) {
          marker[J] = static_cast<int>(C.col.size());
          C.col.push_back(J);
          C.w.push_back(F.w[k]);
        } else {
          C.w[marker[J]] += F.w[k];
        }
      }
    }
    C.row[I + 1] = static_cast<int>(C.col.size());
  }
}

// Next box level: cells grouped in 2 x 2 (x 2) boxes, a partial box at an odd end.
void AggregationMultigrid::boxes(Level &F, Level &C) const
{
  C.stencil = true;
  C.nx = (F.nx + 1) / 2;
  C.ny = (F.ny + 1) / 2;
  C.nz = (F.nz + 1) / 2;
  C.n = C.nx * C.ny * C.nz;
  C.pad = three_d_ ? static_cast<std::size_t>(C.nx) * C.ny : static_cast<std::size_t>(C.nx);
  for (auto *v : {&C.d, &C.wx, &C.wy, &C.wz}) v->assign(C.n + 2 * C.pad, 0.0);
  const double *fd = F.at(F.d), *fx = F.at(F.wx), *fy = F.at(F.wy), *fz = F.at(F.wz);
  double *cd = C.at(C.d), *cx = C.at(C.wx), *cy = C.at(C.wy), *cz = C.at(C.wz);
  std::vector<int> &agg = F.agg;
  agg.resize(F.n);
  const std::size_t fsy = F.nx, fsz = static_cast<std::size_t>(F.nx) * F.ny;
  for (int k = 0; k < F.nz; ++k)
    for (int j = 0; j < F.ny; ++j) {
      const std::size_t frow = fsy * j + fsz * k;
      const std::size_t crow = static_cast<std::size_t>(C.nx) * ((j >> 1) + static_cast<std::size_t>(C.ny) * (k >> 1));
      for (int i = 0; i < F.nx; ++i) {
        const std::size_t c = frow + i, I = crow + (i >> 1);
        agg[c] = static_cast<int>(I);
        cd[I] += fd[c];
        // A face inside a box cancels twice from the box's diagonal (P^T A P of 0/1 vectors);
        // a face between boxes becomes their coupling.
        if (i + 1 < F.nx) {
          if ((i & 1) == 0) cd[I] -= 2 * fx[c];
          else cx[I] += fx[c];
        }
        if (j + 1 < F.ny) {
          if ((j & 1) == 0) cd[I] -= 2 * fy[c];
          else cy[I] += fy[c];
        }
        if (three_d_ && k + 1 < F.nz) {
          if ((k & 1) == 0) cd[I] -= 2 * fz[c];
          else cz[I] += fz[c];
        }
      }
    }
}

// True if no 2 x 2 (x 2) box of the level contains a weak internal coupling, i.e. one below
// kStrong times the strongest coupling of either of its two unknowns: then every box lies
// within one coefficient region and boxes are as good as pairwise aggregates, only cheaper.
bool AggregationMultigrid::boxes_follow_coefficients(const Level &L) const
{
  const double *d = L.at(L.d);
  const double *w[3] = {L.at(L.wx), L.at(L.wy), L.at(L.wz)};
  const std::ptrdiff_t stride[3] = {1, L.nx, static_cast<std::ptrdiff_t>(L.nx) * L.ny};
  const int axes = three_d_ ? 3 : 2;
  std::vector<double> strongest(L.n, 0.0);
  for (int a = 0; a < axes; ++a)
    for (std::ptrdiff_t c = 0; c < L.n; ++c) {
      if (w[a][c] == 0.0) continue;    // no neighbour along a
      const double s = scaled_strength(w[a][c], d[c], d[c + stride[a]]);
      strongest[c] = std::max(strongest[c], s);
      strongest[c + stride[a]] = std::max(strongest[c + stride[a]], s);
    }
  const int n[3] = {L.nx, L.ny, L.nz};
  for (int k = 0; k < L.nz; ++k)
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const int idx[3] = {i, j, k};
        const std::ptrdiff_t c = i + stride[1] * j + stride[2] * k;
        for (int a = 0; a < axes; ++a) {
          if ((idx[a] & 1) || idx[a] + 1 >= n[a]) continue;    // not a face inside a box
          const std::ptrdiff_t nb = c + stride[a];
          const double s = scaled_strength(w[a][c], d[c], d[nb]);
          if (s < kStrong * std::max(strongest[c], strongest[nb])) return false;
        }
      }
  return true;
}

void AggregationMultigrid::stencil_to_csr(Level &L) const
{
  const double *wx = L.at(L.wx), *wy = L.at(L.wy), *wz = L.at(L.wz);
  const int nx = L.nx, ny = L.ny, nz = L.nz, sz = nx * ny;
  L.row.resize(L.n + 1);
  L.col.resize(static_cast<std::size_t>(L.n) * (three_d_ ? 6 : 4));
  L.w.resize(L.col.size());
  int *col = L.col.data();
  double *w = L.w.data();
  int nnz = 0;
  L.row[0] = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = i + nx * j + sz * k;
        auto add = [&](int nb, double v) {
          col[nnz] = nb;
          w[nnz++] = v;
        };
        if (three_d_ && k > 0) add(c - sz, wz[c - sz]);
        if (j > 0) add(c - nx, wy[c - nx]);
        if (i > 0) add(c - 1, wx[c - 1]);
        if (i + 1 < nx) add(c + 1, wx[c]);
        if (j + 1 < ny) add(c + nx, wy[c]);
        if (three_d_ && k + 1 < nz) add(c + sz, wz[c]);
        L.row[c + 1] = nnz;
      }
  L.col.resize(nnz);
  L.w.resize(nnz);
}

void AggregationMultigrid::set_coefficients(const PressureProblem &p)
{
  const Grid &g = p.grid;
  if (levels_.empty()) levels_.emplace_back();
  {
    Level &F = levels_[0];
    F.stencil = true;
    F.nx = g.nx();
    F.ny = g.ny();
    F.nz = g.nz();
    F.n = static_cast<int>(g.cells());
    // Stencil reach: one plane in 3D, one row in 2D.
    F.pad = three_d_ ? static_cast<std::size_t>(F.nx) * F.ny : static_cast<std::size_t>(F.nx);
    for (auto *v : {&F.d, &F.wx, &F.wy, &F.wz}) v->assign(F.n + 2 * F.pad, 0.0);
    double *d = F.at(F.d), *wx = F.at(F.wx), *wy = F.at(F.wy), *wz = F.at(F.wz);
    solver_detail::operator_diagonal(p, d);
    const int nx = F.nx, ny = F.ny, nz = F.nz;
    const double ihx = 1.0 / (g.h(0) * g.h(0)), ihy = 1.0 / (g.h(1) * g.h(1));
    const double ihz = three_d_ ? 1.0 / (g.h(2) * g.h(2)) : 0.0;
    const std::size_t sy = nx, sz = static_cast<std::size_t>(nx) * ny;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = g.index(i, j, k);
          wx[c] = i + 1 < nx ? p.cx[(i + 1) + (nx + 1) * (j + static_cast<std::size_t>(ny) * k)] * ihx : 0.0;
          wy[c] = j + 1 < ny ? p.cy[i + sy * ((j + 1) + static_cast<std::size_t>(ny + 1) * k)] * ihy : 0.0;
          wz[c] = k + 1 < nz ? p.cz[c + sz] * ihz : 0.0;
        }
  }
  // Box levels first, then double pairwise aggregation on the CSR form.
  std::size_t count = 1;
  while (levels_[count - 1].n > kCoarsest && static_cast<int>(count) <= box_levels_ &&
         boxes_follow_coefficients(levels_[count - 1])) {
    if (levels_.size() <= count) levels_.emplace_back();
    boxes(levels_[count - 1], levels_[count]);
    ++count;
  }
  if (levels_[count - 1].stencil && levels_[count - 1].n > kCoarsest) stencil_to_csr(levels_[count - 1]);
  std::vector<int> pairs;
  while (levels_[count - 1].n > kCoarsest) {
    Level &L = levels_[count - 1];
    const int passes = 2;
    // agg: the composition of the pairings so far; each pass pairs the groups of the last on
    // their Galerkin operator (scratch levels alternate).
    std::vector<int> &agg = L.agg;
    agg.resize(L.n);
    for (int i = 0; i < L.n; ++i) agg[i] = i;
    const Level *cur = &L;
    int groups = L.n;
    for (int pass = 0; pass < passes; ++pass) {
      pair_up(*cur, pairs, groups);
      for (int i = 0; i < L.n; ++i) agg[i] = pairs[agg[i]];
      if (pass + 1 < passes) {
        Level &next = scratch_[pass & 1];
        galerkin(*cur, pairs, groups, next);
        cur = &next;
      }
    }
    if (groups > kMinShrink * L.n) break;
    if (levels_.size() <= count) levels_.emplace_back();
    galerkin(levels_[count - 1], levels_[count - 1].agg, groups, levels_[count]);
    ++count;
  }
  levels_.resize(count);
  levels_.back().agg.clear();
  // The coarsest level is solved from its CSR form.
  if (levels_.back().stencil) stencil_to_csr(levels_.back());
  for (std::size_t l = 0; l < count; ++l) {
    Level &L = levels_[l];
    L.inv_d.assign(L.n + 2 * L.pad, 0.0);
    for (int i = 0; i < L.n; ++i) L.at(L.inv_d)[i] = 1.0 / L.at(L.d)[i];
    // Only the pads must be 0 (the cycle writes every unknown before reading it).
    for (auto *v : {&L.b, &L.x, &L.v, &L.q, &L.r2, &L.v2, &L.q2})
      if (v->size() != L.n + 2 * L.pad) v->assign(L.n + 2 * L.pad, 0.0);
  }

  // Coarsest level: sparse LDL^T; with the null space its last unknown is pinned to 0.
  const Level &C = levels_.back();
  const int m = C.n - (singular_ ? 1 : 0);
  coarse_unknowns_ = std::max(m, 0);
  coarse_rhs_.resize(coarse_unknowns_);
  coarse_sol_.resize(coarse_unknowns_);
  if (m <= 0) return;
  triplets_.clear();
  for (int i = 0; i < m; ++i) {
    triplets_.emplace_back(i, i, C.at(C.d)[i]);
    for (int k = C.row[i]; k < C.row[i + 1]; ++k)
      if (C.col[k] < m) triplets_.emplace_back(i, C.col[k], -C.w[k]);
  }
  coarse_matrix_.resize(m, m);
  coarse_matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
  coarse_ldlt_.compute(coarse_matrix_);    // the pattern follows the aggregates: analysed anew
  CFDDEM_CHECK(coarse_ldlt_.info() == Eigen::Success, SolverError,
               "pressure solver: factorisation of the " << m << "-unknown coarsest multigrid level failed");
}

template <bool ThreeD> void AggregationMultigrid::stencil_op(const Level &L, const double *x, double *y) const
{
  const double *d = L.at(L.d), *wx = L.at(L.wx), *wy = L.at(L.wy), *wz = L.at(L.wz);
  const std::ptrdiff_t sy = L.nx, sz = static_cast<std::ptrdiff_t>(L.nx) * L.ny;
  for (std::ptrdiff_t c = 0; c < L.n; ++c) {
    double v = d[c] * x[c] - wx[c] * x[c + 1] - wx[c - 1] * x[c - 1] - wy[c] * x[c + sy] - wy[c - sy] * x[c - sy];
    if (ThreeD) v -= wz[c] * x[c + sz] + wz[c - sz] * x[c - sz];
    y[c] = v;
  }
}

void AggregationMultigrid::op(int l, const double *x, double *y)
{
  const Level &L = levels_[l];
  if (L.stencil && three_d_) return stencil_op<true>(L, x, y);
  if (L.stencil) return stencil_op<false>(L, x, y);
  for (int i = 0; i < L.n; ++i) {
    double v = L.d[i] * x[i];
    for (int k = L.row[i]; k < L.row[i + 1]; ++k) v -= L.w[k] * x[L.col[k]];
    y[i] = v;
  }
}

void AggregationMultigrid::apply_level(int l, const double *x, double *y)
{
  Level &L = levels_[l];
  std::copy(x, x + L.n, L.at(L.v));
  op(l, L.at(L.v), L.at(L.q));
  std::copy(L.at(L.q), L.at(L.q) + L.n, y);
}

// One red-black Gauss-Seidel sweep on the level-0 stencil, colour `first` then the other.
// The two colour passes are pipelined over slabs (rows in 2D, planes in 3D): a cell's
// stencil reaches one slab each way, so the second colour on slab s-1 can follow the first
// colour on slab s, and the sweep reads the arrays once. from_zero: x starts at 0 (its values
// are not read; the pad is 0), so the first colour is just x = b / d.
template <bool ThreeD>
void AggregationMultigrid::stencil_sweep(const Level &S, const double *b, double *x, int first, bool from_zero) const
{
  const double *id = S.at(S.inv_d), *wx = S.at(S.wx), *wy = S.at(S.wy), *wz = S.at(S.wz);
  const std::ptrdiff_t sy = S.nx, sz = static_cast<std::ptrdiff_t>(S.nx) * S.ny;
  auto row = [&](int j, int k, int colour, bool zero) {
    const std::ptrdiff_t r = sy * j + sz * k;
    const std::ptrdiff_t c0 = r + ((j + k + colour) & 1);
    if (zero) {
      for (std::ptrdiff_t c = c0; c < r + sy; c += 2) x[c] = b[c] * id[c];
      return;
    }
    for (std::ptrdiff_t c = c0; c < r + sy; c += 2) {
      double s = b[c] + wx[c] * x[c + 1] + wx[c - 1] * x[c - 1] + wy[c] * x[c + sy] + wy[c - sy] * x[c - sy];
      if (ThreeD) s += wz[c] * x[c + sz] + wz[c - sz] * x[c - sz];
      x[c] = s * id[c];
    }
  };
  const int second = 1 - first;
  if (ThreeD) {
    auto plane = [&](int k, int colour, bool zero) {
      for (int j = 0; j < S.ny; ++j) row(j, k, colour, zero);
    };
    for (int k = 0; k <= S.nz; ++k) {
      if (k < S.nz) plane(k, first, from_zero);
      if (k > 0) plane(k - 1, second, false);
    }
  } else {
    for (int j = 0; j <= S.ny; ++j) {
      if (j < S.ny) row(j, 0, first, from_zero);
      if (j > 0) row(j - 1, 0, second, false);
    }
  }
}

// cb = P^T (b - A x) after a forward level-0 sweep: the black cells were updated last, from
// red neighbours that did not change after, so their residual is exactly 0 and only the red
// cells are visited.
template <bool ThreeD>
void AggregationMultigrid::stencil_restrict(const Level &S, const double *b, const double *x, double *cb) const
{
  const double *d = S.at(S.d), *wx = S.at(S.wx), *wy = S.at(S.wy), *wz = S.at(S.wz);
  const int *agg = S.agg.data();
  const std::ptrdiff_t sy = S.nx, sz = static_cast<std::ptrdiff_t>(S.nx) * S.ny;
  for (int k = 0; k < S.nz; ++k)
    for (int j = 0; j < S.ny; ++j) {
      const std::ptrdiff_t r = sy * j + sz * k;
      for (std::ptrdiff_t c = r + ((j + k) & 1); c < r + sy; c += 2) {
        double v = b[c] - d[c] * x[c] + wx[c] * x[c + 1] + wx[c - 1] * x[c - 1] + wy[c] * x[c + sy] +
                   wy[c - sy] * x[c - sy];
        if (ThreeD) v += wz[c] * x[c + sz] + wz[c - sz] * x[c - sz];
        cb[agg[c]] += v;
      }
    }
}

// Forward: red then black (level 0) or increasing index; backward: the reverse order, the
// adjoint of the forward sweep, which keeps the cycle symmetric.
void AggregationMultigrid::smooth(int l, const double *b, double *x, bool forward, bool from_zero)
{
  Level &L = levels_[l];
  for (int s = 0; s < smoothing_; ++s) {
    const bool zero = from_zero && s == 0;
    if (L.stencil) {
      if (three_d_) stencil_sweep<true>(L, b, x, forward ? 0 : 1, zero);
      else stencil_sweep<false>(L, b, x, forward ? 0 : 1, zero);
      continue;
    }
    if (zero) std::fill(x, x + L.n, 0.0);
    auto update = [&](int i) {
      double v = b[i];
      for (int k = L.row[i]; k < L.row[i + 1]; ++k) v += L.w[k] * x[L.col[k]];
      x[i] = v * L.inv_d[i];
    };
    if (forward)
      for (int i = 0; i < L.n; ++i) update(i);
    else
      for (int i = L.n - 1; i >= 0; --i) update(i);
  }
}

void AggregationMultigrid::restrict_residual(int l, const double *b, const double *x, double *cb)
{
  Level &L = levels_[l];
  std::fill(cb, cb + levels_[l + 1].n, 0.0);
  if (L.stencil) {
    if (three_d_) stencil_restrict<true>(L, b, x, cb);
    else stencil_restrict<false>(L, b, x, cb);
    return;
  }
  for (int i = 0; i < L.n; ++i) {
    double v = b[i] - L.d[i] * x[i];
    for (int k = L.row[i]; k < L.row[i + 1]; ++k) v += L.w[k] * x[L.col[k]];
    cb[L.agg[i]] += v;
  }
}

void AggregationMultigrid::apply(const double *r, double *z)
{
  // b is read only at its own cell, so the unpadded r serves as level 0's right-hand side.
  Level &F = levels_[0];
  double *x = F.at(F.x);
  cycle(0, r, x);
  std::copy(x, x + levels_[0].n, z);
}

void AggregationMultigrid::coarse_solve(const double *b, double *x)
{
  const int n = levels_.back().n, m = coarse_unknowns_;
  std::fill(x, x + n, 0.0);
  if (m == 0) return;
  for (int i = 0; i < m; ++i) coarse_rhs_[i] = b[i];
  coarse_sol_ = coarse_ldlt_.solve(coarse_rhs_);
  for (int i = 0; i < m; ++i) x[i] = coarse_sol_[i];
}

void AggregationMultigrid::cycle(int l, const double *b, double *x)
{
  if (l + 1 == levels()) {
    coarse_solve(b, x);
    return;
  }
  Level &L = levels_[l];
  smooth(l, b, x, true, true);
  Level &C = levels_[l + 1];
  double *cb = C.at(C.b);
  restrict_residual(l, b, x, cb);

  // Coarse problem A_C e = cb: exact on the coarsest level, else two flexible CG steps
  // preconditioned by the level's own cycle (the K-cycle).
  double *e = C.at(C.x);
  const int m = C.n;
  if (l + 2 == levels()) {
    coarse_solve(cb, e);
  } else {
    double *v = C.at(C.v), *q = C.at(C.q), *r2 = C.at(C.r2), *v2 = C.at(C.v2), *q2 = C.at(C.q2);
    cycle(l + 1, cb, v);
    op(l + 1, v, q);
    const double rho1 = dot(v, cb, m), alpha1 = dot(v, q, m);
    if (!(alpha1 > 0)) {
      std::fill(e, e + m, 0.0);
    } else {
      const double a1 = rho1 / alpha1;
      double rr = 0, bb = 0;
      for (int i = 0; i < m; ++i) {
        r2[i] = cb[i] - a1 * q[i];
        rr += r2[i] * r2[i];
        bb += cb[i] * cb[i];
      }
      // One step is enough when it already reduced the coarse residual well (Notay's test).
      if (rr <= 0.0625 * bb) {
        for (int i = 0; i < m; ++i) e[i] = a1 * v[i];
      } else {
        cycle(l + 1, r2, v2);
        op(l + 1, v2, q2);
        const double gamma = dot(v2, q, m), beta = dot(v2, q2, m), alpha2 = dot(v2, r2, m);
        const double rho2 = beta - gamma * gamma / alpha1;
        if (!(rho2 > 0)) {
          for (int i = 0; i < m; ++i) e[i] = a1 * v[i];
        } else {
          const double s1 = a1 - gamma * alpha2 / (alpha1 * rho2), s2 = alpha2 / rho2;
          for (int i = 0; i < m; ++i) e[i] = s1 * v[i] + s2 * v2[i];
        }
      }
    }
  }
  const int *agg = L.agg.data();
  for (int i = 0; i < L.n; ++i) x[i] += e[agg[i]];
  smooth(l, b, x, false, false);
}

}    // namespace cfddem
