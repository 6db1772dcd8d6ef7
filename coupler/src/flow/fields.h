// The fluid fields on the MAC grid (coupler/README.md, "Numerics"): cell fields on the cell
// box, one face field per velocity component on its face box (MacGrid::layout[a]), and the
// exchange coefficients the particles give the fluid equations. Every part of the step reads
// them; which part writes which is said per field.
#ifndef CFDDEM_FLOW_FIELDS_H
#define CFDDEM_FLOW_FIELDS_H

#include "flow/mac_grid.h"

#include <vector>

namespace cfddem {
namespace flow {

using CellField = BoxField<double>;

struct FlowFields {
  // Lays every field on grid: void fraction 1, fluid at rest, viscosity mu0 (Pa s).
  void allocate(const MacGrid &grid, double mu0);

  // Cell fields on the cell box.
  CellField alpha, alpha_prev;    // void fraction now and at the last mapping (mapping)
  CellField p;                    // dynamic pressure (Pa; pressure step)
  CellField mu, gamma;            // viscosity (Pa s) and shear rate (1/s; viscosity)
  std::vector<double> ucell;      // u at the cell centres, 3 per cell (m/s)
  // Face fields per axis, on the face boxes MacGrid::layout[a] (arrays of std::vector, the
  // form the viscous stencil and the boundary conditions take them in).
  std::vector<double> u[3];        // interstitial velocity normal to the face (m/s)
  std::vector<double> af[3], afold[3], muf[3];    // face means of alpha, alpha_prev, mu
  std::vector<double> A[3];        // momentum row diagonal rho alpha/dt + K (+ gap friction), kg/(m^3 s)
  // Drag exchange per unit volume (particle exchange): K (kg/(m^3 s)) implicit, Kv (N/m^3) the
  // explicit part, and phi_h, the solid-volume coefficient of the held pressure-gradient force
  // (empty when the step holds none): the fluid carries -(alpha + phi_h) grad p.
  std::vector<double> K[3], Kv[3], phf[3];

  // Face means of alpha and alpha_prev (af, afold), and of mu (muf).
  void face_void_fractions(const MacGrid &grid);
  void face_viscosity(const MacGrid &grid);

  bool gradp_held() const { return !phf[0].empty(); }
  double pressure_coefficient(int a, std::size_t f) const { return af[a][f] + (phf[0].empty() ? 0.0 : phf[a][f]); }
};

inline void FlowFields::allocate(const MacGrid &grid, double mu0)
{
  alpha.reset(grid.cells, 1.0);
  alpha_prev = alpha;
  p.reset(grid.cells, 0.0);
  gamma.reset(grid.cells, 0.0);
  mu.reset(grid.cells, mu0);
  ucell.assign(3 * grid.g.cells(), 0.0);
  for (int a = 0; a < 3; ++a) {
    const std::size_t nf = a < grid.dims ? grid.layout[a].size() : 0;
    for (auto *v : {&u[a], &af[a], &afold[a], &A[a], &K[a], &Kv[a], &muf[a]}) v->assign(nf, 0.0);
  }
}

inline void FlowFields::face_void_fractions(const MacGrid &grid)
{
  for (int a = 0; a < grid.dims; ++a) {
    grid.cells_to_faces(a, alpha.data(), 1, 0, af[a]);
    grid.cells_to_faces(a, alpha_prev.data(), 1, 0, afold[a]);
  }
}

inline void FlowFields::face_viscosity(const MacGrid &grid)
{
  for (int a = 0; a < grid.dims; ++a) grid.cells_to_faces(a, mu.data(), 1, 0, muf[a]);
}

}    // namespace flow
}    // namespace cfddem

#endif
