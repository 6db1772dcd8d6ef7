#include "problem_fields.h"

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace cfddem {

PressureProblem blocky_pressure_problem(const Grid &g, const std::array<PressureBC, 6> &bc, double contrast,
                                        unsigned seed)
{
  PressureProblem p;
  p.grid = g;
  p.bc = bc;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  // one block more than the cells need along each axis: the faces run to index n
  const int bx = g.nx() / 4 + 2, by = g.ny() / 4 + 2, bz = g.nz() / 4 + 2;
  std::vector<double> level(static_cast<std::size_t>(bx) * by * bz);
  for (double &v : level) v = std::pow(contrast, u(rng));
  std::vector<double> *c[3] = {&p.cx, &p.cy, &p.cz};
  for (int a = 0; a < (g.is2d() ? 2 : 3); ++a) {
    std::array<int, 3> n = g.n;
    ++n[a];
    c[a]->resize(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
    std::size_t f = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i, ++f)
          (*c[a])[f] = level[i / 4 + bx * (j / 4 + static_cast<std::size_t>(by) * (k / 4))];
  }
  return p;
}

}    // namespace cfddem
