// The boundary conditions of the fluid box: one object that answers every question about a
// box face (coupler/README.md, "Boundary conditions"):
//
//   type                normal velocity            tangential velocity        pressure
//   wall/noslip         0 (prescribed)             0 (ghost -u)               Neumann
//   wall/slip           0 (prescribed)             zero gradient              Neumann
//   outlet              solved                     zero gradient              p = 0 on the face
//   inlet/velocity U    alpha_f u_f = U x patch    0 on the patch, else slip  Neumann (inflow flux)
//   inlet/pressure P    solved                     zero gradient              p = P on the face
//
// It checks the conditions (ConfigError naming the face), holds the per-face-cell data (the
// inflow fraction of a patch, where the tangential velocity is held at 0), the prescribed
// face velocities, the one-sided pressure gradient at a box face, and the face pressure of a
// velocity inlet from the face's momentum balance. The values live in the configuration the
// Coupler keeps (set_value changes them between steps).
#ifndef CFDDEM_FLOW_BOUNDARY_CONDITIONS_H
#define CFDDEM_FLOW_BOUNDARY_CONDITIONS_H

#include "cfddem/coupler.h"
#include "cfddem/pressure_solver.h"
#include "flow/mac_grid.h"

#include <array>
#include <vector>

namespace cfddem {
namespace flow {

using FaceConditions = std::array<BoundaryCondition, kNumFaces>;

class BoundaryConditions {
 public:
  // Throws ConfigError on a condition the grid cannot take (unknown type, a quasi-2D plate that
  // is no wall, inlet values out of range, a patch off the face, no open face).
  static void check(const Grid &g, const FaceConditions &bc);

  BoundaryConditions() = default;
  // bc: the conditions, kept by pointer (the Coupler's configuration; must outlive this).
  BoundaryConditions(const MacGrid &grid, FaceConditions *bc);

  const BoundaryCondition &operator[](Face f) const { return (*bc_)[static_cast<int>(f)]; }
  BoundaryCondition::Type type(Face f) const { return (*this)[f].type; }
  // Outlet or pressure inlet: the pressure is given on the face.
  bool pressure_given(Face f) const;
  bool is_inlet(Face f) const;
  bool velocity_inlet(Face f) const { return type(f) == BoundaryCondition::InletVelocity; }
  PressureBC pressure_bc(Face f) const { return pressure_given(f) ? PressureBC::Dirichlet : PressureBC::Neumann; }
  // Changes the value of an inlet (ConfigError if f has none or value is out of range).
  void set_value(Face f, double value) { set_value((*bc_)[static_cast<int>(f)], f, value); }
  // The same on the condition bc of face f.
  static void set_value(BoundaryCondition &bc, Face f, double value);

  // Faces of layout[a] whose velocity is prescribed (walls and velocity inlets): 1, else 0.
  const std::vector<char> &fixed(int a) const { return fixed_[a]; }
  const std::vector<char> (&fixed() const)[3] { return fixed_; }
  // Inflow fraction of the patch of box face f at its face cell q (face_cell_index), 0..1.
  const std::vector<double> &inlet_fraction(Face f) const { return inlet_frac_[static_cast<int>(f)]; }
  // Per box face and face cell: the tangential velocity is held at 0 (no-slip ghost).
  const std::vector<char> (*tangential_noslip() const)[kNumFaces] { return &tangential_noslip_; }

  // Sets the prescribed inflow of the velocity inlets: alpha_f u_f = U x fraction into the box.
  void apply_inlet_values(std::vector<double> (&u)[3], const std::vector<double> (&af)[3]) const;
  // Keeps the inlet faces' velocities before this step's inlet values (inertia of their
  // momentum balance in inlet_face_pressures).
  void save_inlet_velocities(const std::vector<double> (&u)[3]);
  // The pressure on every velocity-inlet face from the face's momentum balance of the last
  // pass (its row diagonal A, source Kv, the void fractions, density rho in kg/m^3).
  void inlet_face_pressures(double dt, double rho, const std::vector<double> (&u)[3],
                            const std::vector<double> (&af)[3], const std::vector<double> (&afold)[3],
                            const std::vector<double> (&A)[3], const std::vector<double> (&Kv)[3],
                            const std::vector<double> &p);
  // Per face cell of a velocity inlet (empty before the first step, and for other faces).
  const std::vector<double> &inlet_face_pressure(Face f) const { return inlet_face_p_[static_cast<int>(f)]; }
  std::vector<double> &inlet_face_pressure(Face f) { return inlet_face_p_[static_cast<int>(f)]; }

  // d p/dx_a at face f of layout[a] (coordinate ia along a) of the cell field pp: the centred
  // difference inside, the one-sided one over half a cell on a face where the pressure is given
  // (with_given_values: the inlet's P, else 0, for an increment), 0 on the other box faces.
  double face_pressure_gradient(int a, std::size_t f, int ia, const std::vector<double> &pp,
                                bool with_given_values) const;
  // The faces f0 (lower) and f1 (upper) of cell idx along axis a and their weights in the
  // cell-centre pressure gradient: 1/2 each, or 1 on the open face beside a prescribed one.
  void cell_gradient_weights(int a, const int idx[3], std::size_t &f0, std::size_t &f1, double &w0,
                             double &w1) const;

 private:
  const MacGrid *grid_ = nullptr;
  FaceConditions *bc_ = nullptr;
  std::vector<char> fixed_[3];
  std::vector<double> inlet_frac_[kNumFaces];
  std::vector<char> tangential_noslip_[kNumFaces];
  std::vector<double> inlet_face_p_[kNumFaces];
  std::vector<double> inlet_u_old_[kNumFaces];
};

inline double BoundaryConditions::face_pressure_gradient(int a, std::size_t f, int ia, const std::vector<double> &pp,
                                                         bool with_given_values) const
{
  const MacGrid &m = *grid_;
  const int na = m.g.n[a];
  const std::size_t cs = cell_stride(m.g, a);
  if (ia > 0 && ia < na) {
    const std::size_t cr = m.face_to_cell(a, f, ia);
    return (pp[cr] - pp[cr - cs]) / m.h[a];
  }
  const BoundaryCondition &bc = (*bc_)[ia == 0 ? 2 * a : 2 * a + 1];
  if (bc.type != BoundaryCondition::Outlet && bc.type != BoundaryCondition::InletPressure) return 0.0;
  const double pb = (with_given_values && bc.type == BoundaryCondition::InletPressure) ? bc.value : 0.0;
  const std::size_t c = m.face_to_cell(a, f, ia == 0 ? 0 : na - 1);
  return ia == 0 ? (pp[c] - pb) / (0.5 * m.h[a]) : (pb - pp[c]) / (0.5 * m.h[a]);
}

inline void BoundaryConditions::cell_gradient_weights(int a, const int idx[3], std::size_t &f0, std::size_t &f1,
                                                      double &w0, double &w1) const
{
  const MacGrid &m = *grid_;
  f0 = m.layout[a].index(idx[0], idx[1], idx[2]);
  f1 = f0 + m.layout[a].stride(a);
  const bool lo_wall = idx[a] == 0 && fixed_[a][f0];
  const bool hi_wall = idx[a] + 1 == m.g.n[a] && fixed_[a][f1];
  const int count = (lo_wall ? 0 : 1) + (hi_wall ? 0 : 1);
  w0 = lo_wall || count == 0 ? 0.0 : 1.0 / count;
  w1 = hi_wall || count == 0 ? 0.0 : 1.0 / count;
}

}    // namespace flow
}    // namespace cfddem

#endif
