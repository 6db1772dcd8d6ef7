// The fluid step's fast kernels against the plain forms they replace: the cell lookup with a
// product instead of a division (Grid::cell_along_fast), the divided mapping's 2 x 2 x 2 count
// (against sampling every piece with Grid::cell_of), the momentum CG's one-pass face stencil
// (against ViscousStencil::apply, bit for bit) and its four-way split sums.
#include "cfddem/grid.h"
#include "cfddem/void_fraction.h"
#include "flow/momentum_kernels.h"
#include "flow/viscous_stress.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

using namespace cfddem;

namespace {

// Coordinates that probe a grid's cell faces: each face position lo + k h, its neighbours a
// few units in the last place away, and points a relative 1e-15..1e-12 off it, plus uniform
// points over the box and beyond it.
std::vector<double> probe_coordinates(double lo, double h, int n, std::mt19937 &rng)
{
  std::vector<double> xs;
  std::uniform_real_distribution<double> u(-2.0, n + 2.0);
  for (int k = -1; k <= n + 1; ++k) {
    const double face = lo + k * h;
    double up = face, down = face;
    xs.push_back(face);
    for (int s = 0; s < 6; ++s) {
      up = std::nextafter(up, 1e300);
      down = std::nextafter(down, -1e300);
      xs.push_back(up);
      xs.push_back(down);
    }
    for (double rel : {1e-15, 3e-15, 1e-14, 1e-13, 1e-12}) {
      xs.push_back(face + rel * h * (k + 1));
      xs.push_back(face - rel * h * (k + 1));
    }
  }
  for (int t = 0; t < 20000; ++t) xs.push_back(lo + u(rng) * h);
  return xs;
}

}    // namespace

// The fast lookup gives Grid::cell_along's cell for every coordinate, the ones on and next
// to cell faces (where the two quotients can fall on either side of an integer) included.
TEST(FluidStepKernels, CellAlongFastIsCellAlong)
{
  std::mt19937 rng(11);
  struct Axis {
    double lo, h;
    int n;
  };
  // The paper's cells (6 mm from 0), an offset origin, a spacing whose reciprocal is inexact.
  const Axis axes[] = {{0.0, 0.006, 100}, {-0.15, 0.006, 50}, {0.0125, 0.3 / 7, 7}, {1.0, 0.1, 1}, {0.0, 1e-3 / 3, 300}};
  long checked = 0;
  for (const Axis &ax : axes) {
    const double inv_h = 1.0 / ax.h;
    for (double x : probe_coordinates(ax.lo, ax.h, ax.n, rng)) {
      ASSERT_EQ(Grid::cell_along_fast(x, ax.lo, ax.h, inv_h, ax.n), Grid::cell_along(x, ax.lo, ax.h, ax.n))
          << "x = " << x << " lo " << ax.lo << " h " << ax.h;
      ++checked;
    }
    for (double x : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), 1e300, -1e300})
      EXPECT_EQ(Grid::cell_along_fast(x, ax.lo, ax.h, inv_h, ax.n), Grid::cell_along(x, ax.lo, ax.h, ax.n));
  }
  EXPECT_GT(checked, 100000);
}

// The divided mapping gives, per particle, the cells of its 28 sample points counted one by
// one with Grid::cell_of (ascending cells, weight = pieces/28): particles smaller than a
// cell (at most two cells per axis), ones larger (the general path), and ones placed so that
// a sample point lies on a cell face or one unit in the last place beside it.
TEST(FluidStepKernels, DividedMappingCountsEverySamplePoint)
{
  const Grid g({10, 5, 1}, {0.0, -0.01, 0.0}, {0.06, 0.02, 0.002});
  const Grid g3({5, 5, 5}, {0.0, 0.0, 0.0}, {0.03, 0.03, 0.03});
  const auto &samples = divided_sample_points();
  auto model = make_void_fraction("divided");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Grid *grid : {&g, &g3}) {
    std::vector<double> x, r;
    const double h0 = grid->h(0);
    for (int t = 0; t < 3000; ++t) {
      // Radii from 0.05 to 0.5 cell (two cells per axis at most), some up to 0.8 cell.
      const double radius = h0 * (t % 5 == 0 ? 0.05 + 0.75 * u(rng) : 0.05 + 0.45 * u(rng));
      double c[3];
      for (int a = 0; a < 3; ++a) c[a] = grid->lo[a] + (grid->hi[a] - grid->lo[a]) * u(rng);
      if (t % 3 == 0) {
        // Sample point i on the x face nearest to it (or an ulp beside it).
        const int i = t % 28, a = t % 2;
        const double p = c[a] + radius * samples[i][a];
        const int k = static_cast<int>(std::lround((p - grid->lo[a]) / grid->h(a)));
        double face = grid->lo[a] + k * grid->h(a);
        if (t % 4 == 1) face = std::nextafter(face, 1e300);
        if (t % 4 == 2) face = std::nextafter(face, -1e300);
        c[a] = face - radius * samples[i][a];
      }
      for (int a = 0; a < 3; ++a) x.push_back(c[a]);
      r.push_back(radius);
    }
    const int n = static_cast<int>(r.size());
    ParticleCellWeights w;
    model->map(*grid, n, x.data(), r.data(), w);
    ASSERT_EQ(w.particles(), n);
    for (int p = 0; p < n; ++p) {
      std::map<std::size_t, int> count;
      for (const auto &s : samples) {
        int idx[3];
        for (int a = 0; a < 3; ++a) idx[a] = grid->cell_of(a, x[3 * p + a] + r[p] * s[a]);
        ++count[grid->index(idx[0], idx[1], idx[2])];
      }
      ASSERT_EQ(w.offset[p + 1] - w.offset[p], count.size()) << "particle " << p;
      std::size_t e = w.offset[p];
      for (const auto &[cell, pieces] : count) {
        EXPECT_EQ(w.cell[e], cell) << "particle " << p;
        EXPECT_EQ(w.weight[e], double(pieces) / 28) << "particle " << p;
        ++e;
      }
    }
  }
}

// The CG's one-pass stencil is ViscousStencil::apply in the same operations per face: the
// same bits, on a 2D and a 3D face layout with random couplings and some fixed rows.
TEST(FluidStepKernels, FaceStencilIsViscousStencilApply)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Grid &g : {Grid({20, 10, 1}, {0, 0, 0}, {0.6, 0.3, 0.002}), Grid({6, 5, 4}, {0, 0, 0}, {1, 1, 1})}) {
    const flow::ViscousStencil stencil(g, nullptr);
    const int dims = g.is2d() ? 2 : 3;
    for (int a = 0; a < dims; ++a) {
      flow::FaceLayout L = flow::face_layout(g, a);
      const std::size_t nf = L.size();
      std::vector<double> diag(nf), coef[3], x(nf), y_ref, y(nf);
      std::vector<char> fixed(nf);
      for (std::size_t f = 0; f < nf; ++f) {
        diag[f] = 4 + u(rng);
        x[f] = u(rng);
        fixed[f] = f % 17 == 3;
      }
      flow::FaceStencil op;
      op.n = nf;
      op.diag = diag.data();
      op.fixed = fixed.data();
      for (int b = 0; b < 3; ++b) {
        coef[b].resize(nf);
        for (double &c : coef[b]) c = u(rng);
        op.coef[b] = coef[b].data();
        op.stride[b] = L.stride(b) < nf ? L.stride(b) : 0;
      }
      stencil.apply(a, diag, coef, fixed, x, y_ref);
      flow::apply_face_stencil(op, x.data(), y.data());
      for (std::size_t f = 0; f < nf; ++f) ASSERT_EQ(y[f], y_ref[f]) << "axis " << a << " face " << f;
    }
  }
}

// split_sum adds every term once, for every length (the tail of fewer than four included):
// integer terms, whose sums are exact in any order.
TEST(FluidStepKernels, SplitSumAddsEveryTermOnce)
{
  for (std::size_t n = 0; n < 23; ++n) {
    std::vector<double> v(n);
    double expected = 0;
    for (std::size_t f = 0; f < n; ++f) {
      v[f] = static_cast<double>((f * 7919) % 101) - 50;
      expected += v[f];
    }
    int calls = 0;
    const double s = flow::split_sum(n, [&](std::size_t f) {
      ++calls;
      return v[f];
    });
    EXPECT_EQ(s, expected) << "n = " << n;
    EXPECT_EQ(calls, static_cast<int>(n));
  }
}
