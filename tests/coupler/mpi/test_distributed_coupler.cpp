// The Coupler's step on a grid divided among the MPI processes that run this (ctest: 1 to 4,
// oversubscribed) against the replicated step: every process also runs the whole grid with all
// particles itself (a plain Coupler, no communication) and compares its own cells, faces and
// particles with it, step after step, in 2D (the paper cell's process grids) and 3D. The scenes
// are those of the injection study (power-law fluid, drag + gradp + viscous forces, implicit
// continuity, divided void fraction with smoothing, two Picard passes) with mobile particles
// that move by the forces they get.
#include "cfddem/coupler.h"
#include "cfddem/coupler_mpi.h"
#include "cfddem/errors.h"
#include "mpi_world.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace cfddem;

namespace {

using mpi_test::world_rank;
using mpi_test::world_size;

// The process grids LAMMPS picks for the paper cell (1, 2x1, 3x1, 2x2), and 3D ones that cut z.
std::array<int, 3> procs_2d(int n) { return n == 4 ? std::array<int, 3>{2, 2, 1} : std::array<int, 3>{n, 1, 1}; }
std::array<int, 3> procs_3d(int n)
{
  if (n == 2) return {1, 1, 2};
  if (n == 3) return {1, 3, 1};
  if (n == 4) return {2, 1, 2};
  return {1, 1, 1};
}

struct Particles {
  std::vector<double> x, v, r, m;
  std::size_t size() const { return r.size(); }
};

// An injection-like scene: xhi a velocity inlet on a patch, xlo, ylo, yhi outlets; a guar-like
// power-law fluid; 2 mm grains (2650 kg/m^3) in a bed filling most of the box.
struct Scene {
  CouplerConfig cfg;
  Particles all;
};

// small: the falling-grain scene's grid of the LAMMPS tests, 6 x 12 cells on 0.03 x 0.03 m,
// the inlet patch [0.01, 0.02] m; divided along y on 2 processes, its ends lie on the edges of
// the parts (a patch end on a cell face must stay there when the part's corner is its own).
Scene make_scene(bool three_d, int nparticles, bool small = false)
{
  Scene s;
  CouplerConfig &c = s.cfg;
  if (three_d)
    c.grid = Grid({12, 10, 8}, {0, 0, 0}, {0.072, 0.06, 0.048});
  else
    c.grid = Grid({30, 15, 1}, {0, 0, 0}, {0.18, 0.09, 0.002});
  c.density = 1000;
  c.rheology = RheologyParams{"powerlaw", 0, 0.5, 0.6};
  c.drag = "powerlaw";
  c.force_drag = c.force_gradp = c.force_viscous = true;
  using BC = BoundaryCondition;
  BC inlet;
  inlet.type = BC::InletVelocity;
  inlet.value = 2e-3;
  inlet.patch_axis = 1;
  inlet.patch_lo = 0.3 * c.grid.hi[1];
  inlet.patch_hi = 0.6 * c.grid.hi[1];
  c.bc[int(Face::XHi)] = inlet;
  c.bc[int(Face::XLo)].type = BC::Outlet;
  c.bc[int(Face::YLo)].type = BC::Outlet;
  c.bc[int(Face::YHi)].type = BC::Outlet;
  c.bc[int(Face::ZLo)].type = three_d ? BC::WallNoSlip : BC::WallSlip;
  c.bc[int(Face::ZHi)].type = BC::WallSlip;
  c.void_fraction = "divided";
  c.smooth_length = 0.008;
  c.solver = "fft";
  c.solver_options.tol = 1e-12;
  c.momentum_tol = 1e-12;
  c.picard_passes = 2;
  c.picard_tol = 5e-2;
  if (small) {
    c.grid = Grid({6, 12, 1}, {0, 0, 0}, {0.03, 0.03, 0.002});
    c.bc[int(Face::XHi)].patch_lo = 0.01;
    c.bc[int(Face::XHi)].patch_hi = 0.02;
    c.smooth_length = 0.006;
  }
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u01(0, 1);
  const Grid &g = c.grid;
  const double radius = 1e-3, mass = 2650 * 4.0 / 3.0 * M_PI * radius * radius * radius;
  for (int i = 0; i < nparticles; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double lo = g.lo[a] + 2 * radius, hi = g.hi[a] - 2 * radius;
      s.all.x.push_back(three_d || a < 2 ? lo + (hi - lo) * u01(rng) : 0.5 * (g.lo[2] + g.hi[2]));
      s.all.v.push_back(three_d || a < 2 ? 1e-3 * (u01(rng) - 0.5) : 0.0);
    }
    s.all.r.push_back(radius);
    s.all.m.push_back(mass);
  }
  return s;
}

// The sub-domain cuts along each axis: equal fractions, or (uneven) the inner ones moved by
// about a fifth of a block, as a load-balanced DEM code would have them.
std::array<std::vector<double>, 3> cuts_of(const Grid &g, const std::array<int, 3> &procs, bool uneven)
{
  std::array<std::vector<double>, 3> cuts;
  for (int a = 0; a < 3; ++a)
    for (int m = 0; m <= procs[a]; ++m) {
      double f = static_cast<double>(m) / procs[a];
      if (uneven && m > 0 && m < procs[a]) f += (m % 2 ? 0.2 : -0.2) / procs[a];
      cuts[a].push_back(g.lo[a] + (g.hi[a] - g.lo[a]) * f);
    }
  return cuts;
}

// The process whose sub-domain holds x (location x fastest, as GridBlocks defaults to).
int owner_of(const double *x, const std::array<int, 3> &procs, const std::array<std::vector<double>, 3> &cuts)
{
  int at[3];
  for (int a = 0; a < 3; ++a) {
    at[a] = 0;
    while (at[a] + 1 < procs[a] && x[a] >= cuts[a][at[a] + 1]) ++at[a];
  }
  return at[0] + procs[0] * (at[1] + procs[1] * at[2]);
}

// The largest |x| over a field (for relative tolerances).
double scale_of(const std::vector<double> &v)
{
  double s = 0;
  for (double x : v) s = std::max(s, std::abs(x));
  return s;
}

// Compares the owned cells (and faces) of the distributed Coupler d with the whole-grid ones of
// r to rel * the field's largest value; returns the largest relative difference seen.
double compare_fields(const Coupler &d, const Coupler &r, double rel, const std::string &when)
{
  const GridPart &part = d.grid_part();
  const Grid &w = r.grid(), &l = part.local;
  double worst = 0;
  auto cells = [&](const std::vector<double> &dv, const std::vector<double> &rv, const char *name) {
    const double s = std::max(scale_of(rv), 1e-300);
    for (int k = 0; k < part.owned_n[2]; ++k)
      for (int j = 0; j < part.owned_n[1]; ++j)
        for (int i = 0; i < part.owned_n[0]; ++i) {
          const int gi = part.owned_lo[0] + i, gj = part.owned_lo[1] + j, gk = part.owned_lo[2] + k;
          const double a = dv[l.index(gi - part.offset[0], gj - part.offset[1], gk - part.offset[2])];
          const double b = rv[w.index(gi, gj, gk)];
          worst = std::max(worst, std::abs(a - b) / s);
          // (the first difference of a field stops its comparison; no collective call follows here)
          ASSERT_LE(std::abs(a - b), rel * s) << name << " at cell (" << gi << ", " << gj << ", " << gk << ") "
                                             << when << ": distributed " << a << ", replicated " << b;
        }
  };
  cells(d.pressure(), r.pressure(), "p");
  cells(d.void_fraction(), r.void_fraction(), "alpha");
  cells(d.viscosity(), r.viscosity(), "mu");
  const int dims = w.is2d() ? 2 : 3;
  auto faces = [&](int a) {
    const std::vector<double> &dv = d.face_velocity(a), &rv = r.face_velocity(a);
    const double s = std::max(scale_of(rv), 1e-300);
    std::array<int, 3> ln = l.n, wn = w.n, hi = part.owned_n;
    ++ln[a];
    ++wn[a];
    if (part.owned_lo[a] + part.owned_n[a] == w.n[a]) ++hi[a];    // the box's high face
    for (int k = 0; k < hi[2]; ++k)
      for (int j = 0; j < hi[1]; ++j)
        for (int i = 0; i < hi[0]; ++i) {
          const int gi = part.owned_lo[0] + i, gj = part.owned_lo[1] + j, gk = part.owned_lo[2] + k;
          const int li = gi - part.offset[0], lj = gj - part.offset[1], lk = gk - part.offset[2];
          const double x = dv[li + static_cast<std::size_t>(ln[0]) * (lj + static_cast<std::size_t>(ln[1]) * lk)];
          const double y = rv[gi + static_cast<std::size_t>(wn[0]) * (gj + static_cast<std::size_t>(wn[1]) * gk)];
          worst = std::max(worst, std::abs(x - y) / s);
          ASSERT_LE(std::abs(x - y), rel * s) << "u" << a << " at face (" << gi << ", " << gj << ", " << gk << ") "
                                              << when << ": distributed " << x << ", replicated " << y;
        }
  };
  for (int a = 0; a < dims; ++a) faces(a);
  return worst;
}

// Runs steps fluid steps of the scene replicated (whole grid, all particles, on this process)
// and distributed (this process's block and particles), moving the particles by the forces
// each got, and compares fields, particle forces and diagnostics after every step.
void run_against_replicated(bool three_d, bool uneven, int steps, bool small = false)
{
  const int np = world_size(), me = world_rank();
  Scene s = make_scene(three_d, small ? 150 : (three_d ? 500 : 700), small);
  Coupler whole(s.cfg);

  CouplerConfig dcfg = s.cfg;
  dcfg.grid_division = "distributed";
  dcfg.blocks.procs = three_d ? procs_3d(np) : procs_2d(np);
  if (small) dcfg.blocks.procs = {1, np, 1};
  dcfg.blocks.cuts = cuts_of(s.cfg.grid, dcfg.blocks.procs, uneven);
  Coupler part(dcfg, CouplerComm{MPI_COMM_WORLD});

  // This process's particles: those in its sub-domain at the start (they stay within a cell
  // of it: they move by micrometres).
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < s.all.size(); ++i)
    if (owner_of(&s.all.x[3 * i], dcfg.blocks.procs, dcfg.blocks.cuts) == me) mine.push_back(i);
  Particles own;
  for (std::size_t i : mine) {
    for (int a = 0; a < 3; ++a) {
      own.x.push_back(s.all.x[3 * i + a]);
      own.v.push_back(s.all.v[3 * i + a]);
    }
    own.r.push_back(s.all.r[i]);
    own.m.push_back(s.all.m[i]);
  }
  long total = static_cast<long>(mine.size()), sum = 0;
  MPI_Allreduce(&total, &sum, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  ASSERT_EQ(sum, static_cast<long>(s.all.size()));

  const double dt = 2e-3;
  std::vector<double> fw(3 * s.all.size()), fd(3 * own.size());
  auto move = [dt](Particles &p, const std::vector<double> &f) {
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        p.v[3 * i + a] += dt * f[3 * i + a] / p.m[i];
        p.x[3 * i + a] += dt * p.v[3 * i + a];
      }
  };
  double worst = 0;
  for (int step = 0; step < steps; ++step) {
    const std::string when = "after step " + std::to_string(step + 1) + " (" + std::to_string(np) + " processes)";
    whole.set_particles(static_cast<int>(s.all.size()), s.all.x.data(), s.all.v.data(), s.all.r.data(),
                        s.all.m.data());
    part.set_particles(static_cast<int>(own.size()), own.x.data(), own.v.data(), own.r.data(), own.m.data());
    whole.advance(dt);
    part.advance(dt);
    whole.particle_forces(fw.data());
    part.particle_forces(fd.data());
    worst = std::max(worst, compare_fields(part, whole, 1e-10, when));
    double fscale = 0;
    for (double v : fw) fscale = std::max(fscale, std::abs(v));
    // (EXPECT, not ASSERT, wherever the processes still have collective calls to make.)
    int bad = 0;
    for (std::size_t q = 0; q < mine.size(); ++q)
      for (int a = 0; a < 3; ++a) {
        const double x = fd[3 * q + a], y = fw[3 * mine[q] + a];
        worst = std::max(worst, std::abs(x - y) / fscale);
        if (std::abs(x - y) > 1e-10 * fscale && bad++ < 3)
          ADD_FAILURE() << "force on particle " << mine[q] << " axis " << a << " " << when << ": distributed " << x
                        << ", replicated " << y;
      }
    // Diagnostics: sums over the processes.
    const double pin = whole.inlet_pressure();
    EXPECT_NEAR(part.inlet_pressure(), pin, 1e-10 * std::abs(pin)) << when;
    for (Face f : {Face::XLo, Face::XHi, Face::YLo, Face::YHi}) {
      const double q = whole.face_flow(f);
      EXPECT_NEAR(part.face_flow(f), q, 1e-10 * std::abs(whole.inlet_flow()) + 1e-300) << face_name(f) << " " << when;
    }
    EXPECT_NEAR(part.mean_pressure(s.cfg.grid.lo, s.cfg.grid.hi), whole.mean_pressure(s.cfg.grid.lo, s.cfg.grid.hi),
                1e-10 * std::abs(pin))
        << when;
    EXPECT_EQ(part.counters().last_picard_passes, whole.counters().last_picard_passes) << when;
    EXPECT_EQ(part.particles_outside(), whole.particles_outside()) << when;
    EXPECT_EQ(part.void_fraction_clips(), whole.void_fraction_clips()) << when;
    // The shear-rate bound hits count each cell of the whole grid once (not the halo cells),
    // and the processes' own shear rates add up to the whole grid's.
    EXPECT_EQ(part.rheology_clamped_low(), whole.rheology_clamped_low()) << when;
    EXPECT_EQ(part.rheology_clamped_high(), whole.rheology_clamped_high()) << when;
    double evaluations = static_cast<double>(part.counters().shear_rate_evaluations);
    MPI_Allreduce(MPI_IN_PLACE, &evaluations, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(static_cast<long>(evaluations), whole.counters().shear_rate_evaluations) << when;
    EXPECT_DOUBLE_EQ(part.min_void_fraction(), whole.min_void_fraction()) << when;
    EXPECT_NEAR(part.max_viscosity(), whole.max_viscosity(), 1e-10 * whole.max_viscosity()) << when;
    const MomentumExchange &ed = part.momentum_exchange(), &ew = whole.momentum_exchange();
    for (int a = 0; a < 3; ++a) {
      const double ref = std::max(std::abs(ew.to_particles[0]), std::abs(ew.to_particles[1]));
      EXPECT_NEAR(ed.to_particles[a], ew.to_particles[a], 1e-10 * ref) << "axis " << a << " " << when;
      EXPECT_NEAR(ed.from_fluid[a], ew.from_fluid[a], 1e-10 * ref) << "axis " << a << " " << when;
    }
    EXPECT_LE(part.continuity_residual(), 1e-9 * part.pressure_rhs_norm() + 1e-300) << when;
    EXPECT_NEAR(part.pressure_rhs_norm(), whole.pressure_rhs_norm(), 1e-10 * whole.pressure_rhs_norm()) << when;
    EXPECT_NEAR(part.pressure_coefficient_contrast(), whole.pressure_coefficient_contrast(),
                1e-10 * whole.pressure_coefficient_contrast())
        << when;
    // The particles move by the forces each side gave them.
    move(s.all, fw);
    move(own, fd);
  }
  // The scene is not at rest: the pressure built up and the Picard loop ran.
  EXPECT_GT(std::abs(whole.inlet_pressure()), 0.0);
  EXPECT_GT(whole.counters().picard_passes, steps);
  // The bound counters had something to count: the fluid at rest in the first pass.
  EXPECT_GT(whole.rheology_clamped_low(), 0);
  if (me == 0)
    std::printf("[          ] %s%s%s, %d processes: largest relative difference %.3g over %d steps\n",
                three_d ? "3D" : "2D", uneven ? " uneven cuts" : "", small ? " 6 x 12 along y" : "", np, worst, steps);
}

TEST(DistributedCoupler, SameStepAsReplicated2D) { run_against_replicated(false, false, 5); }
TEST(DistributedCoupler, SameStepAsReplicated2DUnevenCuts) { run_against_replicated(false, true, 4); }
TEST(DistributedCoupler, SameStepAsReplicated3D) { run_against_replicated(true, false, 3); }
TEST(DistributedCoupler, SameStepAsReplicatedPatchEndsOnPartEdges) { run_against_replicated(false, false, 4, true); }

// The restart state of a divided grid is the whole grid's: saved on N processes it equals the
// replicated state, and it loads on M processes (fewer, or divided along another axis) or on a
// replicated grid, each continuing as the replicated run does.
TEST(DistributedCoupler, RestartSavedOnNLoadsOnM)
{
  const int np = world_size(), me = world_rank();
  Scene s = make_scene(false, 500);
  auto divided_config = [&](const std::array<int, 3> &procs) {
    CouplerConfig c = s.cfg;
    c.grid_division = "distributed";
    c.blocks.procs = procs;
    c.blocks.cuts = cuts_of(c.grid, procs, false);
    return c;
  };
  const CouplerConfig dcfg = divided_config(procs_2d(np));
  // The particles of the process at location x fastest on procs, for a communicator of size.
  auto own_of = [&](const CouplerConfig &c, int rank) {
    Particles own;
    for (std::size_t i = 0; i < s.all.size(); ++i) {
      if (owner_of(&s.all.x[3 * i], c.blocks.procs, c.blocks.cuts) != rank) continue;
      for (int a = 0; a < 3; ++a) {
        own.x.push_back(s.all.x[3 * i + a]);
        own.v.push_back(s.all.v[3 * i + a]);
      }
      own.r.push_back(s.all.r[i]);
      own.m.push_back(s.all.m[i]);
    }
    return own;
  };
  // Steps with the particles held in place; the DEM code keeps the per-particle history (none
  // here: every step starts without one), as on a divided grid it must.
  auto step = [&](Coupler &c, const Particles &p, int n) {
    for (int k = 0; k < n; ++k) {
      c.set_particles(static_cast<int>(p.size()), p.x.data(), p.v.data(), p.r.data(), p.m.data());
      c.set_particle_history(nullptr);
      c.advance(2e-3);
    }
  };
  Coupler whole(s.cfg), part(dcfg, CouplerComm{MPI_COMM_WORLD});
  const Particles mine = own_of(dcfg, me);
  step(whole, s.all, 2);
  step(part, mine, 2);
  std::vector<double> saved, reference;
  part.save_state(saved);
  whole.save_state(reference);
  ASSERT_EQ(saved.size(), reference.size());
  double scale = 0;
  for (std::size_t i = 8; i < reference.size(); ++i) scale = std::max(scale, std::abs(reference[i]));
  for (std::size_t i = 0; i < reference.size(); ++i)
    ASSERT_NEAR(saved[i], reference[i], i < 8 ? 0.0 : 1e-10 * scale) << "state entry " << i;
  // Every process holds the same state.
  std::vector<double> first(saved);
  MPI_Bcast(first.data(), static_cast<int>(first.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_EQ(first, saved);

  // The replicated continuation, and the continuations of the loaded state.
  step(whole, s.all, 1);
  auto check_continuation = [&](const Coupler &c, const char *what) {
    EXPECT_NEAR(c.inlet_pressure(), whole.inlet_pressure(), 1e-10 * std::abs(whole.inlet_pressure())) << what;
    if (c.config().grid_division == "distributed")
      compare_fields(c, whole, 1e-10, what);
    else
      for (std::size_t q = 0; q < whole.pressure().size(); ++q)
        ASSERT_NEAR(c.pressure()[q], whole.pressure()[q], 1e-10 * std::abs(whole.inlet_pressure())) << what;
  };
  {
    Coupler replicated(s.cfg);
    replicated.load_state(saved);
    step(replicated, s.all, 1);
    check_continuation(replicated, "replicated, loaded from the divided state");
  }
  {
    // Divided along y instead of x (or still along x on one process).
    const CouplerConfig ycfg = divided_config({1, np, 1});
    Coupler other(ycfg, CouplerComm{MPI_COMM_WORLD});
    other.load_state(saved);
    step(other, own_of(ycfg, me), 1);
    check_continuation(other, "divided along y, loaded from the state divided along x");
  }
  // One process fewer (the last sits out).
  const int m = std::max(1, np - 1);
  MPI_Comm fewer;
  MPI_Comm_split(MPI_COMM_WORLD, me < m ? 0 : MPI_UNDEFINED, me, &fewer);
  if (fewer != MPI_COMM_NULL) {
    const CouplerConfig mcfg = divided_config(procs_2d(m));
    Coupler smaller(mcfg, CouplerComm{fewer});
    smaller.load_state(saved);
    step(smaller, own_of(mcfg, me), 1);
    check_continuation(smaller, "divided on one process fewer, loaded");
    MPI_Comm_free(&fewer);
  }
}

// The numbers of a .vti file's cell data, in order.
std::vector<double> vti_numbers(const std::string &path)
{
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<double> out;
  const std::size_t begin = text.find("<CellData");
  EXPECT_NE(begin, std::string::npos) << path;
  if (begin == std::string::npos) return out;
  std::istringstream cells(text.substr(begin));
  std::string word;
  while (cells >> word) {
    char *end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end && *end == '\0' && end != word.c_str()) out.push_back(v);
  }
  return out;
}

// The VTK snapshot of a divided grid is the whole grid's: gathered, written by rank 0.
TEST(DistributedCoupler, VtkSnapshotIsTheWholeGrid)
{
  const int np = world_size(), me = world_rank();
  Scene s = make_scene(false, 400);
  CouplerConfig dcfg = s.cfg;
  dcfg.grid_division = "distributed";
  dcfg.blocks.procs = procs_2d(np);
  dcfg.blocks.cuts = cuts_of(s.cfg.grid, dcfg.blocks.procs, true);
  Coupler whole(s.cfg), part(dcfg, CouplerComm{MPI_COMM_WORLD});
  Particles own;
  for (std::size_t i = 0; i < s.all.size(); ++i) {
    if (owner_of(&s.all.x[3 * i], dcfg.blocks.procs, dcfg.blocks.cuts) != me) continue;
    for (int a = 0; a < 3; ++a) {
      own.x.push_back(s.all.x[3 * i + a]);
      own.v.push_back(s.all.v[3 * i + a]);
    }
    own.r.push_back(s.all.r[i]);
    own.m.push_back(s.all.m[i]);
  }
  for (int k = 0; k < 2; ++k) {
    whole.set_particles(static_cast<int>(s.all.size()), s.all.x.data(), s.all.v.data(), s.all.r.data(),
                        s.all.m.data());
    part.set_particles(static_cast<int>(own.size()), own.x.data(), own.v.data(), own.r.data(), own.m.data());
    whole.advance(2e-3);
    part.advance(2e-3);
  }
  const std::string dir = std::string(CFDDEM_TEST_OUTPUT_DIR) + "/";
  const std::string divided = dir + "divided_np" + std::to_string(np) + ".vti";
  const std::string replicated = dir + "replicated_np" + std::to_string(np) + ".vti";
  part.write_vtk(divided);
  if (me == 0) {
    whole.write_vtk(replicated);
    const std::vector<double> a = vti_numbers(divided), b = vti_numbers(replicated);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), 7 * s.cfg.grid.cells());    // alpha, u (3), p, mu, gammadot
    double scale = 0;
    for (double v : b) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-10 * scale) << "value " << i;
  }
}

// What a divided grid refuses, by name.
TEST(DistributedCoupler, RefusesWhatCannotRunDivided)
{
  Scene s = make_scene(false, 0);
  CouplerConfig c = s.cfg;
  c.grid_division = "distributed";
  c.blocks.procs = procs_2d(world_size());
  // No communicator.
  try {
    Coupler bad(c);
    ADD_FAILURE() << "grid distributed without a communicator accepted";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("communicator"), std::string::npos) << e.what();
  }
  // A solver that needs the whole grid: the keyword and what runs divided are named.
  c.solver = "mg";
  try {
    Coupler bad(c, CouplerComm{MPI_COMM_WORLD});
    ADD_FAILURE() << "solver mg accepted on grid distributed";
  } catch (const ConfigError &e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("solver 'mg'"), std::string::npos) << m;
    EXPECT_NE(m.find("fft or jacobi"), std::string::npos) << m;
  }
  c.solver = "fft";
  c.grid_division = "split";
  try {
    Coupler bad(c, CouplerComm{MPI_COMM_WORLD});
    ADD_FAILURE() << "unknown grid division accepted";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("replicated or distributed"), std::string::npos) << e.what();
  }
  // A process grid that does not match the communicator.
  c.grid_division = "distributed";
  c.blocks.procs = {world_size() + 1, 1, 1};
  EXPECT_THROW(Coupler(c, CouplerComm{MPI_COMM_WORLD}), ConfigError);
  // A Reduction is for the replicated grid.
  c.blocks.procs = procs_2d(world_size());
  Coupler ok(c, CouplerComm{MPI_COMM_WORLD});
  struct Nothing : Reduction {
    void sum(double *, std::size_t) override {}
  } nothing;
  EXPECT_THROW(ok.set_reduction(&nothing), ConfigError);
}

}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // A failure on any process fails the run.
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}
