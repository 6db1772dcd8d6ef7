// The viscosity of the step (viscosity.h).
#include "flow/viscosity.h"

#include <cmath>

namespace cfddem {
namespace flow {

void shear_rate_and_viscosity(const MacGrid &grid, const ViscousStencil &viscous, const Rheology &rheology,
                              const CouplerConfig &cfg, FlowFields &fl, CouplerCounters &counters)
{
  const Grid &g = grid.g;
  const int dims = grid.dims;
  const FaceLayout(&layout)[3] = grid.layout;
  const std::array<double, 3> &h = grid.h;
  const std::vector<double>(&u)[3] = fl.u;
  if (rheology.newtonian()) return;
  const double gap_factor = hele_shaw_shear_factor(rheology.index());
  // The owned cells only (all of them when replicated): the caller refills the halo, and the
  // rheology's bound hits count each cell of the whole grid once whatever the division.
  const std::array<int, 3> &lo = grid.own_lo, &n = grid.own_n;
  for (int k = lo[2]; k < lo[2] + n[2]; ++k)
    for (int j = lo[1]; j < lo[1] + n[1]; ++j)
      for (int i = lo[0]; i < lo[0] + n[0]; ++i) {
        const int c[3] = {i, j, k};
        const std::size_t cell = g.index(i, j, k);
        double two_dd = 0;
        for (int a = 0; a < dims; ++a) {
          const double d = (u[a][layout[a].index(c[0] + (a == 0), c[1] + (a == 1), c[2] + (a == 2))] -
                            u[a][layout[a].index(c[0], c[1], c[2])]) /
                           h[a];
          two_dd += 2 * d * d;
        }
        // A cell whose edges are all inside the box: the edge differences without the wall
        // ghosts of edge_derivative (the same values).
        bool interior = true;
        for (int a = 0; a < dims; ++a) interior = interior && c[a] > 0 && c[a] + 2 <= g.n[a];
        for (int a = 0; a < dims; ++a)
          for (int b = a + 1; b < dims; ++b) {
            // Mean of D_ab^2 over the four cell edges parallel to the third axis.
            double s2 = 0;
            for (int ea = 0; ea < 2; ++ea)
              for (int eb = 0; eb < 2; ++eb) {
                int fa[3] = {c[0], c[1], c[2]};
                fa[a] += ea;
                fa[b] += eb;
                double dab;
                if (interior) {
                  const std::size_t fa_a = layout[a].index(fa[0], fa[1], fa[2]);
                  const std::size_t fa_b = layout[b].index(fa[0], fa[1], fa[2]);
                  dab = 0.5 * ((u[a][fa_a] - u[a][fa_a - layout[a].stride(b)]) / h[b] +
                               (u[b][fa_b] - u[b][fa_b - layout[b].stride(a)]) / h[a]);
                } else {
                  dab = 0.5 * (viscous.edge_derivative(u[a], a, b, fa) + viscous.edge_derivative(u[b], b, a, fa));
                }
                s2 += 0.25 * dab * dab;
              }
            two_dd += 4 * s2;
          }
        if (cfg.hele_shaw) {
          // Shear across the gap, added to the in-plane strain rate (flow_kernels.h).
          double s2 = 0;
          for (int a = 0; a < 2; ++a) s2 += fl.ucell[3 * cell + a] * fl.ucell[3 * cell + a];
          const double gg = gap_factor * std::sqrt(s2) / cfg.gap;
          two_dd += gg * gg;
        }
        fl.gamma[cell] = std::sqrt(two_dd);
        fl.mu[cell] = rheology.viscosity(fl.gamma[cell]);
      }
  counters.shear_rate_evaluations += static_cast<long>(n[0]) * n[1] * n[2];
}
}    // namespace flow
}    // namespace cfddem
