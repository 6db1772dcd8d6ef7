#include "solver/multigrid.h"

#include "solver/pressure_internal.h"

#include "cfddem/errors.h"

#include <algorithm>
#include <cmath>

namespace cfddem {

using solver_detail::dot;

namespace {

void resize_padded(std::vector<double> &v, std::size_t n, std::size_t pad) { v.assign(n + 2 * pad, 0.0); }

}    // namespace

AggregationMultigrid::AggregationMultigrid(const PressureProblem &problem, int smoothing) : smoothing_(smoothing)
{
  CFDDEM_CHECK(smoothing >= 1, ConfigError, "pressure solver: multigrid smoothing sweeps must be >= 1, got " << smoothing);
  const Grid &g = problem.grid;
  three_d_ = !g.is2d();
  singular_ = solver_detail::all_neumann(problem);
  Level L;
  L.nx = g.nx();
  L.ny = g.ny();
  L.nz = g.nz();
  while (true) {
    L.n = static_cast<std::size_t>(L.nx) * L.ny * L.nz;
    // Stencil reach: one plane in 3D, one row in 2D (pad >= 1 for a single row).
    L.pad = three_d_ ? static_cast<std::size_t>(L.nx) * L.ny : static_cast<std::size_t>(L.nx);
    for (auto *v : {&L.d, &L.inv_d, &L.wx, &L.wy, &L.wz, &L.b, &L.x, &L.v, &L.w, &L.r2, &L.v2, &L.w2})
      resize_padded(*v, L.n, L.pad);
    levels_.push_back(L);
    if (L.n <= kCoarsest || (L.nx == 1 && L.ny == 1 && L.nz == 1)) break;
    L.nx = (L.nx + 1) / 2;
    L.ny = (L.ny + 1) / 2;
    L.nz = (L.nz + 1) / 2;
  }
}

void AggregationMultigrid::set_coefficients(const PressureProblem &p)
{
  const Grid &g = p.grid;
  Level &F = levels_[0];
  const int nx = F.nx, ny = F.ny, nz = F.nz;
  double *d = F.at(F.d), *wx = F.at(F.wx), *wy = F.at(F.wy), *wz = F.at(F.wz);
  solver_detail::operator_diagonal(p, d);
  const double ihx = 1.0 / (g.h(0) * g.h(0)), ihy = 1.0 / (g.h(1) * g.h(1));
  const double ihz = three_d_ ? 1.0 / (g.h(2) * g.h(2)) : 0.0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g.index(i, j, k);
        wx[c] = i + 1 < nx ? p.cx[(i + 1) + static_cast<std::size_t>(nx + 1) * (j + static_cast<std::size_t>(ny) * k)] * ihx : 0.0;
        wy[c] = j + 1 < ny ? p.cy[i + static_cast<std::size_t>(nx) * ((j + 1) + static_cast<std::size_t>(ny + 1) * k)] * ihy : 0.0;
        wz[c] = k + 1 < nz ? p.cz[c + static_cast<std::size_t>(nx) * ny] * ihz : 0.0;
      }
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) build_coarse(levels_[l], levels_[l + 1]);
  for (Level &L : levels_)
    for (std::size_t c = 0; c < L.n; ++c) L.at(L.inv_d)[c] = 1.0 / L.at(L.d)[c];

  // Coarsest level: dense Cholesky; with the null space its last unknown is pinned to 0.
  Level &C = levels_.back();
  const int m = static_cast<int>(C.n) - (singular_ ? 1 : 0);
  coarse_rhs_.resize(std::max(m, 0));
  if (m <= 0) return;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, m);
  const double *cd = C.at(C.d), *cwx = C.at(C.wx), *cwy = C.at(C.wy), *cwz = C.at(C.wz);
  const std::size_t sy = C.nx, sz = static_cast<std::size_t>(C.nx) * C.ny;
  auto couple = [&](std::size_t a, std::size_t b, double w) {
    if (w != 0.0 && static_cast<int>(a) < m && static_cast<int>(b) < m) M(a, b) = M(b, a) = -w;
  };
  for (std::size_t c = 0; c < C.n; ++c) {
    if (static_cast<int>(c) < m) M(c, c) = cd[c];
    if (c + 1 < C.n) couple(c, c + 1, cwx[c]);
    if (c + sy < C.n) couple(c, c + sy, cwy[c]);
    if (three_d_ && c + sz < C.n) couple(c, c + sz, cwz[c]);
  }
  coarse_llt_.compute(M);
  CFDDEM_CHECK(coarse_llt_.info() == Eigen::Success, SolverError,
               "pressure solver: Cholesky factorisation of the " << m << "-unknown coarsest multigrid level failed");
}

void AggregationMultigrid::build_coarse(const Level &F, Level &C) const
{
  const double *fd = F.d.data() + F.pad, *fx = F.wx.data() + F.pad, *fy = F.wy.data() + F.pad,
               *fz = F.wz.data() + F.pad;
  double *cd = C.d.data() + C.pad, *cx = C.wx.data() + C.pad, *cy = C.wy.data() + C.pad, *cz = C.wz.data() + C.pad;
  std::fill(cd, cd + C.n, 0.0);
  std::fill(cx, cx + C.n, 0.0);
  std::fill(cy, cy + C.n, 0.0);
  std::fill(cz, cz + C.n, 0.0);
  const std::size_t fsy = F.nx, fsz = static_cast<std::size_t>(F.nx) * F.ny;
  for (int k = 0; k < F.nz; ++k)
    for (int j = 0; j < F.ny; ++j) {
      const std::size_t frow = fsy * j + fsz * k;
      const std::size_t crow = static_cast<std::size_t>(C.nx) * ((j >> 1) + static_cast<std::size_t>(C.ny) * (k >> 1));
      for (int i = 0; i < F.nx; ++i) {
        const std::size_t c = frow + i, I = crow + (i >> 1);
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

template <bool ThreeD> void AggregationMultigrid::apply_impl(Level &L, const double *x, double *y)
{
  const double *d = L.at(L.d), *wx = L.at(L.wx), *wy = L.at(L.wy), *wz = L.at(L.wz);
  const std::ptrdiff_t sy = L.nx, sz = static_cast<std::ptrdiff_t>(L.nx) * L.ny;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(L.n);
  for (std::ptrdiff_t c = 0; c < n; ++c) {
    double v = d[c] * x[c] - wx[c] * x[c + 1] - wx[c - 1] * x[c - 1] - wy[c] * x[c + sy] - wy[c - sy] * x[c - sy];
    if (ThreeD) v -= wz[c] * x[c + sz] + wz[c - sz] * x[c - sz];
    y[c] = v;
  }
}

void AggregationMultigrid::op(Level &L, const double *x, double *y)
{
  if (three_d_) apply_impl<true>(L, x, y);
  else apply_impl<false>(L, x, y);
}

// One red-black Gauss-Seidel sweep, colour `first` then the other. The two colour passes are
// pipelined over slabs (rows in 2D, planes in 3D): a cell's stencil reaches one slab each
// way, so the second colour on slab s-1 can follow the first colour on slab s, and the sweep
// reads the arrays once. from_zero: x starts at 0 (its values are not read; the pad is 0), so
// the first colour is just x = b / d.
template <bool ThreeD>
void AggregationMultigrid::sweep(Level &L, const double *b, double *x, int first, bool from_zero)
{
  const double *id = L.at(L.inv_d), *wx = L.at(L.wx), *wy = L.at(L.wy), *wz = L.at(L.wz);
  const std::ptrdiff_t sy = L.nx, sz = static_cast<std::ptrdiff_t>(L.nx) * L.ny;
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
      for (int j = 0; j < L.ny; ++j) row(j, k, colour, zero);
    };
    for (int k = 0; k <= L.nz; ++k) {
      if (k < L.nz) plane(k, first, from_zero);
      if (k > 0) plane(k - 1, second, false);
    }
  } else {
    for (int j = 0; j <= L.ny; ++j) {
      if (j < L.ny) row(j, 0, first, from_zero);
      if (j > 0) row(j - 1, 0, second, false);
    }
  }
}

// Forward sweeps red then black, backward black then red: the backward pass is the adjoint of
// the forward one, which keeps the cycle symmetric.
void AggregationMultigrid::smooth_pass(Level &L, const double *b, double *x, bool forward, bool from_zero)
{
  for (int s = 0; s < smoothing_; ++s) {
    const bool zero = from_zero && s == 0;
    if (three_d_) sweep<true>(L, b, x, forward ? 0 : 1, zero);
    else sweep<false>(L, b, x, forward ? 0 : 1, zero);
  }
}

// cb = P^T (b - A x) after a forward sweep: the black cells were updated last, from red
// neighbours that did not change after, so their residual is exactly 0 and only the red
// cells are visited.
template <bool ThreeD>
void AggregationMultigrid::restrict_residual(Level &L, const double *b, const double *x, Level &C, double *cb)
{
  const double *d = L.at(L.d), *wx = L.at(L.wx), *wy = L.at(L.wy), *wz = L.at(L.wz);
  const std::ptrdiff_t sy = L.nx, sz = static_cast<std::ptrdiff_t>(L.nx) * L.ny;
  std::fill(cb, cb + C.n, 0.0);
  for (int k = 0; k < L.nz; ++k)
    for (int j = 0; j < L.ny; ++j) {
      const std::ptrdiff_t r = sy * j + sz * k;
      double *cr = cb + static_cast<std::ptrdiff_t>(C.nx) * ((j >> 1) + static_cast<std::ptrdiff_t>(C.ny) * (k >> 1));
      for (std::ptrdiff_t i = (j + k) & 1; i < sy; i += 2) {
        const std::ptrdiff_t c = r + i;
        double v = b[c] - d[c] * x[c] + wx[c] * x[c + 1] + wx[c - 1] * x[c - 1] + wy[c] * x[c + sy] +
                   wy[c - sy] * x[c - sy];
        if (ThreeD) v += wz[c] * x[c + sz] + wz[c - sz] * x[c - sz];
        cr[i >> 1] += v;
      }
    }
}

void AggregationMultigrid::apply_level(int l, const double *x, double *y)
{
  Level &L = levels_[l];
  std::copy(x, x + L.n, L.at(L.v));
  op(L, L.at(L.v), L.at(L.w));
  std::copy(L.at(L.w), L.at(L.w) + L.n, y);
}

void AggregationMultigrid::apply(const double *r, double *z)
{
  // b is read only at its own cell, so the unpadded r serves as level 0's right-hand side.
  Level &F = levels_[0];
  cycle(0, r, F.at(F.x));
  std::copy(F.at(F.x), F.at(F.x) + F.n, z);
}

void AggregationMultigrid::cycle(int l, const double *b, double *x)
{
  Level &L = levels_[l];
  const std::size_t n = L.n;
  if (l + 1 == levels()) {
    const int m = static_cast<int>(coarse_rhs_.size());
    std::fill(x, x + n, 0.0);
    if (m == 0) return;
    for (int c = 0; c < m; ++c) coarse_rhs_[c] = b[c];
    coarse_rhs_ = coarse_llt_.solve(coarse_rhs_);
    for (int c = 0; c < m; ++c) x[c] = coarse_rhs_[c];
    return;
  }
  smooth_pass(L, b, x, true, true);
  Level &C = levels_[l + 1];
  double *cb = C.at(C.b);
  if (three_d_) restrict_residual<true>(L, b, x, C, cb);
  else restrict_residual<false>(L, b, x, C, cb);
  const std::size_t fsy = L.nx, fsz = static_cast<std::size_t>(L.nx) * L.ny;

  // Coarse problem A_C e = cb: exact on the coarsest level, else two flexible CG steps
  // preconditioned by the level's own cycle (the K-cycle).
  double *e = C.at(C.x);
  if (l + 2 == levels()) {
    cycle(l + 1, cb, e);
  } else {
    const std::size_t m = C.n;
    double *v = C.at(C.v), *w = C.at(C.w), *r2 = C.at(C.r2), *v2 = C.at(C.v2), *w2 = C.at(C.w2);
    cycle(l + 1, cb, v);
    op(C, v, w);
    const double rho1 = dot(v, cb, m), alpha1 = dot(v, w, m);
    if (!(alpha1 > 0)) {
      std::fill(e, e + m, 0.0);
    } else {
      const double a1 = rho1 / alpha1;
      double rr = 0, bb = 0;
      for (std::size_t c = 0; c < m; ++c) {
        r2[c] = cb[c] - a1 * w[c];
        rr += r2[c] * r2[c];
        bb += cb[c] * cb[c];
      }
      // One step is enough when it already reduced the coarse residual well (Notay's test).
      if (rr <= 0.0625 * bb) {
        for (std::size_t c = 0; c < m; ++c) e[c] = a1 * v[c];
      } else {
        cycle(l + 1, r2, v2);
        op(C, v2, w2);
        const double gamma = dot(v2, w, m), beta = dot(v2, w2, m), alpha2 = dot(v2, r2, m);
        const double rho2 = beta - gamma * gamma / alpha1;
        if (!(rho2 > 0)) {
          for (std::size_t c = 0; c < m; ++c) e[c] = a1 * v[c];
        } else {
          const double s1 = a1 - gamma * alpha2 / (alpha1 * rho2), s2 = alpha2 / rho2;
          for (std::size_t c = 0; c < m; ++c) e[c] = s1 * v[c] + s2 * v2[c];
        }
      }
    }
  }
  for (int k = 0; k < L.nz; ++k)
    for (int j = 0; j < L.ny; ++j) {
      double *xr = x + fsy * j + fsz * k;
      const double *er = e + static_cast<std::size_t>(C.nx) * ((j >> 1) + static_cast<std::size_t>(C.ny) * (k >> 1));
      for (int i = 0; i < L.nx; ++i) xr[i] += er[i >> 1];
    }
  smooth_pass(L, b, x, false, false);
}

}    // namespace cfddem
