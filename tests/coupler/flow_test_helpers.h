// Shared set-up for the flow tests (tests/coupler/test_flow_*.cpp, test_coupler_*.cpp).
#ifndef CFDDEM_FLOW_TEST_HELPERS_H
#define CFDDEM_FLOW_TEST_HELPERS_H

#include "cfddem/coupler.h"

#include <cmath>
#include <vector>

namespace flowtest {

// Particles of diameter d on a regular lattice, m per axis in every cell of the grid (m^3
// per cell), so the "centre" void fraction is uniform.
struct Lattice {
  std::vector<double> x, v, r, mass;
  int n() const { return static_cast<int>(r.size()); }
};

inline Lattice lattice(const cfddem::Grid &g, int m, double d, double density = 2650)
{
  Lattice L;
  const int mz = m;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        for (int c = 0; c < mz; ++c)
          for (int b = 0; b < m; ++b)
            for (int a = 0; a < m; ++a) {
              L.x.push_back(g.lo[0] + (i + (a + 0.5) / m) * g.h(0));
              L.x.push_back(g.lo[1] + (j + (b + 0.5) / m) * g.h(1));
              L.x.push_back(g.lo[2] + (k + (c + 0.5) / mz) * g.h(2));
              L.r.push_back(0.5 * d);
              L.mass.push_back(density * M_PI * d * d * d / 6);
            }
  L.v.assign(L.x.size(), 0.0);
  return L;
}

inline cfddem::CouplerConfig channel(const cfddem::Grid &g, double U)
{
  cfddem::CouplerConfig cfg;
  cfg.grid = g;
  cfg.bc[int(cfddem::Face::XLo)].type = cfddem::BoundaryCondition::InletVelocity;
  cfg.bc[int(cfddem::Face::XLo)].value = U;
  cfg.bc[int(cfddem::Face::XHi)].type = cfddem::BoundaryCondition::Outlet;
  return cfg;
}

}    // namespace flowtest

#endif
