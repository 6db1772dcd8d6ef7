// Injection through a wellbore patch into a held uniform bed: the two-dimensional pressure
// field of the paper's scene, without the particles moving.
//
// The bed fills x in (0, L), y in (-H, H), one 2 mm layer thick; the fluid enters through the
// patch |y| < w/2 of the face x = L at superficial speed U, and leaves through x = 0 and
// y = +-H (p = 0); the rest of x = L is a slip wall. For a Newtonian fluid with the paper's
// drag (model A) the superficial velocity obeys Darcy's law, -grad p = A u with
// A = n_p beta / alpha^2 (n_p particles per volume, beta of one particle), and div u = 0,
// so p is harmonic. With cos(k_m y), k_m = (m + 1/2) pi / H (zero on y = +-H):
//   p(x, y) = sum_m a_m sinh(k_m x) cos(k_m y),
//   dp/dx(L, y) = A U on the patch, 0 elsewhere
//   => a_m = 2 A U sin(k_m w/2) / (H k_m^2 cosh(k_m L)),
// and the mean pressure over the patch, the injection pressure,
//   P = sum_m 4 A U sin^2(k_m w/2) tanh(k_m L) / (w H k_m^3).
// The grid solution converges to it as the cells are refined on the same particles (the
// fluid's viscous stress, which Darcy's law leaves out, adds about sqrt(k)/w).
//
// For a power-law fluid and drag the problem -grad p = A |u|^(n-1) u, div u = 0 is
// homogeneous: scaling U by lambda scales p by lambda^n exactly, in any geometry.
#include "flow_test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace cfddem;

namespace {

const double kD = 2e-3;      // particle diameter (m)
const double kS = 2e-3;      // lattice spacing in x and y (m); one layer, b = kS
const double kL = 0.192;     // bed length along x (m)
const double kHalf = 0.096;  // half height H (m)

// beta of one particle by the paper's eqs 9-10 (written out here, independent of drag.cpp).
double beta_paper(double K, double n, double alpha, double slip)
{
  const double vp = M_PI * kD * kD * kD / 6;
  const double fcm = 150.0 / 12.0 * std::pow(9 + 3 / n, n) * std::pow(alpha, 2 * (1 - n)) * std::pow(1 - alpha, n);
  return fcm * K * std::pow(slip, n - 1) * (1 - alpha) * vp / (std::pow(kD, n + 1) * alpha);
}

// Mean patch pressure of the Newtonian Darcy problem above (series summed to 1e-15).
double patch_pressure_closed_form(double A, double U, double w)
{
  double sum = 0;
  for (int m = 0; m < 200000; ++m) {
    const double k = (m + 0.5) * M_PI / kHalf;
    const double s = std::sin(0.5 * k * w);
    const double term = 4 * A * U * s * s * std::tanh(k * kL) / (w * kHalf * k * k * k);
    sum += term;
    if (m > 100 && term < 1e-16 * sum) break;
  }
  return sum;
}

struct Injection {
  double p_inlet = 0, alpha = 0;
  int steps = 0;
};

// The bed on cells of size h (a multiple of kS), the particles the same at every h.
// transpose: the same bed turned by 90 degrees (injection through y = L along -y).
Injection inject(double h, const RheologyParams &rheology, double U, double w = 0.048,
                 bool transpose = false)
{
  const int nl = static_cast<int>(std::lround(kL / h)), nh = static_cast<int>(std::lround(2 * kHalf / h));
  const Grid g = transpose ? Grid({nh, nl, 1}, {-kHalf, 0, 0}, {kHalf, kL, kS})
                           : Grid({nl, nh, 1}, {0, -kHalf, 0}, {kL, kHalf, kS});
  CouplerConfig cfg;
  cfg.grid = g;
  cfg.rheology = rheology;
  cfg.drag = "powerlaw";
  auto &in = cfg.bc[int(transpose ? Face::YHi : Face::XHi)];
  in.type = BoundaryCondition::InletVelocity;
  in.value = U;
  in.patch_axis = transpose ? 0 : 1;
  in.patch_lo = -0.5 * w;
  in.patch_hi = 0.5 * w;
  for (Face f : transpose ? std::vector<Face>{Face::YLo, Face::XLo, Face::XHi}
                          : std::vector<Face>{Face::XLo, Face::YLo, Face::YHi})
    cfg.bc[int(f)].type = BoundaryCondition::Outlet;
  cfg.picard_passes = 20;
  cfg.picard_tol = 1e-10;
  Coupler fluid(cfg);
  std::vector<double> x, v, r;
  for (int j = 0; j < static_cast<int>(std::lround(2 * kHalf / kS)); ++j)
    for (int i = 0; i < static_cast<int>(std::lround(kL / kS)); ++i) {
      const double along = (i + 0.5) * kS, across = -kHalf + (j + 0.5) * kS;
      x.insert(x.end(), {transpose ? across : along, transpose ? along : across, 0.5 * kS});
      r.push_back(0.5 * kD);
    }
  v.assign(x.size(), 0.0);
  const int n = static_cast<int>(r.size());
  fluid.set_particles(n, x.data(), v.data(), r.data(), nullptr);
  Injection run;
  double prev = 0;
  for (int s = 0; s < 400; ++s) {
    fluid.set_particles(n, x.data(), v.data(), r.data(), nullptr, false);
    fluid.advance(0.05);
    run.steps = s + 1;
    const double p = fluid.inlet_pressure();
    if (s > 2 && std::abs(p - prev) < 1e-11 * std::abs(p)) break;
    prev = p;
  }
  run.p_inlet = fluid.inlet_pressure();
  run.alpha = fluid.min_void_fraction();
  return run;
}

}    // namespace

// Relative errors of the injection pressure against the series on cells of 8, 4 and 2 mm.
std::vector<double> newtonian_errors(double w)
{
  const double mu = 3.0, U = 5e-4;
  std::vector<double> err;
  for (double h : {8e-3, 4e-3, 2e-3}) {
    const Injection run = inject(h, RheologyParams{"newtonian", mu}, U, w);
    EXPECT_NEAR(run.alpha, 1 - M_PI / 6, 1e-12);    // one 2 mm sphere per 2 mm cube
    const double np = 1 / (kS * kS * kS);
    const double A = np * beta_paper(mu, 1.0, run.alpha, 1.0) / (run.alpha * run.alpha);
    const double P = patch_pressure_closed_form(A, U, w);
    err.push_back(run.p_inlet / P - 1);
    std::printf("w %.0f mm, h %.0f mm: P %.8e Pa, series %.8e Pa, relative error %+.3e (%d steps)\n",
                w * 1e3, h * 1e3, run.p_inlet, P, err.back(), run.steps);
  }
  return err;
}

// Patch edges on cell faces: within 0.2 % on every grid. What is left at 2 mm (+4.5e-4) is
// within what the fluid's own viscous stress adds, which Darcy's law leaves out (a Brinkman
// layer of width sqrt(k) = 0.1 mm at the patch edges: sqrt(k)/w is about 2e-3).
TEST(FlowWellbore, NewtonianPatchPressureMatchesTheDarcySeries)
{
  const std::vector<double> err = newtonian_errors(0.048);
  EXPECT_LT(std::abs(err[0]), 2e-3);
  EXPECT_LT(std::abs(err[1]), 1e-3);
  EXPECT_LT(std::abs(err[2]), 1e-3);
}

// Patch edges inside cells (w = 50 mm: a quarter, a half of a cell): the inflow is spread over
// the edge cells, an error of order h that must fall at least linearly with the cells.
TEST(FlowWellbore, NewtonianPatchPressureConvergesWithPartialEdgeCells)
{
  const std::vector<double> err = newtonian_errors(0.05);
  const double order_coarse = std::log2(std::abs(err[0] / err[1]));
  const double order_fine = std::log2(std::abs(err[1] / err[2]));
  std::printf("observed order %.2f (8 to 4 mm), %.2f (4 to 2 mm)\n", order_coarse, order_fine);
  EXPECT_GT(order_coarse, 0.9);
  EXPECT_GT(order_fine, 0.9);
  EXPECT_LT(std::abs(err[2]), 2e-3);
}

TEST(FlowWellbore, PowerLawPatchPressureScalesAsUToTheN)
{
  for (double n : {0.41, 0.1547}) {
    const RheologyParams fluid{"powerlaw", 0, n > 0.3 ? 11.0 : 4.78, n};
    const double U = 5e-4, lambda = 2.8;
    const double p1 = inject(8e-3, fluid, U).p_inlet;
    const double p2 = inject(8e-3, fluid, lambda * U).p_inlet;
    std::printf("n %.4f: P(U) %.8e, P(%.1f U) %.8e, ratio %.10f, lambda^n %.10f\n", n, p1,
                lambda, p2, p2 / p1, std::pow(lambda, n));
    EXPECT_NEAR(p2 / p1 / std::pow(lambda, n), 1.0, 1e-3);
  }
}

// The bed turned by 90 degrees gives the same injection pressure: the drag and the shear rate
// see the whole slip and strain-rate vectors, not one component of them.
TEST(FlowWellbore, PowerLawPatchPressureIsTheSameOnTheTurnedBed)
{
  const RheologyParams guar{"powerlaw", 0, 11.0, 0.41};
  const double p = inject(8e-3, guar, 5e-4).p_inlet;
  const double q = inject(8e-3, guar, 5e-4, 0.048, true).p_inlet;
  std::printf("P %.10e Pa, turned %.10e Pa\n", p, q);
  EXPECT_NEAR(q / p, 1.0, 1e-9);
}
