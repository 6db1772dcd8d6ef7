// Aggregation multigrid of the "mg" pressure solver: every coarse operator is the Galerkin
// product P^T A P of its aggregates, aggregates do not mix a high- and a low-conductance
// region, the preconditioner is positive, mg-PCG reaches the tolerance and agrees with fft-PCG
// for every boundary-condition combination (2D, 3D, the all-Neumann null space), and its
// iteration count is bounded and nearly flat under refinement up to contrast 1e4. The FFT step
// between two cycles (bench_solver fftmg-bounded): same solution, flat iterations, and no more
// (and at most a quarter fewer) iterations than the two cycles alone.
#include "pressure_test_helpers.h"
#include "cfddem/errors.h"
#include "cfddem/pressure_solver.h"

#include "solver/multigrid.h"
#include "solver/pcg_solvers.h"
#include "solver_research.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace cfddem;

namespace {

using pressure_test::has_dirichlet;
using pressure_test::mean;
using pressure_test::norm;
using pressure_test::random_vector;
using pressure_test::relative_residual;

using pressure_test::kAllNeumann;
using pressure_test::kSceneBC;
using pressure_test::pair_bc;

enum class Field { Blocky, TwoValue, Random };

// Cell coefficients on the grid, face conductances their harmonic means (as the coupler and
// bench_solver build them). Blocky: log-uniform in [1, contrast] on blocks x blocks (x blocks)
// pieces of the box; TwoValue: the same blocks, each 1 or contrast; Random: log-uniform per cell.
std::vector<double> make_cells(const Grid &g, Field field, double contrast, int blocks, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int bz = g.is2d() ? 1 : blocks;
  std::vector<double> block(static_cast<std::size_t>(blocks) * blocks * bz);
  for (double &v : block) v = field == Field::TwoValue ? (u(rng) < 0.5 ? 1.0 : contrast) : std::pow(contrast, u(rng));
  std::vector<double> cell(g.cells());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double &c = cell[g.index(i, j, k)];
        if (field == Field::Random) {
          c = std::pow(contrast, u(rng));
          continue;
        }
        const int bi = (2 * i + 1) * blocks / (2 * nx), bj = (2 * j + 1) * blocks / (2 * ny);
        const int bk = g.is2d() ? 0 : (2 * k + 1) * blocks / (2 * nz);
        c = block[bi + blocks * (bj + static_cast<std::size_t>(blocks) * bk)];
      }
  return cell;
}

PressureProblem make_problem(const Grid &g, const std::array<PressureBC, 6> &bc, const std::vector<double> &cell)
{
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  auto harmonic = [](double a, double b) { return 2 * a * b / (a + b); };
  PressureProblem p;
  p.grid = g;
  p.bc = bc;
  p.cx.resize(static_cast<std::size_t>(nx + 1) * ny * nz);
  p.cy.resize(static_cast<std::size_t>(nx) * (ny + 1) * nz);
  if (!g.is2d()) p.cz.resize(static_cast<std::size_t>(nx) * ny * (nz + 1));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i)
        p.cx[i + (nx + 1) * (j + static_cast<std::size_t>(ny) * k)] =
            harmonic(cell[g.index(std::max(i - 1, 0), j, k)], cell[g.index(std::min(i, nx - 1), j, k)]);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i)
        p.cy[i + nx * (j + static_cast<std::size_t>(ny + 1) * k)] =
            harmonic(cell[g.index(i, std::max(j - 1, 0), k)], cell[g.index(i, std::min(j, ny - 1), k)]);
  if (!g.is2d())
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          p.cz[i + nx * (j + static_cast<std::size_t>(ny) * k)] =
              harmonic(cell[g.index(i, j, std::max(k - 1, 0))], cell[g.index(i, j, std::min(k, nz - 1))]);
  return p;
}

PressureProblem make_problem(const Grid &g, const std::array<PressureBC, 6> &bc, Field field, double contrast,
                             int blocks = 8, unsigned seed = 5)
{
  return make_problem(g, bc, make_cells(g, field, contrast, blocks, seed));
}



// Every coarse operator equals P^T A_l P with P the 0/1 matrix of the level's aggregates,
// applied to random coarse vectors; level 0 is the pressure operator itself.
void expect_galerkin(const PressureProblem &p, const std::string &label)
{
  AggregationMultigrid mg(p);
  mg.set_coefficients(p);
  ASSERT_GE(mg.levels(), 3) << label;
  EXPECT_LE(mg.level_unknowns(mg.levels() - 1), AggregationMultigrid::kCoarsest) << label;
  const std::size_t n = p.grid.cells();
  std::vector<double> x = random_vector(n, 2), y0(n), y1(n);
  apply_pressure_operator(p, x.data(), y0.data());
  mg.apply_level(0, x.data(), y1.data());
  for (std::size_t c = 0; c < n; ++c) ASSERT_NEAR(y1[c], y0[c], 1e-12 * norm(y0)) << label;
  for (int l = 0; l + 1 < mg.levels(); ++l) {
    const std::vector<int> &agg = mg.aggregates(l);
    const int nf = mg.level_unknowns(l), nc = mg.level_unknowns(l + 1);
    ASSERT_EQ(static_cast<int>(agg.size()), nf);
    std::vector<int> size(nc, 0);
    for (int a : agg) {
      ASSERT_GE(a, 0);
      ASSERT_LT(a, nc);
      ++size[a];
    }
    for (int s : size) {
      EXPECT_GE(s, 1) << label << " level " << l;
      EXPECT_LE(s, p.grid.is2d() ? 4 : 8) << label << " level " << l;
    }
    const std::vector<double> e = random_vector(nc, 3 + l);
    std::vector<double> pe(nf), ape(nf), ptape(nc, 0.0), ae(nc);
    for (int i = 0; i < nf; ++i) pe[i] = e[agg[i]];
    mg.apply_level(l, pe.data(), ape.data());
    for (int i = 0; i < nf; ++i) ptape[agg[i]] += ape[i];
    mg.apply_level(l + 1, e.data(), ae.data());
    const double scale = norm(ptape);
    for (int I = 0; I < nc; ++I) ASSERT_NEAR(ae[I], ptape[I], 1e-12 * scale) << label << " level " << l + 1 << " unknown " << I;
  }
}

}    // namespace

TEST(Multigrid, CoarseOperatorsAreGalerkinProducts)
{
  // Constant blocks aligned with the boxes (box levels), per-cell random (pairwise from the
  // start), odd sizes, 2D and 3D, with and without the null space.
  expect_galerkin(make_problem(Grid({64, 64, 1}, {0, 0, 0}, {1, 1, 1}), kSceneBC, Field::Blocky, 100.0), "2D blocky");
  expect_galerkin(make_problem(Grid({37, 29, 1}, {0, 0, 0}, {2, 1, 1}), kSceneBC, Field::Random, 1e4), "2D random");
  expect_galerkin(make_problem(Grid({37, 29, 1}, {0, 0, 0}, {2, 1, 1}), kAllNeumann, Field::TwoValue, 1e4, 7),
                  "2D two-valued all-Neumann");
  expect_galerkin(make_problem(Grid({16, 16, 16}, {0, 0, 0}, {1, 1, 1}), kSceneBC, Field::Blocky, 100.0, 4), "3D blocky");
  expect_galerkin(make_problem(Grid({13, 11, 9}, {0, 0, 0}, {1, 1, 1}), kAllNeumann, Field::Random, 1e3),
                  "3D random all-Neumann");
}

TEST(Multigrid, AggregatesDoNotMixTheTwoValuesOfATwoValuedField)
{
  // 7 x 7 blocks on 64^2: jumps inside 2 x 2 boxes, so the first level must be coefficient
  // following; a pair across the jump would tie a 1e-4 region to a 1 region.
  const Grid g({64, 64, 1}, {0, 0, 0}, {1, 1, 1});
  const std::vector<double> cell = make_cells(g, Field::TwoValue, 1e4, 7, 5);
  const PressureProblem p = make_problem(g, kSceneBC, cell);
  AggregationMultigrid mg(p);
  mg.set_coefficients(p);
  const std::vector<int> &agg = mg.aggregates(0);
  std::vector<double> lo(mg.level_unknowns(1), 1e300), hi(mg.level_unknowns(1), 0.0);
  for (std::size_t c = 0; c < cell.size(); ++c) {
    lo[agg[c]] = std::min(lo[agg[c]], cell[c]);
    hi[agg[c]] = std::max(hi[agg[c]], cell[c]);
  }
  int mixed = 0;
  for (std::size_t I = 0; I < lo.size(); ++I) mixed += hi[I] > lo[I] ? 1 : 0;
  EXPECT_EQ(mixed, 0);
  // Fixed 2 x 2 boxes would mix: some box holds both values.
  int boxes_mixed = 0;
  for (int j = 0; j + 1 < g.ny(); j += 2)
    for (int i = 0; i + 1 < g.nx(); i += 2) {
      double bl = 1e300, bh = 0;
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          bl = std::min(bl, cell[g.index(i + di, j + dj, 0)]);
          bh = std::max(bh, cell[g.index(i + di, j + dj, 0)]);
        }
      boxes_mixed += bh > bl ? 1 : 0;
    }
  EXPECT_GT(boxes_mixed, 0);
}

TEST(Multigrid, PreconditionerIsPositive)
{
  for (const auto &bc : {kSceneBC, kAllNeumann}) {
    const Grid g({48, 40, 1}, {0, 0, 0}, {1, 1, 1});
    const PressureProblem p = make_problem(g, bc, Field::Random, 1e4);
    AggregationMultigrid mg(p);
    mg.set_coefficients(p);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      std::vector<double> r = random_vector(g.cells(), seed), z(g.cells());
      if (bc == kAllNeumann) {
        const double m = mean(r);
        for (double &v : r) v -= m;
      }
      mg.apply(r.data(), z.data());
      double rz = 0;
      for (std::size_t c = 0; c < r.size(); ++c) rz += r[c] * z[c];
      EXPECT_GT(rz, 0.0);
      for (double v : z) ASSERT_TRUE(std::isfinite(v));
    }
  }
}

namespace {

// mg (or the given multigrid variant) and fft solve the same problem to 1e-10; returns the
// multigrid solver's iterations.
int expect_agrees_with_fft(const PressureProblem &p, const std::string &label,
                           std::unique_ptr<PressureSolver> mg = nullptr)
{
  const double tol = 1e-10;
  const std::vector<double> b = random_vector(p.grid.cells(), 9);
  if (!mg) mg = make_pressure_solver("mg", {tol, 500});
  auto fft = make_pressure_solver("fft", {tol, 20000});
  EXPECT_EQ(mg->name(), "mg");
  mg->set_operator(p);
  fft->set_operator(p);
  std::vector<double> x(p.grid.cells(), 0.0), y(p.grid.cells(), 0.0);
  const SolveStats s = mg->solve(b, x);
  fft->solve(b, y);
  EXPECT_TRUE(s.converged) << label;
  EXPECT_LT(relative_residual(p, b, x), tol) << label;
  EXPECT_NEAR(s.residual, relative_residual(p, b, x), 1e-3 * tol) << label;
  if (!has_dirichlet(p)) EXPECT_NEAR(mean(x), 0.0, 1e-12 * norm(x)) << label;
  double diff = 0;
  for (std::size_t c = 0; c < x.size(); ++c) diff = std::max(diff, std::abs(x[c] - y[c]));
  EXPECT_LT(diff, 1e-6 * norm(y) / std::sqrt(static_cast<double>(y.size()))) << label;
  return s.iterations;
}

using Combination = std::array<int, 3>;    // kPairs indices on x, y, z

// The 16 pair combinations of a 2D grid (z unused: Neumann).
std::vector<Combination> all_2d_combinations()
{
  std::vector<Combination> combos;
  for (int px = 0; px < 4; ++px)
    for (int py = 0; py < 4; ++py) combos.push_back({px, py, 0});
  return combos;
}

// expect_agrees_with_fft on g for each combination (the multigrid solver from make_mg, or mg),
// each within max_iterations.
void expect_combinations_agree(const Grid &g, const std::vector<Combination> &combos, Field field, double contrast,
                               int blocks, int max_iterations,
                               const std::function<std::unique_ptr<PressureSolver>()> &make_mg = {})
{
  for (const Combination &cb : combos) {
    const std::string label = std::string(g.is2d() ? "2D " : "3D ") + std::to_string(cb[0]) + std::to_string(cb[1]) +
                              (g.is2d() ? "" : std::to_string(cb[2]));
    const PressureProblem p = make_problem(g, pair_bc(cb[0], cb[1], cb[2]), field, contrast, blocks);
    const int it = expect_agrees_with_fft(p, label, make_mg ? make_mg() : nullptr);
    EXPECT_LE(it, max_iterations) << label;
  }
}

}    // namespace

TEST(MgSolver, AgreesWithFftForEveryBoundaryCombination2D)
{
  expect_combinations_agree(Grid({45, 38, 1}, {0, 0, 0}, {1.5, 1, 1}), all_2d_combinations(), Field::Blocky, 100.0, 5,
                            40);
}

TEST(MgSolver, AgreesWithFftForBoundaryCombinations3D)
{
  // Every pair on every axis at least once, the all-Neumann and all-Dirichlet cases included.
  expect_combinations_agree(Grid({14, 12, 10}, {0, 0, 0}, {1.4, 1.2, 1}),
                            {{0, 0, 0}, {1, 1, 1}, {2, 3, 0}, {3, 2, 1}, {0, 1, 2}, {1, 0, 3}, {2, 2, 2}, {3, 3, 3}},
                            Field::Random, 100.0, 8, 40);
}

TEST(MgSolver, SetOperatorRebuildsTheLevels)
{
  const Grid g({40, 40, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem a = make_problem(g, kSceneBC, Field::Blocky, 100.0, 8, 1);
  const PressureProblem b = make_problem(g, kSceneBC, Field::Random, 1e4, 8, 2);
  auto reused = make_pressure_solver("mg", {1e-10, 500});
  reused->set_operator(a);
  reused->set_operator(b);
  auto fresh = make_pressure_solver("mg", {1e-10, 500});
  fresh->set_operator(b);
  const std::vector<double> rhs = random_vector(g.cells(), 4);
  std::vector<double> x(g.cells(), 0.0), y(g.cells(), 0.0);
  const SolveStats sx = reused->solve(rhs, x), sy = fresh->solve(rhs, y);
  EXPECT_EQ(sx.iterations, sy.iterations);
  for (std::size_t c = 0; c < x.size(); ++c) EXPECT_DOUBLE_EQ(x[c], y[c]);
  EXPECT_LT(relative_residual(b, rhs, x), 1e-10);
}

TEST(MgSolver, IterationsBoundedAndNearlyFlatUnderRefinementUpToContrast1e4)
{
  // fft-PCG needs ~sqrt(contrast) more iterations (about 1100 at 1e4 on the blocky field);
  // Jacobi-PCG doubles per refinement. mg: bounded counts, at most a few more on 128^2 than on
  // 32^2, for block-aligned, unaligned two-valued and per-cell random fields.
  struct Case {
    Field field;
    int blocks;
    const char *name;
  };
  for (const Case &cs : {Case{Field::Blocky, 8, "blocky"}, Case{Field::TwoValue, 7, "two-valued 7x7"},
                         Case{Field::Random, 8, "random"}})
    for (double contrast : {1e2, 1e4}) {
      int it[3];
      const int sizes[3] = {32, 64, 128};
      for (int s = 0; s < 3; ++s) {
        const Grid g({sizes[s], sizes[s], 1}, {0, 0, 0}, {1, 1, 1});
        const PressureProblem p = make_problem(g, kSceneBC, cs.field, contrast, cs.blocks);
        auto mg = make_pressure_solver("mg", {1e-10, 500});
        mg->set_operator(p);
        const std::vector<double> b = random_vector(g.cells(), 6);
        std::vector<double> x(g.cells(), 0.0);
        it[s] = mg->solve(b, x).iterations;
        EXPECT_LT(relative_residual(p, b, x), 1e-10);
      }
      std::printf("mg iterations %s contrast %g, 32^2 64^2 128^2: %d %d %d\n", cs.name, contrast, it[0], it[1], it[2]);
      for (int s = 0; s < 3; ++s) EXPECT_LE(it[s], 60) << cs.name << " " << contrast << " " << sizes[s];
      EXPECT_LE(it[2], it[0] + 15) << cs.name << " " << contrast;
    }
}

TEST(MgSolver, FftBetweenTwoCyclesIsNoBetterAtHighContrast)
{
  // The multiplicative FFT + multigrid variant (bench_solver fftmg): the constant-coefficient
  // solve over-corrects by up to c_max / cbar in the high-conductance regions, so at contrast
  // 1e4 it needs more iterations than the cycle alone (README: why FFTW is not the smoother).
  const Grid g({64, 64, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, kSceneBC, Field::Blocky, 1e4);
  const std::vector<double> b = random_vector(g.cells(), 8);
  MultigridPcgSolver plain({1e-10, 2000});
  HybridMultigridPcgSolver hybrid({1e-10, 2000}, AggregationMultigrid::kAllBoxLevels, 1,
                                  HybridMultigridPcgSolver::Hybrid::FftConstant);
  plain.set_operator(p);
  hybrid.set_operator(p);
  std::vector<double> x(g.cells(), 0.0), y(g.cells(), 0.0);
  const int ip = plain.solve(b, x).iterations, ih = hybrid.solve(b, y).iterations;
  std::printf("mg %d, fft between two mg cycles %d iterations\n", ip, ih);
  EXPECT_GT(ih, ip);
}

namespace {

using Hybrid = HybridMultigridPcgSolver::Hybrid;

std::unique_ptr<PressureSolver> hybrid_solver(Hybrid h, double tol = 1e-10)
{
  return std::make_unique<HybridMultigridPcgSolver>(SolverOptions{tol, 500}, AggregationMultigrid::kAllBoxLevels, 1, h);
}

int hybrid_iterations(Hybrid h, const PressureProblem &p, const std::string &label)
{
  auto solver = hybrid_solver(h);
  solver->set_operator(p);
  const std::vector<double> b = random_vector(p.grid.cells(), 6);
  std::vector<double> x(p.grid.cells(), 0.0);
  const SolveStats s = solver->solve(b, x);
  EXPECT_LT(relative_residual(p, b, x), 1e-10) << label;
  return s.iterations;
}

}    // namespace

TEST(MgSolver, BoundedFftHybridAgreesWithFftForBoundaryCombinations)
{
  // FFT step scaled by 1/c_max between two cycles: same solution as fft-PCG on variable
  // coefficients for every 2D pair combination and 3D ones with all-Neumann and all-Dirichlet.
  auto bounded = [] { return hybrid_solver(Hybrid::FftBounded); };
  expect_combinations_agree(Grid({45, 38, 1}, {0, 0, 0}, {1.5, 1, 1}), all_2d_combinations(), Field::Blocky, 100.0, 5,
                            30, bounded);
  expect_combinations_agree(Grid({14, 12, 10}, {0, 0, 0}, {1.4, 1.2, 1}), {{0, 0, 0}, {1, 1, 1}, {2, 3, 0}, {3, 2, 1}},
                            Field::Random, 1e4, 8, 40, bounded);
}

TEST(MgSolver, BoundedFftHybridIterationsFlatFrom64To256)
{
  // fft-PCG alone: ~116 iterations at contrast 100 and ~1160 at 1e4 on the blocky field; with
  // the coefficient-following cycles around it the count is bounded and nearly grid-independent.
  for (Field field : {Field::Blocky, Field::TwoValue, Field::Random})
    for (double contrast : {1e2, 1e4}) {
      const int sizes[3] = {64, 128, 256};
      int it[3];
      for (int s = 0; s < 3; ++s) {
        const Grid g({sizes[s], sizes[s], 1}, {0, 0, 0}, {1, 1, 1});
        const std::string label = "field " + std::to_string(static_cast<int>(field)) + " contrast " +
                                  std::to_string(contrast) + " " + std::to_string(sizes[s]) + "^2";
        it[s] = hybrid_iterations(Hybrid::FftBounded, make_problem(g, kSceneBC, field, contrast, 7), label);
        EXPECT_LE(it[s], 40) << label;
      }
      std::printf("fft between two mg cycles (1/c_max), field %d contrast %g, 64^2 128^2 256^2: %d %d %d\n",
                  static_cast<int>(field), contrast, it[0], it[1], it[2]);
      EXPECT_LE(it[2], it[0] + it[0] / 2) << static_cast<int>(field) << " " << contrast;
    }
}

TEST(MgSolver, BoundedFftStepNeverAddsIterationsAndSavesFew)
{
  // A <= c_max L, so z += (c_max L)^-1 (r - A z) never increases the A-norm of the error: with
  // it between the two cycles, CG needs no more iterations than with the two cycles alone. It
  // also saves at most a quarter of them (measured 0-3 of 16-22): the coefficient-following
  // cycles do the work (README: why fft is not made a two-level method around FFTW).
  const Grid g({96, 96, 1}, {0, 0, 0}, {1, 1, 1});
  for (Field field : {Field::Blocky, Field::Random})
    for (const auto &bc : {kSceneBC, kAllNeumann})
      for (double contrast : {1e2, 1e4}) {
        const PressureProblem p = make_problem(g, bc, field, contrast, 7);
        const std::string label = "field " + std::to_string(static_cast<int>(field)) + " contrast " + std::to_string(contrast) +
                                  (bc == kAllNeumann ? " all-Neumann" : " scene");
        const int with_fft = hybrid_iterations(Hybrid::FftBounded, p, label);
        const int two_cycles = hybrid_iterations(Hybrid::SecondCycle, p, label);
        std::printf("%s: two cycles %d, with the FFT step between them %d iterations\n", label.c_str(), two_cycles,
                    with_fft);
        EXPECT_LE(with_fft, two_cycles) << label;
        EXPECT_GE(with_fft, two_cycles - two_cycles / 4) << label;
      }
}

TEST(MgSolver, SmallGridIsOneExactLevel)
{
  // At most kCoarsest cells: the coarsest level is the grid, one exact solve, one iteration.
  const Grid g({12, 10, 1}, {0, 0, 0}, {1, 1, 1});
  for (const auto &bc : {kSceneBC, kAllNeumann}) {
    const PressureProblem p = make_problem(g, bc, Field::Random, 1e4);
    AggregationMultigrid mg(p);
    mg.set_coefficients(p);
    EXPECT_EQ(mg.levels(), 1);
    EXPECT_LE(expect_agrees_with_fft(p, "12x10"), 2);
  }
}
