// Small vector helpers shared by the pressure-solver tests.
#pragma once

#include "cfddem/pressure_solver.h"

#include <cmath>
#include <random>
#include <vector>

namespace pressure_test {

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

}    // namespace pressure_test
