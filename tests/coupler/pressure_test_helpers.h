// Small helpers shared by the pressure-solver tests.
#pragma once

#include "cfddem/pressure_solver.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace pressure_test {

// The four (lo, hi) face-condition pairs of one axis, and their names.
inline const std::array<std::pair<cfddem::PressureBC, cfddem::PressureBC>, 4> kPairs{
    {{cfddem::PressureBC::Neumann, cfddem::PressureBC::Neumann},
     {cfddem::PressureBC::Dirichlet, cfddem::PressureBC::Dirichlet},
     {cfddem::PressureBC::Neumann, cfddem::PressureBC::Dirichlet},
     {cfddem::PressureBC::Dirichlet, cfddem::PressureBC::Neumann}}};
inline std::string pair_name(int pair) { return std::array<const char *, 4>{"NN", "DD", "ND", "DN"}[pair]; }
// Conditions with pair px on x, py on y and pz on z (indices into kPairs).
inline std::array<cfddem::PressureBC, 6> pair_bc(int px, int py, int pz)
{
  return {kPairs[px].first, kPairs[px].second, kPairs[py].first, kPairs[py].second, kPairs[pz].first,
          kPairs[pz].second};
}
// Scene-like conditions: outlets p = 0 on xlo, ylo, yhi; a wall on xhi (and on z).
inline const std::array<cfddem::PressureBC, 6> kSceneBC = pair_bc(3, 1, 0);
inline const std::array<cfddem::PressureBC, 6> kAllNeumann = pair_bc(0, 0, 0);

// n values uniform in [-1, 1) from a fixed seed.
inline std::vector<double> random_vector(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (double &x : v) x = u(rng);
  return v;
}

inline double norm(const std::vector<double> &v)
{
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

inline double mean(const std::vector<double> &v)
{
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Some face holds p = 0 (else the problem has the constant null space).
inline bool has_dirichlet(const cfddem::PressureProblem &p)
{
  for (int f = 0; f < (p.grid.is2d() ? 4 : 6); ++f)
    if (p.bc[f] == cfddem::PressureBC::Dirichlet) return true;
  return false;
}

// ||b' - A x|| / ||b'|| recomputed from the operator, b' = b projected like the solver does.
inline double relative_residual(const cfddem::PressureProblem &p, std::vector<double> b, const std::vector<double> &x)
{
  if (!has_dirichlet(p)) {
    const double m = mean(b);
    for (double &v : b) v -= m;
  }
  std::vector<double> ax(b.size());
  cfddem::apply_pressure_operator(p, x.data(), ax.data());
  for (std::size_t c = 0; c < b.size(); ++c) ax[c] = b[c] - ax[c];
  return norm(ax) / norm(b);
}

// Iterations of solver on p from x = 0, after checking (gtest) that it reached tol on the
// recomputed residual.
inline int iterations_to_tol(cfddem::PressureSolver &solver, const cfddem::PressureProblem &p,
                             const std::vector<double> &b, double tol)
{
  solver.set_operator(p);
  std::vector<double> x(p.grid.cells(), 0.0);
  const int it = solver.solve(b, x).iterations;
  EXPECT_LT(relative_residual(p, b, x), tol);
  return it;
}

}    // namespace pressure_test
