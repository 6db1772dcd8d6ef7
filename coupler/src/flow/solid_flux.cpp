// Continuity of the fluid step: the mixture form with the implicitly predicted solid velocity
// ("implicit", default) or the lagged d(alpha)/dt form ("lagged"). See solid_flux.h for the
// prediction and coupler/README.md ("Continuity") for why the lagged form is unstable with
// mobile particles.
#include "flow/particle_exchange.h"

#include "cfddem/particle_forces.h"

#include <algorithm>

namespace cfddem {
namespace flow {

SolidTermSources ParticleExchange::solid_term_sources(double dt) const
{
  const std::size_t n3 = 3 * static_cast<std::size_t>(np);
  SolidTermSources s;
  s.dt = dt;
  s.mobile = have_mass;
  s.gradp = cfg.force_gradp;
  s.mass = have_mass ? pm.data() : nullptr;
  s.beta_eff = beta_eff.data();
  s.hold = hold_frac.size() == beta_eff.size() ? hold_frac.data() : nullptr;
  s.v = pv.data();
  s.offset = drag_offset.data();
  s.accel = solid.accel.size() == n3 ? solid.accel.data() : nullptr;
  s.u_start = up_start.size() == n3 ? up_start.data() : nullptr;
  s.g_old = gpart_old.size() == n3 ? gpart_old.data() : nullptr;
  return s;
}

void ParticleExchange::solid_flux_coefficients(double dt)
{
  flow::SolidFlux &s = solid;
  s.dt_last = dt;
  s.advanced = true;
  s.held_valid = false;
  constexpr int kComp = flow::kSolidComponents;
  const std::size_t nc = grid.g.cells();
  if (np_total == 0) s.cq.assign(kComp * nc, 0.0);
  if (cfg.smooth_length > 0) {
    // The same smoothing as the solid fraction, so the ratios below are means over the same
    // particles that make up the smoothed alpha.
    s.cfield.resize(nc);
    for (int k = 0; k < kComp; ++k) {
      for (std::size_t c = 0; c < nc; ++c) s.cfield[c] = s.cq[kComp * c + k];
      smooth(s.cfield);
      for (std::size_t c = 0; c < nc; ++c) s.cq[kComp * c + k] = s.cfield[c];
    }
  }
  // Solid-volume means of the particles times the solid fraction phi = 1 - alpha of the cell
  // (the clipped, smoothed one the fluid sees), so alpha + phi = 1 in the mixture flux.
  for (std::size_t c = 0; c < nc; ++c) {
    double *q = &s.cq[kComp * c];
    const double scale = q[0] > 0 ? (1 - fl.alpha[c]) / q[0] : 0.0;
    for (int k = 1; k < kComp; ++k) q[k] *= scale;
  }
  // Decided from what every process shares (the particle sets differ): u_start and up_start
  // exist whenever there is drag, gface_old and gpart_old whenever gradp is held.
  const bool start_u = cfg.force_drag && np_total > 0;
  const bool start_g = !gface_old[0].empty();
  for (int a = 0; a < grid.dims; ++a) {
    const flow::FaceLayout &L = grid.layout[a];
    s.g[a].assign(L.size(), 0.0);
    s.q[a].assign(L.size(), 0.0);
    s.mob[a].assign(L.size(), 0.0);
    const std::size_t cs = flow::cell_stride(grid.g, a);
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] == 0 || idx[a] == grid.g.n[a]) continue;    // box faces: no solid flux
          const std::size_t f = L.index(i, j, k);
          const double *r = &s.cq[kComp * grid.face_to_cell(a, f, idx[a])];
          const double *l = &s.cq[kComp * (grid.face_to_cell(a, f, idx[a]) - cs)];
          s.g[a][f] = 0.5 * (l[1] + r[1]);
          s.q[a][f] = 0.5 * (l[2 + a] + r[2 + a]);
          s.mob[a][f] = 0.5 * (l[5] + r[5]);
          // The start-of-step response in face form (see solid_particle_terms).
          if (start_u) s.q[a][f] -= s.g[a][f] * u_start[a][f];
          if (start_g) s.q[a][f] += s.mob[a][f] * gface_old[a][f];
        }
    grid.fill_faces(a, s.g[a]);
    grid.fill_faces(a, s.q[a]);
    grid.fill_faces(a, s.mob[a]);
  }
}

void ParticleExchange::particle_accel(std::size_t i, const double *held_v, const double *held_f, double inv_dt)
{
  // F_other/m = (v - v_held)/dt - F_held/m: what the DEM added besides the drag and gradp.
  flow::SolidFlux &s = solid;
  const double inv_m = 1.0 / pm[i];
  for (int k = 0; k < 3; ++k) {
    const std::size_t e = 3 * i + k;
    s.accel[e] = (s.v_given[e] - held_v[k]) * inv_dt - held_f[k] * inv_m;
  }
}

void ParticleExchange::record_particle_history()
{
  flow::SolidFlux &s = solid;
  const std::size_t n = static_cast<std::size_t>(np);
  if (!implicit_continuity()) return;
  s.history_usable = have_mass && s.held_valid && s.dt_last > 0;
  const bool valid = s.history_usable && !external_history && s.held_v.size() == 3 * n;
  s.advanced = false;
  s.held_valid = false;
  s.v_given = pv;
  if (!valid) {
    s.accel.clear();
    return;
  }
  s.accel.resize(3 * n);
  const double inv_dt = 1.0 / s.dt_last;    // reciprocals: one division per particle, not six
  for (std::size_t i = 0; i < n; ++i) particle_accel(i, &s.held_v[3 * i], &s.held_force[3 * i], inv_dt);
}

double *ParticleExchange::hold_forces_begin() const
{
  if (!implicit_continuity() || !solid.advanced || !have_mass) return nullptr;
  const std::size_t n3 = 3 * static_cast<std::size_t>(np);
  solid.held_force.resize(n3);
  solid.held_v = solid.v_given;
  solid.held_valid = solid.held_v.size() == n3;
  return solid.held_force.data();
}

void ParticleExchange::save_solid_history(std::vector<double> &state) const
{
  const flow::SolidFlux &s = solid;
  state.push_back(s.held_valid ? 1.0 : 0.0);
  state.push_back(s.advanced ? 1.0 : 0.0);
  state.push_back(s.dt_last);
  // The per-particle rows only while the coupler keeps them (not set_particle_history).
  const bool rows = s.held_valid && !external_history;
  state.push_back(static_cast<double>(rows ? s.held_v.size() : 0));
  if (!rows) return;
  state.insert(state.end(), s.held_v.begin(), s.held_v.end());
  state.insert(state.end(), s.held_force.begin(), s.held_force.end());
}

std::size_t ParticleExchange::load_solid_history(const std::vector<double> &state, std::size_t pos)
{
  flow::SolidFlux &s = solid;
  CFDDEM_CHECK(state.size() >= pos + 4, ConfigError, "load_state: state ends before the solid-flux history");
  s.held_valid = state[pos] != 0;
  s.advanced = state[pos + 1] != 0;
  s.dt_last = state[pos + 2];
  const std::size_t nh = static_cast<std::size_t>(state[pos + 3]);
  pos += 4;
  CFDDEM_CHECK(state.size() == pos + 2 * nh, ConfigError,
               "load_state: state holds " << state.size() << " values, expected " << pos + 2 * nh);
  s.held_v.assign(state.begin() + pos, state.begin() + pos + nh);
  s.held_force.assign(state.begin() + pos + nh, state.begin() + pos + 2 * nh);
  s.accel.clear();
  return pos + 2 * nh;
}

void ParticleExchange::particle_history(double *h) const
{
  const flow::SolidFlux &s = solid;
  const std::size_t n = static_cast<std::size_t>(np);
  const bool have = s.held_valid && s.held_v.size() == 3 * n && s.held_force.size() == 3 * n;
  constexpr int kRow = Coupler::kParticleHistoryValues;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      h[kRow * i + k] = have ? s.held_v[3 * i + k] : 0.0;
      h[kRow * i + 3 + k] = have ? s.held_force[3 * i + k] : 0.0;
    }
}

void ParticleExchange::set_particle_history(const double *h)
{
  flow::SolidFlux &s = solid;
  external_history = true;
  if (!implicit_continuity()) return;
  if (!h || !s.history_usable) {
    s.accel.clear();
    return;
  }
  const std::size_t n = static_cast<std::size_t>(np);
  s.accel.resize(3 * n);
  const double inv_dt = 1.0 / s.dt_last;
  constexpr int kRow = Coupler::kParticleHistoryValues;
  for (std::size_t i = 0; i < n; ++i) particle_accel(i, &h[kRow * i], &h[kRow * i + 3], inv_dt);
}

}    // namespace flow
}    // namespace cfddem
