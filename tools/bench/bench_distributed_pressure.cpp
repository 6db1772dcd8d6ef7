// The pressure solve on a grid divided among MPI processes against the whole-grid solve, in
// one invocation: mpirun -np N build/tools/bench_distributed_pressure [--grid NX,NY[,NZ]]
// [--solvers fft,jacobi] [--contrast C] [--repeat R] [--tol T].
// Problem: the scenes' conditions (p = 0 on xlo, ylo, yhi; Neumann elsewhere) on a box of
// 0.006 m cells, a blocky log-uniform conductance of the given contrast (blocks of 4 cells),
// a random right-hand side, x0 = 0. The process grid is the one LAMMPS picks for a flat box
// wider than tall (N x 1, 2 x 2 at 4; 3D: along z first). Seconds (wall): one set_operator
// (new coefficients, plans made before and untimed) plus one solve, the minimum over --repeat
// rounds. The whole-grid solver runs on process 0 alone while the others wait; then every
// process runs the distributed one on its block. Prints iterations, seconds and the ratio.
#include "cfddem/errors.h"
#include "cfddem/pressure_solver.h"

#include "parallel/block_layout.h"
#include "solver/distributed_pressure.h"

#include "problem_fields.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace cfddem;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::vector<std::string> split(const std::string &s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

PressureProblem problem(const Grid &g, double contrast)
{
  return blocky_pressure_problem(g,
                                 {PressureBC::Dirichlet, PressureBC::Neumann, PressureBC::Dirichlet,
                                  PressureBC::Dirichlet, PressureBC::Neumann, PressureBC::Neumann},
                                 contrast, 3);
}

}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::array<int, 3> n{100, 50, 1};
  std::vector<std::string> solvers{"fft", "jacobi"};
  double contrast = 100, tol = 1e-8;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--grid") {
      const std::vector<std::string> g = split(v);
      for (std::size_t d = 0; d < 3; ++d) n[d] = d < g.size() ? std::atoi(g[d].c_str()) : 1;
      ++i;
    } else if (a == "--solvers") {
      solvers = split(v);
      ++i;
    } else if (a == "--contrast") {
      contrast = std::atof(v);
      ++i;
    } else if (a == "--repeat") {
      repeat = std::max(1, std::atoi(v));
      ++i;
    } else if (a == "--tol") {
      tol = std::atof(v);
      ++i;
    } else {
      if (rank == 0)
        std::fprintf(stderr,
                     "bench_distributed_pressure: unknown option '%s' (use --grid NX,NY[,NZ], --solvers a,b, "
                     "--contrast C, --repeat R, --tol T)\n",
                     a.c_str());
      MPI_Finalize();
      return 2;
    }
  }
  try {
    const Grid g(n, {0, 0, 0}, {0.006 * n[0], 0.006 * n[1], 0.006 * n[2]});
    std::array<int, 3> procs{size, 1, 1};
    if (!g.is2d()) procs = {1, 1, size};
    if (size == 4) procs = g.is2d() ? std::array<int, 3>{2, 2, 1} : std::array<int, 3>{1, 2, 2};
    const parallel::BlockLayout layout = parallel::BlockLayout::uniform(g, procs, 1);
    const PressureProblem whole = problem(g, contrast);
    const PressureProblem mine = block_problem(whole, layout, rank);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> b(g.cells());
    for (double &v : b) v = u(rng);
    const flow::Box blk = layout.block(rank);
    std::vector<double> bb(blk.size());
    flow::for_each_index(blk, [&](int i, int j, int k, std::size_t c) {
      bb[c] = b[g.index(blk.lo[0] + i, blk.lo[1] + j, blk.lo[2] + k)];
    });
    SolverOptions options;
    options.tol = tol;
    options.maxiter = 100000;
    if (rank == 0)
      std::printf("grid %d x %d x %d, %d processes (%d x %d x %d), contrast %g, tol %g, best of %d\n", n[0], n[1],
                  n[2], size, procs[0], procs[1], procs[2], contrast, tol, repeat);
    if (rank == 0) std::printf("%-8s %10s %12s %10s %12s %8s\n", "solver", "whole it", "whole s", "dist it", "dist s", "ratio");
    for (const std::string &name : solvers) {
      std::unique_ptr<PressureSolver> serial;
      if (rank == 0) {
        serial = make_pressure_solver(name, options);
        serial->set_operator(whole);
      }
      std::unique_ptr<PressureSolver> dist = make_distributed_pressure_solver(name, options, layout, MPI_COMM_WORLD);
      dist->set_operator(mine);
      double ts = 1e30, td = 1e30;
      int its = 0, itd = 0;
      for (int r = 0; r < repeat; ++r) {
        if (rank == 0) {
          std::vector<double> x(g.cells(), 0.0);
          const double t0 = now();
          serial->set_operator(whole);
          its = serial->solve(b, x).iterations;
          ts = std::min(ts, now() - t0);
        }
        MPI_Barrier(MPI_COMM_WORLD);
        std::vector<double> x(blk.size(), 0.0);
        const double t0 = now();
        dist->set_operator(mine);
        itd = dist->solve(bb, x).iterations;
        double t = now() - t0;
        MPI_Allreduce(MPI_IN_PLACE, &t, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
        td = std::min(td, t);
      }
      if (rank == 0) std::printf("%-8s %10d %12.5f %10d %12.5f %8.2f\n", name.c_str(), its, ts, itd, td, ts / td);
    }
  } catch (const std::exception &e) {
    std::fprintf(stderr, "bench_distributed_pressure: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return 0;
}
