// Cost of one fluid step with the grid replicated on every process (particles divided, cell
// sums by MPI_Allreduce) against the grid divided among the processes (grid_division
// "distributed"), on 1 process and on all processes of the run, in one invocation:
//
//   mpirun -np 2 build/tools/bench_distributed_coupler [--steps N] [--repeat R] [--only 2d|3d]
//
// Scenes: the paper's cell (grid 100 x 50 x 1 over 0.6 x 0.3 x 0.002 m, 45000 grains of 2 mm,
// the injection scene's fluid: guar, drag + gradp + viscous, implicit continuity, divided void
// fraction with a 4 mm smoothing, fft tol 1e-8, two Picard passes) and a 3D grid (40^3 cells
// of 6 mm, 20000 grains). Each process gets the grains of its x-slab of the box (the
// sub-domain a DEM code would give it). Per configuration: the wall time per step, the largest
// over the processes, median over the repeats; the ratios are between numbers of this run.
#include "cfddem/coupler.h"
#include "cfddem/coupler_mpi.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

struct Particles {
  std::vector<double> x, v, r, m;
  int size() const { return static_cast<int>(r.size()); }
};

struct Scene {
  const char *name;
  cfddem::CouplerConfig cfg;
  Particles all;
};

Scene make_scene(bool three_d)
{
  Scene s;
  s.name = three_d ? "3D grid 40 x 40 x 40, 20000 grains" : "paper cell 100 x 50 x 1, 45000 grains";
  cfddem::CouplerConfig &c = s.cfg;
  c.grid = three_d ? cfddem::Grid({40, 40, 40}, {0, 0, 0}, {0.24, 0.24, 0.24})
                   : cfddem::Grid({100, 50, 1}, {0, 0, 0}, {0.6, 0.3, 0.002});
  c.rheology = cfddem::RheologyParams{"guar", 0, 0, 1};
  c.drag = "powerlaw";
  c.force_drag = c.force_gradp = c.force_viscous = true;
  using BC = cfddem::BoundaryCondition;
  BC inlet;
  inlet.type = BC::InletVelocity;
  inlet.value = 3e-3;
  inlet.patch_axis = 1;
  inlet.patch_lo = 0.45 * c.grid.hi[1];
  inlet.patch_hi = 0.55 * c.grid.hi[1];
  c.bc[int(cfddem::Face::XHi)] = inlet;
  c.bc[int(cfddem::Face::XLo)].type = BC::Outlet;
  c.bc[int(cfddem::Face::YLo)].type = BC::Outlet;
  c.bc[int(cfddem::Face::YHi)].type = BC::Outlet;
  c.void_fraction = "divided";
  c.smooth_length = 0.004;
  const int n = three_d ? 20000 : 45000;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  const double radius = 1e-3, mass = 2650 * 4.0 / 3.0 * M_PI * radius * radius * radius;
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double lo = c.grid.lo[a] + radius, hi = c.grid.hi[a] - radius;
      s.all.x.push_back(three_d || a < 2 ? lo + (hi - lo) * u01(rng) : 0.001);
      s.all.v.push_back(three_d || a < 2 ? 1e-3 * (u01(rng) - 0.5) : 0.0);
    }
    s.all.r.push_back(radius);
    s.all.m.push_back(mass);
  }
  return s;
}

// The grains of process rank of k along x (equal slabs).
Particles slab(const Scene &s, int rank, int k)
{
  Particles p;
  const double lo = s.cfg.grid.lo[0], w = (s.cfg.grid.hi[0] - lo) / k;
  for (int i = 0; i < s.all.size(); ++i) {
    int at = static_cast<int>((s.all.x[3 * i] - lo) / w);
    at = std::min(std::max(at, 0), k - 1);
    if (at != rank) continue;
    for (int a = 0; a < 3; ++a) {
      p.x.push_back(s.all.x[3 * i + a]);
      p.v.push_back(s.all.v[3 * i + a]);
    }
    p.r.push_back(s.all.r[i]);
    p.m.push_back(s.all.m[i]);
  }
  return p;
}

struct AllreduceSum : cfddem::Reduction {
  MPI_Comm comm;
  explicit AllreduceSum(MPI_Comm c) : comm(c) {}
  void sum(double *v, std::size_t n) override
  {
    MPI_Allreduce(MPI_IN_PLACE, v, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, comm);
  }
};

// Seconds per step on the k processes of comm (the largest over them), median of repeat runs.
double seconds_per_step(const Scene &s, MPI_Comm comm, int k, bool divided, int steps, int repeat,
                        double &p_inlet)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const Particles own = slab(s, rank, k);
  std::vector<double> times;
  for (int rep = 0; rep < repeat; ++rep) {
    cfddem::CouplerConfig c = s.cfg;
    AllreduceSum sum(comm);
    std::unique_ptr<cfddem::Coupler> fluid;
    if (divided) {
      c.grid_division = "distributed";
      c.blocks.procs = {k, 1, 1};
      fluid = std::make_unique<cfddem::Coupler>(c, cfddem::CouplerComm{comm});
    } else {
      fluid = std::make_unique<cfddem::Coupler>(c);
      if (k > 1) fluid->set_reduction(&sum);
    }
    std::vector<double> f(3 * static_cast<std::size_t>(own.size()));
    auto step = [&] {
      fluid->set_particles(own.size(), own.x.data(), own.v.data(), own.r.data(), own.m.data());
      fluid->advance(1e-3);
      fluid->particle_forces(f.data());
    };
    step();    // the first step builds plans and starts from rest: not timed
    MPI_Barrier(comm);
    const double t0 = MPI_Wtime();
    for (int i = 0; i < steps; ++i) step();
    double t = (MPI_Wtime() - t0) / steps;
    MPI_Allreduce(MPI_IN_PLACE, &t, 1, MPI_DOUBLE, MPI_MAX, comm);
    times.push_back(t);
    p_inlet = fluid->inlet_pressure();
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int steps = 5, repeat = 3, size = 1, rank = 0;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--only")) only = argv[i + 1];
  }
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("fluid step cost, replicated vs distributed grid (%d steps timed, median of %d; largest over "
                "the processes)\n",
                steps, repeat);
  for (bool three_d : {false, true}) {
    if ((only == "2d" && three_d) || (only == "3d" && !three_d)) continue;
    const Scene s = make_scene(three_d);
    double per[2][2] = {{0, 0}, {0, 0}};    // [1 or all processes][replicated, distributed]
    const int counts[2] = {1, size};
    for (int q = 0; q < (size > 1 ? 2 : 1); ++q) {
      const int k = counts[q];
      MPI_Comm sub;
      MPI_Comm_split(MPI_COMM_WORLD, rank < k ? 0 : MPI_UNDEFINED, rank, &sub);
      for (int d = 0; d < 2; ++d) {
        double p = 0, t = 0;
        if (sub != MPI_COMM_NULL) t = seconds_per_step(s, sub, k, d == 1, steps, repeat, p);
        MPI_Bcast(&t, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        per[q][d] = t;
        if (rank == 0)
          std::printf("  %-40s %d process(es) %-11s %9.2f ms per step (p_inlet %.6g Pa)\n", s.name, k,
                      d ? "distributed" : "replicated", 1e3 * t, p);
      }
      if (sub != MPI_COMM_NULL) MPI_Comm_free(&sub);
      MPI_Barrier(MPI_COMM_WORLD);
    }
    if (rank == 0) {
      std::printf("  %s: replicated / distributed on 1 process %.2fx", s.name, per[0][0] / per[0][1]);
      if (size > 1)
        std::printf(", on %d %.2fx; 1 -> %d processes: replicated %.2fx faster, distributed %.2fx faster", size,
                    per[1][0] / per[1][1], size, per[0][0] / per[1][0], per[0][1] / per[1][1]);
      std::printf("\n");
    }
  }
  MPI_Finalize();
  return 0;
}
