// The discrete operator A = -div(c grad .) of the pressure equation and its diagonal.
#include "solver/pressure_internal.h"
#include "solver/pressure_kernels.h"

#include "cfddem/errors.h"
#include "cfddem/fast_math.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>

namespace cfddem {

using solver_kernels::boundary_face_factor;
using solver_kernels::face_term;

namespace {

// Per-face factors (k_in, k_bd) of face_term for the low and high face of a cell along one
// axis, given whether the neighbour exists.
struct AxisFactors {
  double ih2 = 0, flo = 0, fhi = 0;    // 1/h^2 (1/m^2); boundary factors of the two box faces
  double k_in(bool has_nb) const { return has_nb ? ih2 : 0.0; }
  double k_lo(bool has_nb) const { return has_nb ? 0.0 : flo * ih2; }
  double k_hi(bool has_nb) const { return has_nb ? 0.0 : fhi * ih2; }
};

struct Geometry {
  int nx, ny, nz;
  AxisFactors ax[3];
};

Geometry geometry(const PressureProblem &p)
{
  const Grid &g = p.grid;
  Geometry r{g.nx(), g.ny(), g.nz(), {}};
  for (int a = 0; a < (g.is2d() ? 2 : 3); ++a) {
    r.ax[a].ih2 = 1.0 / (g.h(a) * g.h(a));
    r.ax[a].flo = boundary_face_factor(p.bc[2 * a]);
    r.ax[a].fhi = boundary_face_factor(p.bc[2 * a + 1]);
  }
  return r;
}

// Updates rows of the operator's input in place before the stencil reads them (the PCG's
// direction update, fused into the product): update(first, count) for rows of nx cells.
struct NoUpdate {
  static constexpr bool active = false;
  void operator()(std::size_t, std::size_t) const {}
};

// y = A x on all cells, x first updated in place by update (writing through its own
// pointer to x); returns x.y if Dot (the PCG's p.Ap comes with the product). Compiled for
// AVX2 and the baseline (fast_math.h: the same IEEE operations, so the same bits).
template <bool Dot, bool ThreeD, class RowUpdate>
CFDDEM_VECTOR_CLONES double apply_impl(const PressureProblem &p, const double *x, double *y, RowUpdate &&update)
{
  const Geometry g = geometry(p);
  const AxisFactors &X = g.ax[0], &Y = g.ax[1], &Z = g.ax[2];
  const std::size_t nx = g.nx, plane = nx * g.ny;
  // The update runs this many rows ahead of the stencil, which reads the rows beside it (in
  // 3D also the planes): every row is updated once, before its first read, and is still in
  // cache when the stencil reads it.
  const std::size_t rows = static_cast<std::size_t>(g.ny) * g.nz, lead = ThreeD ? g.ny : 1;
  std::size_t updated = 0;
  double dot = 0;
  for (int k = 0; k < g.nz; ++k) {
    const bool hb = k > 0, ht = k < g.nz - 1;
    for (int j = 0; j < g.ny; ++j) {
      const bool hs = j > 0, hn = j < g.ny - 1;
      const std::size_t row = nx * (j + static_cast<std::size_t>(g.ny) * k);
      if constexpr (std::decay_t<RowUpdate>::active) {
        const std::size_t through = std::min(row / nx + lead, rows - 1) + 1;
        update(updated, through - updated);
        updated = through;
      }
      const double *cx = p.cx.data() + (nx + 1) * (j + static_cast<std::size_t>(g.ny) * k);
      const double *cs = p.cy.data() + nx * (j + static_cast<std::size_t>(g.ny + 1) * k), *cn = cs + nx;
      const double *xr = x + row;
      // Beyond a boundary the neighbour row is never weighted (k_in = 0): point at xr.
      const double *xs = hs ? xr - nx : xr, *xn = hn ? xr + nx : xr;
      const double ks = Y.k_in(hs), bs = Y.k_lo(hs), kn = Y.k_in(hn), bn = Y.k_hi(hn);
      const double *cb = nullptr, *ct = nullptr, *xb = xr, *xt = xr;
      double kb = 0, bb = 0, kt = 0, bt = 0;
      if (ThreeD) {
        cb = p.cz.data() + row;
        ct = cb + plane;
        xb = hb ? xr - plane : xr;
        xt = ht ? xr + plane : xr;
        kb = Z.k_in(hb), bb = Z.k_lo(hb), kt = Z.k_in(ht), bt = Z.k_hi(ht);
      }
      double *yr = y + row;
      auto cell = [&](std::size_t i, double kw, double bw, double xw, double ke, double be, double xe) {
        double v = solver_kernels::stencil5(xr[i], cx[i], kw, bw, xw, cx[i + 1], ke, be, xe, cs[i], ks, bs, xs[i],
                                            cn[i], kn, bn, xn[i]);
        if (ThreeD) v += face_term(cb[i], kb, bb, xr[i], xb[i]) + face_term(ct[i], kt, bt, xr[i], xt[i]);
        yr[i] = v;
      };
      // Peel the two boundary cells of the row so that the interior loop has no branches.
      const std::size_t last = nx - 1;
      cell(0, X.k_in(false), X.k_lo(false), xr[0], X.k_in(nx > 1), X.k_hi(nx > 1), xr[nx > 1 ? 1 : 0]);
      if (hs && hn && (!ThreeD || (hb && ht))) {
        // No boundary face: the interior kernel (same values, fewer operations).
        const double kx = X.ih2, ky = Y.ih2, kz = Z.ih2;
        for (std::size_t i = 1; i < last; ++i) {
          double v = solver_kernels::interior_stencil5(xr[i], kx, ky, cx[i], xr[i - 1], cx[i + 1], xr[i + 1], cs[i],
                                                       xs[i], cn[i], xn[i]);
          if (ThreeD) v += cb[i] * (kz * (xr[i] - xb[i])) + ct[i] * (kz * (xr[i] - xt[i]));
          yr[i] = v;
        }
      } else {
        for (std::size_t i = 1; i < last; ++i) cell(i, X.ih2, 0.0, xr[i - 1], X.ih2, 0.0, xr[i + 1]);
      }
      if (nx > 1) cell(last, X.ih2, 0.0, xr[last - 1], 0.0, X.fhi * X.ih2, xr[last]);
      // x.y per row (still in cache) in partial sums: a running sum in the stencil loop would
      // be bound by the add latency.
      if (Dot) dot += solver_detail::blocked_sum(nx, [xr, yr](std::size_t i) { return xr[i] * yr[i]; });
    }
  }
  return dot;
}

// x = z for rows [first, first + count).
struct CopyRows {
  static constexpr bool active = true;
  std::size_t nx;
  const double *z;
  double *x;
  void operator()(std::size_t first, std::size_t count) const
  {
    std::copy(z + nx * first, z + nx * (first + count), x + nx * first);
  }
};

// w += alpha x, then x = z + beta x, for rows [first, first + count).
struct StepRows {
  static constexpr bool active = true;
  std::size_t nx;
  double alpha;
  double *w;
  const double *z;
  double beta;
  double *x;
  void operator()(std::size_t first, std::size_t count) const
  {
    for (std::size_t c = nx * first, end = nx * (first + count); c < end; ++c) {
      w[c] += alpha * x[c];
      x[c] = z[c] + beta * x[c];
    }
  }
};

template <bool Dot, class RowUpdate>
double apply_any(const PressureProblem &p, const double *x, double *y, RowUpdate &&update)
{
  return p.grid.is2d() ? apply_impl<Dot, false>(p, x, y, update) : apply_impl<Dot, true>(p, x, y, update);
}

}    // namespace

void apply_pressure_operator(const PressureProblem &p, const double *x, double *y)
{
  apply_any<false>(p, x, y, NoUpdate{});
}

namespace solver_detail {

double apply_operator_dot(const PressureProblem &p, const double *x, double *y)
{
  return apply_any<true>(p, x, y, NoUpdate{});
}

double copy_apply_operator_dot(const PressureProblem &p, const double *z, double *x, double *y)
{
  return apply_any<true>(p, x, y, CopyRows{static_cast<std::size_t>(p.grid.nx()), z, x});
}

double step_apply_operator_dot(const PressureProblem &p, double alpha, double *w, const double *z, double beta,
                               double *x, double *y)
{
  return apply_any<true>(p, x, y, StepRows{static_cast<std::size_t>(p.grid.nx()), alpha, w, z, beta, x});
}

namespace {
void diagonal_impl(const PressureProblem &p, bool unit, double *diag)
{
  const Geometry g = geometry(p);
  const std::size_t nx = g.nx;
  auto c = [unit](const std::vector<double> &v, std::size_t i) { return unit ? 1.0 : v[i]; };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t cell = i + nx * (j + static_cast<std::size_t>(g.ny) * k);
        const std::size_t fx = i + (nx + 1) * (j + static_cast<std::size_t>(g.ny) * k);
        const std::size_t fy = i + nx * (j + static_cast<std::size_t>(g.ny + 1) * k);
        // face_term with x_c = 1, x_nb = 0 is the face's diagonal contribution.
        const AxisFactors &X = g.ax[0], &Y = g.ax[1];
        double d = face_term(c(p.cx, fx), X.k_in(i > 0), X.k_lo(i > 0), 1, 0) +
                   face_term(c(p.cx, fx + 1), X.k_in(i < g.nx - 1), X.k_hi(i < g.nx - 1), 1, 0) +
                   face_term(c(p.cy, fy), Y.k_in(j > 0), Y.k_lo(j > 0), 1, 0) +
                   face_term(c(p.cy, fy + nx), Y.k_in(j < g.ny - 1), Y.k_hi(j < g.ny - 1), 1, 0);
        if (!p.grid.is2d()) {
          const AxisFactors &Z = g.ax[2];
          d += face_term(c(p.cz, cell), Z.k_in(k > 0), Z.k_lo(k > 0), 1, 0) +
               face_term(c(p.cz, cell + nx * g.ny), Z.k_in(k < g.nz - 1), Z.k_hi(k < g.nz - 1), 1, 0);
        }
        diag[cell] = d;
      }
}

void check_coefficients(const char *name, const std::vector<double> &c, int n0, int n1, int n2,
                        int axis, bool lo_used, bool hi_used)
{
  // Layout: index i0 + n0 (i1 + n1 i2) with the face index along `axis` running 0..n_axis.
  for (int i2 = 0; i2 < n2; ++i2)
    for (int i1 = 0; i1 < n1; ++i1)
      for (int i0 = 0; i0 < n0; ++i0) {
        const int along = axis == 0 ? i0 : (axis == 1 ? i1 : i2);
        const int last = (axis == 0 ? n0 : (axis == 1 ? n1 : n2)) - 1;
        if ((along == 0 && !lo_used) || (along == last && !hi_used)) continue;
        const double v = c[static_cast<std::size_t>(i0) + static_cast<std::size_t>(n0) * (i1 + static_cast<std::size_t>(n1) * i2)];
        CFDDEM_CHECK(std::isfinite(v) && v > 0, SolverError,
                     "pressure solver: face coefficient " << name << "[" << i0 << "," << i1 << "," << i2
                                                          << "] = " << v << " must be finite and > 0");
      }
}
}    // namespace

void check_problem(const PressureProblem &p)
{
  const Grid &g = p.grid;
  const std::size_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  CFDDEM_CHECK(p.cx.size() == (nx + 1) * ny * nz, ConfigError,
               "pressure solver: cx has " << p.cx.size() << " entries, expected (nx+1)*ny*nz = " << (nx + 1) * ny * nz);
  CFDDEM_CHECK(p.cy.size() == nx * (ny + 1) * nz, ConfigError,
               "pressure solver: cy has " << p.cy.size() << " entries, expected nx*(ny+1)*nz = " << nx * (ny + 1) * nz);
  if (!g.is2d())
    CFDDEM_CHECK(p.cz.size() == nx * ny * (nz + 1), ConfigError,
                 "pressure solver: cz has " << p.cz.size() << " entries, expected nx*ny*(nz+1) = " << nx * ny * (nz + 1));
  auto dir = [&](Face f) { return p.bc[static_cast<int>(f)] == PressureBC::Dirichlet; };
  check_coefficients("cx", p.cx, g.nx() + 1, g.ny(), g.nz(), 0, dir(Face::XLo), dir(Face::XHi));
  check_coefficients("cy", p.cy, g.nx(), g.ny() + 1, g.nz(), 1, dir(Face::YLo), dir(Face::YHi));
  if (!g.is2d()) check_coefficients("cz", p.cz, g.nx(), g.ny(), g.nz() + 1, 2, dir(Face::ZLo), dir(Face::ZHi));
}

bool all_neumann(const PressureProblem &p)
{
  const int faces = p.grid.is2d() ? 4 : 6;
  for (int f = 0; f < faces; ++f)
    if (p.bc[f] == PressureBC::Dirichlet) return false;
  return true;
}

bool same_layout(const PressureProblem &a, const PressureProblem &b)
{
  return a.grid.n == b.grid.n && a.grid.lo == b.grid.lo && a.grid.hi == b.grid.hi && a.bc == b.bc;
}

void operator_diagonal(const PressureProblem &p, double *diag) { diagonal_impl(p, false, diag); }

void unit_operator_diagonal(const PressureProblem &p, double *diag) { diagonal_impl(p, true, diag); }

void check_finite(const char *solver, const char *what, const double *v, std::size_t n)
{
  for (std::size_t i = 0; i < n; ++i)
    CFDDEM_CHECK(std::isfinite(v[i]), SolverError,
                 "pressure solver " << solver << ": " << what << "[" << i << "] = " << v[i] << " is not finite");
}

void project_zero_mean(std::vector<double> &v)
{
  if (v.empty()) return;
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  for (double &x : v) x -= mean;
}

// The PCG's vector kernels, compiled for AVX2 and the baseline like the operator (no FMA in
// either: the same bits).
CFDDEM_VECTOR_CLONES double dot(const double *a, const double *b, std::size_t n)
{
  return blocked_sum(n, [a, b](std::size_t i) { return a[i] * b[i]; });
}

CFDDEM_VECTOR_CLONES double residual_step(double alpha, const double *q, double *r, std::size_t n)
{
  return blocked_sum(n, [=](std::size_t c) {
    r[c] -= alpha * q[c];
    return r[c] * r[c];
  });
}

CFDDEM_VECTOR_CLONES void add_scaled(double alpha, const double *p, double *x, std::size_t n)
{
  for (std::size_t c = 0; c < n; ++c) x[c] += alpha * p[c];
}

}    // namespace solver_detail
}    // namespace cfddem
