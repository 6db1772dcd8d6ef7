// cfddem::Coupler's diagnostics after advance(): flows through the box faces, inlet and mean
// pressures, solver statistics, bounds and counters (coupler/README.md, "Using it").
#include "flow/coupler_impl.h"

#include <algorithm>

namespace cfddem {

double Coupler::face_flow(Face f) const
{
  const Impl &m = *impl_;
  const int a = face_axis(f);
  if (a >= m.grid.dims) return 0.0;    // quasi-2D plates: walls
  const flow::FaceLayout &L = m.grid.layout[a];
  const int ia = face_is_high(f) ? m.grid.g.n[a] : 0;
  const double sign = face_is_high(f) ? 1.0 : -1.0;
  double q = 0;
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j)
      for (int i = 0; i < L.n[0]; ++i) {
        const int idx[3] = {i, j, k};
        if (idx[a] != ia) continue;
        const std::size_t fi = L.index(i, j, k);
        q += m.fields.af[a][fi] * m.fields.u[a][fi];
      }
  return sign * q * m.grid.face_area(a);
}

double Coupler::inlet_flow() const
{
  double q = 0;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const auto t = impl_->bcs[static_cast<Face>(fi)].type;
    if (t == BoundaryCondition::InletVelocity || t == BoundaryCondition::InletPressure)
      q -= face_flow(static_cast<Face>(fi));
  }
  return q;
}

double Coupler::outlet_flow() const
{
  double q = 0;
  for (int fi = 0; fi < kNumFaces; ++fi)
    if (impl_->bcs[static_cast<Face>(fi)].type == BoundaryCondition::Outlet) q += face_flow(static_cast<Face>(fi));
  return q;
}

double Coupler::inlet_pressure() const
{
  const Impl &m = *impl_;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const BoundaryCondition &bc = m.bcs[static_cast<Face>(fi)];
    if (bc.type != BoundaryCondition::InletVelocity && bc.type != BoundaryCondition::InletPressure) continue;
    const Face f = static_cast<Face>(fi);
    const int a = face_axis(f);
    const int ia = face_is_high(f) ? m.grid.g.n[a] - 1 : 0;
    // A velocity inlet: the face pressures of its momentum balance (after the first step),
    // weighted by the inflow fraction of each face cell; a pressure inlet: its cells.
    const std::vector<double> &pf = m.bcs.inlet_face_pressure(Face(fi));
    const bool on_face = bc.type == BoundaryCondition::InletVelocity && pf.size() == m.bcs.inlet_fraction(Face(fi)).size();
    double sum = 0, wsum = 0;
    for (int k = 0; k < m.grid.g.nz(); ++k)
      for (int j = 0; j < m.grid.g.ny(); ++j)
        for (int i = 0; i < m.grid.g.nx(); ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] != ia) continue;
          const double wgt = bc.type == BoundaryCondition::InletVelocity
                                 ? m.bcs.inlet_fraction(Face(fi))[m.grid.face_cells_index(f, i, j, k)]
                                 : 1.0;
          sum += wgt * (on_face ? pf[m.grid.face_cells_index(f, i, j, k)] : m.fields.p[m.grid.g.index(i, j, k)]);
          wsum += wgt;
        }
    return wsum > 0 ? sum / wsum : 0.0;
  }
  return 0.0;
}

double Coupler::mean_pressure(const std::array<double, 3> &lo, const std::array<double, 3> &hi) const
{
  const Impl &m = *impl_;
  double sum = 0;
  long count = 0;
  for (int k = 0; k < m.grid.g.nz(); ++k)
    for (int j = 0; j < m.grid.g.ny(); ++j)
      for (int i = 0; i < m.grid.g.nx(); ++i) {
        const double c[3] = {m.grid.g.centre(0, i), m.grid.g.centre(1, j), m.grid.g.centre(2, k)};
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && c[a] >= lo[a] && c[a] <= hi[a];
        if (!in) continue;
        sum += m.fields.p[m.grid.g.index(i, j, k)];
        ++count;
      }
  CFDDEM_CHECK(count > 0, ConfigError, "mean_pressure: no cell centre lies in the given box");
  return sum / count;
}

const SolveStats &Coupler::last_solve() const { return impl_->pressure.stats(); }
double Coupler::pressure_coefficient_contrast() const
{
  const Impl &m = *impl_;
  const PressureProblem &problem = m.pressure.problem();
  const std::vector<double> *cs[3] = {&problem.cx, &problem.cy, &problem.cz};
  double lo = 0, hi = 0;
  for (int a = 0; a < m.grid.dims; ++a)
    for (std::size_t f = 0; f < cs[a]->size(); ++f) {
      if (m.bcs.fixed(a)[f]) continue;    // Neumann boundary faces: not part of the operator
      const double v = (*cs[a])[f];
      lo = (lo == 0 || v < lo) ? v : lo;
      hi = std::max(hi, v);
    }
  return lo > 0 ? hi / lo : 1.0;
}
double Coupler::max_viscosity() const
{
  double mx = 0;
  for (double v : impl_->fields.mu) mx = std::max(mx, v);
  return mx;
}
double Coupler::min_void_fraction() const
{
  double mn = 1;
  for (double v : impl_->fields.alpha) mn = std::min(mn, v);
  return mn;
}
long Coupler::void_fraction_clips() const { return impl_->particles.clips; }
long Coupler::particles_outside() const { return impl_->particles.outside; }
long Coupler::rheology_clamped_low() const { return impl_->rheology->clamped_low; }
long Coupler::rheology_clamped_high() const { return impl_->rheology->clamped_high; }
long Coupler::drag_slip_floor_hits() const { return impl_->drag->floor_hits; }
long Coupler::drag_cap_hits() const { return impl_->drag->cap_hits; }
double Coupler::continuity_residual() const { return impl_->pressure.continuity_residual(); }
double Coupler::pressure_rhs_norm() const { return impl_->pressure.rhs_norm(); }
const CouplerTimers &Coupler::timers() const { return impl_->timers; }
const CouplerCounters &Coupler::counters() const { return impl_->counters; }

const MomentumExchange &Coupler::momentum_exchange() const { return impl_->particles.exchange; }

}    // namespace cfddem
