// Cost of one fluid step with the grid replicated on every process (particles divided, cell
// sums by MPI_Allreduce) against the grid divided among the processes (grid_division
// "distributed"), on 1 process and on all processes of the run, in one invocation:
//
//   mpirun -np 2 build/tools/bench_distributed_coupler [--steps N] [--repeat R] [--only 2d|3d|bed]
//                                                      [--division replicated|distributed]
//
// Scenes: the paper's cell (grid 100 x 50 x 1 over 0.6 x 0.3 x 0.002 m, 45000 grains of 2 mm,
// the injection scene's fluid: guar, drag + gradp + viscous, implicit continuity, divided void
// fraction with a 4 mm smoothing, fft tol 1e-8, two Picard passes) and a 3D grid (40^3 cells
// of 6 mm, 20000 grains); with --only bed, the scene of inputs/bench/in.bench_3d (a block of
// 120 x 120 x 20 grains on a simple cubic lattice, grid 40 x 40 x 6 over 0.24 x 0.24 x 0.0418 m,
// inlet 1 mm/s). Each process gets the grains of its x-slab of the box (the
// sub-domain a DEM code would give it). Per configuration: the wall time per step, the largest
// over the processes, median over the repeats; the ratios are between numbers of this run.
// Then per configuration the phases of the step (CouplerTimers, wall ms per step, and the
// iterations per step of the momentum CG and the pressure solve) and the MPI traffic per step.
//
// Per rank (the divided grid on all processes of the run): the rank's owned and halo cells,
// its particles, the point-to-point messages it sent (count and kB per step), the collective
// calls it made (count and kB it contributed), and its CPU time per step
// (CLOCK_THREAD_CPUTIME_ID: meaningful when the ranks are oversubscribed, where wall time is
// not), split into the CPU time inside MPI calls (which includes the polling of a rank that
// waits) and the rest, the rank's own work. The MPI calls are counted by wrappers of this
// program (the MPI profiling interface): they see the coupler's and FFTW's calls.
#include "cfddem/coupler.h"
#include "cfddem/coupler_mpi.h"

#include <mpi.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

double thread_cpu_seconds()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// What this process's MPI calls did since the last reset (the wrappers below add to it).
struct MpiTraffic {
  double messages = 0;         // point-to-point messages sent (to a real process)
  double message_bytes = 0;
  double collectives = 0;      // collective calls
  double collective_bytes = 0; // what this process contributed to them
  double cpu_seconds = 0;      // CPU time inside the calls
  double message_cpu = 0;      // ... of which inside the point-to-point calls (halo exchanges)
};
MpiTraffic traffic;

int type_bytes(MPI_Datatype t)
{
  int s = 0;
  PMPI_Type_size(t, &s);
  return s;
}

struct InMpi {
  bool point_to_point = false;
  double t0 = thread_cpu_seconds();
  ~InMpi()
  {
    const double t = thread_cpu_seconds() - t0;
    traffic.cpu_seconds += t;
    if (point_to_point) traffic.message_cpu += t;
  }
};

void count_collective(double bytes)
{
  ++traffic.collectives;
  traffic.collective_bytes += bytes;
}

struct Particles {
  std::vector<double> x, v, r, m;
  int size() const { return static_cast<int>(r.size()); }
};

struct Scene {
  const char *name;
  cfddem::CouplerConfig cfg;
  Particles all;
};

enum class SceneKind { Cell2d, Grid3d, Bed3d };

Scene make_scene(SceneKind kind)
{
  Scene s;
  const bool three_d = kind != SceneKind::Cell2d;
  cfddem::CouplerConfig &c = s.cfg;
  if (kind == SceneKind::Cell2d) {
    s.name = "paper cell 100 x 50 x 1, 45000 grains";
    c.grid = cfddem::Grid({100, 50, 1}, {0, 0, 0}, {0.6, 0.3, 0.002});
  } else if (kind == SceneKind::Grid3d) {
    s.name = "3D grid 40 x 40 x 40, 20000 grains";
    c.grid = cfddem::Grid({40, 40, 40}, {0, 0, 0}, {0.24, 0.24, 0.24});
  } else {
    s.name = "3D bed 40 x 40 x 6, 288000 grains";
    c.grid = cfddem::Grid({40, 40, 6}, {0, 0, 0}, {0.24, 0.24, 0.0418});
  }
  c.rheology = cfddem::RheologyParams{"guar", 0, 0, 1};
  c.drag = "powerlaw";
  c.force_drag = c.force_gradp = c.force_viscous = true;
  using BC = cfddem::BoundaryCondition;
  BC inlet;
  inlet.type = BC::InletVelocity;
  inlet.value = kind == SceneKind::Bed3d ? 1e-3 : 3e-3;
  inlet.patch_axis = 1;
  inlet.patch_lo = 0.45 * c.grid.hi[1];
  inlet.patch_hi = 0.55 * c.grid.hi[1];
  c.bc[int(cfddem::Face::XHi)] = inlet;
  c.bc[int(cfddem::Face::XLo)].type = BC::Outlet;
  c.bc[int(cfddem::Face::YLo)].type = BC::Outlet;
  c.bc[int(cfddem::Face::YHi)].type = BC::Outlet;
  c.void_fraction = "divided";
  c.smooth_length = 0.004;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  const double radius = 1e-3, mass = 2650 * 4.0 / 3.0 * M_PI * radius * radius * radius;
  auto add = [&](const double *x, const double *v) {
    s.all.x.insert(s.all.x.end(), x, x + 3);
    s.all.v.insert(s.all.v.end(), v, v + 3);
    s.all.r.push_back(radius);
    s.all.m.push_back(mass);
  };
  if (kind == SceneKind::Bed3d) {
    // inputs/bench/in.bench_3d: the simple cubic lattice of spacing 1.99 mm from the origin, the
    // points at least a radius from every face (120 x 120 x 20 grains).
    const double a = 0.00199;
    for (int k = 0; k < 20; ++k)
      for (int j = 0; j < 120; ++j)
        for (int i = 0; i < 120; ++i) {
          const double x[3] = {(i + 1) * a, (j + 1) * a, (k + 1) * a};
          double v[3];
          for (double &w : v) w = 1e-3 * (u01(rng) - 0.5);
          add(x, v);
        }
    return s;
  }
  const int n = three_d ? 20000 : 45000;
  for (int i = 0; i < n; ++i) {
    double x[3], v[3];
    for (int a = 0; a < 3; ++a) {
      const double lo = c.grid.lo[a] + radius, hi = c.grid.hi[a] - radius;
      x[a] = three_d || a < 2 ? lo + (hi - lo) * u01(rng) : 0.001;
      v[a] = three_d || a < 2 ? 1e-3 * (u01(rng) - 0.5) : 0.0;
    }
    add(x, v);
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

// One configuration's figures per step: the wall time (the largest over the processes), this
// process's phases, iterations, MPI traffic and CPU time, and its share of the grid.
struct Figures {
  double wall = 0;
  double phases[4] = {0, 0, 0, 0};    // mapping, momentum, pressure, forces (CouplerTimers, wall s)
  double momentum_iterations = 0, pressure_iterations = 0, picard_passes = 0;
  MpiTraffic mpi;                     // per step
  double cpu = 0;                     // s per step, this thread
  long owned_cells = 0, halo_cells = 0, particles = 0;
  double p_inlet = 0;
};

// The figures of steps steps on the k processes of comm, from the repeat of median wall time.
Figures run(const Scene &s, MPI_Comm comm, int k, bool divided, int steps, int repeat)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const Particles own = slab(s, rank, k);
  std::vector<Figures> runs;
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
    const cfddem::CouplerTimers t_before = fluid->timers();
    const cfddem::CouplerCounters c_before = fluid->counters();
    traffic = MpiTraffic();
    const double cpu0 = thread_cpu_seconds(), t0 = MPI_Wtime();
    for (int i = 0; i < steps; ++i) step();
    Figures r;
    r.wall = (MPI_Wtime() - t0) / steps;
    r.cpu = (thread_cpu_seconds() - cpu0) / steps;
    r.mpi = traffic;
    r.mpi.messages /= steps;
    r.mpi.collectives /= steps;
    r.mpi.message_bytes /= steps;
    r.mpi.collective_bytes /= steps;
    r.mpi.cpu_seconds /= steps;
    r.mpi.message_cpu /= steps;
    MPI_Allreduce(MPI_IN_PLACE, &r.wall, 1, MPI_DOUBLE, MPI_MAX, comm);
    const cfddem::CouplerTimers &t = fluid->timers();
    const double before[4] = {t_before.mapping, t_before.momentum, t_before.pressure, t_before.forces};
    const double after[4] = {t.mapping, t.momentum, t.pressure, t.forces};
    for (int q = 0; q < 4; ++q) r.phases[q] = (after[q] - before[q]) / steps;
    const cfddem::CouplerCounters &cn = fluid->counters();
    r.momentum_iterations = static_cast<double>(cn.momentum_iterations - c_before.momentum_iterations) / steps;
    r.pressure_iterations = static_cast<double>(cn.pressure_iterations - c_before.pressure_iterations) / steps;
    r.picard_passes = static_cast<double>(cn.picard_passes - c_before.picard_passes) / steps;
    const cfddem::GridPart &part = fluid->grid_part();
    r.owned_cells = static_cast<long>(part.owned_n[0]) * part.owned_n[1] * part.owned_n[2];
    r.halo_cells = static_cast<long>(part.local.cells()) - r.owned_cells;
    r.particles = own.size();
    r.p_inlet = fluid->inlet_pressure();
    runs.push_back(r);
  }
  std::sort(runs.begin(), runs.end(), [](const Figures &a, const Figures &b) { return a.wall < b.wall; });
  return runs[runs.size() / 2];
}

// The per-rank table of a divided run on all processes (rank 0 prints).
void print_rank_table(const Figures &mine, MPI_Comm comm)
{
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int nv = 10;
  const double row[nv] = {static_cast<double>(mine.owned_cells), static_cast<double>(mine.halo_cells),
                          static_cast<double>(mine.particles), static_cast<double>(mine.mpi.messages),
                          mine.mpi.message_bytes / 1e3, static_cast<double>(mine.mpi.collectives),
                          mine.mpi.collective_bytes / 1e3, 1e3 * mine.cpu, 1e3 * mine.mpi.cpu_seconds,
                          1e3 * (mine.cpu - mine.mpi.cpu_seconds)};
  std::vector<double> all(static_cast<std::size_t>(nv) * size);
  MPI_Gather(row, nv, MPI_DOUBLE, all.data(), nv, MPI_DOUBLE, 0, comm);
  if (rank != 0) return;
  std::printf("    per rank, per fluid step (CPU time of the rank's thread; \"in MPI\" includes waiting):\n");
  std::printf("    | rank | owned cells | halo cells | particles | messages | msg kB | collectives | coll kB | CPU ms "
              "| in MPI ms | outside MPI ms |\n");
  double sum[nv] = {0};
  for (int r = 0; r < size; ++r) {
    const double *v = &all[static_cast<std::size_t>(nv) * r];
    for (int q = 0; q < nv; ++q) sum[q] += v[q];
    std::printf("    | %d | %.0f | %.0f | %.0f | %.0f | %.1f | %.0f | %.2f | %.2f | %.2f | %.2f |\n", r, v[0], v[1], v[2],
                v[3], v[4], v[5], v[6], v[7], v[8], v[9]);
  }
  std::printf("    | sum | %.0f | %.0f | %.0f | %.0f | %.1f | %.0f | %.2f | %.2f | %.2f | %.2f |\n", sum[0], sum[1], sum[2],
              sum[3], sum[4], sum[5], sum[6], sum[7], sum[8], sum[9]);
}

}    // namespace

// The MPI profiling interface: these definitions take the place of the library's for every
// caller in the process (the coupler, FFTW), count, and call the PMPI_ entry points.
extern "C" {
int MPI_Sendrecv(const void *sb, int sc, MPI_Datatype st, int dest, int stag, void *rb, int rc, MPI_Datatype rt,
                 int src, int rtag, MPI_Comm comm, MPI_Status *status)
{
  InMpi in{true};
  if (dest != MPI_PROC_NULL) {
    ++traffic.messages;
    traffic.message_bytes += static_cast<double>(sc) * type_bytes(st);
  }
  return PMPI_Sendrecv(sb, sc, st, dest, stag, rb, rc, rt, src, rtag, comm, status);
}
int MPI_Send(const void *b, int c, MPI_Datatype t, int dest, int tag, MPI_Comm comm)
{
  InMpi in{true};
  if (dest != MPI_PROC_NULL) {
    ++traffic.messages;
    traffic.message_bytes += static_cast<double>(c) * type_bytes(t);
  }
  return PMPI_Send(b, c, t, dest, tag, comm);
}
int MPI_Recv(void *b, int c, MPI_Datatype t, int src, int tag, MPI_Comm comm, MPI_Status *status)
{
  InMpi in{true};
  return PMPI_Recv(b, c, t, src, tag, comm, status);
}
int MPI_Allreduce(const void *sb, void *rb, int c, MPI_Datatype t, MPI_Op op, MPI_Comm comm)
{
  InMpi in;
  count_collective(static_cast<double>(c) * type_bytes(t));
  return PMPI_Allreduce(sb, rb, c, t, op, comm);
}
int MPI_Bcast(void *b, int c, MPI_Datatype t, int root, MPI_Comm comm)
{
  InMpi in;
  count_collective(static_cast<double>(c) * type_bytes(t));
  return PMPI_Bcast(b, c, t, root, comm);
}
int MPI_Allgather(const void *sb, int sc, MPI_Datatype st, void *rb, int rc, MPI_Datatype rt, MPI_Comm comm)
{
  InMpi in;
  count_collective(static_cast<double>(sc) * type_bytes(st));
  return PMPI_Allgather(sb, sc, st, rb, rc, rt, comm);
}
int MPI_Allgatherv(const void *sb, int sc, MPI_Datatype st, void *rb, const int *rc, const int *displs,
                   MPI_Datatype rt, MPI_Comm comm)
{
  InMpi in;
  count_collective(static_cast<double>(sc) * type_bytes(st));
  return PMPI_Allgatherv(sb, sc, st, rb, rc, displs, rt, comm);
}
int MPI_Alltoall(const void *sb, int sc, MPI_Datatype st, void *rb, int rc, MPI_Datatype rt, MPI_Comm comm)
{
  InMpi in;
  int size = 1;
  PMPI_Comm_size(comm, &size);
  count_collective(static_cast<double>(sc) * size * type_bytes(st));
  return PMPI_Alltoall(sb, sc, st, rb, rc, rt, comm);
}
int MPI_Alltoallv(const void *sb, const int *sc, const int *sd, MPI_Datatype st, void *rb, const int *rc,
                  const int *rd, MPI_Datatype rt, MPI_Comm comm)
{
  InMpi in;
  int size = 1;
  PMPI_Comm_size(comm, &size);
  double n = 0;
  for (int r = 0; r < size; ++r) n += sc[r];
  count_collective(n * type_bytes(st));
  return PMPI_Alltoallv(sb, sc, sd, st, rb, rc, rd, rt, comm);
}
int MPI_Gatherv(const void *sb, int sc, MPI_Datatype st, void *rb, const int *rc, const int *displs,
                MPI_Datatype rt, int root, MPI_Comm comm)
{
  InMpi in;
  count_collective(static_cast<double>(sc) * type_bytes(st));
  return PMPI_Gatherv(sb, sc, st, rb, rc, displs, rt, root, comm);
}
int MPI_Barrier(MPI_Comm comm)
{
  InMpi in;
  count_collective(0);
  return PMPI_Barrier(comm);
}
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int steps = 5, repeat = 3, size = 1, rank = 0;
  std::string only, division;    // division: replicated or distributed only (for a profiler)
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--only")) only = argv[i + 1];
    if (!std::strcmp(argv[i], "--division")) division = argv[i + 1];
  }
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("fluid step cost, replicated vs distributed grid (%d steps timed, median of %d; largest over "
                "the processes)\n",
                steps, repeat);
  for (SceneKind kind : {SceneKind::Cell2d, SceneKind::Grid3d, SceneKind::Bed3d}) {
    const char *key = kind == SceneKind::Cell2d ? "2d" : (kind == SceneKind::Grid3d ? "3d" : "bed");
    // Default: the paper cell and the 3D grid; --only picks one (bed: in.bench_3d's scene).
    if (only.empty() ? kind == SceneKind::Bed3d : only != key) continue;
    const Scene s = make_scene(kind);
    double per[2][2] = {{0, 0}, {0, 0}};    // [1 or all processes][replicated, distributed]
    const int counts[2] = {1, size};
    for (int q = 0; q < (size > 1 ? 2 : 1); ++q) {
      const int k = counts[q];
      MPI_Comm sub;
      MPI_Comm_split(MPI_COMM_WORLD, rank < k ? 0 : MPI_UNDEFINED, rank, &sub);
      for (int d = 0; d < 2; ++d) {
        if ((division == "replicated" && d == 1) || (division == "distributed" && d == 0)) continue;
        Figures fig;
        if (sub != MPI_COMM_NULL) fig = run(s, sub, k, d == 1, steps, repeat);
        MPI_Bcast(&fig.wall, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        per[q][d] = fig.wall;
        if (rank == 0) {
          const double *ph = fig.phases;
          std::printf("  %-40s %d process(es) %-11s %9.2f ms per step (p_inlet %.6g Pa)\n", s.name, k,
                      d ? "distributed" : "replicated", 1e3 * fig.wall, fig.p_inlet);
          std::printf("    rank 0: mapping %.2f, momentum %.2f, pressure %.2f, forces %.2f ms; %.1f Picard passes, "
                      "%.1f momentum and %.1f pressure iterations; %.0f messages (%.1f kB), %.0f collectives "
                      "(%.1f kB); CPU %.2f ms, %.2f in MPI (%.2f in point-to-point calls)\n",
                      1e3 * ph[0], 1e3 * ph[1], 1e3 * ph[2], 1e3 * ph[3], fig.picard_passes, fig.momentum_iterations,
                      fig.pressure_iterations, fig.mpi.messages, fig.mpi.message_bytes / 1e3, fig.mpi.collectives,
                      fig.mpi.collective_bytes / 1e3, 1e3 * fig.cpu, 1e3 * fig.mpi.cpu_seconds,
                      1e3 * fig.mpi.message_cpu);
        }
        if (d == 1 && k == size && sub != MPI_COMM_NULL) print_rank_table(fig, sub);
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
  if (size > 1) {
    // The cost of one synchronisation between the processes of this run, for a model of the
    // divided step: an MPI_Allreduce of 3 doubles (the CG's sums) and an MPI_Sendrecv with the
    // next and previous rank of 8 bytes and of 25.6 kB (a 2-layer halo of a 40 x 40 face), wall
    // microseconds per call, the median of 5 rounds of 200 calls.
    const int calls = 200;
    auto per_call = [&](auto &&call) {
      std::vector<double> t;
      for (int round = 0; round < 5; ++round) {
        MPI_Barrier(MPI_COMM_WORLD);
        const double t0 = MPI_Wtime();
        for (int i = 0; i < calls; ++i) call();
        double dt = (MPI_Wtime() - t0) / calls;
        MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        t.push_back(dt);
      }
      std::sort(t.begin(), t.end());
      return 1e6 * t[t.size() / 2];
    };
    double sums[3] = {1, 2, 3};
    const double allreduce = per_call([&] { MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD); });
    const int next = (rank + 1) % size, prev = (rank + size - 1) % size;
    std::vector<double> out(3200, 1.0), in(3200);
    const double small = per_call([&] {
      MPI_Sendrecv(out.data(), 1, MPI_DOUBLE, next, 1, in.data(), 1, MPI_DOUBLE, prev, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    });
    const double halo = per_call([&] {
      MPI_Sendrecv(out.data(), 3200, MPI_DOUBLE, next, 2, in.data(), 3200, MPI_DOUBLE, prev, 2, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE);
    });
    if (rank == 0)
      std::printf("latency on %d processes (wall us per call): MPI_Allreduce of 3 doubles %.2f, MPI_Sendrecv of 8 B %.2f, "
                  "of 25.6 kB %.2f\n",
                  size, allreduce, small, halo);
  }
  MPI_Finalize();
  return 0;
}
