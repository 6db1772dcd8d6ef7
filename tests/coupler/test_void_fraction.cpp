// Void fraction: exact solid-volume conservation of both mappings (also across cell and box
// faces, and after smoothing), closed-form alpha, face splitting, clipping counts, smoothing.
#include "cfddem/errors.h"
#include "cfddem/void_fraction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

using namespace cfddem;

namespace {

struct Particles {
  std::vector<double> x, r;
  int n() const { return static_cast<int>(r.size()); }
  double volume() const
  {
    double v = 0;
    for (double ri : r) v += sphere_volume(ri);
    return v;
  }
};

// Random particles over the box and up to one radius beyond its faces.
Particles random_particles(const Grid &g, int n, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> rad(0.5e-3, 2e-3), u(0.0, 1.0);
  Particles p;
  for (int i = 0; i < n; ++i) {
    const double r = rad(gen);
    p.r.push_back(r);
    for (int a = 0; a < 3; ++a) p.x.push_back(g.lo[a] - r + u(gen) * (g.hi[a] - g.lo[a] + 2 * r));
  }
  return p;
}

double total_solid_volume(const Grid &g, const std::vector<double> &solid)
{
  return std::accumulate(solid.begin(), solid.end(), 0.0) * g.cell_volume();
}

const Grid kGrid3d({8, 6, 5}, {0, 0, 0}, {0.04, 0.03, 0.025});
const Grid kGrid2d({10, 7, 1}, {0, 0, 0}, {0.05, 0.035, 0.002});

}    // namespace

TEST(VoidFraction, RegistryAndErrors)
{
  EXPECT_EQ(void_fraction_names(), (std::vector<std::string>{"centre", "divided"}));
  for (const auto &name : void_fraction_names()) EXPECT_EQ(make_void_fraction(name)->name(), name);
  try {
    make_void_fraction("bigparticle");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("unknown void fraction model 'bigparticle' (use centre or divided)"),
              std::string::npos)
        << e.what();
  }
  std::vector<double> solid(kGrid3d.cells(), 0.0), alpha;
  EXPECT_THROW(void_fraction_from_solid(kGrid3d, solid, 0.0, alpha), ConfigError);
  EXPECT_THROW(void_fraction_from_solid(kGrid3d, solid, 1.0, alpha), ConfigError);
  EXPECT_THROW(smooth_field(kGrid3d, -1e-3, solid), ConfigError);
}

TEST(VoidFraction, ConservesSolidVolumeForRandomParticles)
{
  for (const Grid *g : {&kGrid3d, &kGrid2d})
    for (const auto &name : void_fraction_names()) {
      auto model = make_void_fraction(name);
      const Particles p = random_particles(*g, 400, 7u);
      ParticleCellWeights w;
      model->map(*g, p.n(), p.x.data(), p.r.data(), w);
      ASSERT_EQ(w.particles(), p.n());
      for (int i = 0; i < p.n(); ++i) {
        double s = 0;
        for (std::size_t e = w.offset[i]; e < w.offset[i + 1]; ++e) {
          ASSERT_LT(w.cell[e], g->cells());
          s += w.weight[e];
        }
        EXPECT_NEAR(s, 1.0, 1e-15);
      }
      std::vector<double> solid;
      solid_fraction(*g, w, p.r.data(), solid);
      EXPECT_NEAR(total_solid_volume(*g, solid), p.volume(), 1e-14 * p.volume()) << name;
      std::vector<double> alpha;
      const VoidFractionResult res = void_fraction_from_solid(*g, solid, 0.05, alpha);
      EXPECT_NEAR(res.solid_volume, p.volume(), 1e-14 * p.volume());
      for (double a : alpha) EXPECT_TRUE(a >= 0.05 && a <= 1.0);
      // Smoothing keeps the total, the bounds and the sign.
      const double max_before = *std::max_element(solid.begin(), solid.end());
      smooth_field(*g, 3.0 * g->h(0), solid);
      EXPECT_NEAR(total_solid_volume(*g, solid), p.volume(), 1e-13 * p.volume()) << name;
      EXPECT_GE(*std::min_element(solid.begin(), solid.end()), 0.0);
      EXPECT_LE(*std::max_element(solid.begin(), solid.end()), max_before);
    }
}

TEST(VoidFraction, SingleParticleInsideCellClosedForm)
{
  const double r = 1e-3;
  for (const auto &name : void_fraction_names()) {
    auto model = make_void_fraction(name);
    // Cell (2, 3, 1) of the 3D grid is 5 mm wide: a 1 mm particle at its centre is inside it.
    const double x[3] = {kGrid3d.centre(0, 2), kGrid3d.centre(1, 3), kGrid3d.centre(2, 1)};
    ParticleCellWeights w;
    std::vector<double> alpha;
    const auto res = compute_void_fraction(kGrid3d, *model, 1, x, &r, 0.0, 0.2, w, alpha);
    const std::size_t c = kGrid3d.index(2, 3, 1);
    const double expected = 1.0 - 4.0 / 3.0 * M_PI * r * r * r / kGrid3d.cell_volume();
    EXPECT_NEAR(alpha[c], expected, 1e-15) << name;
    EXPECT_EQ(res.clipped, 0);
    for (std::size_t k = 0; k < alpha.size(); ++k) {
      if (k != c) {
        EXPECT_EQ(alpha[k], 1.0);
      }
    }
  }
}

TEST(VoidFraction, QuasiTwoDimensionalCellSpansTheGap)
{
  // A 2 mm sphere in a 2 mm gap: alpha is the 3D fraction V_p / (hx hy b), whatever its z.
  const double r = 1e-3;
  for (const auto &name : void_fraction_names()) {
    auto model = make_void_fraction(name);
    for (double z : {0.001, 0.0, 0.002}) {
      const double x[3] = {kGrid2d.centre(0, 4), kGrid2d.centre(1, 2), z};
      ParticleCellWeights w;
      std::vector<double> alpha;
      compute_void_fraction(kGrid2d, *model, 1, x, &r, 0.0, 0.2, w, alpha);
      const double expected = 1.0 - sphere_volume(r) / (kGrid2d.h(0) * kGrid2d.h(1) * 0.002);
      EXPECT_NEAR(alpha[kGrid2d.index(4, 2, 0)], expected, 1e-15) << name << " z " << z;
    }
  }
}

TEST(VoidFraction, DividedSplitsAParticleOnAFaceEqually)
{
  auto model = make_void_fraction("divided");
  const double r = 1.5e-3;
  for (int axis = 0; axis < 3; ++axis) {
    // Centre exactly on the face between cells 1 and 2 along axis, elsewhere mid-cell.
    double x[3] = {kGrid3d.centre(0, 3), kGrid3d.centre(1, 2), kGrid3d.centre(2, 2)};
    x[axis] = kGrid3d.lo[axis] + 2 * kGrid3d.h(axis);
    ParticleCellWeights w;
    model->map(kGrid3d, 1, x, &r, w);
    int idx[3] = {3, 2, 2};
    idx[axis] = 1;
    const std::size_t lower = kGrid3d.index(idx[0], idx[1], idx[2]);
    idx[axis] = 2;
    const std::size_t upper = kGrid3d.index(idx[0], idx[1], idx[2]);
    double wl = 0, wu = 0;
    for (std::size_t e = 0; e < w.cell.size(); ++e) {
      if (w.cell[e] == lower) wl += w.weight[e];
      if (w.cell[e] == upper) wu += w.weight[e];
    }
    EXPECT_NEAR(wl, 0.5, 1e-15) << "axis " << axis;
    EXPECT_NEAR(wu, 0.5, 1e-15) << "axis " << axis;
    // The centre model puts it all on one side.
    ParticleCellWeights wc;
    make_void_fraction("centre")->map(kGrid3d, 1, x, &r, wc);
    EXPECT_EQ(wc.cell.size(), 1u);
  }
  // Shifted by a quarter radius the split is unequal but still near the volume cut by the face
  // (the cap beyond the plane at distance r/4 holds 31.6 % of the sphere).
  double x[3] = {kGrid3d.lo[0] + 2 * kGrid3d.h(0) + 0.25 * r, kGrid3d.centre(1, 2), kGrid3d.centre(2, 2)};
  ParticleCellWeights w;
  model->map(kGrid3d, 1, x, &r, w);
  double wl = 0;
  for (std::size_t e = 0; e < w.cell.size(); ++e)
    if (w.cell[e] == kGrid3d.index(1, 2, 2)) wl += w.weight[e];
  EXPECT_NEAR(wl, 0.316, 0.05) << wl;
}

// The divided model samples only the axes along which a particle crosses a cell face (and not
// at all inside one cell): every weight is k/28, a particle's weights sum to 1 in ascending cell
// order, all its cells lie within its bounding box's cells, and a particle crossing a face
// along one axis only stays in the two cells beside that face.
TEST(VoidFraction, DividedEntriesStayWithinTheCellsTheParticleSpans)
{
  auto model = make_void_fraction("divided");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 400; ++t) {
    // Radii from a tenth of a cell to 1.5 cells (5 mm cells), centres anywhere in the box.
    const double r = 0.5e-3 + 7e-3 * u(rng);
    double x[3];
    for (int a = 0; a < 3; ++a) x[a] = kGrid3d.lo[a] + (kGrid3d.hi[a] - kGrid3d.lo[a]) * u(rng);
    ParticleCellWeights w;
    model->map(kGrid3d, 1, x, &r, w);
    double sum = 0;
    for (std::size_t e = 0; e < w.cell.size(); ++e) {
      const double k = w.weight[e] * 28;
      EXPECT_NEAR(k, std::round(k), 1e-12);
      sum += w.weight[e];
      if (e > 0) EXPECT_LT(w.cell[e - 1], w.cell[e]);
      const std::size_t c = w.cell[e];
      const int idx[3] = {static_cast<int>(c % kGrid3d.nx()), static_cast<int>(c / kGrid3d.nx() % kGrid3d.ny()),
                          static_cast<int>(c / (std::size_t(kGrid3d.nx()) * kGrid3d.ny()))};
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(idx[a], kGrid3d.cell_of(a, x[a] - r));
        EXPECT_LE(idx[a], kGrid3d.cell_of(a, x[a] + r));
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
  }
  // Across the x face between cells 1 and 2 only (mid-cell in y and z): the two cells beside it.
  const double r = 1e-3;
  const double x[3] = {kGrid3d.lo[0] + 2 * kGrid3d.h(0) - 0.3e-3, kGrid3d.centre(1, 2), kGrid3d.centre(2, 2)};
  ParticleCellWeights w;
  model->map(kGrid3d, 1, x, &r, w);
  ASSERT_EQ(w.cell.size(), 2u);
  EXPECT_EQ(w.cell[0], kGrid3d.index(1, 2, 2));
  EXPECT_EQ(w.cell[1], kGrid3d.index(2, 2, 2));
  EXPECT_GT(w.weight[0], w.weight[1]);
}

// Grid::cell_of clamps in double before converting: positions far outside the box, infinite
// or NaN map to a boundary cell (NaN: 0) instead of an out-of-range int conversion, and the
// map stays monotone, which the divided model's axis skipping relies on.
TEST(VoidFraction, CellOfIsDefinedAndMonotoneForAnyCoordinate)
{
  const Grid &g = kGrid3d;
  EXPECT_EQ(g.cell_of(0, 1e300), g.nx() - 1);
  EXPECT_EQ(g.cell_of(0, std::numeric_limits<double>::infinity()), g.nx() - 1);
  EXPECT_EQ(g.cell_of(0, -1e300), 0);
  EXPECT_EQ(g.cell_of(0, -std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(g.cell_of(0, std::nan("")), 0);
  EXPECT_EQ(g.cell_of(1, g.lo[1] + 2.5 * g.h(1)), 2);
  EXPECT_EQ(g.cell_of(1, g.lo[1] - 0.5 * g.h(1)), 0);
  // Non-decreasing along increasing coordinates, from -inf through every cell to +inf.
  std::vector<double> xs{-std::numeric_limits<double>::infinity(), -1e300, -1e12, -1.0, -1e-9};
  for (int k = 0; k <= g.nz(); ++k)
    for (double d : {-1e-12, 0.0, 1e-12}) xs.push_back(g.lo[2] + k * g.h(2) + d);
  for (double v : {1.0, 1e12, 1e300, std::numeric_limits<double>::infinity()}) xs.push_back(v);
  for (std::size_t i = 1; i < xs.size(); ++i) EXPECT_GE(g.cell_of(2, xs[i]), g.cell_of(2, xs[i - 1])) << xs[i];
  // A huge particle (radius beyond 2^31 cells) covers the whole box along every axis.
  const double x[3] = {0.02, 0.015, 0.0125}, r = 1e9;
  ParticleCellWeights w;
  make_void_fraction("divided")->map(g, 1, x, &r, w);
  double sum = 0;
  for (double v : w.weight) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_GT(w.cell.size(), 1u);
}

TEST(VoidFraction, ParticlesBeyondTheBoxAreClampedIntoBoundaryCells)
{
  const double r = 1e-3;
  // Centres outside the box on every side: all volume stays in the grid.
  const double x[] = {-0.5e-3, 0.01, 0.01,  0.0405, 0.01, 0.01,  0.01, -0.8e-3, 0.01,
                      0.01, 0.0309, 0.01,  0.01, 0.01, -0.2e-3,  0.01, 0.01, 0.0252};
  const std::vector<double> radius(6, r);
  for (const auto &name : void_fraction_names()) {
    ParticleCellWeights w;
    make_void_fraction(name)->map(kGrid3d, 6, x, radius.data(), w);
    std::vector<double> solid;
    solid_fraction(kGrid3d, w, radius.data(), solid);
    EXPECT_NEAR(total_solid_volume(kGrid3d, solid), 6 * sphere_volume(r), 1e-14 * 6 * sphere_volume(r)) << name;
    EXPECT_GT(solid[kGrid3d.index(0, 2, 2)], 0.0);
    EXPECT_GT(solid[kGrid3d.index(7, 2, 2)], 0.0);
  }
}

TEST(VoidFraction, HeavyOverlapIsClippedAndCounted)
{
  // 120 particles of 1.5 mm radius in cell (1,1,1) (solid fraction 13.6) and 30 in (5,4,3)
  // (3.4): both clip at alpha_min; one particle in (6,1,1) (0.11) does not.
  std::vector<double> x, radius;
  auto put = [&](int i, int j, int k, int count) {
    for (int m = 0; m < count; ++m) {
      x.insert(x.end(), {kGrid3d.centre(0, i), kGrid3d.centre(1, j), kGrid3d.centre(2, k)});
      radius.push_back(1.5e-3);
    }
  };
  put(1, 1, 1, 120);
  put(5, 4, 3, 30);
  put(6, 1, 1, 1);
  for (const auto &name : void_fraction_names()) {
    ParticleCellWeights w;
    std::vector<double> alpha;
    const auto res = compute_void_fraction(kGrid3d, *make_void_fraction(name), static_cast<int>(radius.size()),
                                           x.data(), radius.data(), 0.0, 0.3, w, alpha);
    EXPECT_EQ(res.clipped, 2) << name;
    EXPECT_EQ(alpha[kGrid3d.index(1, 1, 1)], 0.3);
    EXPECT_EQ(alpha[kGrid3d.index(5, 4, 3)], 0.3);
    EXPECT_NEAR(alpha[kGrid3d.index(6, 1, 1)], 1 - sphere_volume(1.5e-3) / kGrid3d.cell_volume(), 1e-15);
    EXPECT_NEAR(res.solid_volume, 151 * sphere_volume(1.5e-3), 1e-13 * 151 * sphere_volume(1.5e-3));
  }
}

TEST(VoidFraction, SmoothingIsDiffusionOverTheStatedLength)
{
  // A point mass in the middle of a 2D grid spreads with variance L^2/2 per axis (the
  // discrete flux-form step adds exactly 2 dtau per axis while the box faces are far).
  const Grid g({81, 61, 1}, {0, 0, 0}, {0.081, 0.061, 0.002});
  const double L = 0.006;
  std::vector<double> f(g.cells(), 0.0);
  f[g.index(40, 30, 0)] = 1.0;
  smooth_field(g, L, f);
  double m0 = 0, vx = 0, vy = 0;
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const double v = f[g.index(i, j, 0)];
      m0 += v;
      vx += v * std::pow(g.centre(0, i) - g.centre(0, 40), 2);
      vy += v * std::pow(g.centre(1, j) - g.centre(1, 30), 2);
    }
  EXPECT_NEAR(m0, 1.0, 1e-14);
  EXPECT_NEAR(vx, 0.5 * L * L, 1e-9 * L * L);
  EXPECT_NEAR(vy, 0.5 * L * L, 1e-9 * L * L);
  EXPECT_GT(smooth_field_sweeps(g, L), 1);
  // Zero flux at the box faces: a uniform field stays uniform; a field against a face keeps its sum.
  std::vector<double> u(g.cells(), 0.37);
  smooth_field(g, L, u);
  for (double v : u) EXPECT_NEAR(v, 0.37, 1e-14);
  std::vector<double> edge(g.cells(), 0.0);
  for (int j = 0; j < g.ny(); ++j) edge[g.index(0, j, 0)] = 1.0;
  smooth_field(g, 4 * L, edge);
  EXPECT_NEAR(std::accumulate(edge.begin(), edge.end(), 0.0), g.ny(), 1e-12);
  // Length 0 is a no-op.
  std::vector<double> same = edge;
  smooth_field(g, 0.0, same);
  EXPECT_EQ(same, edge);
}
