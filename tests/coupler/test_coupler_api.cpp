// The public Coupler API: configuration errors (message names the problem), work counters
// (an effect that is off costs nothing), probes, quasi-2D grids, VTK and PVD output.
#include "flow_test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

using namespace cfddem;

namespace {

const double kD = 2e-3, kH = 4e-3;

CouplerConfig base()
{
  return flowtest::channel(Grid({6, 4, 1}, {0, 0, 0}, {6 * kH, 4 * kH, kH}), 1e-3);
}

void expect_config_error(const CouplerConfig &cfg, const std::string &fragment)
{
  try {
    Coupler c(cfg);
    FAIL() << "no ConfigError, expected one containing '" << fragment << "'";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

std::string slurp(const std::string &path)
{
  std::ifstream is(path);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

}    // namespace

TEST(CouplerApi, RejectsBadConfiguration)
{
  CouplerConfig c = base();
  c.density = 0;
  expect_config_error(c, "density must be > 0");
  c = base();
  c.bc[int(Face::XHi)].type = BoundaryCondition::WallSlip;
  expect_config_error(c, "at least one face must be an outlet or a pressure inlet");
  c = base();
  c.bc[int(Face::XLo)].patch_axis = 1;
  c.bc[int(Face::XLo)].patch_lo = 0.01;
  c.bc[int(Face::XLo)].patch_hi = 0.02;
  expect_config_error(c, "lies outside the face");
  c.bc[int(Face::XLo)].patch_axis = 0;
  expect_config_error(c, "tangential axis");
  c = base();
  c.bc[int(Face::ZHi)].type = BoundaryCondition::Outlet;
  expect_config_error(c, "quasi-2D");
  c = base();
  c.bc[int(Face::XLo)].value = -1;
  expect_config_error(c, "inlet velocity on xlo must be in [0, 1000] m/s");
  c.bc[int(Face::XLo)].value = 1e30;    // a typing slip, named here rather than as its effect later
  expect_config_error(c, "inlet velocity on xlo must be in [0, 1000] m/s (into the domain), got 1e+30");
  c = base();
  c.bc[int(Face::XHi)].type = BoundaryCondition::InletPressure;
  c.bc[int(Face::XHi)].value = -2e10;
  expect_config_error(c, "inlet pressure on xhi must be within +-1e+10 Pa, got -2e+10");
  c = base();
  // Checked before allocating: the estimate, not std::bad_alloc.
  c.grid = Grid({100000, 100000, 100000}, {0, 0, 0}, {1, 1, 1});
  expect_config_error(c, "coupler: grid 100000 x 100000 x 100000 (1e+15 cells) needs at least 339 PB for its "
                         "fields, more than this machine's");
  c = base();
  c.solver = "multigrid";
  expect_config_error(c, "unknown pressure solver 'multigrid'");
  c = base();
  c.drag = "ergun";
  expect_config_error(c, "ergun");
  c = base();
  c.void_fraction = "kernel";
  expect_config_error(c, "kernel");
  c = base();
  c.rheology = RheologyParams{"powerlaw", 0, -1, 0.5};
  EXPECT_THROW(Coupler x(c), ConfigError);
  c = base();
  c.hele_shaw = true;
  expect_config_error(c, "gap > 0");
}

TEST(CouplerApi, RejectsParticlesLargerThanACell)
{
  Coupler fluid(base());
  const double x[3] = {0.01, 0.01, 0.002}, v[3] = {0, 0, 0}, r = 2.5e-3, m = 1e-4;
  try {
    fluid.set_particles(1, x, v, &r, &m);
    FAIL() << "no ConfigError";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the smallest cell size"), std::string::npos) << e.what();
  }
  const double bad_mass = 0;
  const double r_ok = 1e-3;
  EXPECT_THROW(fluid.set_particles(1, x, v, &r_ok, &bad_mass), ConfigError);
  EXPECT_THROW(fluid.advance(-1), ConfigError);
}

// Errors about one particle carry its index in the caller's order (the DEM code names it by its
// own ID) and the message without it.
TEST(CouplerApi, ParticleErrorsCarryTheParticleIndex)
{
  Coupler fluid(base());
  const double x[9] = {0.01, 0.01, 0.002, 0.02, 0.01, 0.002, 0.03, 0.01, 0.002};
  const double v[9] = {0, 0, 0, 0, 0, std::nan(""), 0, 0, 0};
  const double r[3] = {1e-3, 1e-3, 1e-3}, m[3] = {1e-4, 1e-4, 1e-4};
  try {
    fluid.set_particles(3, x, v, r, m);
    FAIL() << "no ParticleError";
  } catch (const ParticleError &e) {
    EXPECT_EQ(e.particle(), 1);
    EXPECT_EQ(e.detail().find("non-finite velocity"), 0u) << e.detail();
    EXPECT_EQ(std::string(e.what()).find("coupler: particle 1: non-finite velocity"), 0u) << e.what();
  }
}

// Centres outside the grid box are counted: they would otherwise get the edge cell's fluid
// without a word. On the boundary counts as inside.
TEST(CouplerApi, CountsParticlesOutsideTheGrid)
{
  Coupler fluid(base());
  const Grid &g = fluid.grid();
  const double x[12] = {g.lo[0], 0.01, 0.002, g.hi[0], 0.01, 0.002, g.hi[0] + 1e-4, 0.01, 0.002,
                        0.01, g.lo[1] - 1e-9, 0.002};
  const double v[12] = {};
  const double r[4] = {1e-3, 1e-3, 1e-3, 1e-3}, m[4] = {1e-4, 1e-4, 1e-4, 1e-4};
  fluid.set_particles(4, x, v, r, m);
  EXPECT_EQ(fluid.particles_outside(), 2);
  fluid.set_particles(2, x, v, r, m);
  EXPECT_EQ(fluid.particles_outside(), 0);
}

// A ramp's value is checked like the configured one.
TEST(CouplerApi, InletValueOutOfRangeIsRefused)
{
  Coupler fluid(base());
  EXPECT_NO_THROW(fluid.set_inlet_value(Face::XLo, 1000));
  try {
    fluid.set_inlet_value(Face::XLo, 1e30);
    FAIL() << "no ConfigError";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("inlet velocity on xlo must be in [0, 1000] m/s, got 1e+30"),
              std::string::npos)
        << e.what();
  }
}

TEST(CouplerApi, DisabledEffectsCostNothing)
{
  CouplerConfig cfg = base();
  cfg.rheology = RheologyParams{"newtonian", 3.0};
  cfg.force_drag = true;
  const flowtest::Lattice b = flowtest::lattice(cfg.grid, 2, kD);
  std::vector<double> f(b.x.size());
  {
    Coupler fluid(cfg);
    for (int s = 0; s < 4; ++s) {
      fluid.set_particles(b.n(), b.x.data(), b.v.data(), b.r.data(), b.mass.data(), s == 0);
      fluid.advance(1e-3);
      fluid.particle_forces(f.data());
    }
    const CouplerCounters &c = fluid.counters();
    EXPECT_EQ(c.steps, 4);
    EXPECT_EQ(c.remaps, 1);
    EXPECT_EQ(c.remaps_skipped, 3);
    EXPECT_EQ(c.drag_evaluations, 4L * b.n());
    EXPECT_EQ(c.shear_rate_evaluations, 0);    // Newtonian: no shear rates at all
    EXPECT_EQ(c.gradp_evaluations, 0);
    EXPECT_EQ(c.viscous_evaluations, 0);
    EXPECT_EQ(c.buoyancy_evaluations, 0);
    EXPECT_EQ(fluid.rheology_clamped_low() + fluid.rheology_clamped_high(), 0);
    EXPECT_GT(fluid.timers().pressure, 0);
  }
  cfg.rheology = RheologyParams{"powerlaw", 0, 11, 0.41};
  cfg.force_drag = false;
  cfg.force_gradp = cfg.force_viscous = cfg.force_buoyancy = true;
  cfg.gravity = {0, 0, -9.81};
  Coupler fluid(cfg);
  for (int s = 0; s < 2; ++s) {
    fluid.set_particles(b.n(), b.x.data(), b.v.data(), b.r.data(), b.mass.data());
    fluid.advance(1e-3);
    fluid.particle_forces(f.data());
  }
  const CouplerCounters &c = fluid.counters();
  EXPECT_EQ(c.drag_evaluations, 0);
  // Two steps of two Picard passes each.
  EXPECT_EQ(c.shear_rate_evaluations, 2L * cfg.picard_passes * static_cast<long>(cfg.grid.cells()));
  EXPECT_EQ(c.gradp_evaluations, 2L * b.n());
  EXPECT_EQ(c.viscous_evaluations, 2L * b.n());
  EXPECT_EQ(c.buoyancy_evaluations, 2L * b.n());
  // z force on the first particle: Archimedes -rho_f V_p g only (no z pressure gradient or
  // viscous stress on a quasi-2D grid).
  const double archimedes = 1000 * M_PI * kD * kD * kD / 6 * 9.81;
  EXPECT_NEAR(f[2], archimedes, 1e-12 * archimedes);
}

TEST(CouplerApi, ProbesAndInletRamp)
{
  CouplerConfig cfg = base();
  BoundaryCondition &in = cfg.bc[int(Face::XLo)];
  in.patch_axis = 1;
  in.patch_lo = 0.003;    // covers parts of cells 0 and 1 along y
  in.patch_hi = 0.011;
  Coupler fluid(cfg);
  fluid.advance(1e-3);
  const double area = (0.011 - 0.003) * kH;
  EXPECT_NEAR(fluid.inlet_flow(), 1e-3 * area, 1e-16);
  EXPECT_NEAR(fluid.outlet_flow(), 1e-3 * area, 1e-12 * 1e-3 * area);
  EXPECT_NEAR(fluid.face_flow(Face::XLo), -1e-3 * area, 1e-16);
  EXPECT_GT(fluid.inlet_pressure(), 0);
  fluid.set_inlet_value(Face::XLo, 0);
  fluid.advance(1e-3);
  EXPECT_EQ(fluid.inlet_flow(), 0);
  EXPECT_THROW(fluid.set_inlet_value(Face::YLo, 1), ConfigError);
  EXPECT_THROW(fluid.set_inlet_value(Face::XLo, -1), ConfigError);
  // Quasi-2D: no z velocity at all.
  EXPECT_TRUE(fluid.face_velocity(2).empty());
  EXPECT_EQ(fluid.face_velocity(0).size(), 7u * 4u);
  const double pm = fluid.mean_pressure({0, 0, 0}, {1, 1, 1});
  EXPECT_TRUE(std::isfinite(pm));
  EXPECT_THROW(fluid.mean_pressure({1, 1, 1}, {2, 2, 2}), ConfigError);
}

TEST(CouplerApi, WritesParseableVtkAndPvd)
{
  CouplerConfig cfg = base();
  cfg.rheology = RheologyParams{"powerlaw", 0, 11, 0.41};
  Coupler fluid(cfg);
  const flowtest::Lattice b = flowtest::lattice(cfg.grid, 2, kD);
  fluid.set_particles(b.n(), b.x.data(), b.v.data(), b.r.data(), b.mass.data());
  fluid.advance(1e-3);
  const std::string dir = CFDDEM_BINARY_DIR "/tests";
  fluid.write_vtk(dir + "/flow_api_0.vti");
  PvdWriter pvd(dir + "/flow_api.pvd");
  pvd.add(fluid.time(), "flow_api_0.vti");
  pvd.write();
  const std::string vti = slurp(dir + "/flow_api_0.vti");
  EXPECT_EQ(vti.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\"", 0), 0u);
  EXPECT_NE(vti.find("WholeExtent=\"0 6 0 4 0 1\""), std::string::npos);
  const std::size_t cells = cfg.grid.cells();
  const std::pair<const char *, std::size_t> arrays[] = {
      {"alpha", cells}, {"u", 3 * cells}, {"p", cells}, {"mu", cells}, {"gammadot", cells}};
  for (const auto &a : arrays) {
    const std::string open = std::string("Name=\"") + a.first + "\"";
    const std::size_t at = vti.find(open);
    ASSERT_NE(at, std::string::npos) << a.first;
    const std::size_t body = vti.find('>', at) + 1, end = vti.find("</DataArray>", body);
    std::istringstream is(vti.substr(body, end - body));
    std::size_t count = 0;
    double v;
    while (is >> v) {
      EXPECT_TRUE(std::isfinite(v));
      ++count;
    }
    EXPECT_EQ(count, a.second) << a.first;
  }
  EXPECT_NE(vti.find("</VTKFile>"), std::string::npos);
  const std::string p = slurp(dir + "/flow_api.pvd");
  EXPECT_NE(p.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(p.find("file=\"flow_api_0.vti\""), std::string::npos);
}

// A run continued from a restart file at t = 2 takes over the earlier index up to t (its
// snapshots after t belong to the part the continuation runs again) and replaces a snapshot
// written again at the same time.
TEST(CouplerApi, PvdOfAContinuedRunKeepsTheEarlierSnapshots)
{
  const std::string path = CFDDEM_BINARY_DIR "/tests/flow_continued.pvd";
  {
    PvdWriter first(path);
    for (int k = 0; k <= 4; ++k) first.add(0.5 * k, "part1_" + std::to_string(k) + (k == 1 ? "&<a>\".vti" : ".vti"));
    first.write();
  }
  PvdWriter again(path);
  EXPECT_EQ(again.keep_earlier(1.0), 3u);       // 0, 0.5 and 1.0; not 1.5 and 2.0
  again.add(1.0, "part2_1.0.vti");              // the restart step written again: replaced
  again.add(1.5, "part2_1.5.vti");
  again.write();
  const std::string p = slurp(path);
  std::vector<std::pair<double, std::string>> listed;
  for (std::size_t at = p.find("<DataSet"); at != std::string::npos; at = p.find("<DataSet", at + 1)) {
    const std::size_t t0 = p.find("timestep=\"", at) + 10, f0 = p.find("file=\"", at) + 6;
    listed.emplace_back(std::stod(p.substr(t0, p.find('"', t0) - t0)), p.substr(f0, p.find('"', f0) - f0));
  }
  const std::vector<std::pair<double, std::string>> expected = {
      {0.0, "part1_0.vti"}, {0.5, "part1_1&amp;&lt;a&gt;&quot;.vti"}, {1.0, "part2_1.0.vti"},
      {1.5, "part2_1.5.vti"}};
  EXPECT_EQ(listed, expected);
  // a first run (no index yet) keeps nothing
  std::remove(path.c_str());
  PvdWriter fresh(path);
  EXPECT_EQ(fresh.keep_earlier(1.0), 0u);
}

TEST(CouplerApi, NonConvergenceIsAnErrorWithNumbers)
{
  CouplerConfig cfg = base();
  cfg.rheology = RheologyParams{"newtonian", 100.0};
  cfg.bc[int(Face::YLo)].type = BoundaryCondition::WallNoSlip;
  cfg.momentum_maxiter = 1;
  Coupler fluid(cfg);
  try {
    fluid.advance(1.0);
    FAIL() << "no SolverError";
  } catch (const SolverError &e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no convergence after 1 iterations"), std::string::npos) << msg;
    EXPECT_NE(msg.find("> tol"), std::string::npos) << msg;
  }
  cfg = base();
  cfg.bc[int(Face::YLo)].type = BoundaryCondition::WallNoSlip;
  cfg.solver = "jacobi";
  cfg.solver_options.maxiter = 1;
  cfg.solver_options.tol = 1e-12;
  Coupler p(cfg);
  EXPECT_THROW(p.advance(1e-3), SolverError);
}
