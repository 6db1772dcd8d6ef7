// Viscous stress of the MAC grid: the discrete alpha div(tau), tau = mu (grad u + grad u^T),
// of the momentum equation (coupler/README.md, "Viscous stress"). Pointwise stencils over the
// face layouts; the velocity ghosts at the box faces come from the per-face-cell no-slip flags
// of the boundary conditions (BoundaryConditions::tangential_noslip). Quasi-2D grids (nz = 1) have no z velocity and no z
// derivatives, only the wall ghost of the z plates on the in-plane velocity.
//
// Component a of div(tau), at the faces of u_a (per unit volume):
//   [div tau]_a = div(mu grad u_a)                     Laplacian part: implicit (add_laplacian)
//               + sum_b d/dx_b (mu du_b/dx_a)          transposed part: lagged (add_transposed)
// Normal stresses live at cell centres (mu of the cell, du_a/dx_a from its two faces), shear
// stresses on cell edges (mu the mean of the cells touching the edge, du_a/dx_b and du_b/dx_a
// the edge differences of edge_derivative, with the wall ghosts). The Laplacian part involves
// u_a only: the symmetric couplings of each component's momentum system. The transposed part
// couples the components and is a source evaluated at a lagged velocity (the last step's, or
// the last Picard pass's). In the discrete energy the lagged part X is bounded by the implicit
// part I for any mu field: I - X = sum over edges of mu (du_a/dx_b - du_b/dx_a)^2 >= 0 and
// I + X = the full dissipation >= 0, so the lagged iteration cannot grow at any mu dt/h^2.
// The bound is reached by curl-free velocities only. (The normal piece d/dx_a(mu du_a/dx_a)
// could go into the implicit couplings too, with a strict margin, but the stiffer implicit
// operator then slows the projection's relaxation of viscous flows about twofold: measured,
// coupler/README.md.) For constant mu and a divergence-free u the transposed part is
// mu grad(div u) = 0, also discretely: the MAC differences commute.
//
// Boundary edges (on a box face normal to b, b != a): du_a/dx_b from the face's ghost for u_a
// (no-slip, u_a held at 0: ghost -u; otherwise zero gradient), du_b/dx_a along the face from
// the boundary values of u_b (0 on walls, the inflow of a velocity inlet, the solved outflow of
// an outlet), mu of the adjacent face: the shear stress of the strain rate the viscosity is
// computed from. An outlet keeps the zero normal gradient of the tangential velocity of the
// Laplacian form, so a parallel (e.g. Poiseuille) outflow is still a solution; a traction-free
// outlet, mu (du_a/dx_b + du_b/dx_a) = 0, would bend it. The energy bound above holds edge by
// edge in the interior and on walls; on open faces the shear term is one-sided (the outlet
// row of u_b sees du_a/dx_b = 0), a boundary perturbation of it.
#ifndef CFDDEM_VISCOUS_STRESS_H
#define CFDDEM_VISCOUS_STRESS_H

#include "cfddem/grid.h"
#include "flow/flow_kernels.h"

#include <array>
#include <vector>

namespace cfddem {
namespace flow {

class ViscousStencil {
 public:
  ViscousStencil() = default;
  // tangential_noslip[f][face_cell_index(g, f, c)]: u tangential to box face f is held at 0 at
  // that face cell (no-slip ghost -u); 0: zero-gradient ghost. Kept by pointer: the flags must
  // outlive the stencil.
  ViscousStencil(const Grid &g, const std::vector<char> (*tangential_noslip)[kNumFaces]);

  int dims() const { return dims_; }
  const FaceLayout &layout(int a) const { return layout_[a]; }

  // du_a/dx_b (b != a) at the edge with coordinate fc[b] along b (0..n_b), u_a faces at fc[a];
  // ua: the u_a face field (layout(a)).
  double edge_derivative(const std::vector<double> &ua, int a, int b, const int fc[3]) const;

  // The momentum rows of u_a are s * (the rest) - s * [div tau]_a, s the face's control-volume
  // fraction (face_volume_fraction).
  // add_laplacian adds -s div(mu grad u_a) to diag (per face) and coef[b] (coupling of face f
  // with f + stride_b, symmetric) of layout(a). mu: cell viscosity, muf_a: face viscosity of
  // layout(a) (mean of the adjacent cells), fixed_a: prescribed faces (they keep their
  // couplings, their values enter the neighbours' rows, but get no wall term). An open box face
  // normal to a has no outer neighbour (zero normal gradient); a no-slip box face normal to b
  // adds the wall ghost.
  void add_laplacian(int a, const double *mu, const std::vector<double> &muf_a, const std::vector<char> &fixed_a,
                     std::vector<double> &diag, std::vector<double> (&coef)[3]) const;
  // src[f] += sum_b d/dx_b (mu du_b/dx_a) at every non-fixed face f of layout(a), per unit
  // volume (not scaled by s), from the velocity u (all components), mu and muf_a as above.
  void add_transposed(int a, const double *mu, const std::vector<double> &muf_a, const std::vector<double> (&u)[3],
                      const std::vector<char> &fixed_a, std::vector<double> &src) const;

  // y = diag x - sum_b (coef_b couplings) x on layout(a), zero on fixed rows: the operator
  // assembled by the add_* functions (and the momentum matrix of MomentumPredictor).
  void apply(int a, const std::vector<double> &diag, const std::vector<double> (&coef)[3],
             const std::vector<char> &fixed_a, const std::vector<double> &x, std::vector<double> &y) const;
  // The same on arrays of layout(a).size() values (x and y must not alias).
  void apply(int a, const std::vector<double> &diag, const std::vector<double> (&coef)[3],
             const std::vector<char> &fixed_a, const double *x, double *y) const;

  // [div tau]_a at every face of every component (0 on fixed faces): the Laplacian couplings
  // applied to u plus the transposed part, the operator of the momentum predictor (there with
  // the transposed part lagged). For the viscous force on particles, and for tests.
  void stress_divergence(const double *mu, const std::vector<double> (&muf)[3], const std::vector<char> (&fixed)[3],
                         const std::vector<double> (&u)[3], std::vector<double> (&out)[3]) const;

 private:
  // -1 if u_a is held at 0 on box face bface (no-slip ghost), +1 otherwise (zero gradient);
  // fc: face coordinates of the u_a face.
  double tangential_sign(Face bface, int a, const int fc[3]) const;

  Grid g_;
  int dims_ = 3;
  std::array<double, 3> h_{};
  FaceLayout layout_[3];
  const std::vector<char> (*noslip_)[kNumFaces] = nullptr;
};

// Inline: called per cell edge by the shear rate (viscosity.cpp) and the transposed part.
inline double ViscousStencil::tangential_sign(Face bface, int a, const int fc[3]) const
{
  // u_a lives on faces along a: the face at fc[a] lies between the face cells fc[a] - 1 and
  // fc[a] of bface; no-slip if either is (a patch edge is no-slip from both sides alike).
  int c[3] = {fc[0], fc[1], fc[2]};
  const std::vector<char> &flags = (*noslip_)[static_cast<int>(bface)];
  const int upper = fc[a] < g_.n[a] ? fc[a] : g_.n[a] - 1, lower = fc[a] > 0 ? fc[a] - 1 : 0;
  c[a] = upper;
  const bool above = flags[face_cell_index(g_, bface, c)] != 0;
  c[a] = lower;
  const bool below = flags[face_cell_index(g_, bface, c)] != 0;
  return above || below ? -1.0 : 1.0;
}

inline double ViscousStencil::edge_derivative(const std::vector<double> &ua, int a, int b, const int fc[3]) const
{
  int c[3] = {fc[0], fc[1], fc[2]};
  const int e = fc[b], nb = g_.n[b];
  auto at = [&](int jb) {
    c[b] = jb;
    return ua[layout_[a].index(c[0], c[1], c[2])];
  };
  const double lower = e > 0 ? at(e - 1) : tangential_sign(static_cast<Face>(2 * b), a, fc) * at(0);
  const double upper = e < nb ? at(e) : tangential_sign(static_cast<Face>(2 * b + 1), a, fc) * at(nb - 1);
  return (upper - lower) / h_[b];
}

}    // namespace flow
}    // namespace cfddem

#endif
