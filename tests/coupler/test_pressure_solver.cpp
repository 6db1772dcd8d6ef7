// Pressure solver: the FFT preconditioner is the exact inverse for constant coefficients with
// every boundary-condition pair, PCG reaches the tolerance (residual recomputed here with
// apply_pressure_operator) for every solver, a manufactured solution converges at second
// order, fft-PCG iterations do not grow with the grid, and errors carry their numbers.
#include "pressure_test_helpers.h"
#include "cfddem/errors.h"
#include "cfddem/pressure_solver.h"

#include "solver/deflation.h"
#include "solver/fft_poisson.h"
#include "solver/pcg_solvers.h"
#include "solver/pressure_internal.h"
#include "solver/pressure_kernels.h"
#include "solver_research.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

using namespace cfddem;

namespace {

using pressure_test::has_dirichlet;
using pressure_test::iterations_to_tol;
using pressure_test::mean;
using pressure_test::norm;
using pressure_test::random_vector;
using pressure_test::relative_residual;

constexpr double kPi = 3.14159265358979323846;
using Coefficient = std::function<double(double, double, double)>;    // c at a face centre

// Face conductances sampled at the face centres of the grid.
PressureProblem make_problem(const Grid &g, const std::array<PressureBC, 6> &bc, const Coefficient &c)
{
  PressureProblem p;
  p.grid = g;
  p.bc = bc;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double zc = 0.5 * (g.lo[2] + g.hi[2]);
  auto zcen = [&](int k) { return g.is2d() ? zc : g.centre(2, k); };
  p.cx.resize(static_cast<std::size_t>(nx + 1) * ny * nz);
  p.cy.resize(static_cast<std::size_t>(nx) * (ny + 1) * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i) p.cx[i + (nx + 1) * (j + ny * k)] = c(g.lo[0] + i * g.h(0), g.centre(1, j), zcen(k));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i) p.cy[i + nx * (j + (ny + 1) * k)] = c(g.centre(0, i), g.lo[1] + j * g.h(1), zcen(k));
  if (!g.is2d()) {
    p.cz.resize(static_cast<std::size_t>(nx) * ny * (nz + 1));
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) p.cz[i + nx * (j + ny * k)] = c(g.centre(0, i), g.centre(1, j), g.lo[2] + k * g.h(2));
  }
  return p;
}

// Piecewise-constant field on 8 x 8 (x 8) blocks of the box with log-uniform values in
// [1, contrast]: the same physical field on every grid.
Coefficient blocky(const Grid &g, double contrast, unsigned seed = 7)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto values = std::make_shared<std::vector<double>>(512);
  for (double &v : *values) v = std::pow(contrast, u(rng));
  (*values)[0] = 1.0;
  (*values)[1] = contrast;    // both ends of the range present
  return [g, values](double x, double y, double z) {
    auto block = [&](int a, double v) {
      const int b = static_cast<int>(8.0 * (v - g.lo[a]) / (g.hi[a] - g.lo[a]) + 1e-9);
      return b < 0 ? 0 : (b > 7 ? 7 : b);
    };
    const int bz = g.is2d() ? 0 : block(2, z);
    return (*values)[block(0, x) + 8 * (block(1, y) + 8 * bz)];
  };
}



const PressureBC N = PressureBC::Neumann, D = PressureBC::Dirichlet;
using pressure_test::kAllNeumann;
using pressure_test::kSceneBC;
using pressure_test::pair_bc;
using pressure_test::pair_name;

// The unit-coefficient FFT inverse, scaled by 1/c, applied to A x for constant c, returns x.
// row_block: rows per FFTW call of the DFT rows (0: FftPoisson's choice).
void expect_fft_exact(const Grid &g, const std::array<PressureBC, 6> &bc, const std::string &label, int row_block = 0)
{
  const double c = 2.5;
  const PressureProblem p = make_problem(g, bc, [c](double, double, double) { return c; });
  std::vector<double> x = random_vector(g.cells(), 11);
  if (!has_dirichlet(p)) {
    const double m = mean(x);
    for (double &v : x) v -= m;
  }
  std::vector<double> b(g.cells()), z(g.cells());
  apply_pressure_operator(p, x.data(), b.data());
  double xmax = 0;
  for (double v : x) xmax = std::max(xmax, std::abs(v));
  // Condition number of L on the space it inverts (the constant mode excluded if singular),
  // from the eigenvalues of every mode.
  double lmin = 0, lmax = 0;
  const int dims = g.is2d() ? 2 : 3;
  for (int k = 0; k < (dims == 3 ? g.nz() : 1); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const int mode[3] = {i, j, k};
        double lambda = 0;
        for (int a = 0; a < dims; ++a)
          lambda += solver_kernels::laplacian_eigenvalue(bc[2 * a], bc[2 * a + 1], mode[a], g.n[a], g.h(a));
        if (lambda <= 0) continue;
        lmin = lmin == 0 ? lambda : std::min(lmin, lambda);
        lmax = std::max(lmax, lambda);
      }
  const double kappa = lmax / lmin;
  using Transforms = FftPoisson::Transforms;
  struct Variant {
    FftPoisson::Mode mode;
    Transforms transforms;
    const char *name;
  };
  const Variant variants[] = {{FftPoisson::Mode::Transform, Transforms::Dft, "transforms"},
                              {FftPoisson::Mode::Tridiagonal, Transforms::Dft, "tridiagonal, DFT rows"},
                              {FftPoisson::Mode::Tridiagonal, Transforms::R2r, "tridiagonal, r2r"}};
  for (const auto precision : {FftPoisson::Precision::Double, FftPoisson::Precision::Single})
    for (const Variant &v : variants) {
      FftPoisson fft(p, FFTW_ESTIMATE, v.mode, precision, v.transforms, row_block);
      if (fft.dft_rows() && row_block > 0) EXPECT_EQ(fft.row_block(), std::min(row_block, g.ny())) << label;
      // DFT rows: 2D tridiagonal, any n for the half-wave pairs, even n for the quarter-wave ones.
      const bool quarter_wave = p.bc[0] != p.bc[1];
      EXPECT_EQ(fft.dft_rows(), v.transforms == Transforms::Dft && v.mode == FftPoisson::Mode::Tridiagonal &&
                                    g.is2d() && (!quarter_wave || g.nx() % 2 == 0))
          << label;
      // Twice: nothing left over from one application may change the next.
      fft.apply(b.data(), z.data(), 1.0 / c);
      fft.apply(b.data(), z.data(), 1.0 / c);
      double err = 0;
      for (std::size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(z[i] - x[i]));
      const std::string what = label + " (" + v.name +
                               (precision == FftPoisson::Precision::Double ? ", double)" : ", single)");
      if (precision == FftPoisson::Precision::Double) {
        EXPECT_LT(err, 1e-11) << what;    // round-off of double
      } else {
        // Exact up to float rounding amplified by at most the condition of L (measured here:
        // err / max|x| between 1e-7 and 4.4e-6, at most 0.06 FLT_EPSILON kappa).
        EXPECT_LT(err, FLT_EPSILON * kappa * xmax) << what << ", kappa " << kappa;
        EXPECT_GT(err, 1e-9 * xmax) << what;    // it really ran in float
      }
    }
}

}    // namespace

TEST(PressureOperator, StencilMatchesHandComputedValues)
{
  // 3 x 2 cells, h = (0.5, 0.25); Dirichlet on xlo only; c = 1 + face index.
  Grid g({3, 2, 1}, {0, 0, 0}, {1.5, 0.5, 1});
  PressureProblem p = make_problem(g, {D, N, N, N, N, N}, [](double, double, double) { return 1.0; });
  for (std::size_t f = 0; f < p.cx.size(); ++f) p.cx[f] = 1.0 + f;
  for (std::size_t f = 0; f < p.cy.size(); ++f) p.cy[f] = 10.0 + f;
  std::vector<double> x{1, 2, 4, 8, 16, 32}, y(6);
  apply_pressure_operator(p, x.data(), y.data());
  // Cell (0,0): Dirichlet xlo face cx[0] = 1: 2*1/0.25*1; east cx[1] = 2: 2/0.25*(1-2);
  // north cy[3] = 13: 13/0.0625*(1-8).
  EXPECT_DOUBLE_EQ(y[0], 2.0 * 1 / 0.25 * 1 + 2.0 / 0.25 * (1 - 2) + 13.0 / 0.0625 * (1 - 8));
  // Cell (1,1): west cx[5] = 6, east cx[6] = 7, south cy[4] = 14, north face is Neumann.
  EXPECT_DOUBLE_EQ(y[4], 6.0 / 0.25 * (16 - 8) + 7.0 / 0.25 * (16 - 32) + 14.0 / 0.0625 * (16 - 2));
  // Symmetry: x.A e == e.A x for random vectors.
  const std::vector<double> u = random_vector(6, 1), v = random_vector(6, 2);
  std::vector<double> au(6), av(6);
  apply_pressure_operator(p, u.data(), au.data());
  apply_pressure_operator(p, v.data(), av.data());
  double uav = 0, vau = 0;
  for (int i = 0; i < 6; ++i) {
    uav += u[i] * av[i];
    vau += v[i] * au[i];
  }
  EXPECT_NEAR(uav, vau, 1e-12 * std::abs(uav));
}

// The PCG's direction updates fused into the operator's pass (row by row ahead of the
// stencil) give exactly what the separate passes give, on grids with one row, one column and
// planes, and where the update must run a whole plane ahead (3D).
TEST(PressureOperator, FusedDirectionUpdatesMatchTheSeparatePassesBitForBit)
{
  const Grid grids[] = {Grid({7, 5, 1}, {0, 0, 0}, {1.4, 1, 1}), Grid({1, 4, 1}, {0, 0, 0}, {0.25, 1, 1}),
                        Grid({6, 1, 1}, {0, 0, 0}, {1.5, 0.25, 1}), Grid({5, 4, 3}, {0, 0, 0}, {1, 0.8, 0.6}),
                        Grid({3, 1, 4}, {0, 0, 0}, {0.75, 0.25, 1})};
  for (const Grid &g : grids) {
    PressureProblem p = make_problem(g, kSceneBC, [](double, double, double) { return 1.0; });
    unsigned seed = 20;
    for (auto *c : {&p.cx, &p.cy, &p.cz}) {
      const std::vector<double> u = random_vector(c->size(), seed++);
      for (std::size_t f = 0; f < c->size(); ++f) (*c)[f] = std::pow(100.0, 0.5 * (u[f] + 1));
    }
    const std::size_t n = g.cells();
    const std::vector<double> z = random_vector(n, 3), p0 = random_vector(n, 4), w0 = random_vector(n, 5);
    const double alpha = 0.37, beta = 0.81;
    const std::string label = std::to_string(g.nx()) + "x" + std::to_string(g.ny()) + "x" + std::to_string(g.nz());

    std::vector<double> x = p0, y(n), x_ref = z, y_ref(n);
    const double dot_ref = solver_detail::apply_operator_dot(p, x_ref.data(), y_ref.data());
    EXPECT_EQ(solver_detail::copy_apply_operator_dot(p, z.data(), x.data(), y.data()), dot_ref) << label;
    EXPECT_EQ(x, x_ref) << label;
    EXPECT_EQ(y, y_ref) << label;

    std::vector<double> w = w0, w_ref = w0;
    x = p0;
    x_ref = p0;
    for (std::size_t c = 0; c < n; ++c) {
      w_ref[c] += alpha * x_ref[c];
      x_ref[c] = z[c] + beta * x_ref[c];
    }
    const double step_ref = solver_detail::apply_operator_dot(p, x_ref.data(), y_ref.data());
    EXPECT_EQ(solver_detail::step_apply_operator_dot(p, alpha, w.data(), z.data(), beta, x.data(), y.data()),
              step_ref)
        << label;
    EXPECT_EQ(w, w_ref) << label;
    EXPECT_EQ(x, x_ref) << label;
    EXPECT_EQ(y, y_ref) << label;
  }
}

TEST(FftPreconditioner, ExactForConstantCoefficientEveryBoundaryPair2D)
{
  // Unequal spacings and sizes so that a swapped axis or kind shows up.
  // One cell across either axis: a single transform point, or a single tridiagonal row.
  for (const Grid &line : {Grid({1, 5, 1}, {0, 0, 0}, {1, 1, 1}), Grid({5, 1, 1}, {0, 0, 0}, {1, 1, 1})})
    for (const auto &bc : {kSceneBC, kAllNeumann})
      for (int block : {0, 2}) expect_fft_exact(line, bc, "single row or column, block " + std::to_string(block), block);
  // Even and odd nx: the quarter-wave DFT rows need an even n (odd: r2r).
  for (const Grid &g : {Grid({12, 9, 1}, {0, 0, 0}, {1.3, 0.7, 0.01}), Grid({11, 8, 1}, {0, 0, 0}, {0.9, 1.1, 0.01})})
    for (int px = 0; px < 4; ++px)
      for (int py = 0; py < 4; ++py) {
        const std::array<PressureBC, 6> bc = pair_bc(px, py, 1);
        const std::string label = "nx " + std::to_string(g.nx()) + ", x " + pair_name(px) + ", y " + pair_name(py);
        expect_fft_exact(g, bc, label);
        // The DFT rows go through the grid in blocks of rows: one row per block, blocks with a
        // shorter last one (9 rows in blocks of 2 and 4, 8 rows in 3s: also with odd nx), and
        // whole blocks (8 rows in 2s and 4s).
        for (int block : {1, 2, 3, 4})
          expect_fft_exact(g, bc, label + ", blocks of " + std::to_string(block), block);
      }
}

TEST(FftPreconditioner, ExactForConstantCoefficientEveryBoundaryPair3D)
{
  const Grid g({7, 6, 5}, {0, 0, 0}, {1.0, 0.8, 0.45});
  for (int px = 0; px < 4; ++px)
    for (int py = 0; py < 4; ++py)
      for (int pz = 0; pz < 4; ++pz) {
        expect_fft_exact(g, pair_bc(px, py, pz), "x " + pair_name(px) + ", y " + pair_name(py) + ", z " + pair_name(pz));
      }
}

TEST(FftPreconditioner, MixedPairsUseQuarterWaveTransforms)
{
  const Grid g({8, 8, 8}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, {N, D, D, N, N, N}, [](double, double, double) { return 1.0; });
  FftPoisson fft(p, FFTW_ESTIMATE, FftPoisson::Mode::Transform);
  EXPECT_EQ(fft.transformed_axes(), 3);
  EXPECT_EQ(fft.forward_kind(0), FFTW_REDFT11);
  EXPECT_EQ(fft.inverse_kind(0), FFTW_REDFT11);
  EXPECT_EQ(fft.forward_kind(1), FFTW_RODFT11);
  EXPECT_EQ(fft.forward_kind(2), FFTW_REDFT10);
  EXPECT_EQ(fft.inverse_kind(2), FFTW_REDFT01);
  FftPoisson line(p, FFTW_ESTIMATE, FftPoisson::Mode::Tridiagonal);
  EXPECT_EQ(line.transformed_axes(), 2);    // z by the tridiagonal solve
  EXPECT_EQ(line.forward_kind(1), FFTW_RODFT11);
}

TEST(PressureSolver, FftPcgSolvesConstantCoefficientInOneIteration)
{
  for (const auto &bc : {kSceneBC, kAllNeumann}) {
    const Grid g({40, 24, 1}, {0, 0, 0}, {2.0, 1.0, 0.002});
    const PressureProblem p = make_problem(g, bc, [](double, double, double) { return 3e-4; });
    auto solver = make_pressure_solver("fft", {1e-12, 50});
    solver->set_operator(p);
    const std::vector<double> b = random_vector(g.cells(), 5);
    std::vector<double> x(g.cells(), 0.0);
    const SolveStats s = solver->solve(b, x);
    EXPECT_EQ(s.iterations, 1);
    EXPECT_LT(relative_residual(p, b, x), 1e-12);
  }
}

namespace {
struct SolverCase {
  Grid grid;
  std::array<PressureBC, 6> bc;
  std::string label;
};
// The solver tests' 2D (48 x 40) and 3D (14 x 12 x 10) grids with the scene's and all-Neumann
// conditions; mixed adds pairs that take the quarter-wave transforms and all-Dirichlet.
std::vector<SolverCase> solver_cases(bool mixed)
{
  const Grid g2({48, 40, 1}, {0, 0, 0}, {1.2, 1.0, 0.002});
  const Grid g3({14, 12, 10}, {0, 0, 0}, {1.4, 1.2, 1.0});
  std::vector<SolverCase> cases{{g2, kSceneBC, "2D scene"}, {g2, kAllNeumann, "2D all-Neumann"},
                                {g3, kSceneBC, "3D scene"}, {g3, kAllNeumann, "3D all-Neumann"}};
  if (mixed) {
    cases.push_back({g2, {N, D, D, N, N, N}, "2D ND, DN"});
    cases.push_back({g2, {D, D, D, D, N, N}, "2D all-Dirichlet"});
    cases.push_back({g3, {N, D, N, N, D, N}, "3D ND, NN, DN"});
  }
  return cases;
}
}    // namespace

TEST(PressureSolver, AllSolversReachToleranceOnVariableCoefficients)
{
  const double tol = 1e-10;
  for (const SolverCase &cs : solver_cases(false)) {
    const Coefficient block = blocky(cs.grid, 100.0);
    const PressureProblem p = make_problem(cs.grid, cs.bc, [&](double x, double y, double z) {
      return block(x, y, z) * (1.0 + 0.3 * std::sin(5 * x) * std::cos(3 * y + z));
    });
    const std::vector<double> b = random_vector(cs.grid.cells(), 3);
    std::vector<std::vector<double>> solutions;
    for (const std::string &name : pressure_solver_names()) {
      auto solver = make_pressure_solver(name, {tol, 5000});
      EXPECT_EQ(solver->name(), name);
      solver->set_operator(p);
      std::vector<double> x(cs.grid.cells(), 0.0);
      const SolveStats s = solver->solve(b, x);
      EXPECT_TRUE(s.converged);
      EXPECT_GT(s.iterations, 1) << name;
      const double res = relative_residual(p, b, x);
      EXPECT_LT(res, tol) << name << " " << cs.label;
      EXPECT_NEAR(s.residual, res, 1e-3 * tol) << name << " " << cs.label;
      if (cs.bc == kAllNeumann) {
        EXPECT_NEAR(mean(x), 0.0, 1e-12 * norm(x)) << name;
      }
      solutions.push_back(x);
    }
    for (std::size_t s = 1; s < solutions.size(); ++s) {
      double diff = 0;
      for (std::size_t c = 0; c < solutions[0].size(); ++c) diff = std::max(diff, std::abs(solutions[s][c] - solutions[0][c]));
      EXPECT_LT(diff, 1e-6 * norm(solutions[0]) / std::sqrt(solutions[0].size())) << cs.label;
    }
  }
}

TEST(PressureSolver, InitialGuessAndNewCoefficientsAreUsed)
{
  const Grid g({32, 32, 1}, {0, 0, 0}, {1, 1, 1});
  auto solver = make_pressure_solver("fft", {1e-10, 500});
  const PressureProblem p1 = make_problem(g, kSceneBC, blocky(g, 10.0, 1));
  const PressureProblem p2 = make_problem(g, kSceneBC, blocky(g, 10.0, 2));
  const std::vector<double> b = random_vector(g.cells(), 9);
  solver->set_operator(p1);
  std::vector<double> x(g.cells(), 0.0);
  solver->solve(b, x);
  // Solved already: the exact solution as the guess needs no iteration.
  std::vector<double> again = x;
  EXPECT_EQ(solver->solve(b, again).iterations, 0);
  solver->set_operator(p2);
  EXPECT_GT(solver->solve(b, again).iterations, 0);
  EXPECT_LT(relative_residual(p2, b, again), 1e-10);
}

namespace {
// -div(c grad p) = f on [0,1]^2 with p = sin(pi x) cos(pi y) (p = 0 on x = 0, 1; dp/dy = 0 on
// y = 0, 1) and c = 1 + 0.5 sin(2 pi x + 1) sin(3 y); returns the max error at the centres.
double manufactured_error_2d(int n)
{
  const Grid g({n, n, 1}, {0, 0, 0}, {1, 1, 1});
  auto c = [](double x, double y) { return 1.0 + 0.5 * std::sin(2 * kPi * x + 1) * std::sin(3 * y); };
  const PressureProblem p = make_problem(g, {D, D, N, N, N, N}, [&](double x, double y, double) { return c(x, y); });
  std::vector<double> f(g.cells()), exact(g.cells()), x(g.cells(), 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double X = g.centre(0, i), Y = g.centre(1, j);
      const double cx = kPi * std::cos(2 * kPi * X + 1) * std::sin(3 * Y);    // dc/dx
      const double cy = 1.5 * std::sin(2 * kPi * X + 1) * std::cos(3 * Y);    // dc/dy
      const double px = kPi * std::cos(kPi * X) * std::cos(kPi * Y), py = -kPi * std::sin(kPi * X) * std::sin(kPi * Y);
      const double lap = -2 * kPi * kPi * std::sin(kPi * X) * std::cos(kPi * Y);
      f[g.index(i, j, 0)] = -(cx * px + cy * py + c(X, Y) * lap);
      exact[g.index(i, j, 0)] = std::sin(kPi * X) * std::cos(kPi * Y);
    }
  auto solver = make_pressure_solver("fft", {1e-11, 500});
  solver->set_operator(p);
  solver->solve(f, x);
  double err = 0;
  for (std::size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(x[i] - exact[i]));
  return err;
}

// 3D, all three kinds of axis: p = cos(pi x) sin(pi y/2) cos(pi z/2): Neumann on both x faces,
// Dirichlet ylo / Neumann yhi, Neumann zlo / Dirichlet zhi; c = exp(x y) + z.
double manufactured_error_3d(int n)
{
  const Grid g({n, n, n}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, {N, N, D, N, N, D}, [](double x, double y, double z) { return std::exp(x * y) + z; });
  std::vector<double> f(g.cells()), exact(g.cells()), x(g.cells(), 0.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double X = g.centre(0, i), Y = g.centre(1, j), Z = g.centre(2, k);
        const double c = std::exp(X * Y) + Z, cx = Y * std::exp(X * Y), cy = X * std::exp(X * Y), cz = 1.0;
        const double a = std::cos(kPi * X), b = std::sin(kPi * Y / 2), d = std::cos(kPi * Z / 2);
        const double px = -kPi * std::sin(kPi * X) * b * d, py = a * kPi / 2 * std::cos(kPi * Y / 2) * d;
        const double pz = -a * b * kPi / 2 * std::sin(kPi * Z / 2);
        const double lap = -(kPi * kPi + kPi * kPi / 4 + kPi * kPi / 4) * a * b * d;
        f[g.index(i, j, k)] = -(cx * px + cy * py + cz * pz + c * lap);
        exact[g.index(i, j, k)] = a * b * d;
      }
  auto solver = make_pressure_solver("fft", {1e-13, 500});
  solver->set_operator(p);
  solver->solve(f, x);
  double err = 0;
  for (std::size_t i = 0; i < x.size(); ++i) err = std::max(err, std::abs(x[i] - exact[i]));
  return err;
}
}    // namespace

TEST(PressureSolver, ManufacturedSolutionConvergesAtSecondOrder2D)
{
  const double e1 = manufactured_error_2d(32), e2 = manufactured_error_2d(64), e3 = manufactured_error_2d(128);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  RecordProperty("order_32_64", std::to_string(o1));
  RecordProperty("order_64_128", std::to_string(o2));
  std::printf("2D max errors %.3e %.3e %.3e, orders %.3f %.3f\n", e1, e2, e3, o1, o2);
  EXPECT_GT(o1, 1.8) << "errors " << e1 << " " << e2;
  EXPECT_GT(o2, 1.8) << "errors " << e2 << " " << e3;
  EXPECT_LT(o2, 2.3);
  EXPECT_LT(e3, 1e-3);
}

TEST(PressureSolver, ManufacturedSolutionConvergesAtSecondOrder3D)
{
  const double e1 = manufactured_error_3d(12), e2 = manufactured_error_3d(24);
  const double order = std::log2(e1 / e2);
  std::printf("3D max errors %.3e %.3e, order %.3f\n", e1, e2, order);
  EXPECT_GT(order, 1.8) << "errors " << e1 << " " << e2;
  EXPECT_LT(order, 2.3);
}

namespace {
int iterations(const std::string &name, int n, double contrast)
{
  const Grid g({n, n, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, kSceneBC, blocky(g, contrast));
  auto solver = make_pressure_solver(name, {1e-10, 20000});
  solver->set_operator(p);
  const std::vector<double> b = random_vector(g.cells(), 4);
  std::vector<double> x(g.cells(), 0.0);
  const SolveStats s = solver->solve(b, x);
  EXPECT_LT(relative_residual(p, b, x), 1e-10);
  for (double v : x) EXPECT_TRUE(std::isfinite(v));
  return s.iterations;
}
}    // namespace

TEST(PressureSolver, FftPcgIterationsDoNotGrowWithTheGrid)
{
  const int i32 = iterations("fft", 32, 100.0), i256 = iterations("fft", 256, 100.0);
  RecordProperty("fft_iterations_32", i32);
  RecordProperty("fft_iterations_256", i256);
  std::printf("fft iterations 32^2 -> 256^2: %d -> %d\n", i32, i256);
  EXPECT_LT(static_cast<double>(i256) / i32, 1.5) << i32 << " -> " << i256;
  // Jacobi on the same problems grows like 1/h: the test can tell the two apart.
  const int j32 = iterations("jacobi", 32, 100.0), j256 = iterations("jacobi", 256, 100.0);
  std::printf("jacobi iterations 32^2 -> 256^2: %d -> %d\n", j32, j256);
  EXPECT_GT(static_cast<double>(j256) / j32, 4.0) << j32 << " -> " << j256;
}

TEST(PressureSolver, HighContrastStaysFiniteWithBoundedIterations)
{
  // kappa <= contrast: CG iterations grow like sqrt(contrast), so 100x the contrast may cost
  // up to about 10x the iterations, and no more (finite, converged: checked in iterations()).
  const int i100 = iterations("fft", 128, 1e2), i10000 = iterations("fft", 128, 1e4);
  RecordProperty("fft_iterations_128_contrast_1e2", i100);
  RecordProperty("fft_iterations_128_contrast_1e4", i10000);
  std::printf("fft iterations 128^2, contrast 1e2 -> 1e4: %d -> %d\n", i100, i10000);
  EXPECT_LT(i10000, 15 * i100) << i100 << " -> " << i10000;
  EXPECT_LT(i10000, 2000);
}

namespace {
// SolverOptions with the fft-only settings.
SolverOptions fft_options(double tol, int maxiter, FftPrecision precision, int deflation_block = 0)
{
  SolverOptions o{tol, maxiter};
  o.fft_precision = precision;
  o.deflation_block = deflation_block;
  return o;
}
}    // namespace

TEST(PressureSolver, SinglePrecisionPreconditionerReachesTolAndAgreesWithDouble)
{
  // Float transforms and sweeps, CG in double with the flexible beta: the same tolerance is
  // reached on the true residual and the solution is the double path's to solver accuracy.
  const double tol = 1e-10;
  for (const SolverCase &cs : solver_cases(true)) {
    for (const double contrast : {1e2, 1e4}) {
      const PressureProblem p = make_problem(cs.grid, cs.bc, blocky(cs.grid, contrast));
      const std::vector<double> b = random_vector(cs.grid.cells(), 8);
      std::vector<double> x[2];
      int its[2] = {0, 0};
      for (int single = 0; single < 2; ++single) {
        auto solver = make_pressure_solver(
            "fft", fft_options(tol, 5000, single ? FftPrecision::Single : FftPrecision::Double));
        solver->set_operator(p);
        x[single].assign(cs.grid.cells(), 0.0);
        const SolveStats s = solver->solve(b, x[single]);
        its[single] = s.iterations;
        const double res = relative_residual(p, b, x[single]);
        EXPECT_TRUE(s.converged) << cs.label;
        EXPECT_LT(res, tol) << cs.label << (single ? " single" : " double");
        EXPECT_NEAR(s.residual, res, 1e-3 * tol) << cs.label;
        if (cs.bc == kAllNeumann) {
          EXPECT_NEAR(mean(x[single]), 0.0, 1e-12 * norm(x[single])) << cs.label;
        }
      }
      std::printf("%s, contrast %g: fft double %d, single %d iterations\n", cs.label.c_str(), contrast, its[0], its[1]);
      // Same discrete solution: both residuals are below tol, so they differ by at most about
      // kappa(A) tol relative (kappa <= contrast times that of L).
      double diff = 0;
      for (std::size_t c = 0; c < x[0].size(); ++c) diff = std::max(diff, std::abs(x[1][c] - x[0][c]));
      EXPECT_LT(diff, 1e-6 * norm(x[0]) / std::sqrt(x[0].size())) << cs.label;
      EXPECT_LE(its[1], its[0] + std::max(3, its[0] / 5)) << cs.label << ", contrast " << contrast;
    }
  }
}

TEST(PressureSolver, DftRowsAndR2rRowsGiveTheSameIterations)
{
  // The same preconditioner to round-off: the same iterations within a few, same solution.
  const Grid g({64, 48, 1}, {0, 0, 0}, {1.0, 0.75, 0.002});
  for (const auto &bc : {kSceneBC, kAllNeumann, std::array<PressureBC, 6>{D, D, N, N, N, N},
                         std::array<PressureBC, 6>{N, D, D, N, N, N}}) {
    const PressureProblem p = make_problem(g, bc, blocky(g, 1e3));
    const std::vector<double> b = random_vector(g.cells(), 6);
    std::vector<double> x[2];
    int its[2];
    for (int r2r = 0; r2r < 2; ++r2r) {
      FftPcgSolver solver({1e-10, 5000}, FftPcgSolver::Scaling::Constant, FFTW_ESTIMATE, FftPoisson::Mode::Tridiagonal,
                          r2r ? FftPoisson::Transforms::R2r : FftPoisson::Transforms::Dft);
      solver.set_operator(p);
      x[r2r].assign(g.cells(), 0.0);
      its[r2r] = solver.solve(b, x[r2r]).iterations;
      EXPECT_LT(relative_residual(p, b, x[r2r]), 1e-10);
    }
    std::printf("contrast 1e3: fft %d (DFT rows), %d (r2r) iterations\n", its[0], its[1]);
    // Round-off differs, and CG's iteration count at this contrast reacts to it a little.
    EXPECT_LE(std::abs(its[0] - its[1]), 3);
    double diff = 0;
    for (std::size_t c = 0; c < x[0].size(); ++c) diff = std::max(diff, std::abs(x[1][c] - x[0][c]));
    EXPECT_LT(diff, 1e-7 * norm(x[0]) / std::sqrt(x[0].size()));
  }
}

TEST(PressureSolver, SinglePrecisionIterationsStayCloseToDoubleOnLargerGrids)
{
  // 128^2 scene, blocky contrast 1e2: within a few iterations of the double preconditioner.
  const Grid g({128, 128, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, kSceneBC, blocky(g, 1e2));
  const std::vector<double> b = random_vector(g.cells(), 4);
  int its[2];
  for (int single = 0; single < 2; ++single) {
    auto solver =
        make_pressure_solver("fft", fft_options(1e-10, 5000, single ? FftPrecision::Single : FftPrecision::Double));
    its[single] = iterations_to_tol(*solver, p, b, 1e-10);
  }
  std::printf("128^2, contrast 1e2: fft double %d, single %d iterations\n", its[0], its[1]);
  EXPECT_LE(its[1], its[0] + 3);
}

TEST(PressureSolver, UnknownNameListsTheValidOnes)
{
  try {
    make_pressure_solver("multigrid", {});
    FAIL() << "no ConfigError";
  } catch (const ConfigError &e) {
    EXPECT_STREQ(e.what(), "unknown pressure solver 'multigrid' (use fft, jacobi, eigen-ic or mg)");
  }
  EXPECT_THROW(make_pressure_solver("fft", {0.0, 10}), ConfigError);
  EXPECT_THROW(make_pressure_solver("fft", {1e-8, 0}), ConfigError);
}

TEST(PressureSolver, NonConvergenceReportsIterationsResidualAndTolerance)
{
  const Grid g({64, 64, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, kSceneBC, blocky(g, 100.0));
  const std::vector<double> b = random_vector(g.cells(), 4);
  for (const std::string &name : pressure_solver_names()) {
    auto solver = make_pressure_solver(name, {1e-10, 2});
    solver->set_operator(p);
    std::vector<double> x(g.cells(), 0.0);
    try {
      solver->solve(b, x);
      FAIL() << name << ": no SolverError";
    } catch (const SolverError &e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      EXPECT_NE(msg.find("no convergence after 2 iterations, residual "), std::string::npos) << msg;
      EXPECT_NE(msg.find(" > tol 1e-10"), std::string::npos) << msg;
      const double r = std::stod(msg.substr(msg.find("residual ") + 9));
      EXPECT_GT(r, 1e-10) << msg;
      EXPECT_LT(r, 1.0) << msg;
    }
  }
}

TEST(PressureSolver, NonFiniteOrBadInputIsRejected)
{
  const Grid g({16, 8, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, kSceneBC, [](double, double, double) { return 1.0; });
  for (const std::string &name : pressure_solver_names()) {
    auto solver = make_pressure_solver(name, {});
    solver->set_operator(p);
    std::vector<double> b(g.cells(), 1.0), x(g.cells(), 0.0);
    b[5] = std::nan("");
    EXPECT_THROW(solver->solve(b, x), SolverError) << name;
    b[5] = 1.0;
    x[3] = INFINITY;
    try {
      solver->solve(b, x);
      FAIL() << name;
    } catch (const SolverError &e) {
      EXPECT_NE(std::string(e.what()).find("initial x[3] = inf is not finite"), std::string::npos) << e.what();
    }
    std::vector<double> short_b(3, 1.0);
    x.assign(g.cells(), 0.0);
    EXPECT_THROW(solver->solve(short_b, x), ConfigError) << name;

    PressureProblem bad = p;
    bad.cy[20] = -1.0;
    try {
      solver->set_operator(bad);
      FAIL() << name;
    } catch (const SolverError &e) {
      EXPECT_NE(std::string(e.what()).find("cy[4,1,0] = -1 must be finite and > 0"), std::string::npos) << e.what();
    }
    bad = p;
    bad.cx[7] = std::nan("");
    EXPECT_THROW(solver->set_operator(bad), SolverError) << name;
    bad = p;
    bad.cx.pop_back();
    EXPECT_THROW(solver->set_operator(bad), ConfigError) << name;
    bad = p;
    bad.bc[static_cast<int>(Face::XHi)] = D;
    EXPECT_THROW(solver->set_operator(bad), ConfigError) << name;    // layout is fixed
  }
  // Neumann boundary faces are never read: zero there is fine.
  PressureProblem q = p;
  q.cx[static_cast<std::size_t>(g.nx())] = 0.0;    // xhi face of row 0 (Neumann)
  auto solver = make_pressure_solver("fft", {});
  EXPECT_NO_THROW(solver->set_operator(q));
}

TEST(PressureSolver, ConstantLaplacianBeatsDiagonalScalingOnJumpingCoefficients)
{
  // The README's choice of preconditioner, kept honest: the same blocky problems with both
  // scalings. Diagonal scaling makes smooth modes jump at coefficient jumps, so its count
  // grows with the grid; the constant-coefficient one stays put.
  int its[2][2];
  for (int g = 0; g < 2; ++g) {
    const int n = g == 0 ? 32 : 128;
    const Grid grid({n, n, 1}, {0, 0, 0}, {1, 1, 1});
    const PressureProblem p = make_problem(grid, kSceneBC, blocky(grid, 100.0));
    const std::vector<double> b = random_vector(grid.cells(), 4);
    for (int s = 0; s < 2; ++s) {
      FftPcgSolver solver({1e-10, 5000}, s == 0 ? FftPcgSolver::Scaling::Constant : FftPcgSolver::Scaling::Diagonal,
                          FFTW_ESTIMATE);
      its[g][s] = iterations_to_tol(solver, p, b, 1e-10);
    }
  }
  RecordProperty("constant_32_128", std::to_string(its[0][0]) + " " + std::to_string(its[1][0]));
  RecordProperty("diagonal_32_128", std::to_string(its[0][1]) + " " + std::to_string(its[1][1]));
  std::printf("fft iterations 32^2, 128^2: constant %d %d, diagonal %d %d\n", its[0][0], its[1][0], its[0][1], its[1][1]);
  EXPECT_LT(its[1][0], its[1][1]);
  EXPECT_LT(static_cast<double>(its[1][0]) / its[0][0], 1.3);
  EXPECT_GT(static_cast<double>(its[1][1]) / its[0][1], 1.5);
}

// M^-1 = L^-1 A(1/c) L^-1 (the reciprocal face coefficients between two FFT solves) is the
// exact inverse for constant c (A(1/c) = L / c), in 2D and 3D, with and without the null
// space, and on jumping coefficients it needs well under half of the constant scaling's
// iterations (this problem: 44 vs 108).
TEST(PressureSolver, ReciprocalSandwichIsExactForConstantCoefficientsAndCutsIterations)
{
  for (const Grid &g : {Grid({16, 12, 1}, {0, 0, 0}, {1.6, 1.0, 1}), Grid({6, 5, 4}, {0, 0, 0}, {0.6, 0.5, 0.4})})
    for (const auto &bc : {kSceneBC, kAllNeumann}) {
      PressureProblem p = make_problem(g, bc, [](double, double, double) { return 2.5; });
      // A Neumann boundary face enters with a zero factor and may hold zero: the sandwich must
      // not turn it into 1/0 (0 * inf would be NaN).
      p.cx[static_cast<std::size_t>(g.nx())] = 0.0;
      std::vector<double> b = random_vector(g.cells(), 8);
      ReciprocalFftPcgSolver solver({1e-10, 100}, FFTW_ESTIMATE);
      solver.set_operator(p);
      std::vector<double> x;
      const SolveStats s = solver.solve(b, x);
      if (!has_dirichlet(p)) {
        const double m = mean(b);
        for (double &v : b) v -= m;
      }
      EXPECT_LE(s.iterations, 1) << g.nx() << "x" << g.ny() << "x" << g.nz();
      EXPECT_LT(relative_residual(p, b, x), 1e-10);
    }
  {
    // 2D: cz may be empty in one call and full in the next (the reciprocal copy follows it).
    const Grid g({16, 12, 1}, {0, 0, 0}, {1.6, 1.0, 1});
    PressureProblem p = make_problem(g, kSceneBC, blocky(g, 10.0));
    ReciprocalFftPcgSolver solver({1e-10, 200}, FFTW_ESTIMATE);
    const std::vector<double> b = random_vector(g.cells(), 9);
    for (std::size_t cz : {std::size_t(0), g.cells() * 2, std::size_t(0)}) {
      p.cz.assign(cz, 1.0);
      solver.set_operator(p);
      std::vector<double> x;
      solver.solve(b, x);
      EXPECT_LT(relative_residual(p, b, x), 1e-10) << "cz size " << cz;
    }
  }
  const Grid grid({64, 64, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(grid, kSceneBC, blocky(grid, 100.0));
  const std::vector<double> b = random_vector(grid.cells(), 4);
  int its[2];
  for (int s = 0; s < 2; ++s) {
    std::unique_ptr<PressureSolver> solver;
    if (s == 0)
      solver = std::make_unique<FftPcgSolver>(SolverOptions{1e-10, 5000}, FftPcgSolver::Scaling::Constant, FFTW_ESTIMATE);
    else
      solver = std::make_unique<ReciprocalFftPcgSolver>(SolverOptions{1e-10, 5000}, FFTW_ESTIMATE);
    its[s] = iterations_to_tol(*solver, p, b, 1e-10);
  }
  std::printf("fft iterations 64^2, contrast 100: constant %d, reciprocal %d\n", its[0], its[1]);
  EXPECT_LT(2 * its[1], its[0]);
}

namespace {
SolverOptions deflated(double tol, int maxiter, int block)
{
  return fft_options(tol, maxiter, FftPrecision::Double, block);
}
}    // namespace

// E = Z^T A Z assembled from the faces equals the product formed with the operator itself
// (A applied to each block's indicator vector), with partial blocks and mixed conditions.
TEST(Deflation, CoarseOperatorIsTheGalerkinProduct)
{
  const Grid g({10, 7, 5}, {0, 0, 0}, {1.0, 0.7, 0.4});
  for (const auto &bc : {std::array<PressureBC, 6>{D, N, N, D, D, N}, kAllNeumann}) {
    const PressureProblem p = make_problem(g, bc, blocky(g, 50.0));
    const int B = 3;
    BlockDeflation defl(p, B);
    defl.set_coefficients(p);
    const int bx = 4, by = 3, bz = 2;
    ASSERT_EQ(defl.blocks(), bx * by * bz);
    ASSERT_EQ(defl.unknowns(), defl.blocks() - (bc == kAllNeumann ? 1 : 0));
    auto block_of = [&](int i, int j, int k) { return i / B + bx * (j / B + by * (k / B)); };
    const Eigen::MatrixXd E = Eigen::MatrixXd(defl.coarse_operator());
    double emax = E.cwiseAbs().maxCoeff(), worst = 0;
    std::vector<double> z(g.cells()), az(g.cells());
    for (int J = 0; J < defl.unknowns(); ++J) {
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) z[g.index(i, j, k)] = block_of(i, j, k) == J ? 1.0 : 0.0;
      apply_pressure_operator(p, z.data(), az.data());
      std::vector<double> col(defl.blocks(), 0.0);
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) col[block_of(i, j, k)] += az[g.index(i, j, k)];
      for (int I = 0; I < defl.unknowns(); ++I) worst = std::max(worst, std::abs(E(I, J) - col[I]));
    }
    EXPECT_LT(worst, 1e-12 * emax);
  }
}

TEST(Deflation, DeflatedFftReachesToleranceWithEveryBoundaryKind)
{
  const double tol = 1e-10;
  const Grid g2({48, 40, 1}, {0, 0, 0}, {1.2, 1.0, 0.002});
  const Grid g3({14, 12, 10}, {0, 0, 0}, {1.4, 1.2, 1.0});
  const std::array<PressureBC, 6> all_dirichlet{D, D, D, D, D, D}, mixed3d{N, D, D, N, D, N};
  struct Case {
    Grid grid;
    std::array<PressureBC, 6> bc;
    int block;
    std::string label;
  };
  for (const Case &cs : {Case{g2, kSceneBC, 8, "2D scene"}, Case{g2, kAllNeumann, 8, "2D all-Neumann"},
                         Case{g2, all_dirichlet, 5, "2D all-Dirichlet"}, Case{g2, kAllNeumann, 64, "2D one block"},
                         Case{g3, kSceneBC, 4, "3D scene"}, Case{g3, kAllNeumann, 4, "3D all-Neumann"},
                         Case{g3, mixed3d, 3, "3D mixed"}}) {
    const Coefficient block = blocky(cs.grid, 1e3);
    const PressureProblem p = make_problem(cs.grid, cs.bc, [&](double x, double y, double z) {
      return block(x, y, z) * (1.0 + 0.3 * std::sin(5 * x) * std::cos(3 * y + z));
    });
    const std::vector<double> b = random_vector(cs.grid.cells(), 3);
    auto plain = make_pressure_solver("fft", {tol, 5000});
    auto defl = make_pressure_solver("fft", deflated(tol, 5000, cs.block));
    plain->set_operator(p);
    defl->set_operator(p);
    std::vector<double> x0(cs.grid.cells(), 0.0), x1(cs.grid.cells(), 0.0);
    const int plain_iterations = plain->solve(b, x0).iterations;
    const SolveStats s = defl->solve(b, x1);
    EXPECT_TRUE(s.converged) << cs.label;
    const double res = relative_residual(p, b, x1);
    EXPECT_LT(res, tol) << cs.label;
    EXPECT_NEAR(s.residual, res, 1e-3 * tol) << cs.label;
    if (cs.bc == kAllNeumann) {
      EXPECT_NEAR(mean(x1), 0.0, 1e-12 * norm(x1)) << cs.label;
    }
    double diff = 0;
    for (std::size_t c = 0; c < x0.size(); ++c) diff = std::max(diff, std::abs(x1[c] - x0[c]));
    EXPECT_LT(diff, 1e-6 * norm(x0) / std::sqrt(x0.size())) << cs.label;
    std::printf("%s: fft %d, deflated %d iterations\n", cs.label.c_str(), plain_iterations, s.iterations);
  }
}

// New coefficients at every step: E is rebuilt by set_operator (a stale E would still converge,
// so check the coarse operator itself: it scales with the coefficients).
TEST(Deflation, SetOperatorRebuildsTheCoarseOperator)
{
  const Grid g({24, 20, 1}, {0, 0, 0}, {1, 1, 1});
  PressureProblem p = make_problem(g, kSceneBC, blocky(g, 100.0));
  auto solver = make_pressure_solver("fft", deflated(1e-10, 2000, 4));
  solver->set_operator(p);
  const std::vector<double> b = random_vector(g.cells(), 8);
  std::vector<double> x(g.cells(), 0.0);
  solver->solve(b, x);
  BlockDeflation d(p, 4);
  d.set_coefficients(p);
  const double e1 = Eigen::MatrixXd(d.coarse_operator()).trace();
  for (auto *c : {&p.cx, &p.cy})
    for (double &v : *c) v *= 7.0;
  d.set_coefficients(p);
  EXPECT_NEAR(Eigen::MatrixXd(d.coarse_operator()).trace(), 7.0 * e1, 1e-12 * 7.0 * e1);
  solver->set_operator(p);
  x.assign(g.cells(), 0.0);
  const SolveStats s = solver->solve(b, x);
  EXPECT_LT(relative_residual(p, b, x), 1e-10);
  EXPECT_LT(s.iterations, 2000);
}

// Contrast 1e3 on a blocky field whose jumps do not line up with the deflation blocks
// (8 coefficient blocks over 100 cells, deflation blocks of 4): deflation must not cost iterations.
TEST(Deflation, NoMoreIterationsThanPlainFftAtContrast1e3)
{
  const Grid g({100, 100, 1}, {0, 0, 0}, {1, 1, 1});
  const PressureProblem p = make_problem(g, kSceneBC, blocky(g, 1e3));
  const std::vector<double> b = random_vector(g.cells(), 4);
  int its[2];
  for (int d = 0; d < 2; ++d) {
    auto solver = make_pressure_solver("fft", deflated(1e-10, 20000, d ? 4 : 0));
    its[d] = iterations_to_tol(*solver, p, b, 1e-10);
  }
  RecordProperty("fft_iterations_100_contrast_1e3", its[0]);
  RecordProperty("deflated_iterations_100_contrast_1e3", its[1]);
  std::printf("100^2, contrast 1e3: fft %d, deflated (B = 4) %d iterations\n", its[0], its[1]);
  EXPECT_LE(its[1], its[0]);
}

TEST(Deflation, NegativeBlockIsAConfigError)
{
  try {
    make_pressure_solver("fft", deflated(1e-8, 10, -2));
    FAIL() << "no error";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("deflation_block"), std::string::npos) << e.what();
  }
}
