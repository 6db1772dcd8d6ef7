// Pointwise kernels of the MAC-grid flow solver: face indexing, face averages, inlet patch
// overlap, the control volume of a face, the Hele-Shaw shear factor. The classes that own data
// and boundary conditions are apart (mac_grid.h, boundary_conditions.h, fields.h).
#ifndef CFDDEM_FLOW_KERNELS_H
#define CFDDEM_FLOW_KERNELS_H

#include "cfddem/grid.h"
#include "flow/box.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace cfddem {
namespace flow {

// Face layout of axis a: the box of n[b] + (a == b) faces along b (the layout of cx, cy, cz
// in pressure_solver.h). Face index i_a is the face between cells i_a - 1 and i_a.
using FaceLayout = Box;

inline FaceLayout face_layout(const Grid &g, int axis)
{
  FaceLayout l;
  l.n = g.n;
  l.n[axis] += 1;
  return l;
}

// Calls fn(i, j, k, face_index) for every face of a layout, in index order.
template <class Fn> void for_each_face(const FaceLayout &L, Fn fn) { for_each_index(L, fn); }

// Index of the cell with coordinates c among the cells of box face f: the 2D index over the
// face's two tangential axes, the lower axis first (the per-face-cell arrays of the coupler).
inline int face_cell_index(const Grid &g, Face f, const int c[3])
{
  const int a = face_axis(f);
  const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  const int m1 = std::min(t1, t2), m2 = std::max(t1, t2);
  return c[m1] + g.n[m1] * c[m2];
}

// Stride of the cell index along axis b.
inline std::size_t cell_stride(const Grid &g, int b)
{
  return b == 0 ? 1 : (b == 1 ? static_cast<std::size_t>(g.n[0]) : static_cast<std::size_t>(g.n[0]) * g.n[1]);
}

// Fraction of the extent [a, b] covered by [lo, hi].
inline double overlap_fraction(double a, double b, double lo, double hi)
{
  const double len = std::min(b, hi) - std::max(a, lo);
  return len > 0 ? len / (b - a) : 0.0;
}

// Control-volume fraction of a face-velocity unknown: a boundary face owns half a cell.
inline double face_volume_fraction(int index_along_axis, int cells_along_axis)
{
  return (index_along_axis == 0 || index_along_axis == cells_along_axis) ? 0.5 : 1.0;
}

// Hele-Shaw gap shear rate gammadot_gap = c(n) |u| / b for the gap friction 12 mu / b^2:
// with mu = K gammadot_gap^(n-1) it reproduces the mean velocity of power-law plane
// Poiseuille flow across the gap, -dp/dx = K ((2n+1)/n u)^n (2/b)^(n+1), for any n:
//   c(n) = [((2n+1)/n)^n 2^(n+1) / 12]^(1/(n-1)),  c(1) = 6 exp(-1/3) (the limit).
inline double hele_shaw_shear_factor(double n)
{
  if (std::abs(n - 1) < 1e-6) return 6 * std::exp(-1.0 / 3.0);
  return std::pow(std::pow((2 * n + 1) / n, n) * std::pow(2.0, n + 1) / 12, 1 / (n - 1));
}

}    // namespace flow
}    // namespace cfddem

#endif
