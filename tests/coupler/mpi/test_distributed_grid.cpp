// The distributed grid (coupler/src/parallel) and the distributed pressure solvers
// (solver/distributed_pressure.h) on however many MPI processes run this (ctest: 1 to 4,
// oversubscribed). Each process also builds the whole-grid answer itself (the test grids are
// small) and compares its own block with it.
#include "parallel/block_layout.h"
#include "parallel/gather.h"
#include "parallel/halo.h"
#include "solver/distributed_fft_poisson.h"
#include "solver/distributed_pressure.h"
#include "solver/fft_poisson.h"

#include "../pressure_test_helpers.h"
#include "problem_fields.h"
#include "mpi_world.h"

#include "cfddem/errors.h"
#include "cfddem/pressure_solver.h"
#include "cfddem/void_fraction.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace cfddem;
using parallel::BlockLayout;
using parallel::Halo;

namespace {

using pressure_test::random_vector;

using mpi_test::world_rank;
using mpi_test::world_size;

// The process grid LAMMPS picks for the paper cell (0.6 x 0.3 x 0.002 m): 1, 2x1, 3x1, 2x2.
std::array<int, 3> paper_procs(int n)
{
  if (n == 4) return {2, 2, 1};
  return {n, 1, 1};
}

// A 3D split that divides z too from 2 processes up.
std::array<int, 3> procs_3d(int n)
{
  if (n == 2) return {1, 1, 2};
  if (n == 3) return {1, 3, 1};
  if (n == 4) return {2, 1, 2};
  return {1, 1, 1};
}

// Processes placed on the grid in the order LAMMPS's MPI_Cart_create gives (z fastest), not x
// fastest, and with cuts away from equal fractions where given: the layout must follow the
// table, whatever it is.
// Cut m (0 .. procs[a]) along axis a: equal fractions, or (uneven) the inner ones moved in turn
// by +-0.185 of a block.
double layout_cut(const Grid &g, const std::array<int, 3> &procs, int a, int m, bool uneven)
{
  double f = static_cast<double>(m) / procs[a];
  if (uneven && m > 0 && m < procs[a]) f += 0.37 / procs[a] * (m % 2 ? 1 : -1) * 0.5;
  return g.lo[a] + (g.hi[a] - g.lo[a]) * f;
}

// The sub-domain of the process at location me along axis a, as LAMMPS gives it with the
// uneven cuts: open towards the box faces at the first and last blocks.
void sub_domain(const Grid &g, const std::array<int, 3> &procs, const std::array<int, 3> &me, int a, double &lo,
                double &hi)
{
  lo = me[a] == 0 ? -1e30 : layout_cut(g, procs, a, me[a], true);
  hi = me[a] + 1 == procs[a] ? 1e30 : layout_cut(g, procs, a, me[a] + 1, true);
}

BlockLayout lammps_like_layout(const Grid &g, const std::array<int, 3> &procs, int halo, bool uneven)
{
  std::array<std::vector<double>, 3> cuts;
  for (int a = 0; a < 3; ++a) {
    cuts[a].resize(procs[a] + 1);
    for (int m = 0; m <= procs[a]; ++m) cuts[a][m] = layout_cut(g, procs, a, m, uneven);
  }
  std::vector<std::array<int, 3>> location;
  for (int i = 0; i < procs[0]; ++i)
    for (int j = 0; j < procs[1]; ++j)
      for (int k = 0; k < procs[2]; ++k) location.push_back({i, j, k});
  return BlockLayout(g, procs, cuts, location, halo);
}

Grid paper_grid() { return Grid({100, 50, 1}, {0, 0, 0}, {0.6, 0.3, 0.002}); }
Grid grid_3d() { return Grid({20, 18, 12}, {0, 0, 0}, {0.2, 0.18, 0.12}); }

double field_value(int i, int j, int k, int comp) { return 0.5 + i + 1000.0 * j + 1e6 * k + 0.25 * comp; }

// Largest |a - b| over the block, relative to the largest |b| of the whole vector.
double block_difference(const Halo &halo, const std::vector<double> &block, const std::vector<double> &whole,
                        const Grid &g)
{
  const flow::Box &b = halo.owned();
  double diff = 0, scale = 0;
  for (double v : whole) scale = std::max(scale, std::abs(v));
  flow::for_each_index(b, [&](int i, int j, int k, std::size_t c) {
    diff = std::max(diff, std::abs(block[c] - whole[g.index(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k)]));
  });
  double both[2] = {diff, scale};
  MPI_Allreduce(MPI_IN_PLACE, both, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return both[0] / both[1];
}

std::vector<double> block_of(const Halo &halo, const std::vector<double> &whole, const Grid &g)
{
  const flow::Box &b = halo.owned();
  std::vector<double> v(b.size());
  flow::for_each_index(
      b, [&](int i, int j, int k, std::size_t c) { v[c] = whole[g.index(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k)]; });
  return v;
}

const std::array<PressureBC, 6> kScene = {PressureBC::Dirichlet, PressureBC::Neumann, PressureBC::Dirichlet,
                                          PressureBC::Dirichlet, PressureBC::Neumann, PressureBC::Neumann};
const std::array<PressureBC, 6> kAllNeumann = {PressureBC::Neumann, PressureBC::Neumann, PressureBC::Neumann,
                                               PressureBC::Neumann, PressureBC::Neumann, PressureBC::Neumann};

}    // namespace

TEST(BlockLayout, BlocksTileTheGridAndFollowTheSubdomains)
{
  const Grid g = paper_grid();
  const std::array<int, 3> procs = paper_procs(world_size());
  for (bool uneven : {false, true}) {
    const BlockLayout layout = lammps_like_layout(g, procs, 1, uneven);
    std::vector<int> owners(g.cells(), -1);
    long cells = 0;
    for (int r = 0; r < layout.processes(); ++r) {
      const flow::Box b = layout.block(r);
      cells += static_cast<long>(b.size());
      flow::for_each_index(b, [&](int i, int j, int k, std::size_t) {
        const std::size_t c = g.index(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
        EXPECT_EQ(owners[c], -1) << "cell owned twice";
        owners[c] = r;
      });
    }
    EXPECT_EQ(cells, static_cast<long>(g.cells()));
    // Each cell lies with the process whose sub-domain holds its centre (cuts at the fractions
    // lammps_like_layout used), and owner() agrees.
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const int r = owners[g.index(i, j, 0)];
        ASSERT_GE(r, 0);
        EXPECT_EQ(layout.owner(i, j, 0), r);
        const std::array<int, 3> &loc = layout.location(r);
        for (int a = 0; a < 2; ++a) {
          const int idx = a == 0 ? i : j;
          const double x = g.centre(a, idx);
          const int m = loc[a];
          double lo = static_cast<double>(m) / procs[a], hi = static_cast<double>(m + 1) / procs[a];
          if (uneven) {
            if (m > 0) lo += 0.37 / procs[a] * (m % 2 ? 1 : -1) * 0.5;
            if (m + 1 < procs[a]) hi += 0.37 / procs[a] * ((m + 1) % 2 ? 1 : -1) * 0.5;
          }
          if (m > 0) EXPECT_GE(x, g.lo[a] + (g.hi[a] - g.lo[a]) * lo);
          if (m + 1 < procs[a]) EXPECT_LT(x, g.lo[a] + (g.hi[a] - g.lo[a]) * hi);
        }
      }
  }
  if (world_size() == 2) {
    const BlockLayout layout = BlockLayout::uniform(g, procs, 1);
    EXPECT_EQ(layout.block(0).n[0], 50);
    EXPECT_EQ(layout.block(1).lo[0], 50);
  }
  if (world_size() == 3) {    // centres below 0.2 m: cells 0-32; below 0.4 m: 33-66
    const BlockLayout layout = BlockLayout::uniform(g, procs, 1);
    EXPECT_EQ(layout.cut(0, 1), 33);
    EXPECT_EQ(layout.cut(0, 2), 67);
  }
}

TEST(BlockLayout, RejectsWhatItCannotDivide)
{
  const Grid g = paper_grid();
  try {
    BlockLayout::uniform(g, {1, 1, 2}, 1);
    FAIL() << "a quasi-2D grid divided along z";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("along z"), std::string::npos) << e.what();
  }
  try {
    BlockLayout::uniform(g, {60, 1, 1}, 2);
    FAIL() << "blocks thinner than the halo";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("fewer than 2 (the halo width)"), std::string::npos) << e.what();
  }
  try {
    BlockLayout(g, {2, 1, 1}, {std::vector<double>{0, 0.3, 0.6}, {0, 0.3}, {0, 0.002}}, {{0, 0, 0}, {0, 0, 0}}, 1);
    FAIL() << "two processes at one position";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("share the position"), std::string::npos) << e.what();
  }
}

// fill: every halo entry holds the value of the cell it mirrors (faces, edges and corners);
// the local box lies within the grid (halos only towards neighbours).
void check_fill(const Grid &g, const std::array<int, 3> &procs, int width, int ncomp)
{
  const BlockLayout layout = lammps_like_layout(g, procs, width, true);
  const Halo halo(layout, MPI_COMM_WORLD, width);
  const flow::Box &L = halo.local();
  std::vector<double> v(ncomp * L.size(), -1.0);
  const flow::Box &b = halo.owned();
  flow::for_each_index(b, [&](int i, int j, int k, std::size_t) {
    for (int q = 0; q < ncomp; ++q)
      v[ncomp * halo.local_index(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k) + q] =
          field_value(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k, q);
  });
  halo.fill(v.data(), ncomp);
  long wrong = 0, checked = 0;
  flow::for_each_index(L, [&](int i, int j, int k, std::size_t l) {
    const int gi = L.lo[0] + i, gj = L.lo[1] + j, gk = L.lo[2] + k;
    const bool inside = gi >= 0 && gj >= 0 && gk >= 0 && gi < g.nx() && gj < g.ny() && gk < g.nz();
    if (!inside) ++wrong;
    for (int q = 0; q < ncomp; ++q) {
      const double want = field_value(gi, gj, gk, q);
      if (v[ncomp * l + q] != want) ++wrong;
      ++checked;
    }
  });
  EXPECT_EQ(wrong, 0) << "of " << checked << " entries on process " << world_rank() << ", width " << width;
}

TEST(Halo, FillMirrorsTheNeighboursCells)
{
  check_fill(paper_grid(), paper_procs(world_size()), 1, 1);
  check_fill(paper_grid(), paper_procs(world_size()), 2, 3);
  check_fill(grid_3d(), procs_3d(world_size()), 1, 2);
  check_fill(grid_3d(), procs_3d(world_size()), 2, 1);
}

// Particles deposit by cloud-in-cell (the 2^dims cells around the centre, clamped at the box)
// from the process whose sub-domain holds them, into the block and its halo; after
// sum_to_owners the owned cells equal the mapping of all particles on the whole grid.
void check_reverse_sum(const Grid &g, const std::array<int, 3> &procs)
{
  const BlockLayout layout = lammps_like_layout(g, procs, 1, true);
  const Halo halo(layout, MPI_COMM_WORLD, 1);
  const int dims = g.is2d() ? 2 : 3;
  // Sub-domain of this process, from the cuts lammps_like_layout made.
  const std::array<int, 3> &me = layout.location(world_rank());
  std::array<double, 3> sub_lo, sub_hi;
  for (int a = 0; a < 3; ++a) sub_domain(g, procs, me, a, sub_lo[a], sub_hi[a]);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const int np = 3000;
  std::vector<double> whole(2 * g.cells(), 0.0), local(2 * halo.local().size(), 0.0);
  long mine = 0;
  for (int p = 0; p < np; ++p) {
    double x[3];
    for (int a = 0; a < 3; ++a) x[a] = g.lo[a] + (g.hi[a] - g.lo[a]) * u(rng);
    const double volume = 1e-9 * (1 + u(rng));
    bool own = true;
    for (int a = 0; a < 3; ++a) own = own && x[a] >= sub_lo[a] && x[a] < sub_hi[a];
    int c0[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
      const double s = (x[a] - g.lo[a]) / g.h(a) - 0.5;
      c0[a] = static_cast<int>(std::floor(s));
      t[a] = s - c0[a];
    }
    for (int corner = 0; corner < (1 << dims); ++corner) {
      int c[3] = {0, 0, 0};
      double w = volume;
      for (int a = 0; a < dims; ++a) {
        const int up = (corner >> a) & 1;
        c[a] = std::clamp(c0[a] + up, 0, g.n[a] - 1);
        w *= up ? t[a] : 1 - t[a];
      }
      whole[2 * g.index(c[0], c[1], c[2])] += w;
      whole[2 * g.index(c[0], c[1], c[2]) + 1] += w * x[0];
      if (own) {
        local[2 * halo.local_index(c[0], c[1], c[2])] += w;
        local[2 * halo.local_index(c[0], c[1], c[2]) + 1] += w * x[0];
      }
    }
    if (own) ++mine;
  }
  long all = mine;
  MPI_Allreduce(MPI_IN_PLACE, &all, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(all, np);    // every particle on exactly one process
  halo.sum_to_owners(local.data(), 2);
  std::vector<double> owned(2 * halo.owned().size());
  halo.to_owned(local.data(), owned.data(), 2);
  for (int q = 0; q < 2; ++q) {
    std::vector<double> ow(halo.owned().size()), wh(g.cells());
    for (std::size_t c = 0; c < ow.size(); ++c) ow[c] = owned[2 * c + q];
    for (std::size_t c = 0; c < wh.size(); ++c) wh[c] = whole[2 * c + q];
    EXPECT_LT(block_difference(halo, ow, wh, g), 1e-13) << "component " << q;
  }
  // The halo entries inside the grid were handed over (zero now).
  double left = 0;
  const flow::Box &L = halo.local(), &b = halo.owned();
  flow::for_each_index(L, [&](int i, int j, int k, std::size_t l) {
    const int gi = L.lo[0] + i, gj = L.lo[1] + j, gk = L.lo[2] + k;
    const bool owned_cell = gi >= b.lo[0] && gi < b.lo[0] + b.n[0] && gj >= b.lo[1] && gj < b.lo[1] + b.n[1] &&
                            gk >= b.lo[2] && gk < b.lo[2] + b.n[2];
    if (!owned_cell) left += std::abs(local[2 * l]);
  });
  EXPECT_EQ(left, 0.0);
}

TEST(Halo, SumToOwnersGivesTheWholeGridMapping)
{
  check_reverse_sum(paper_grid(), paper_procs(world_size()));
  check_reverse_sum(grid_3d(), procs_3d(world_size()));
}

void check_operator(const Grid &g, const std::array<int, 3> &procs, const std::array<PressureBC, 6> &bc)
{
  const BlockLayout layout = lammps_like_layout(g, procs, 1, true);
  const Halo halo(layout, MPI_COMM_WORLD, 1);
  const PressureProblem whole = blocky_pressure_problem(g, bc, 100, 3);
  const std::vector<double> x = random_vector(g.cells(), 5);
  std::vector<double> y(g.cells());
  apply_pressure_operator(whole, x.data(), y.data());
  const PressureProblem mine = block_problem(whole, layout, world_rank());
  const std::vector<double> xb = block_of(halo, x, g);
  std::vector<double> yb(xb.size());
  apply_distributed_pressure_operator(mine, layout, MPI_COMM_WORLD, xb.data(), yb.data());
  EXPECT_LT(block_difference(halo, yb, y, g), 1e-14);
}

TEST(DistributedPressure, OperatorEqualsTheWholeGridOne)
{
  check_operator(paper_grid(), paper_procs(world_size()), kScene);
  check_operator(paper_grid(), paper_procs(world_size()), kAllNeumann);
  check_operator(grid_3d(), procs_3d(world_size()), kScene);
}

// The distributed fast-Poisson solve equals FftPoisson's for every pair of face conditions.
TEST(DistributedPressure, FftPoissonEqualsTheWholeGridOne)
{
  const PressureBC N = PressureBC::Neumann, D = PressureBC::Dirichlet;
  const std::array<std::pair<PressureBC, PressureBC>, 4> pairs{{{N, N}, {D, D}, {N, D}, {D, N}}};
  // The last grid has fewer rows than processes from 4 up: some hold no slab rows.
  for (const Grid &g : {paper_grid(), grid_3d(), Grid({6, 3, 1}, {0, 0, 0}, {0.6, 0.3, 0.01})}) {
    const std::array<int, 3> procs = g.is2d() ? paper_procs(world_size()) : procs_3d(world_size());
    const BlockLayout layout = lammps_like_layout(g, procs, 1, g.nx() > 6);
    const Halo halo(layout, MPI_COMM_WORLD, 1);
    for (int px = 0; px < 4; ++px)
      for (int py = 0; py < 4; ++py) {
        const int pz = g.is2d() ? 0 : (px + py) % 4;
        PressureProblem p;
        p.grid = g;
        p.bc = {pairs[px].first, pairs[px].second, pairs[py].first, pairs[py].second, pairs[pz].first,
                pairs[pz].second};
        FftPoisson serial(p, FFTW_ESTIMATE);
        const std::vector<double> r = random_vector(g.cells(), 11 + px + 4 * py);
        std::vector<double> z(g.cells());
        const double rz = serial.apply(r.data(), z.data(), 0.5);
        DistributedFftPoisson distributed(layout, p.bc, MPI_COMM_WORLD, FFTW_ESTIMATE);
        const std::vector<double> rb = block_of(halo, r, g);
        std::vector<double> zb(rb.size());
        const double rzb = distributed.apply(rb.data(), zb.data(), 0.5);
        EXPECT_LT(block_difference(halo, zb, z, g), 1e-12) << "pairs " << px << py << pz << " nz " << g.nz();
        EXPECT_NEAR(rzb, rz, 1e-12 * std::abs(rz));
      }
  }
}

// jacobi and fft on the blocks reach the whole-grid solution of the same solver to 1e-10, fft
// in the same number of iterations (its preconditioner is the same operator), whether fft
// applies it on slabs (gather_cells 0) or to the gathered whole residual (the default on these
// small grids).
void check_solver(const std::string &name, const Grid &g, const std::array<int, 3> &procs,
                  const std::array<PressureBC, 6> &bc, long gather_cells = SolverOptions().fft_gather_cells)
{
  const BlockLayout layout = lammps_like_layout(g, procs, 1, true);
  const Halo halo(layout, MPI_COMM_WORLD, 1);
  SolverOptions options;
  options.tol = 1e-12;
  options.maxiter = 20000;
  options.fft_gather_cells = gather_cells;
  const PressureProblem whole = blocky_pressure_problem(g, bc, 100, 9);
  const std::vector<double> b = random_vector(g.cells(), 13);
  std::unique_ptr<PressureSolver> serial = make_pressure_solver(name, options);
  serial->set_operator(whole);
  std::vector<double> x(g.cells(), 0.0);
  const SolveStats s = serial->solve(b, x);
  std::unique_ptr<PressureSolver> dist = make_distributed_pressure_solver(name, options, layout, MPI_COMM_WORLD);
  EXPECT_EQ(dist->name(), name);
  const PressureProblem mine = block_problem(whole, layout, world_rank());
  std::vector<double> xb;
  SolveStats d;
  // Twice: the second set_operator changes the coefficients only (as each fluid step does).
  for (int round = 0; round < 2; ++round) {
    dist->set_operator(mine);
    xb.assign(halo.owned().size(), 0.0);
    d = dist->solve(block_of(halo, b, g), xb);
  }
  EXPECT_TRUE(d.converged);
  EXPECT_LT(block_difference(halo, xb, x, g), 1e-10) << name << " nz " << g.nz() << " gather_cells " << gather_cells;
  if (name == "fft") EXPECT_NEAR(d.iterations, s.iterations, 2) << "serial " << s.iterations;
  // The distributed solution's own residual on the whole grid.
  std::vector<double> y(xb.size());
  apply_distributed_pressure_operator(mine, layout, MPI_COMM_WORLD, xb.data(), y.data());
  std::vector<double> bb = block_of(halo, b, g);
  double s2[3] = {0, 0, static_cast<double>(bb.size())};
  for (double v : bb) s2[1] += v;
  MPI_Allreduce(MPI_IN_PLACE, &s2[1], 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const bool singular = bc == kAllNeumann;
  const double mean = singular ? s2[1] / s2[2] : 0.0;
  double rr[2] = {0, 0};
  for (std::size_t c = 0; c < bb.size(); ++c) {
    rr[0] += (bb[c] - mean - y[c]) * (bb[c] - mean - y[c]);
    rr[1] += (bb[c] - mean) * (bb[c] - mean);
  }
  MPI_Allreduce(MPI_IN_PLACE, rr, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_LT(std::sqrt(rr[0] / rr[1]), 1e-11);
}

TEST(DistributedPressure, JacobiEqualsTheWholeGridSolve)
{
  check_solver("jacobi", paper_grid(), paper_procs(world_size()), kScene);
  check_solver("jacobi", paper_grid(), paper_procs(world_size()), kAllNeumann);
  check_solver("jacobi", grid_3d(), procs_3d(world_size()), kScene);
}

TEST(DistributedPressure, FftEqualsTheWholeGridSolve)
{
  check_solver("fft", paper_grid(), paper_procs(world_size()), kScene);
  check_solver("fft", paper_grid(), paper_procs(world_size()), kAllNeumann);
  check_solver("fft", grid_3d(), procs_3d(world_size()), kScene);
  check_solver("fft", Grid({6, 3, 1}, {0, 0, 0}, {0.6, 0.3, 0.01}), paper_procs(world_size()), kScene);
  // The same on FFTW's slabs.
  check_solver("fft", paper_grid(), paper_procs(world_size()), kScene, 0);
  check_solver("fft", paper_grid(), paper_procs(world_size()), kAllNeumann, 0);
  check_solver("fft", grid_3d(), procs_3d(world_size()), kScene, 0);
  check_solver("fft", Grid({6, 3, 1}, {0, 0, 0}, {0.6, 0.3, 0.01}), paper_procs(world_size()), kScene, 0);
}

TEST(DistributedPressure, OtherSolversSayWhatRunsDistributed)
{
  const BlockLayout layout = BlockLayout::uniform(paper_grid(), paper_procs(world_size()), 1);
  for (const char *name : {"mg", "eigen-ic"}) {
    try {
      make_distributed_pressure_solver(name, SolverOptions(), layout, MPI_COMM_WORLD);
      FAIL() << name << " accepted on a distributed grid";
    } catch (const ConfigError &e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(std::string("'") + name + "'"), std::string::npos) << m;
      EXPECT_NE(m.find("fft or jacobi"), std::string::npos) << m;
    }
  }
  try {
    make_distributed_pressure_solver("fftt", SolverOptions(), layout, MPI_COMM_WORLD);
    FAIL() << "unknown name accepted";
  } catch (const ConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("unknown pressure solver 'fftt'"), std::string::npos) << e.what();
  }
}

// The coupler's own "divided" mapping run by each process on its local grid (block and halo)
// for its own particles, then sum_to_owners: the solid fraction of every cell equals the
// whole-grid mapping of all particles (2 mm spheres on the paper cell, many near the cuts).
TEST(Halo, DividedVoidFractionOnBlocksEqualsTheWholeGridOne)
{
  const Grid g = paper_grid();
  const std::array<int, 3> procs = paper_procs(world_size());
  const BlockLayout layout = lammps_like_layout(g, procs, 1, true);
  const Halo halo(layout, MPI_COMM_WORLD, 1);
  const Grid lg = halo.local_grid();
  if (world_size() == 1)
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(lg.lo[a], g.lo[a]);
      EXPECT_EQ(lg.hi[a], g.hi[a]);
      EXPECT_EQ(lg.n[a], g.n[a]);
    }
  // Sub-domain of this process along x and y (the cuts of lammps_like_layout).
  const std::array<int, 3> &me = layout.location(world_rank());
  double sub_lo[2], sub_hi[2];
  for (int a = 0; a < 2; ++a) sub_domain(g, procs, me, a, sub_lo[a], sub_hi[a]);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  const int np = 4000;
  std::vector<double> x_all(3 * np), r_all(np), x_own, r_own;
  for (int p = 0; p < np; ++p) {
    r_all[p] = 1e-3 * (0.9 + 0.2 * u(rng));
    for (int a = 0; a < 2; ++a) x_all[3 * p + a] = g.lo[a] + (g.hi[a] - g.lo[a]) * u(rng);
    x_all[3 * p + 2] = 0.001;
    const double *x = &x_all[3 * p];
    if (x[0] >= sub_lo[0] && x[0] < sub_hi[0] && x[1] >= sub_lo[1] && x[1] < sub_hi[1]) {
      x_own.insert(x_own.end(), x, x + 3);
      r_own.push_back(r_all[p]);
    }
  }
  const auto model = make_void_fraction("divided");
  ParticleCellWeights w_all, w_own;
  std::vector<double> solid_all, solid_own;
  model->map(g, np, x_all.data(), r_all.data(), w_all);
  solid_fraction(g, w_all, r_all.data(), solid_all);
  model->map(lg, static_cast<int>(r_own.size()), x_own.data(), r_own.data(), w_own);
  solid_fraction(lg, w_own, r_own.data(), solid_own);
  halo.sum_to_owners(solid_own.data());
  std::vector<double> owned(halo.owned().size());
  halo.to_owned(solid_own.data(), owned.data());
  EXPECT_LT(block_difference(halo, owned, solid_all, g), 1e-13);
}

// A field gathered to one process from the blocks of one layout and scattered to the blocks
// of another, on all processes or on fewer (a restart written on N processes read on M).
TEST(Gather, WrittenOnOneLayoutReadOnAnother)
{
  const Grid g = paper_grid();
  const int n = world_size(), rank = world_rank();
  const BlockLayout written = lammps_like_layout(g, paper_procs(n), 1, true);
  const flow::Box whole_cells{{0, 0, 0}, g.n};
  for (int axis = -1; axis < 2; ++axis) {    // cells, then the faces along x and y
    const flow::Box whole = axis < 0 ? whole_cells : parallel::face_box(whole_cells, axis);
    auto box_of = [&](const BlockLayout &l, int r) {
      return axis < 0 ? l.block(r) : parallel::face_box(l.block(r), axis);
    };
    auto values = [&](const flow::Box &b) {
      std::vector<double> v(2 * b.size());
      flow::for_each_index(b, [&](int i, int j, int k, std::size_t e) {
        for (int q = 0; q < 2; ++q) v[2 * e + q] = field_value(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k, q);
      });
      return v;
    };
    const flow::Box mine = box_of(written, rank);
    std::vector<double> file;
    parallel::gather_to_root(MPI_COMM_WORLD, mine, values(mine).data(), 2, whole, file);
    if (rank == 0) {
      EXPECT_EQ(file, values(whole)) << "gathered field, axis " << axis;
    } else {
      EXPECT_TRUE(file.empty());
    }
    // Read on all processes divided along y instead, and on one process fewer.
    for (int readers : {n, std::max(1, n - 1)}) {
      MPI_Comm comm;
      MPI_Comm_split(MPI_COMM_WORLD, rank < readers ? 0 : MPI_UNDEFINED, rank, &comm);
      if (comm == MPI_COMM_NULL) continue;
      const BlockLayout read = readers == n ? lammps_like_layout(g, {1, n, 1}, 1, false)
                                            : BlockLayout::uniform(g, paper_procs(readers), 1);
      const flow::Box b = box_of(read, rank);
      std::vector<double> got(2 * b.size(), -1.0);
      parallel::scatter_from_root(comm, b, got.data(), 2, whole, file);
      EXPECT_EQ(got, values(b)) << "read on " << readers << " processes, axis " << axis;
      MPI_Comm_free(&comm);
    }
  }
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed;
}
