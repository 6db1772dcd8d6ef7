// cfddem::Coupler's restart state (coupler/README.md, "Restart"): a flat vector of doubles with
// a marker, a layout version and the grid size, then u, p, alpha, mu, the shear rate, the
// particles' drag coefficients and offsets (while the coupler keeps them), the inlet faces'
// pressures and the solid-flux history. A restarted run continues bit-identically.
#include "flow/coupler_impl.h"

#include <algorithm>

namespace cfddem {

namespace {

// Restart layout marker and version.
constexpr double kStateMagic = 20261213.0;
constexpr double kStateVersion = 5.0;

}    // namespace

void Coupler::save_state(std::vector<double> &state) const
{
  const Impl &m = *impl_;
  state.clear();
  state.push_back(kStateMagic);
  state.push_back(kStateVersion);
  for (int a = 0; a < 3; ++a) state.push_back(m.grid.g.n[a]);
  state.push_back(m.t);
  state.push_back(m.particles.mapped_once ? 1.0 : 0.0);
  // Per-particle values only while the coupler keeps its particles' history (a DEM code that
  // calls set_particle_history keeps them in its own restart).
  const std::size_t nbeta = m.particles.external_history ? 0 : m.particles.beta_eff.size();
  state.push_back(static_cast<double>(nbeta));
  auto put = [&state](const std::vector<double> &v) { state.insert(state.end(), v.begin(), v.end()); };
  for (int a = 0; a < 3; ++a) put(m.fields.u[a]);
  put(m.fields.p);
  put(m.fields.alpha);
  put(m.fields.mu);
  put(m.fields.gamma);
  state.insert(state.end(), m.particles.beta_eff.begin(), m.particles.beta_eff.begin() + nbeta);
  // The held-drag offsets of the same particles (3 per beta_eff, zeros if never computed).
  std::vector<double> offset = m.particles.drag_offset;
  offset.resize(3 * nbeta, 0.0);
  put(offset);
  // The inlet faces' pressures of the last step (vector element 1 right after a restart).
  for (int fi = 0; fi < kNumFaces; ++fi) {
    state.push_back(static_cast<double>(m.bcs.inlet_face_pressure(Face(fi)).size()));
    put(m.bcs.inlet_face_pressure(Face(fi)));
  }
  m.particles.save_solid_history(state);
}

void Coupler::load_state(const std::vector<double> &state)
{
  Impl &m = *impl_;
  const std::size_t head = 8;
  CFDDEM_CHECK(state.size() >= head && state[0] == kStateMagic && state[1] == kStateVersion, ConfigError,
               "load_state: not a coupler state (version " << kStateVersion << ")");
  for (int a = 0; a < 3; ++a)
    CFDDEM_CHECK(state[2 + a] == m.grid.g.n[a], ConfigError,
                 "load_state: saved grid has " << state[2 + a] << " cells along axis " << a << ", this one "
                                               << m.grid.g.n[a]);
  const std::size_t nbeta = static_cast<std::size_t>(state[7]);
  std::size_t need = head + 4 * m.grid.g.cells() + 4 * nbeta;
  for (int a = 0; a < 3; ++a) need += m.fields.u[a].size();
  CFDDEM_CHECK(state.size() >= need, ConfigError,
               "load_state: state holds " << state.size() << " values, expected at least " << need);
  m.t = state[5];
  m.particles.mapped_once = state[6] != 0;
  std::size_t pos = head;
  auto get = [&state, &pos](std::vector<double> &v) {
    std::copy(state.begin() + pos, state.begin() + pos + v.size(), v.begin());
    pos += v.size();
  };
  for (int a = 0; a < 3; ++a) get(m.fields.u[a]);
  get(m.fields.p);
  get(m.fields.alpha);
  get(m.fields.mu);
  get(m.fields.gamma);
  m.particles.beta_eff.assign(nbeta, 0.0);
  get(m.particles.beta_eff);
  m.particles.drag_offset.assign(3 * nbeta, 0.0);
  get(m.particles.drag_offset);
  for (int fi = 0; fi < kNumFaces; ++fi) {
    CFDDEM_CHECK(pos < state.size(), ConfigError, "load_state: state ends before the inlet face pressures");
    const std::size_t nf = static_cast<std::size_t>(state[pos++]);
    CFDDEM_CHECK(nf == 0 || nf == m.bcs.inlet_fraction(Face(fi)).size(), ConfigError,
                 "load_state: saved inlet face " << fi << " has " << nf << " cells, this grid "
                                                 << m.bcs.inlet_fraction(Face(fi)).size());
    CFDDEM_CHECK(pos + nf <= state.size(), ConfigError, "load_state: state ends inside the inlet face pressures");
    m.bcs.inlet_face_pressure(Face(fi)).assign(nf, 0.0);
    get(m.bcs.inlet_face_pressure(Face(fi)));
  }
  m.particles.load_solid_history(state, pos);
  m.fields.alpha_prev = m.fields.alpha;
  m.fields.face_void_fractions(m.grid);
  m.fields.face_viscosity(m.grid);
  m.grid.cell_velocity(m.fields.u, m.fields.ucell);
  // gradp and div(tau) of the saved state: the next step's held-drag offsets include them.
  m.particles.force_fields();
  // The particle-to-cell weights are not saved: rebuilt from the particles at the next step.
  m.particles.need_map = true;
  m.particles.drag_current = false;
}

}    // namespace cfddem
