// cfddem::Coupler: configuration checks, particles, probes, diagnostics and restart state.
// The time step itself is in flow_step.cpp.
#include "flow/coupler_impl.h"

#include "cfddem/particle_forces.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <sstream>
#include <string>
#include <unistd.h>

namespace cfddem {

namespace {

using BC = BoundaryCondition;

const char *const kTypeNames[] = {"wall/noslip", "wall/slip", "outlet", "inlet/velocity", "inlet/pressure"};

bool is_dirichlet(BC::Type t) { return t == BC::Outlet || t == BC::InletPressure; }

// Restart layout marker and version.
constexpr double kStateMagic = 20261213.0;
constexpr double kStateVersion = 5.0;

// A lower bound of the memory the fluid fields take (bytes): per cell the cell fields (alpha
// and its history, p, mu, gamma, the cell velocity) and the vectors of the momentum and
// pressure systems; per face of each solved axis its seven face fields, its flag and its cell
// index. Solver work arrays and particles come on top.
double field_bytes(const Grid &g)
{
  const double cells = static_cast<double>(g.n[0]) * g.n[1] * g.n[2];
  const int dims = g.is2d() ? 2 : 3;
  double faces = 0;
  for (int a = 0; a < dims; ++a) faces += cells / g.n[a] * (g.n[a] + 1.0);
  return cells * 18 * sizeof(double) + faces * (7 * sizeof(double) + sizeof(char) + sizeof(std::size_t));
}

// Physical memory of this machine (bytes), 0 if unknown.
double physical_memory()
{
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return static_cast<double>(pages) * page;
#endif
  return 0;
}

std::string bytes_text(double b)
{
  const char *units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 1000 && u < 6) {
    b /= 1000;
    ++u;
  }
  std::ostringstream os;
  os.precision(3);
  os << b << " " << units[u];
  return os.str();
}

std::string grid_text(const Grid &g)
{
  std::ostringstream os;
  os << g.n[0] << " x " << g.n[1] << " x " << g.n[2] << " ("
     << static_cast<double>(g.n[0]) * g.n[1] * g.n[2] << " cells)";
  return os.str();
}

void check_config(const CouplerConfig &c)
{
  const Grid &g = c.grid;
  {
    const double need = field_bytes(g), have = physical_memory();
    CFDDEM_CHECK(have == 0 || need <= have, ConfigError,
                 "coupler: grid " << grid_text(g) << " needs at least " << bytes_text(need)
                                  << " for its fields, more than this machine's " << bytes_text(have)
                                  << " of memory: use fewer cells");
  }
  CFDDEM_CHECK(std::isfinite(c.density) && c.density > 0, ConfigError,
               "coupler: density must be > 0 kg/m^3, got " << c.density);
  CFDDEM_CHECK(c.alpha_min > 0 && c.alpha_min < 1, ConfigError,
               "coupler: alpha_min must be in (0, 1), got " << c.alpha_min);
  CFDDEM_CHECK(std::isfinite(c.smooth_length) && c.smooth_length >= 0, ConfigError,
               "coupler: smooth length must be >= 0 m, got " << c.smooth_length);
  // Beyond the box the diffusion is uniform anyway, and its sweep count grows like (L/h)^2.
  const double extent = std::max({g.hi[0] - g.lo[0], g.hi[1] - g.lo[1], g.hi[2] - g.lo[2]});
  CFDDEM_CHECK(c.smooth_length <= extent, ConfigError,
               "coupler: smooth length must be at most the largest box extent " << extent
                                                                                << " m, got " << c.smooth_length);
  for (int a = 0; a < 3; ++a)
    CFDDEM_CHECK(std::isfinite(c.gravity[a]), ConfigError, "coupler: gravity must be finite");
  CFDDEM_CHECK(c.momentum_tol > 0 && c.momentum_tol < 1, ConfigError,
               "coupler: momentum_tol must be in (0, 1), got " << c.momentum_tol);
  CFDDEM_CHECK(c.momentum_maxiter >= 1, ConfigError,
               "coupler: momentum_maxiter must be >= 1, got " << c.momentum_maxiter);
  CFDDEM_CHECK(c.picard_passes >= 1 && c.picard_passes <= 20, ConfigError,
               "coupler: picard_passes must be in [1, 20], got " << c.picard_passes);
  CFDDEM_CHECK(c.picard_tol >= 0 && c.picard_tol < 1, ConfigError,
               "coupler: picard_tol must be in [0, 1), got " << c.picard_tol);
  CFDDEM_CHECK(c.continuity == "implicit" || c.continuity == "lagged", ConfigError,
               "coupler: unknown continuity '" << c.continuity << "' (use implicit or lagged)");
  CFDDEM_CHECK(!c.hele_shaw || (std::isfinite(c.gap) && c.gap > 0), ConfigError,
               "coupler: hele_shaw needs a gap > 0 m, got " << c.gap);
  bool open = false;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face f = static_cast<Face>(fi);
    const BC &bc = c.bc[fi];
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
    open = open || is_dirichlet(bc.type);
  }
  CFDDEM_CHECK(open, ConfigError,
               "coupler: at least one face must be an outlet or a pressure inlet: with walls and velocity "
               "inlets only, the pressure is defined up to a constant and a net inflow has no solution");
}

}    // namespace

const char *boundary_type_name(BoundaryCondition::Type t) { return kTypeNames[static_cast<int>(t)]; }

Coupler::Impl::Impl(const CouplerConfig &c) : cfg(c), g(c.grid)
{
  check_config(cfg);
  rheology = make_rheology(cfg.rheology);
  drag = make_drag(cfg.drag);
  drag->check(*rheology);
  vfmodel = make_void_fraction(cfg.void_fraction);
  solver = make_pressure_solver(cfg.solver, cfg.solver_options);
  implicit = cfg.continuity == "implicit";

  dims = g.is2d() ? 2 : 3;
  for (int a = 0; a < 3; ++a) h[a] = g.h(a);
  vol = g.cell_volume();
  const std::size_t nc = g.cells();
  alpha.assign(nc, 1.0);
  alpha_prev = alpha;
  p.assign(nc, 0.0);
  gamma.assign(nc, 0.0);
  mu.assign(nc, rheology->newtonian() ? rheology->viscosity(0.0) : 0.0);
  rheology->reset_counters();

  for (int a = 0; a < 3; ++a) {
    layout[a] = flow::face_layout(g, a);
    const std::size_t nf = a < dims ? layout[a].size() : 0;
    u[a].assign(nf, 0.0);
    fixed[a].assign(nf, 0);
    for (auto *v : {&af[a], &afold[a], &A[a], &K[a], &muf[a]}) v->assign(nf, 0.0);
    Kv[a].assign(nf, 0.0);
    // Cell index of each face with its coordinate along a set to 0 (face_to_cell).
    face_column[a].resize(nf);
    const flow::FaceLayout &L = layout[a];
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          if (L.index(i, j, k) >= nf) continue;
          int c[3] = {i, j, k};
          c[a] = 0;
          face_column[a][L.index(i, j, k)] = g.index(c[0], c[1], c[2]);
        }
  }

  // Prescribed faces and per-face-cell patch data.
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face f = static_cast<Face>(fi);
    const BC &bc = cfg.bc[fi];
    const int a = face_axis(f);
    const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    const int m1 = t1 < t2 ? t1 : t2, m2 = t1 < t2 ? t2 : t1;
    inlet_frac[fi].assign(static_cast<std::size_t>(g.n[m1]) * g.n[m2], 0.0);
    tangential_noslip[fi].assign(inlet_frac[fi].size(), bc.type == BC::WallNoSlip ? 1 : 0);
    if (bc.type == BC::InletVelocity) {
      for (int j2 = 0; j2 < g.n[m2]; ++j2)
        for (int j1 = 0; j1 < g.n[m1]; ++j1) {
          double frac = 1.0;
          if (bc.patch_axis >= 0) {
            const int pa = bc.patch_axis;
            const int ip = pa == m1 ? j1 : j2;
            frac = flow::overlap_fraction(g.lo[pa] + ip * h[pa], g.lo[pa] + (ip + 1) * h[pa], bc.patch_lo,
                                          bc.patch_hi);
          }
          const std::size_t q = j1 + static_cast<std::size_t>(g.n[m1]) * j2;
          inlet_frac[fi][q] = frac;
          // The injected fluid enters normal to the face: no tangential velocity on the patch.
          tangential_noslip[fi][q] = frac > 0 ? 1 : 0;
        }
    }
    if (a >= dims) continue;
    const bool fix = !is_dirichlet(bc.type);
    const flow::FaceLayout &L = layout[a];
    const int ia = face_is_high(f) ? g.n[a] : 0;
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] == ia) fixed[a][L.index(i, j, k)] = fix ? 1 : 0;
        }
  }

  problem.grid = g;
  for (int fi = 0; fi < kNumFaces; ++fi)
    problem.bc[fi] = is_dirichlet(cfg.bc[fi].type) ? PressureBC::Dirichlet : PressureBC::Neumann;
  ucell.assign(3 * nc, 0.0);
  viscous = flow::ViscousStencil(g, &tangential_noslip);
}

int Coupler::Impl::face_cells_index(Face f, int i, int j, int k) const
{
  const int idx[3] = {i, j, k};
  return flow::face_cell_index(g, f, idx);
}

Coupler::Coupler(const CouplerConfig &config)
try : impl_(std::make_unique<Impl>(config)) {
} catch (const std::bad_alloc &) {
  // Below the machine's memory (check_config) but more than it could give now.
  throw ConfigError("coupler: cannot allocate the fluid of grid " + grid_text(config.grid) + " (at least " +
                    bytes_text(field_bytes(config.grid)) + " for its fields): not enough free memory, use fewer cells");
}
Coupler::~Coupler() = default;

const CouplerConfig &Coupler::config() const { return impl_->cfg; }
const Grid &Coupler::grid() const { return impl_->g; }

void Coupler::set_particles(int n, const double *x, const double *v, const double *radius, const double *mass,
                            bool positions_changed, const double *other_force)
{
  Impl &m = *impl_;
  CFDDEM_CHECK(n >= 0, ConfigError, "coupler: particle count must be >= 0, got " << n);
  CFDDEM_CHECK(n == 0 || (x && v && radius), ConfigError, "coupler: set_particles needs x, v and radius arrays");
  double hmin = m.h[0];
  for (int a = 1; a < 3; ++a) hmin = std::min(hmin, m.h[a]);
  // The same conditions as the checks below, in a branch-free pass (x - x is 0 only for finite
  // x); the checks, which name the first bad particle, run only if one fails.
  bool all_valid = true;
  for (int i = 0; i < n; ++i) {
    bool ok = std::isfinite(radius[i]) && radius[i] > 0 && 2 * radius[i] <= hmin * (1 + 1e-9);
    if (mass) ok = ok && std::isfinite(mass[i]) && mass[i] > 0;
    double finite = 0;
    for (int a = 0; a < 3; ++a) finite += (x[3 * i + a] - x[3 * i + a]) + (v[3 * i + a] - v[3 * i + a]);
    if (other_force)
      for (int a = 0; a < 3; ++a) finite += other_force[3 * i + a] - other_force[3 * i + a];
    all_valid = all_valid && ok && finite == 0;
  }
  for (int i = 0; i < n && !all_valid; ++i) {
    CFDDEM_CHECK_PARTICLE(std::isfinite(radius[i]) && radius[i] > 0, i, "radius must be > 0 m, got " << radius[i]);
    // A cell must hold at least one particle: unresolved coupling (cells of about 3 d or more).
    CFDDEM_CHECK_PARTICLE(2 * radius[i] <= hmin * (1 + 1e-9), i,
                          "diameter " << 2 * radius[i] << " m exceeds the smallest cell size " << hmin
                                      << " m (use fewer, larger cells)");
    CFDDEM_CHECK_PARTICLE(!mass || (std::isfinite(mass[i]) && mass[i] > 0), i,
                          "mass must be > 0 kg, got " << (mass ? mass[i] : 0.0));
    for (int a = 0; a < 3; ++a) {
      CFDDEM_CHECK_PARTICLE(std::isfinite(x[3 * i + a]), i,
                            "non-finite position (" << x[3 * i] << ", " << x[3 * i + 1] << ", " << x[3 * i + 2]
                                                    << ") m");
      CFDDEM_CHECK_PARTICLE(std::isfinite(v[3 * i + a]), i,
                            "non-finite velocity (" << v[3 * i] << ", " << v[3 * i + 1] << ", " << v[3 * i + 2]
                                                    << ") m/s");
    }
    for (int a = 0; a < 3 && other_force; ++a)
      CFDDEM_CHECK_PARTICLE(std::isfinite(other_force[3 * i + a]), i, "non-finite other force");
  }
  // Centres outside the grid box are mapped into the nearest edge cell: counted, so the caller
  // can tell (a box that moved, particles that left it).
  long outside = 0;
  for (int i = 0; i < n; ++i) {
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && x[3 * i + a] >= m.g.lo[a] && x[3 * i + a] <= m.g.hi[a];
    if (!in) ++outside;
  }
  m.outside_local = outside;
  if (!m.reduction) m.outside = outside;
  if (n != m.np) {
    positions_changed = true;
    m.beta_eff.clear();
    m.drag_offset.clear();
  }
  if (other_force)
    m.pother.assign(other_force, other_force + 3 * static_cast<std::size_t>(n));
  else
    m.pother.clear();
  m.np = n;
  m.px.assign(x, x + 3 * static_cast<std::size_t>(n));
  m.pv.assign(v, v + 3 * static_cast<std::size_t>(n));
  m.pr.assign(radius, radius + n);
  m.have_mass = mass != nullptr;
  if (mass)
    m.pm.assign(mass, mass + n);
  else
    m.pm.clear();
  if (positions_changed) m.need_map = true;
  m.drag_current = false;
  m.record_particle_history();
}

void Coupler::set_reduction(Reduction *r) { impl_->reduction = r; }

void Coupler::set_inlet_value(Face f, double value)
{
  BoundaryCondition &bc = impl_->cfg.bc[static_cast<int>(f)];
  CFDDEM_CHECK(bc.type == BoundaryCondition::InletVelocity || bc.type == BoundaryCondition::InletPressure,
               ConfigError, "set_inlet_value: face " << face_name(f) << " has no inlet");
  CFDDEM_CHECK(std::isfinite(value), ConfigError, "set_inlet_value: value on " << face_name(f) << " must be finite");
  CFDDEM_CHECK(bc.type != BoundaryCondition::InletVelocity || (value >= 0 && value <= kMaxInletVelocity),
               ConfigError,
               "set_inlet_value: inlet velocity on " << face_name(f) << " must be in [0, " << kMaxInletVelocity
                                                     << "] m/s, got " << value);
  CFDDEM_CHECK(bc.type != BoundaryCondition::InletPressure || std::abs(value) <= kMaxInletPressure, ConfigError,
               "set_inlet_value: inlet pressure on " << face_name(f) << " must be within +-" << kMaxInletPressure
                                                     << " Pa, got " << value);
  bc.value = value;
}

void Coupler::particle_forces(double *f) const
{
  const Impl &m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = static_cast<std::size_t>(m.np);
  const bool mapped = m.w.particles() == m.np && !m.need_map;
  const bool drag = m.cfg.force_drag && mapped && m.beta_eff.size() == n;
  const bool gradp = m.cfg.force_gradp && mapped && !m.gradp_cell.empty();
  const bool viscous = m.cfg.force_viscous && mapped && !m.divtau_cell.empty();
  const bool buoyancy = m.cfg.force_buoyancy;
  // The drag of the last advance() (drag_exchange computed it for the momentum balance).
  const bool drag_cached = drag && m.drag_current && m.scratch_f.size() == 3 * n;
  // The parts the implicit continuity predicts (drag + gradp) are kept for the next
  // set_particles, which measures the rest.
  double *held = m.hold_forces_begin();
  const bool offsets = m.drag_offset.size() == 3 * n;
  const std::size_t *woff = m.w.offset.data(), *wcell = m.w.cell.data();
  const double *wt = m.w.weight.data();
  const double *uc = m.ucell.data(), *gpc = m.gradp_cell.data(), *dtc = m.divtau_cell.data();
  const double zero[3] = {0, 0, 0};
  // One pass over the particles and their cell weights for every force (same sums in the
  // same order as separate passes).
  for (std::size_t i = 0; i < n; ++i) {
    double up[3] = {0, 0, 0}, gp[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
    if ((drag && !drag_cached) || gradp || viscous)
      for (std::size_t e = woff[i]; e < woff[i + 1]; ++e) {
        const double we = wt[e];
        const std::size_t c = 3 * wcell[e];
        for (int k = 0; k < 3; ++k) {
          if (drag && !drag_cached) up[k] += we * uc[c + k];
          if (gradp) gp[k] += we * gpc[c + k];
          if (viscous) dv[k] += we * dtc[c + k];
        }
      }
    double fi[3] = {0, 0, 0};
    if (drag) {
      double fd[3];
      if (drag_cached)
        for (int k = 0; k < 3; ++k) fd[k] = m.scratch_f[3 * i + k];
      else {
        const bool held_gp = gradp && m.gradp_held() && m.hold_frac.size() == n && m.gpart_old.size() == 3 * n;
        const double V = sphere_volume(m.pr[i]);
        double vg[3] = {0, 0, 0};
        if (held_gp)
          for (int k = 0; k < 3; ++k) vg[k] = V * (gp[k] - m.gpart_old[3 * i + k]);
        interval_mean_drag(m.beta_eff[i], up, &m.pv[3 * i], offsets ? &m.drag_offset[3 * i] : zero,
                           held_gp ? m.hold_frac[i] : 0.0, vg, fd);
      }
      for (int k = 0; k < 3; ++k) fi[k] += fd[k];
    }
    const double V = (gradp || viscous || buoyancy) ? sphere_volume(m.pr[i]) : 0.0;
    if (gradp) {
      double fg[3];
      pressure_gradient_force(V, gp, fg);
      for (int k = 0; k < 3; ++k) fi[k] += fg[k];
    }
    if (held)
      for (int k = 0; k < 3; ++k) held[3 * i + k] = fi[k];
    if (viscous) {
      double fv[3];
      viscous_force(V, dv, fv);
      for (int k = 0; k < 3; ++k) fi[k] += fv[k];
    }
    if (buoyancy) {
      double fb[3];
      buoyancy_force(m.cfg.density, V, m.cfg.gravity.data(), fb);
      for (int k = 0; k < 3; ++k) fi[k] += fb[k];
    }
    for (int k = 0; k < 3; ++k) f[3 * i + k] = fi[k];
  }
  if (gradp) m.counters.gradp_evaluations += m.np;
  if (viscous) m.counters.viscous_evaluations += m.np;
  if (buoyancy) m.counters.buoyancy_evaluations += m.np;
  m.timers.forces += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Coupler::particle_drag_coefficients(double *beta) const
{
  const Impl &m = *impl_;
  const std::size_t n = static_cast<std::size_t>(m.np);
  const bool have = m.cfg.force_drag && m.w.particles() == m.np && !m.need_map &&
                    m.beta_eff.size() == n && m.scratch_beta.size() == n;
  for (std::size_t i = 0; i < n; ++i) beta[i] = have ? m.scratch_beta[i] : 0.0;
}

void Coupler::particle_effective_drag_coefficients(double *beta_eff) const
{
  const Impl &m = *impl_;
  const std::size_t n = static_cast<std::size_t>(m.np);
  const bool have = m.cfg.force_drag && m.w.particles() == m.np && !m.need_map &&
                    m.beta_eff.size() == n && m.scratch_beta.size() == n;
  for (std::size_t i = 0; i < n; ++i) beta_eff[i] = have ? m.beta_eff[i] : 0.0;
}

double Coupler::face_flow(Face f) const
{
  const Impl &m = *impl_;
  const int a = face_axis(f);
  if (a >= m.dims) return 0.0;    // quasi-2D plates: walls
  const flow::FaceLayout &L = m.layout[a];
  const int ia = face_is_high(f) ? m.g.n[a] : 0;
  const double sign = face_is_high(f) ? 1.0 : -1.0;
  double q = 0;
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j)
      for (int i = 0; i < L.n[0]; ++i) {
        const int idx[3] = {i, j, k};
        if (idx[a] != ia) continue;
        const std::size_t fi = L.index(i, j, k);
        q += m.af[a][fi] * m.u[a][fi];
      }
  return sign * q * m.face_area(a);
}

double Coupler::inlet_flow() const
{
  double q = 0;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const auto t = impl_->cfg.bc[fi].type;
    if (t == BoundaryCondition::InletVelocity || t == BoundaryCondition::InletPressure)
      q -= face_flow(static_cast<Face>(fi));
  }
  return q;
}

double Coupler::outlet_flow() const
{
  double q = 0;
  for (int fi = 0; fi < kNumFaces; ++fi)
    if (impl_->cfg.bc[fi].type == BoundaryCondition::Outlet) q += face_flow(static_cast<Face>(fi));
  return q;
}

double Coupler::inlet_pressure() const
{
  const Impl &m = *impl_;
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const BoundaryCondition &bc = m.cfg.bc[fi];
    if (bc.type != BoundaryCondition::InletVelocity && bc.type != BoundaryCondition::InletPressure) continue;
    const Face f = static_cast<Face>(fi);
    const int a = face_axis(f);
    const int ia = face_is_high(f) ? m.g.n[a] - 1 : 0;
    // A velocity inlet: the face pressures of its momentum balance (after the first step),
    // weighted by the inflow fraction of each face cell; a pressure inlet: its cells.
    const std::vector<double> &pf = m.inlet_face_p[fi];
    const bool on_face = bc.type == BoundaryCondition::InletVelocity && pf.size() == m.inlet_frac[fi].size();
    double sum = 0, wsum = 0;
    for (int k = 0; k < m.g.nz(); ++k)
      for (int j = 0; j < m.g.ny(); ++j)
        for (int i = 0; i < m.g.nx(); ++i) {
          const int idx[3] = {i, j, k};
          if (idx[a] != ia) continue;
          const double wgt = bc.type == BoundaryCondition::InletVelocity
                                 ? m.inlet_frac[fi][m.face_cells_index(f, i, j, k)]
                                 : 1.0;
          sum += wgt * (on_face ? pf[m.face_cells_index(f, i, j, k)] : m.p[m.g.index(i, j, k)]);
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
  for (int k = 0; k < m.g.nz(); ++k)
    for (int j = 0; j < m.g.ny(); ++j)
      for (int i = 0; i < m.g.nx(); ++i) {
        const double c[3] = {m.g.centre(0, i), m.g.centre(1, j), m.g.centre(2, k)};
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && c[a] >= lo[a] && c[a] <= hi[a];
        if (!in) continue;
        sum += m.p[m.g.index(i, j, k)];
        ++count;
      }
  CFDDEM_CHECK(count > 0, ConfigError, "mean_pressure: no cell centre lies in the given box");
  return sum / count;
}

const SolveStats &Coupler::last_solve() const { return impl_->stats; }
double Coupler::pressure_coefficient_contrast() const
{
  const Impl &m = *impl_;
  const std::vector<double> *cs[3] = {&m.problem.cx, &m.problem.cy, &m.problem.cz};
  double lo = 0, hi = 0;
  for (int a = 0; a < m.dims; ++a)
    for (std::size_t f = 0; f < cs[a]->size(); ++f) {
      if (m.fixed[a][f]) continue;    // Neumann boundary faces: not part of the operator
      const double v = (*cs[a])[f];
      lo = (lo == 0 || v < lo) ? v : lo;
      hi = std::max(hi, v);
    }
  return lo > 0 ? hi / lo : 1.0;
}
double Coupler::max_viscosity() const
{
  double mx = 0;
  for (double v : impl_->mu) mx = std::max(mx, v);
  return mx;
}
double Coupler::min_void_fraction() const
{
  double mn = 1;
  for (double v : impl_->alpha) mn = std::min(mn, v);
  return mn;
}
long Coupler::void_fraction_clips() const { return impl_->clips; }
long Coupler::particles_outside() const { return impl_->outside; }
long Coupler::rheology_clamped_low() const { return impl_->rheology->clamped_low; }
long Coupler::rheology_clamped_high() const { return impl_->rheology->clamped_high; }
long Coupler::drag_slip_floor_hits() const { return impl_->drag->floor_hits; }
long Coupler::drag_cap_hits() const { return impl_->drag->cap_hits; }
double Coupler::continuity_residual() const { return impl_->cont_residual; }
double Coupler::pressure_rhs_norm() const { return impl_->rhs_norm; }
const CouplerTimers &Coupler::timers() const { return impl_->timers; }
const CouplerCounters &Coupler::counters() const { return impl_->counters; }

bool Coupler::nonlinear() const
{
  const Impl &m = *impl_;
  // A power law with n = 1 has mu = K and the power-law drag beta independent of the slip.
  const ModelInfo *drag = find_model(drag_models(), m.drag->name());
  return m.rheology->index() != 1 || (drag && drag->has(kNonlinearInSlip));
}

ModelDescriptions Coupler::describe_models() const
{
  const Impl &m = *impl_;
  ModelDescriptions d;
  d.rheology = m.rheology->description();
  d.drag = m.drag->description();
  d.void_fraction = m.vfmodel->description();
  const ModelInfo *solver = find_model(pressure_solver_models(), m.solver->name());
  d.pressure_solver = m.solver->name() + (solver ? ": " + solver->help : std::string());
  return d;
}
const MomentumExchange &Coupler::momentum_exchange() const { return impl_->exchange; }
double Coupler::time() const { return impl_->t; }
const std::vector<double> &Coupler::void_fraction() const { return impl_->alpha; }
const std::vector<double> &Coupler::pressure() const { return impl_->p; }
const std::vector<double> &Coupler::viscosity() const { return impl_->mu; }
const std::vector<double> &Coupler::shear_rate() const { return impl_->gamma; }
std::vector<double> Coupler::cell_velocity() const
{
  std::vector<double> uc;
  impl_->cell_velocity(uc);
  return uc;
}
const std::vector<double> &Coupler::face_velocity(int axis) const
{
  CFDDEM_CHECK(axis >= 0 && axis < 3, ConfigError, "face_velocity: axis must be 0, 1 or 2, got " << axis);
  return impl_->u[axis];
}

void Coupler::save_state(std::vector<double> &state) const
{
  const Impl &m = *impl_;
  state.clear();
  state.push_back(kStateMagic);
  state.push_back(kStateVersion);
  for (int a = 0; a < 3; ++a) state.push_back(m.g.n[a]);
  state.push_back(m.t);
  state.push_back(m.mapped_once ? 1.0 : 0.0);
  // Per-particle values only while the coupler keeps its particles' history (a DEM code that
  // calls set_particle_history keeps them in its own restart).
  const std::size_t nbeta = m.external_history ? 0 : m.beta_eff.size();
  state.push_back(static_cast<double>(nbeta));
  auto put = [&state](const std::vector<double> &v) { state.insert(state.end(), v.begin(), v.end()); };
  for (int a = 0; a < 3; ++a) put(m.u[a]);
  put(m.p);
  put(m.alpha);
  put(m.mu);
  put(m.gamma);
  state.insert(state.end(), m.beta_eff.begin(), m.beta_eff.begin() + nbeta);
  // The held-drag offsets of the same particles (3 per beta_eff, zeros if never computed).
  std::vector<double> offset = m.drag_offset;
  offset.resize(3 * nbeta, 0.0);
  put(offset);
  // The inlet faces' pressures of the last step (vector element 1 right after a restart).
  for (int fi = 0; fi < kNumFaces; ++fi) {
    state.push_back(static_cast<double>(m.inlet_face_p[fi].size()));
    put(m.inlet_face_p[fi]);
  }
  m.save_solid_history(state);
}

void Coupler::load_state(const std::vector<double> &state)
{
  Impl &m = *impl_;
  const std::size_t head = 8;
  CFDDEM_CHECK(state.size() >= head && state[0] == kStateMagic && state[1] == kStateVersion, ConfigError,
               "load_state: not a coupler state (version " << kStateVersion << ")");
  for (int a = 0; a < 3; ++a)
    CFDDEM_CHECK(state[2 + a] == m.g.n[a], ConfigError,
                 "load_state: saved grid has " << state[2 + a] << " cells along axis " << a << ", this one "
                                               << m.g.n[a]);
  const std::size_t nbeta = static_cast<std::size_t>(state[7]);
  std::size_t need = head + 4 * m.g.cells() + 4 * nbeta;
  for (int a = 0; a < 3; ++a) need += m.u[a].size();
  CFDDEM_CHECK(state.size() >= need, ConfigError,
               "load_state: state holds " << state.size() << " values, expected at least " << need);
  m.t = state[5];
  m.mapped_once = state[6] != 0;
  std::size_t pos = head;
  auto get = [&state, &pos](std::vector<double> &v) {
    std::copy(state.begin() + pos, state.begin() + pos + v.size(), v.begin());
    pos += v.size();
  };
  for (int a = 0; a < 3; ++a) get(m.u[a]);
  get(m.p);
  get(m.alpha);
  get(m.mu);
  get(m.gamma);
  m.beta_eff.assign(nbeta, 0.0);
  get(m.beta_eff);
  m.drag_offset.assign(3 * nbeta, 0.0);
  get(m.drag_offset);
  for (int fi = 0; fi < kNumFaces; ++fi) {
    CFDDEM_CHECK(pos < state.size(), ConfigError, "load_state: state ends before the inlet face pressures");
    const std::size_t nf = static_cast<std::size_t>(state[pos++]);
    CFDDEM_CHECK(nf == 0 || nf == m.inlet_frac[fi].size(), ConfigError,
                 "load_state: saved inlet face " << fi << " has " << nf << " cells, this grid "
                                                 << m.inlet_frac[fi].size());
    CFDDEM_CHECK(pos + nf <= state.size(), ConfigError, "load_state: state ends inside the inlet face pressures");
    m.inlet_face_p[fi].assign(nf, 0.0);
    get(m.inlet_face_p[fi]);
  }
  m.load_solid_history(state, pos);
  m.alpha_prev = m.alpha;
  m.face_averages();
  m.cell_velocity(m.ucell);
  // gradp and div(tau) of the saved state: the next step's held-drag offsets include them.
  m.force_fields();
  // The particle-to-cell weights are not saved: rebuilt from the particles at the next step.
  m.need_map = true;
  m.drag_current = false;
}

}    // namespace cfddem
