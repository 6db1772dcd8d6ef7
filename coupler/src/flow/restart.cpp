// cfddem::Coupler's restart state (coupler/README.md, "Restart"): a flat vector of doubles with
// a marker, a layout version and the grid size, then u, p, alpha, mu, the shear rate, the
// particles' drag coefficients and offsets (while the coupler keeps them), the inlet faces'
// pressures and the solid-flux history. A restarted run continues bit-identically.
//
// On a divided grid the state is the same vector as on the whole grid (the fields of the whole
// grid, gathered from the blocks through parallel/gather.h and given to every process), so a
// state saved on N processes, divided or not, loads on M; each process takes its part (halo
// included) from it. The per-particle values are then the DEM code's (set_particle_history).
#include "flow/coupler_impl.h"

#include "parallel/gather.h"

#include <algorithm>

namespace cfddem {

namespace {

// Restart layout marker and version.
constexpr double kStateMagic = 20261213.0;
constexpr double kStateVersion = 5.0;

// The cells of a part (axis < 0) or its faces along axis, as a box of global indices.
flow::Box part_box(const flow::MacGrid &g, int axis)
{
  flow::Box b = axis < 0 ? g.cells : g.layout[axis];
  b.lo = g.offset;
  return b;
}

flow::Box whole_box(const flow::MacGrid &g, int axis)
{
  flow::Box b;
  b.n = g.whole.n;
  return axis < 0 ? b : parallel::face_box(b, axis);
}

}    // namespace

std::vector<double> flow::whole_field(const Coupler::Impl &m, const std::vector<double> &values, int axis, int ncomp)
{
  const flow::MacGrid &g = m.grid;
  const flow::Box own = axis < 0 ? m.halo->owned() : parallel::face_box(m.halo->owned(), axis);
  const flow::Box part = part_box(g, axis), whole = whole_box(g, axis);
  std::vector<double> mine(own.size() * ncomp), out;
  flow::for_each_index(own, [&](int i, int j, int k, std::size_t e) {
    const std::size_t l = part.index(own.lo[0] + i - part.lo[0], own.lo[1] + j - part.lo[1], own.lo[2] + k - part.lo[2]);
    for (int q = 0; q < ncomp; ++q) mine[ncomp * e + q] = values[ncomp * l + q];
  });
  parallel::gather_to_root(m.comm, own, mine.data(), ncomp, whole, out, 0);
  out.resize(whole.size() * ncomp);
  MPI_Bcast(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, 0, m.comm);
  return out;
}

namespace {

using flow::whole_field;

// The part (halo included) of a whole field.
void part_of(const Coupler::Impl &m, const double *whole_values, int axis, std::vector<double> &values)
{
  const flow::Box part = part_box(m.grid, axis), whole = whole_box(m.grid, axis);
  values.resize(part.size());
  flow::for_each_index(part, [&](int i, int j, int k, std::size_t l) {
    values[l] = whole_values[whole.index(part.lo[0] + i, part.lo[1] + j, part.lo[2] + k)];
  });
}

// The face cells of box face f (face_cell_index order: the lower tangential axis first) as a
// box over those two axes: the whole face, this part's face cells, its owned ones (empty when
// the part has no cell on f).
void face_cell_boxes(const flow::MacGrid &g, const parallel::Halo &halo, Face f, flow::Box &whole, flow::Box &part,
                     flow::Box &own)
{
  const int a = face_axis(f);
  const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  const int m1 = std::min(t1, t2), m2 = std::max(t1, t2);
  whole = flow::Box();
  whole.n = {g.whole.n[m1], g.whole.n[m2], 1};
  part = flow::Box();
  part.lo = {g.offset[m1], g.offset[m2], 0};
  part.n = {g.g.n[m1], g.g.n[m2], 1};
  own = flow::Box();
  own.lo = {halo.owned().lo[m1], halo.owned().lo[m2], 0};
  own.n = {halo.owned().n[m1], halo.owned().n[m2], 1};
  if (!g.box_face(f)) own.n = {0, 0, 0};
}

}    // namespace

void Coupler::save_state(std::vector<double> &state) const
{
  const Impl &m = *impl_;
  if (m.halo) {
    save_divided_state(state);
    return;
  }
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

void Coupler::save_divided_state(std::vector<double> &state) const
{
  const Impl &m = *impl_;
  const flow::MacGrid &g = m.grid;
  // Per-particle values belong to the DEM code on a divided grid.
  double rows = m.particles.external_history ? 0.0 : static_cast<double>(m.particles.beta_eff.size() +
                                                                         m.particles.solid.held_v.size());
  rows = g.sum(rows);
  CFDDEM_CHECK(rows == 0, ConfigError,
               "save_state: on grid distributed the particles' history is the DEM code's: call "
               "set_particle_history before each step (and keep particle_history with the particles)");
  state.clear();
  state.push_back(kStateMagic);
  state.push_back(kStateVersion);
  for (int a = 0; a < 3; ++a) state.push_back(g.whole.n[a]);
  state.push_back(m.t);
  state.push_back(m.particles.mapped_once ? 1.0 : 0.0);
  state.push_back(0.0);
  auto put = [&state](const std::vector<double> &v) { state.insert(state.end(), v.begin(), v.end()); };
  for (int a = 0; a < g.dims; ++a) put(whole_field(m, m.fields.u[a], a));
  put(whole_field(m, m.fields.p, -1));
  put(whole_field(m, m.fields.alpha, -1));
  put(whole_field(m, m.fields.mu, -1));
  put(whole_field(m, m.fields.gamma, -1));
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face f = static_cast<Face>(fi);
    flow::Box whole, part, own;
    face_cell_boxes(g, *m.halo, f, whole, part, own);
    const std::vector<double> &pf = m.bcs.inlet_face_pressure(f);
    const bool have = g.box_face(f) && !pf.empty();
    if (g.max(have ? 1.0 : 0.0) == 0) {
      state.push_back(0.0);
      continue;
    }
    if (!have) own.n = {0, 0, 0};
    std::vector<double> mine(own.size()), out;
    flow::for_each_index(own, [&](int i, int j, int, std::size_t e) {
      mine[e] = pf[part.index(own.lo[0] + i - part.lo[0], own.lo[1] + j - part.lo[1], 0)];
    });
    parallel::gather_to_root(m.comm, own, mine.data(), 1, whole, out, 0);
    out.resize(whole.size());
    MPI_Bcast(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, 0, m.comm);
    state.push_back(static_cast<double>(out.size()));
    put(out);
  }
  m.particles.save_solid_history(state);
}

void Coupler::load_state(const std::vector<double> &state)
{
  Impl &m = *impl_;
  if (m.halo) {
    load_divided_state(state);
    return;
  }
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

void Coupler::load_divided_state(const std::vector<double> &state)
{
  Impl &m = *impl_;
  const flow::MacGrid &g = m.grid;
  const std::size_t head = 8;
  CFDDEM_CHECK(state.size() >= head && state[0] == kStateMagic && state[1] == kStateVersion, ConfigError,
               "load_state: not a coupler state (version " << kStateVersion << ")");
  for (int a = 0; a < 3; ++a)
    CFDDEM_CHECK(state[2 + a] == g.whole.n[a], ConfigError,
                 "load_state: saved grid has " << state[2 + a] << " cells along axis " << a << ", this one "
                                               << g.whole.n[a]);
  const std::size_t nbeta = static_cast<std::size_t>(state[7]);
  CFDDEM_CHECK(nbeta == 0, ConfigError,
               "load_state: the state holds the drag coefficients of " << nbeta << " particles, which a grid "
                                                                       << "distributed cannot place (save it with "
                                                                       << "set_particle_history in use)");
  std::size_t need = head + 4 * whole_box(g, -1).size();
  for (int a = 0; a < g.dims; ++a) need += whole_box(g, a).size();
  CFDDEM_CHECK(state.size() >= need, ConfigError,
               "load_state: state holds " << state.size() << " values, expected at least " << need);
  m.t = state[5];
  m.particles.mapped_once = state[6] != 0;
  std::size_t pos = head;
  auto get = [&](std::vector<double> &v, int axis) {
    part_of(m, state.data() + pos, axis, v);
    pos += whole_box(g, axis).size();
  };
  for (int a = 0; a < g.dims; ++a) get(m.fields.u[a], a);
  get(m.fields.p.values(), -1);
  get(m.fields.alpha.values(), -1);
  get(m.fields.mu.values(), -1);
  get(m.fields.gamma.values(), -1);
  m.particles.beta_eff.clear();
  m.particles.drag_offset.clear();
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face f = static_cast<Face>(fi);
    CFDDEM_CHECK(pos < state.size(), ConfigError, "load_state: state ends before the inlet face pressures");
    const std::size_t nf = static_cast<std::size_t>(state[pos++]);
    flow::Box whole, part, own;
    face_cell_boxes(g, *m.halo, f, whole, part, own);
    CFDDEM_CHECK(nf == 0 || nf == whole.size(), ConfigError,
                 "load_state: saved inlet face " << fi << " has " << nf << " cells, this grid " << whole.size());
    CFDDEM_CHECK(pos + nf <= state.size(), ConfigError, "load_state: state ends inside the inlet face pressures");
    std::vector<double> &pf = m.bcs.inlet_face_pressure(f);
    pf.clear();
    if (nf > 0 && g.box_face(f)) {
      pf.resize(part.size());
      flow::for_each_index(part, [&](int i, int j, int, std::size_t l) {
        pf[l] = state[pos + whole.index(part.lo[0] + i, part.lo[1] + j, 0)];
      });
    }
    pos += nf;
  }
  m.particles.load_solid_history(state, pos);
  m.fields.alpha_prev = m.fields.alpha;
  m.fields.face_void_fractions(m.grid);
  m.fields.face_viscosity(m.grid);
  m.grid.fill_faces(m.fields.af);
  m.grid.fill_faces(m.fields.afold);
  m.grid.fill_faces(m.fields.muf);
  m.grid.cell_velocity(m.fields.u, m.fields.ucell);
  m.grid.fill_cells(m.fields.ucell, 3);
  m.particles.force_fields();
  m.particles.need_map = true;
  m.particles.drag_current = false;
}

}    // namespace cfddem
