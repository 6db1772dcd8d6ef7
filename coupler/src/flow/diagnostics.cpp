// cfddem::Coupler's diagnostics after advance(): flows through the box faces, inlet and mean
// pressures, solver statistics, bounds and counters (coupler/README.md, "Using it"). On a
// divided grid each sums (or takes the bound over) the cells and faces this process owns, over
// the processes: collective.
#include "flow/coupler_impl.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  if (m.grid.box_face(f))
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] != ia) continue;
          const std::size_t fi = L.index(i, j, k);
          if (!m.grid.owns_face(a, fi)) continue;
          q += m.fields.af[a][fi] * m.fields.u[a][fi];
        }
  return sign * m.grid.sum(q) * m.grid.face_area(a);
}

double Coupler::inlet_flow() const
{
  double q = 0;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const auto t = impl_->whole.bc[fi].type;    // the whole box's (a part's own may be a cut)
    if (t == BoundaryCondition::InletVelocity || t == BoundaryCondition::InletPressure)
      q -= face_flow(static_cast<Face>(fi));
  }
  return q;
}

double Coupler::outlet_flow() const
{
  double q = 0;
  for (int fi = 0; fi < kNumFaces; ++fi)
    if (impl_->whole.bc[fi].type == BoundaryCondition::Outlet) q += face_flow(static_cast<Face>(fi));
  return q;
}

double Coupler::inlet_pressure() const
{
  const Impl &m = *impl_;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    // The first inlet of the whole box (every process takes the same face).
    const BoundaryCondition &bc = m.whole.bc[fi];
    if (bc.type != BoundaryCondition::InletVelocity && bc.type != BoundaryCondition::InletPressure) continue;
    const Face f = static_cast<Face>(fi);
    const int a = face_axis(f);
    const int ia = face_is_high(f) ? m.grid.g.n[a] - 1 : 0;
    // A velocity inlet: the face pressures of its momentum balance (after the first step),
    // weighted by the inflow fraction of each face cell; a pressure inlet: its cells.
    const std::vector<double> &pf = m.bcs.inlet_face_pressure(Face(fi));
    const bool on_face = bc.type == BoundaryCondition::InletVelocity && pf.size() == m.bcs.inlet_fraction(Face(fi)).size();
    double sum[2] = {0, 0};
    double &wsum = sum[1];
    for (int k = 0; k < m.grid.g.nz() && m.grid.box_face(f); ++k)
      for (int j = 0; j < m.grid.g.ny(); ++j)
        for (int i = 0; i < m.grid.g.nx(); ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] != ia || !m.grid.owns_cell(m.grid.g.index(i, j, k))) continue;
          const double wgt = bc.type == BoundaryCondition::InletVelocity
                                 ? m.bcs.inlet_fraction(Face(fi))[m.grid.face_cells_index(f, i, j, k)]
                                 : 1.0;
          sum[0] += wgt * (on_face ? pf[m.grid.face_cells_index(f, i, j, k)] : m.fields.p[m.grid.g.index(i, j, k)]);
          wsum += wgt;
        }
    m.grid.sum(sum, 2);
    return wsum > 0 ? sum[0] / wsum : 0.0;
  }
  return 0.0;
}

double Coupler::mean_pressure(const std::array<double, 3> &lo, const std::array<double, 3> &hi) const
{
  const Impl &m = *impl_;
  // Cell centres from the whole grid's corner (the same numbers on every division).
  const Grid &w = m.grid.whole;
  const std::array<int, 3> &o = m.grid.offset;
  double sum[2] = {0, 0};
  for (int k = 0; k < m.grid.g.nz(); ++k)
    for (int j = 0; j < m.grid.g.ny(); ++j)
      for (int i = 0; i < m.grid.g.nx(); ++i) {
        if (!m.grid.owns_cell(m.grid.g.index(i, j, k))) continue;
        const double c[3] = {w.centre(0, i + o[0]), w.centre(1, j + o[1]), w.centre(2, k + o[2])};
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && c[a] >= lo[a] && c[a] <= hi[a];
        if (!in) continue;
        sum[0] += m.fields.p[m.grid.g.index(i, j, k)];
        sum[1] += 1;
      }
  m.grid.sum(sum, 2);
  CFDDEM_CHECK(sum[1] > 0, ConfigError, "mean_pressure: no cell centre lies in the given box");
  return sum[0] / sum[1];
}

const SolveStats &Coupler::last_solve() const { return impl_->pressure.stats(); }
double Coupler::pressure_coefficient_contrast() const
{
  const Impl &m = *impl_;
  const PressureProblem &problem = m.pressure.problem();
  const std::vector<double> *cs[3] = {&problem.cx, &problem.cy, &problem.cz};
  double lo = 0, hi = 0;
  if (m.grid.divided()) {
    // The owned block's faces (distributed_pressure.h), the box's Neumann faces left out.
    const flow::Box &b = m.halo->owned();
    for (int a = 0; a < m.grid.dims; ++a) {
      flow::Box faces = b;
      ++faces.n[a];
      const bool dlo = problem.bc[2 * a] == PressureBC::Dirichlet, dhi = problem.bc[2 * a + 1] == PressureBC::Dirichlet;
      flow::for_each_index(faces, [&](int i, int j, int k, std::size_t q) {
        const int at[3] = {i, j, k}, gi = b.lo[a] + at[a];
        if ((gi == 0 && !dlo) || (gi == m.grid.whole.n[a] && !dhi)) return;
        const double v = (*cs[a])[q];
        lo = (lo == 0 || v < lo) ? v : lo;
        hi = std::max(hi, v);
      });
    }
    lo = m.grid.min(lo > 0 ? lo : std::numeric_limits<double>::infinity());
    hi = m.grid.max(hi);
    return std::isfinite(lo) && lo > 0 ? hi / lo : 1.0;
  }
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
  const flow::MacGrid &g = impl_->grid;
  double mx = 0;
  for (std::size_t c = 0; c < impl_->fields.mu.size(); ++c)
    if (g.owns_cell(c)) mx = std::max(mx, impl_->fields.mu[c]);
  return g.max(mx);
}
double Coupler::min_void_fraction() const
{
  const flow::MacGrid &g = impl_->grid;
  double mn = 1;
  for (std::size_t c = 0; c < impl_->fields.alpha.size(); ++c)
    if (g.owns_cell(c)) mn = std::min(mn, impl_->fields.alpha[c]);
  return g.min(mn);
}
long Coupler::void_fraction_clips() const { return impl_->particles.clips; }
long Coupler::particles_outside() const { return impl_->particles.outside; }
long Coupler::rheology_clamped_low() const { return impl_->clamped[0]; }
long Coupler::rheology_clamped_high() const { return impl_->clamped[1]; }
long Coupler::drag_slip_floor_hits() const { return impl_->drag->floor_hits; }
long Coupler::drag_cap_hits() const { return impl_->drag->cap_hits; }
double Coupler::continuity_residual() const { return impl_->pressure.continuity_residual(); }
double Coupler::pressure_rhs_norm() const { return impl_->pressure.rhs_norm(); }
const CouplerTimers &Coupler::timers() const { return impl_->timers; }
const CouplerCounters &Coupler::counters() const { return impl_->counters; }

const MomentumExchange &Coupler::momentum_exchange() const { return impl_->particles.exchange; }

}    // namespace cfddem
