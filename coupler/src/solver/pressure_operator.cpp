// The discrete operator A = -div(c grad .) of the pressure equation and its diagonal.
#include "solver/pressure_internal.h"
#include "solver/pressure_kernels.h"

#include "cfddem/errors.h"

#include <cmath>
#include <numeric>

namespace cfddem {

using solver_kernels::boundary_face_factor;

namespace {

// Face weights of one row of cells along x: everything apply and diagonal need.
struct RowGeometry {
  int nx, ny, nz;
  double ihx2, ihy2, ihz2;    // 1/h^2 per axis (1/m^2)
  double fxlo, fxhi, fylo, fyhi, fzlo, fzhi;
};

RowGeometry row_geometry(const PressureProblem &p)
{
  const Grid &g = p.grid;
  RowGeometry r{};
  r.nx = g.nx();
  r.ny = g.ny();
  r.nz = g.nz();
  r.ihx2 = 1.0 / (g.h(0) * g.h(0));
  r.ihy2 = 1.0 / (g.h(1) * g.h(1));
  r.ihz2 = g.is2d() ? 0.0 : 1.0 / (g.h(2) * g.h(2));
  auto f = [&](Face face) { return boundary_face_factor(p.bc[static_cast<int>(face)]); };
  r.fxlo = f(Face::XLo);
  r.fxhi = f(Face::XHi);
  r.fylo = f(Face::YLo);
  r.fyhi = f(Face::YHi);
  r.fzlo = g.is2d() ? 0.0 : f(Face::ZLo);
  r.fzhi = g.is2d() ? 0.0 : f(Face::ZHi);
  return r;
}

// Calls body(...) once per row of cells along x with the row's first cell index, the face
// coefficient rows (x faces of the row; y faces south and north; z faces below and above,
// null in 2D), the boundary factors of the row's y and z faces (1 inside) and whether the
// south, north, bottom and top neighbour rows exist.
template <class Body> void for_each_cell(const PressureProblem &p, Body body)
{
  const RowGeometry g = row_geometry(p);
  const bool three_d = g.nz > 1;
  for (int k = 0; k < g.nz; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      const std::size_t row = static_cast<std::size_t>(g.nx) * (j + static_cast<std::size_t>(g.ny) * k);
      const double *cxr = p.cx.data() + static_cast<std::size_t>(g.nx + 1) * (j + static_cast<std::size_t>(g.ny) * k);
      const double *cys = p.cy.data() + static_cast<std::size_t>(g.nx) * (j + static_cast<std::size_t>(g.ny + 1) * k);
      const double *cyn = cys + g.nx;
      const double *czb = three_d ? p.cz.data() + row : nullptr;
      const double *czt = three_d ? czb + static_cast<std::size_t>(g.nx) * g.ny : nullptr;
      const double fs = j > 0 ? 1.0 : g.fylo, fn = j < g.ny - 1 ? 1.0 : g.fyhi;
      const double fb = k > 0 ? 1.0 : g.fzlo, ft = k < g.nz - 1 ? 1.0 : g.fzhi;
      body(row, cxr, cys, cyn, czb, czt, g, fs, fn, fb, ft, j > 0, j < g.ny - 1, k > 0, k < g.nz - 1);
    }
  }
}

}    // namespace

void apply_pressure_operator(const PressureProblem &p, const double *x, double *y)
{
  const std::size_t plane = static_cast<std::size_t>(p.grid.nx()) * p.grid.ny();
  for_each_cell(p, [&](std::size_t row, const double *cxr, const double *cys, const double *cyn,
                       const double *czb, const double *czt, const RowGeometry &g, double fs,
                       double fn, double fb, double ft, bool has_s, bool has_n, bool has_b,
                       bool has_t) {
    const double *xr = x + row;
    double *yr = y + row;
    const double *xs = has_s ? xr - g.nx : nullptr;
    const double *xn = has_n ? xr + g.nx : nullptr;
    if (czb == nullptr) {
      for (int i = 0; i < g.nx; ++i) {
        const double ww = (i > 0 ? 1.0 : g.fxlo) * cxr[i] * g.ihx2;
        const double we = (i < g.nx - 1 ? 1.0 : g.fxhi) * cxr[i + 1] * g.ihx2;
        yr[i] = solver_kernels::stencil5(xr[i], ww, i > 0 ? xr[i - 1] : 0.0, we, i < g.nx - 1 ? xr[i + 1] : 0.0,
                                         fs * cys[i] * g.ihy2, has_s ? xs[i] : 0.0,
                                         fn * cyn[i] * g.ihy2, has_n ? xn[i] : 0.0);
      }
    } else {
      const double *xb = has_b ? xr - plane : nullptr;
      const double *xt = has_t ? xr + plane : nullptr;
      for (int i = 0; i < g.nx; ++i) {
        const double ww = (i > 0 ? 1.0 : g.fxlo) * cxr[i] * g.ihx2;
        const double we = (i < g.nx - 1 ? 1.0 : g.fxhi) * cxr[i + 1] * g.ihx2;
        yr[i] = solver_kernels::stencil7(xr[i], ww, i > 0 ? xr[i - 1] : 0.0, we, i < g.nx - 1 ? xr[i + 1] : 0.0,
                                         fs * cys[i] * g.ihy2, has_s ? xs[i] : 0.0,
                                         fn * cyn[i] * g.ihy2, has_n ? xn[i] : 0.0,
                                         fb * czb[i] * g.ihz2, has_b ? xb[i] : 0.0,
                                         ft * czt[i] * g.ihz2, has_t ? xt[i] : 0.0);
      }
    }
  });
}

namespace solver_detail {

namespace {
void diagonal_impl(const PressureProblem &p, bool unit, double *diag)
{
  for_each_cell(p, [&](std::size_t row, const double *cxr, const double *cys, const double *cyn,
                       const double *czb, const double *czt, const RowGeometry &g, double fs,
                       double fn, double fb, double ft, bool, bool, bool, bool) {
    for (int i = 0; i < g.nx; ++i) {
      const double fw = i > 0 ? 1.0 : g.fxlo, fe = i < g.nx - 1 ? 1.0 : g.fxhi;
      double d = unit ? (fw + fe) * g.ihx2 + (fs + fn) * g.ihy2
                      : (fw * cxr[i] + fe * cxr[i + 1]) * g.ihx2 + (fs * cys[i] + fn * cyn[i]) * g.ihy2;
      if (czb != nullptr) d += unit ? (fb + ft) * g.ihz2 : (fb * czb[i] + ft * czt[i]) * g.ihz2;
      diag[row + i] = d;
    }
  });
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

double dot(const double *a, const double *b, std::size_t n)
{
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

}    // namespace solver_detail
}    // namespace cfddem
