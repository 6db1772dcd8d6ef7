// The run indicators fix cfd/coupling prints at the end of a run: the Courant-like numbers of
// the coupling interval against closed forms, the solver and bound figures, the warnings,
// and the cell-size guard.
#include "cfd_run_indicators.h"

#include "cfddem/coupler.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace cfddem;

namespace {

// An empty channel (alpha = 1) with a uniform inflow U through xlo and an outlet on xhi:
// every x face carries u = U.
CouplerConfig channel(double U, int nx = 8, int ny = 4)
{
  CouplerConfig cfg;
  cfg.grid = Grid({nx, ny, 1}, {0, 0, 0}, {nx * 4e-3, ny * 4e-3, 4e-3});
  cfg.bc[int(Face::XLo)].type = BoundaryCondition::InletVelocity;
  cfg.bc[int(Face::XLo)].value = U;
  cfg.bc[int(Face::XHi)].type = BoundaryCondition::Outlet;
  return cfg;
}

}    // namespace

TEST(RunIndicators, CourantNumbersOfTheIntervalMatchClosedForms)
{
  const double U = 0.02, T = 1e-3, h = 4e-3;
  Coupler c(channel(U));
  RunIndicators ind;
  ind.reset(c, ParticleFigures::local(c, 0, nullptr, nullptr));
  c.set_particles(0, nullptr, nullptr, nullptr, nullptr);
  c.advance(T);
  // two particles, the faster at (3, 4, 0) m/s; beta/m 50 and 200 1/s
  const std::vector<double> v = {0.1, 0, 0, 3.0, 4.0, 0};
  const std::vector<double> bm = {50.0, 200.0};
  const ParticleFigures fig = ParticleFigures::local(c, 2, v.data(), bm.data());
  EXPECT_NEAR(fig.speed_max, 5.0, 1e-12);
  EXPECT_EQ(fig.beta_over_m_max, 200.0);
  ind.record(c, T, fig, 2);
  ind.note_momentum(7, 2000);
  EXPECT_EQ(ind.steps, 1);
  EXPECT_NEAR(ind.fluid_courant, U * T / h, 1e-9 * U * T / h);
  EXPECT_NEAR(ind.particle_courant, 5.0 * T / h, 1e-12);
  EXPECT_NEAR(ind.drag_number, 200.0 * T, 1e-12);
  EXPECT_EQ(ind.momentum_iterations_max, 7);
  EXPECT_EQ(ind.pressure_unconverged, 0);
  EXPECT_LE(ind.pressure_residual_max, c.config().solver_options.tol);
  EXPECT_EQ(ind.outside_max, 0);

  // the particles cross 1.25 cells per interval: over the limit 0.5, a warning names it
  const std::string w = ind.warnings(1e-8);
  EXPECT_NE(w.find("particles moved up to 1.25 cells per coupling interval"), std::string::npos) << w;
  EXPECT_EQ(w.find("fluid moved"), std::string::npos) << w;
  const std::string s = ind.summary("cfd", 1e-8);
  EXPECT_NE(s.find("1 fluid steps"), std::string::npos) << s;
  EXPECT_NE(s.find("particles max|v| T/h 1.25"), std::string::npos) << s;
  EXPECT_NE(s.find("drag max beta T/m 0.2"), std::string::npos) << s;

  // the maxima hold over steps: a slower second step changes nothing
  const std::vector<double> slow = {0.0, 0, 0, 0.0, 0.0, 0};
  ind.record(c, T, ParticleFigures::local(c, 2, slow.data(), nullptr), 2);
  EXPECT_EQ(ind.steps, 2);
  EXPECT_NEAR(ind.particle_courant, 5.0 * T / h, 1e-12);
  EXPECT_NEAR(ind.drag_number, 200.0 * T, 1e-12);
  // and reset starts the next run afresh
  ind.reset(c, ParticleFigures());
  EXPECT_EQ(ind.steps, 0);
  EXPECT_EQ(ind.particle_courant, 0.0);
}

TEST(RunIndicators, FluidFasterThanACellPerIntervalIsWarned)
{
  const double U = 10.0, T = 1e-3, h = 4e-3;    // U T / h = 2.5 cells
  Coupler c(channel(U));
  RunIndicators ind;
  ind.reset(c, ParticleFigures());
  c.set_particles(0, nullptr, nullptr, nullptr, nullptr);
  c.advance(T);
  ind.record(c, T, ParticleFigures::local(c, 0, nullptr, nullptr), 2);
  EXPECT_NEAR(ind.fluid_courant, U * T / h, 1e-9 * U * T / h);
  const std::string w = ind.warnings(1e-8);
  EXPECT_NE(w.find("fluid moved up to 2.5 cells per coupling interval"), std::string::npos) << w;
}

TEST(RunIndicators, CellsFinerThanAParticleAreWarnedUnlessSmoothed)
{
  const Grid g({10, 5, 1}, {0, 0, 0}, {0.015, 0.0075, 0.002});    // h = 1.5 mm in plane
  EXPECT_NE(cell_size_warning(g, 0.002, 0.0).find("finer than the largest particle"),
            std::string::npos);
  EXPECT_EQ(cell_size_warning(g, 0.002, 0.002), "");    // smoothed over a diameter
  EXPECT_EQ(cell_size_warning(g, 0.0015, 0.0), "");     // one diameter per cell
  // quasi-2D: the z extent (one cell across the gap) does not count
  const Grid thin({5, 5, 1}, {0, 0, 0}, {0.03, 0.03, 0.001});
  EXPECT_EQ(cell_size_warning(thin, 0.002, 0.0), "");
  // 3D: the smallest of the three counts
  const Grid flat({5, 5, 10}, {0, 0, 0}, {0.03, 0.03, 0.01});
  EXPECT_NE(cell_size_warning(flat, 0.002, 0.0), "");
}
