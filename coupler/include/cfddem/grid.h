// The structured, cell-centred Cartesian grid shared by every part of the coupler.
// Cell (i, j, k) spans [lo + i h, lo + (i+1) h) per axis; its linear index is
// i + nx (j + ny k). nz = 1 means a quasi-2D grid (one cell across the gap): no z
// derivatives are formed and no third dimension is paid for.
#ifndef CFDDEM_GRID_H
#define CFDDEM_GRID_H

#include "cfddem/errors.h"

#include <array>
#include <cstddef>

namespace cfddem {

enum class Face { XLo = 0, XHi = 1, YLo = 2, YHi = 3, ZLo = 4, ZHi = 5 };
constexpr int kNumFaces = 6;
inline int face_axis(Face f) { return static_cast<int>(f) / 2; }
inline bool face_is_high(Face f) { return static_cast<int>(f) % 2 == 1; }
const char *face_name(Face f);    // "xlo", ... ; defined in src/core/grid.cpp
Face face_from_name(const char *name);    // throws ConfigError naming the accepted faces

struct Grid {
  std::array<int, 3> n{1, 1, 1};          // cells per axis
  std::array<double, 3> lo{0, 0, 0};      // box lower corner (m)
  std::array<double, 3> hi{1, 1, 1};      // box upper corner (m)

  Grid() = default;
  Grid(std::array<int, 3> cells, std::array<double, 3> lower, std::array<double, 3> upper)
      : n(cells), lo(lower), hi(upper)
  {
    for (int a = 0; a < 3; ++a) {
      CFDDEM_CHECK(n[a] >= 1, ConfigError, "grid: cells along axis " << a << " must be >= 1, got " << n[a]);
      CFDDEM_CHECK(hi[a] > lo[a], ConfigError, "grid: box extent along axis " << a << " must be positive");
    }
  }

  int nx() const { return n[0]; }
  int ny() const { return n[1]; }
  int nz() const { return n[2]; }
  bool is2d() const { return n[2] == 1; }
  double h(int axis) const { return (hi[axis] - lo[axis]) / n[axis]; }
  double cell_volume() const { return h(0) * h(1) * h(2); }
  std::size_t cells() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  std::size_t index(int i, int j, int k) const
  {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0]) * (j + static_cast<std::size_t>(n[1]) * k);
  }
  double centre(int axis, int i) const { return lo[axis] + (i + 0.5) * h(axis); }
  // Cell holding coordinate x along axis (clamped to the grid).
  int cell_of(int axis, double x) const { return cell_along(x, lo[axis], h(axis), n[axis]); }
  // The cell of x along an axis of n cells of size h from lo, clamped to [0, n-1] in double
  // before the conversion, so any x (far outside, infinite, NaN -> 0) is defined and the map
  // is monotone. (For loops that keep h: the same value as cell_of.)
  static int cell_along(double x, double lo, double h, int n)
  {
    const double t = (x - lo) / h;
    if (!(t >= 1.0)) return 0;
    return t >= n ? n - 1 : static_cast<int>(t);
  }
  // cell_along with the division replaced by a product with inv_h = 1/h where that cannot
  // change the cell: the two quotients differ by a few units in the last place, so unless t
  // lies within 1e-13 (t + 1) of an integer (next to a cell face, or outside [0, 1e9)) both
  // have the same integer part and the same comparisons; there the exact cell_along decides.
  static int cell_along_fast(double x, double lo, double h, double inv_h, int n)
  {
    const double t = (x - lo) * inv_h;
    if (t >= 0 && t < 1e9) {
      const int k = static_cast<int>(t);
      const double frac = t - k, margin = 1e-13 * (t + 1);
      if (frac > margin && 1 - frac > margin) return k < 1 ? 0 : (k >= n ? n - 1 : k);
    }
    return cell_along(x, lo, h, n);
  }
};

}    // namespace cfddem

#endif
