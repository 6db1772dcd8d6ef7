// The boundary conditions of the fluid box (boundary_conditions.h).
#include "flow/boundary_conditions.h"

#include <cmath>

namespace cfddem {

namespace {

using BC = BoundaryCondition;

const char *const kTypeNames[] = {"wall/noslip", "wall/slip", "outlet", "inlet/velocity", "inlet/pressure"};

bool gives_pressure(BC::Type t) { return t == BC::Outlet || t == BC::InletPressure; }

}    // namespace

const char *boundary_type_name(BoundaryCondition::Type t) { return kTypeNames[static_cast<int>(t)]; }

namespace flow {

void BoundaryConditions::check(const Grid &g, const FaceConditions &conditions)
{
  bool open = false;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face f = static_cast<Face>(fi);
    const BC &bc = conditions[fi];
    const int axis = face_axis(f);
    CFDDEM_CHECK(bc.type >= BC::WallNoSlip && bc.type <= BC::InletPressure, ConfigError,
                 "coupler: face " << face_name(f) << ": unknown boundary type");
    CFDDEM_CHECK(std::isfinite(bc.value), ConfigError, "coupler: face " << face_name(f) << ": value must be finite");
    if (g.is2d() && axis == 2)
      CFDDEM_CHECK(bc.type == BC::WallNoSlip || bc.type == BC::WallSlip, ConfigError,
                   "coupler: face " << face_name(f) << " of a quasi-2D grid (nz = 1) must be a wall "
                                    "(wall/noslip or wall/slip), got " << kTypeNames[bc.type]);
    if (bc.type == BC::InletVelocity)
      CFDDEM_CHECK(bc.value >= 0 && bc.value <= kMaxInletVelocity, ConfigError,
                   "coupler: inlet velocity on " << face_name(f) << " must be in [0, " << kMaxInletVelocity
                                                 << "] m/s (into the domain), got " << bc.value);
    if (bc.type == BC::InletPressure)
      CFDDEM_CHECK(std::abs(bc.value) <= kMaxInletPressure, ConfigError,
                   "coupler: inlet pressure on " << face_name(f) << " must be within +-" << kMaxInletPressure
                                                 << " Pa, got " << bc.value);
    if (bc.patch_axis != -1) {
      CFDDEM_CHECK(bc.type == BC::InletVelocity, ConfigError,
                   "coupler: face " << face_name(f) << ": a patch is only allowed on an inlet/velocity face");
      CFDDEM_CHECK(bc.patch_axis >= 0 && bc.patch_axis <= 2 && bc.patch_axis != axis, ConfigError,
                   "coupler: inlet patch on " << face_name(f) << ": axis must be a tangential axis of the face, got "
                                              << bc.patch_axis);
      const int pa = bc.patch_axis;
      const double tol = 1e-9 * (g.hi[pa] - g.lo[pa]);
      CFDDEM_CHECK(bc.patch_lo < bc.patch_hi, ConfigError,
                   "coupler: inlet patch on " << face_name(f) << ": lo " << bc.patch_lo << " must be < hi "
                                              << bc.patch_hi);
      CFDDEM_CHECK(bc.patch_lo >= g.lo[pa] - tol && bc.patch_hi <= g.hi[pa] + tol, ConfigError,
                   "coupler: inlet patch [" << bc.patch_lo << ", " << bc.patch_hi << "] on " << face_name(f)
                                            << " lies outside the face [" << g.lo[pa] << ", " << g.hi[pa] << "]");
    }
    open = open || gives_pressure(bc.type);
  }
  CFDDEM_CHECK(open, ConfigError,
               "coupler: at least one face must be an outlet or a pressure inlet: with walls and velocity "
               "inlets only, the pressure is defined up to a constant and a net inflow has no solution");
}

BoundaryConditions::BoundaryConditions(const MacGrid &grid, FaceConditions *bc) : grid_(&grid), bc_(bc)
{
  const Grid &g = grid.g;
  for (int a = 0; a < 3; ++a) fixed_[a].assign(a < grid.dims ? grid.layout[a].size() : 0, 0);
  // Prescribed faces and per-face-cell patch data.
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face f = static_cast<Face>(fi);
    const BC &c = (*bc_)[fi];
    const int a = face_axis(f);
    const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    const int m1 = t1 < t2 ? t1 : t2, m2 = t1 < t2 ? t2 : t1;
    inlet_frac_[fi].assign(static_cast<std::size_t>(g.n[m1]) * g.n[m2], 0.0);
    tangential_noslip_[fi].assign(inlet_frac_[fi].size(), c.type == BC::WallNoSlip ? 1 : 0);
    if (c.type == BC::InletVelocity) {
      for (int j2 = 0; j2 < g.n[m2]; ++j2)
        for (int j1 = 0; j1 < g.n[m1]; ++j1) {
          double frac = 1.0;
          if (c.patch_axis >= 0) {
            const int pa = c.patch_axis;
            const int ip = pa == m1 ? j1 : j2;
            // Cell bounds from the whole grid's corner and index (the same numbers for the
            // part of a divided grid as for the whole one: a patch end on a cell face stays
            // there).
            const Grid &w = grid.whole;
            const int iw = ip + grid.offset[pa];
            frac = overlap_fraction(w.lo[pa] + iw * w.h(pa), w.lo[pa] + (iw + 1) * w.h(pa), c.patch_lo, c.patch_hi);
          }
          const std::size_t q = j1 + static_cast<std::size_t>(g.n[m1]) * j2;
          inlet_frac_[fi][q] = frac;
          // The injected fluid enters normal to the face: no tangential velocity on the patch.
          tangential_noslip_[fi][q] = frac > 0 ? 1 : 0;
        }
    }
    if (a >= grid.dims) continue;
    const bool fix = !gives_pressure(c.type);
    const FaceLayout &L = grid.layout[a];
    const int ia = face_is_high(f) ? g.n[a] : 0;
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] == ia) fixed_[a][L.index(i, j, k)] = fix ? 1 : 0;
        }
  }
}

bool BoundaryConditions::pressure_given(Face f) const { return gives_pressure(type(f)); }

bool BoundaryConditions::is_inlet(Face f) const
{
  return type(f) == BC::InletVelocity || type(f) == BC::InletPressure;
}

void BoundaryConditions::set_value(BoundaryCondition &bc, Face f, double value)
{
  CFDDEM_CHECK(bc.type == BC::InletVelocity || bc.type == BC::InletPressure, ConfigError,
               "set_inlet_value: face " << face_name(f) << " has no inlet");
  CFDDEM_CHECK(std::isfinite(value), ConfigError, "set_inlet_value: value on " << face_name(f) << " must be finite");
  CFDDEM_CHECK(bc.type != BC::InletVelocity || (value >= 0 && value <= kMaxInletVelocity), ConfigError,
               "set_inlet_value: inlet velocity on " << face_name(f) << " must be in [0, " << kMaxInletVelocity
                                                     << "] m/s, got " << value);
  CFDDEM_CHECK(bc.type != BC::InletPressure || std::abs(value) <= kMaxInletPressure, ConfigError,
               "set_inlet_value: inlet pressure on " << face_name(f) << " must be within +-" << kMaxInletPressure
                                                     << " Pa, got " << value);
  bc.value = value;
}

void BoundaryConditions::apply_inlet_values(std::vector<double> (&u)[3], const std::vector<double> (&af)[3]) const
{
  const MacGrid &m = *grid_;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const BC &bc = (*bc_)[fi];
    const Face face = static_cast<Face>(fi);
    const int a = face_axis(face);
    if (bc.type != BC::InletVelocity || a >= m.dims) continue;
    const int ia = face_is_high(face) ? m.g.n[a] : 0;
    const double sign = face_is_high(face) ? -1.0 : 1.0;    // into the domain
    for_each_face(m.layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      if (idx[a] != ia) return;
      // Superficial inflow U on the covered part of the face: alpha_f u_f = U * fraction.
      u[a][f] = sign * bc.value * inlet_frac_[fi][m.face_cells_index(face, i, j, k)] / af[a][f];
    });
  }
}

void BoundaryConditions::save_inlet_velocities(const std::vector<double> (&u)[3])
{
  const MacGrid &m = *grid_;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face face = static_cast<Face>(fi);
    const int a = face_axis(face);
    inlet_u_old_[fi].clear();
    if ((*bc_)[fi].type != BC::InletVelocity || a >= m.dims) continue;
    const int ia = face_is_high(face) ? m.g.n[a] : 0;
    inlet_u_old_[fi].assign(inlet_frac_[fi].size(), 0.0);
    for_each_face(m.layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      if (idx[a] == ia) inlet_u_old_[fi][m.face_cells_index(face, i, j, k)] = u[a][f];
    });
  }
}

void BoundaryConditions::inlet_face_pressures(double dt, double rho, const std::vector<double> (&u)[3],
                                              const std::vector<double> (&af)[3],
                                              const std::vector<double> (&afold)[3],
                                              const std::vector<double> (&A)[3], const std::vector<double> (&Kv)[3],
                                              const std::vector<double> &p)
{
  // The momentum balance of a prescribed inlet face, solved for its pressure gradient:
  //   alpha_f grad p_f = rho (alpha_old u_old - alpha u)/dt + Kv_f - K_f u_f (- gap friction),
  // the same terms as an open face's row (viscous stress at the face left out: it is small
  // beside the drag in a bed, and the inflow is uniform across the patch). The face pressure
  // is then the adjacent cell's plus half a cell of that gradient.
  const MacGrid &m = *grid_;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face face = static_cast<Face>(fi);
    const int a = face_axis(face);
    inlet_face_p_[fi].clear();
    if ((*bc_)[fi].type != BC::InletVelocity || a >= m.dims) continue;
    const bool high = face_is_high(face);
    const int ia = high ? m.g.n[a] : 0;
    inlet_face_p_[fi].assign(inlet_frac_[fi].size(), 0.0);
    for_each_face(m.layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      if (idx[a] != ia) return;
      const int q = m.face_cells_index(face, i, j, k);
      // A: the face's row diagonal of the last pass (inertia, drag, gap friction).
      const double gp = (rho * afold[a][f] * inlet_u_old_[fi][q] / dt + Kv[a][f] - A[a][f] * u[a][f]) / af[a][f];
      const double pc = p[m.face_to_cell(a, f, high ? ia - 1 : 0)];
      inlet_face_p_[fi][q] = high ? pc + 0.5 * m.h[a] * gp : pc - 0.5 * m.h[a] * gp;
    });
  }
}

}    // namespace flow
}    // namespace cfddem
