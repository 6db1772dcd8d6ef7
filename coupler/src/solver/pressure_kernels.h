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

// Contribution of one face of a cell to (A x)_c: c_f (k_in (x_c - x_nb) + k_bd x_c).
// Interior face: k_in = 1/h^2, k_bd = 0. Boundary face: k_in = 0 (x_nb is not read for its
// value: any finite number will do), k_bd = boundary_face_factor / h^2. Writing both cases as
// one expression keeps the row loops branch-free and vectorisable.
inline double face_term(double c, double k_in, double k_bd, double xc, double xnb)
{
  return c * (k_in * (xc - xnb) + k_bd * xc);
}

// 2D 5-point stencil: the four faces west, east, south, north.
inline double stencil5(double xc, double cw, double kw, double bw, double xw, double ce, double ke, double be,
                       double xe, double cs, double ks, double bs, double xs, double cn, double kn, double bn,
                       double xn)
{
  return face_term(cw, kw, bw, xc, xw) + face_term(ce, ke, be, xc, xe) + face_term(cs, ks, bs, xc, xs) +
         face_term(cn, kn, bn, xc, xn);
}

// stencil5 for a cell whose four faces are interior (k_bd = 0 on each, k_in = kx on west and
// east, ky on south and north): the same value for finite x (the dropped terms are 0 * x_c),
// in about 15 instead of 23 operations.
inline double interior_stencil5(double xc, double kx, double ky, double cw, double xw, double ce, double xe,
                                double cs, double xs, double cn, double xn)
{
  return cw * (kx * (xc - xw)) + ce * (kx * (xc - xe)) + cs * (ky * (xc - xs)) + cn * (ky * (xc - xn));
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
