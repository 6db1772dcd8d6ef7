// Pointwise kernels of the pressure operator and of its fast-Poisson preconditioner.
// The operator (see cfddem/pressure_solver.h): (A p)_c = sum_f w_f (p_c - p_nb), where
// w_f = c_f / h^2 for an interior face, 2 c_f / h^2 with p_nb = 0 for a Dirichlet boundary
// face, and 0 for a Neumann boundary face.
#ifndef CFDDEM_SOLVER_PRESSURE_KERNELS_H
#define CFDDEM_SOLVER_PRESSURE_KERNELS_H

#include "cfddem/pressure_solver.h"

#include <cmath>

namespace cfddem {
namespace solver_kernels {

constexpr double kPi = 3.14159265358979323846;

// Weight factor of a boundary face relative to c_f / h^2: the Dirichlet value sits on the
// face, half a cell from the centre, hence 2; a Neumann face carries no flux.
inline double boundary_face_factor(PressureBC bc) { return bc == PressureBC::Dirichlet ? 2.0 : 0.0; }

// 2D 5-point stencil at one cell: w, e, s, n are the face weights (already divided by h^2
// and with boundary factors applied), xw.. the neighbour values (0 beyond a boundary).
inline double stencil5(double xc, double ww, double xw, double we, double xe, double ws, double xs,
                       double wn, double xn)
{
  return ww * (xc - xw) + we * (xc - xe) + ws * (xc - xs) + wn * (xc - xn);
}

// 3D 7-point stencil: the 5-point one plus the bottom (b) and top (t) faces.
inline double stencil7(double xc, double ww, double xw, double we, double xe, double ws, double xs,
                       double wn, double xn, double wb, double xb, double wt, double xt)
{
  return stencil5(xc, ww, xw, we, xe, ws, xs, wn, xn) + wb * (xc - xb) + wt * (xc - xt);
}

// Eigenvalue k (k = 0 .. n-1) of the 1D constant-coefficient operator
// (2 p_i - p_{i-1} - p_{i+1}) / h^2 on n cells with the given face conditions:
//   Neumann-Neumann     eigenvector cos(pi k (i+1/2)/n)        -> theta = pi k / n
//   Dirichlet-Dirichlet sin(pi (k+1) (i+1/2)/n)                -> theta = pi (k+1) / n
//   Dirichlet-Neumann   sin(pi (k+1/2) (i+1/2)/n)              -> theta = pi (k+1/2) / n
//   Neumann-Dirichlet   cos(pi (k+1/2) (i+1/2)/n)              -> theta = pi (k+1/2) / n
// lambda = (2/h^2)(1 - cos theta) = (4/h^2) sin^2(theta/2) >= 0 (only Neumann-Neumann k = 0
// gives 0); the sine form keeps full relative precision for the smooth modes.
inline double laplacian_eigenvalue(PressureBC lo, PressureBC hi, int k, int n, double h)
{
  double shift = 0.0;
  if (lo == PressureBC::Dirichlet && hi == PressureBC::Dirichlet)
    shift = 1.0;
  else if (lo != hi)
    shift = 0.5;
  const double theta = kPi * (k + shift) / n;
  const double s = std::sin(0.5 * theta);
  return 4.0 / (h * h) * s * s;
}

}    // namespace solver_kernels
}    // namespace cfddem

#endif
