// Particle-force kernels: the exact-exponential drag coefficient (limits, bound, no overshoot),
// the closed-form gradp/viscous/buoyancy forces, and cell <-> particle transfer with the
// void-fraction weights (interpolation exact for uniform fields, spreading conserves the sum).
#include "cfddem/particle_forces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>
#include <random>

using namespace cfddem;

TEST(ParticleForces, EffectiveDragSmallStepIsBeta)
{
  const double m = 1.1e-5, dt = 1e-4;
  for (double beta : {1e-12, 1e-8, 1e-6}) {
    const double x = beta * dt / m;
    const double eff = effective_drag_coefficient(beta, m, dt);
    EXPECT_NEAR(eff / beta, 1.0 - 0.5 * x, x * x + 4e-16);    // series 1 - x/2 + x^2/6
  }
  // x = 1e-12: expm1 keeps full accuracy (1 - exp(-x) would keep only about 4 digits).
  const double beta = 1e-12 * m / dt;
  EXPECT_NEAR(effective_drag_coefficient(beta, m, dt) / beta, 1.0 - 0.5e-12, 1e-15);
  EXPECT_EQ(effective_drag_coefficient(0.0, m, dt), 0.0);
  EXPECT_EQ(effective_drag_coefficient(2.5, m, 0.0), 2.5);    // dt -> 0 limit
}

TEST(ParticleForces, EffectiveDragNeverExceedsMassOverDt)
{
  const double m = 1.1e-5, dt = 1e-4;
  for (double x : {1e-3, 0.5, 1.0, 2.0, 10.0, 1e3, 1e8, 1e300}) {
    const double beta = x * m / dt;
    const double eff = effective_drag_coefficient(beta, m, dt);
    EXPECT_TRUE(std::isfinite(eff));
    EXPECT_LE(eff, m / dt);
    EXPECT_LE(eff, beta);
    EXPECT_NEAR(eff, (m / dt) * (1.0 - std::exp(-x)), 1e-14 * m / dt);
  }
  EXPECT_DOUBLE_EQ(effective_drag_coefficient(1e3 * m / dt, m, dt), m / dt);
}

TEST(ParticleForces, HeldDragForceDoesNotOvershootTheFluid)
{
  // One coupling interval with the force held constant: v1 = v0 + beta_eff (u - v0) dt / m.
  // Exact relaxation: v1 - u = (v0 - u) exp(-beta dt / m), so v1 stays on the same side of u.
  // The explicit force beta (u - v0) overshoots as soon as beta dt / m > 1.
  const double m = 2.3e-5, dt = 1e-4, u = 0.02, v0 = -0.01;
  int explicit_overshoots = 0;
  for (double x : {0.01, 0.9, 1.5, 3.0, 50.0, 1e6}) {
    const double beta = x * m / dt;
    const double v1 = v0 + effective_drag_coefficient(beta, m, dt) * (u - v0) * dt / m;
    EXPECT_LE(v1, u);
    EXPECT_GE(v1, v0);
    EXPECT_NEAR(v1 - u, (v0 - u) * std::exp(-x), 1e-15);
    // Sub-cycled over 10 DEM steps with the same held force, the result is the same.
    double v = v0;
    for (int s = 0; s < 10; ++s) v += effective_drag_coefficient(beta, m, dt) * (u - v0) * (dt / 10) / m;
    EXPECT_NEAR(v, v1, 1e-15);
    if (v0 + beta * (u - v0) * dt / m > u) ++explicit_overshoots;
  }
  EXPECT_EQ(explicit_overshoots, 4);
}

TEST(ParticleForces, PointForcesClosedForms)
{
  const double r = 1e-3, vol = sphere_volume(r);
  EXPECT_NEAR(vol, 4.0 / 3.0 * M_PI * 1e-9, 1e-24);
  // Pressure gradient: p = 1000 - 2e4 x (Pa) pushes along +x with V_p 2e4.
  const double gp[3] = {-2e4, 0, 300.0};
  double f[3];
  pressure_gradient_force(vol, gp, f);
  EXPECT_DOUBLE_EQ(f[0], 2e4 * vol);
  EXPECT_DOUBLE_EQ(f[1], 0.0);
  EXPECT_DOUBLE_EQ(f[2], -300.0 * vol);
  const double dtau[3] = {5.0, -7.0, 0.0};
  viscous_force(vol, dtau, f);
  EXPECT_DOUBLE_EQ(f[0], 5.0 * vol);
  EXPECT_DOUBLE_EQ(f[1], -7.0 * vol);
  // Archimedes: gravity down z gives an upward force rho_f V_p |g|.
  const double g[3] = {0, 0, -9.81};
  buoyancy_force(1000.0, vol, g, f);
  EXPECT_DOUBLE_EQ(f[2], 1000.0 * vol * 9.81);
  EXPECT_DOUBLE_EQ(f[0], 0.0);
  const double uf[3] = {1.0, 2.0, 3.0}, vp[3] = {0.5, 2.0, 4.0};
  drag_force(2.0, uf, vp, f);
  EXPECT_DOUBLE_EQ(f[0], 1.0);
  EXPECT_DOUBLE_EQ(f[1], 0.0);
  EXPECT_DOUBLE_EQ(f[2], -2.0);
}

namespace {

struct RandomParticles {
  Grid grid{{6, 5, 4}, {0, 0, 0}, {0.03, 0.025, 0.02}};
  std::vector<double> x, r;
  int n = 200;
  RandomParticles()
  {
    std::mt19937 gen(11u);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int p = 0; p < n; ++p) {
      r.push_back(0.5e-3 + 1e-3 * u(gen));
      for (int a = 0; a < 3; ++a) x.push_back(grid.lo[a] + u(gen) * (grid.hi[a] - grid.lo[a]));
    }
  }
};

}    // namespace

TEST(ParticleForces, InterpolationIsExactForUniformAndCellWiseFields)
{
  RandomParticles s;
  for (const auto &name : void_fraction_names()) {
    ParticleCellWeights w;
    make_void_fraction(name)->map(s.grid, s.n, s.x.data(), s.r.data(), w);
    // A uniform vector field comes back unchanged at every particle.
    std::vector<double> field(3 * s.grid.cells());
    for (std::size_t c = 0; c < s.grid.cells(); ++c) {
      field[3 * c] = 0.1;
      field[3 * c + 1] = -2.0;
      field[3 * c + 2] = 7.0;
    }
    std::vector<double> at(3 * s.n);
    interpolate_to_particles(w, field.data(), 3, at.data());
    for (int p = 0; p < s.n; ++p) {
      EXPECT_NEAR(at[3 * p], 0.1, 1e-15);
      EXPECT_NEAR(at[3 * p + 1], -2.0, 1e-14);
      EXPECT_NEAR(at[3 * p + 2], 7.0, 1e-14);
    }
    // A field varying per cell: the per-component form agrees with the interleaved one.
    std::vector<double> comp(s.grid.cells()), inter(3 * s.grid.cells(), 0.0);
    for (std::size_t c = 0; c < s.grid.cells(); ++c) inter[3 * c + 1] = comp[c] = std::sin(0.37 * c);
    std::vector<double> a(3 * s.n), b(3 * s.n, -1.0);
    interpolate_to_particles(w, inter.data(), 3, a.data());
    interpolate_component(w, comp.data(), b.data() + 1, 3);
    for (int p = 0; p < s.n; ++p) EXPECT_DOUBLE_EQ(a[3 * p + 1], b[3 * p + 1]);
    if (name == "centre") {
      // Centre model: the value of the cell holding the particle centre.
      for (int p = 0; p < s.n; ++p) {
        const std::size_t c = s.grid.index(s.grid.cell_of(0, s.x[3 * p]), s.grid.cell_of(1, s.x[3 * p + 1]),
                                           s.grid.cell_of(2, s.x[3 * p + 2]));
        EXPECT_EQ(b[3 * p + 1], comp[c]);
      }
    }
  }
}

TEST(ParticleForces, SpreadingConservesTheForceSum)
{
  RandomParticles s;
  std::mt19937 gen(5u);
  std::normal_distribution<double> nd(0.0, 1e-3);
  std::vector<double> f(3 * s.n);
  for (double &v : f) v = nd(gen);
  for (const auto &name : void_fraction_names()) {
    ParticleCellWeights w;
    make_void_fraction(name)->map(s.grid, s.n, s.x.data(), s.r.data(), w);
    std::vector<double> minus_f(f.size()), fluid(3 * s.grid.cells(), 0.0);
    for (std::size_t k = 0; k < f.size(); ++k) minus_f[k] = -f[k];
    spread_to_cells(w, minus_f.data(), 3, fluid.data());    // the fluid receives minus the force on particles
    for (int k = 0; k < 3; ++k) {
      double on_particles = 0, on_fluid = 0, scale = 0;
      for (int p = 0; p < s.n; ++p) {
        on_particles += f[3 * p + k];
        scale += std::abs(f[3 * p + k]);
      }
      for (std::size_t c = 0; c < s.grid.cells(); ++c) on_fluid += fluid[3 * c + k];
      EXPECT_NEAR(on_particles + on_fluid, 0.0, 1e-14 * scale) << name << " component " << k;
    }
  }
}

// The many-particle loop (vectorised, fast_math.h) gives the scalar function's bits, over
// beta dt/m from 1e-14 (beta_eff = beta) to 1e4 (beta_eff = m/dt) and for beta = 0.
TEST(ParticleForces, EffectiveDragOfManyParticlesIsBitIdentical)
{
  const double dt = 1e-4;
  std::vector<double> beta, mass;
  for (int i = 0; i < 301; ++i) {
    mass.push_back(1e-5 * (1 + i % 7));
    beta.push_back(i % 50 == 1 ? 0.0 : mass.back() / dt * std::pow(10.0, -14.0 + 18.0 * i / 300.0));
  }
  std::vector<double> out(beta.size());
  effective_drag_coefficients(beta.size(), beta.data(), mass.data(), dt, out.data());
  for (std::size_t i = 0; i < beta.size(); ++i)
    EXPECT_EQ(out[i], effective_drag_coefficient(beta[i], mass[i], dt)) << "particle " << i;
  EXPECT_EQ(out[1], 0.0);
  EXPECT_DOUBLE_EQ(out.back(), mass.back() / dt);
}
