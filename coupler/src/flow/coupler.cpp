// cfddem::Coupler: configuration checks, construction, and the calls that hand over to its
// parts (particles, boundary values, forces, fields). The time step is in flow_step.cpp, the
// diagnostics in diagnostics.cpp, the restart state in restart.cpp.
#include "flow/coupler_impl.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <sstream>
#include <string>
#include <unistd.h>

namespace cfddem {

namespace {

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
  flow::BoundaryConditions::check(g, c.bc);
}

}    // namespace

namespace {

// The drag model, checked against the rheology it will see.
std::unique_ptr<DragModel> make_checked_drag(const std::string &name, const Rheology &rheology)
{
  std::unique_ptr<DragModel> drag = make_drag(name);
  drag->check(rheology);
  return drag;
}

const CouplerConfig &checked(const CouplerConfig &c)
{
  check_config(c);
  return c;
}

}    // namespace

Coupler::Impl::Impl(const CouplerConfig &c)
    : cfg(checked(c)), grid(cfg.grid), bcs(grid, &cfg.bc), rheology(make_rheology(cfg.rheology)),
      drag(make_checked_drag(cfg.drag, *rheology)), vfmodel(make_void_fraction(cfg.void_fraction)),
      pressure(grid, bcs, cfg), viscous(cfg.grid, bcs.tangential_noslip()), momentum(grid, bcs, viscous, cfg),
      particles(cfg, grid, bcs, viscous, fields, *drag, *rheology, *vfmodel, counters)
{
  fields.allocate(grid, rheology->newtonian() ? rheology->viscosity(0.0) : 0.0);
  rheology->reset_counters();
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
const Grid &Coupler::grid() const { return impl_->grid.g; }

void Coupler::set_particles(int n, const double *x, const double *v, const double *radius, const double *mass,
                            bool positions_changed, const double *other_force)
{
  impl_->particles.set_particles(n, x, v, radius, mass, positions_changed, other_force);
}

void Coupler::set_reduction(Reduction *r) { impl_->particles.reduction = r; }

void Coupler::set_inlet_value(Face f, double value) { impl_->bcs.set_value(f, value); }

void Coupler::particle_forces(double *f) const
{
  const auto t0 = std::chrono::steady_clock::now();
  impl_->particles.forces(f);
  impl_->timers.forces += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Coupler::particle_drag_coefficients(double *beta) const { impl_->particles.drag_coefficients_out(beta); }

void Coupler::particle_effective_drag_coefficients(double *beta_eff) const
{
  impl_->particles.effective_drag_coefficients_out(beta_eff);
}

void Coupler::particle_history(double *h) const { impl_->particles.particle_history(h); }
void Coupler::set_particle_history(const double *h) { impl_->particles.set_particle_history(h); }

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
  const PressureSolver &solver = m.pressure.solver();
  const ModelInfo *info = find_model(pressure_solver_models(), solver.name());
  d.pressure_solver = solver.name() + (info ? ": " + info->help : std::string());
  return d;
}

double Coupler::time() const { return impl_->t; }
const std::vector<double> &Coupler::void_fraction() const { return impl_->fields.alpha; }
const std::vector<double> &Coupler::pressure() const { return impl_->fields.p; }
const std::vector<double> &Coupler::viscosity() const { return impl_->fields.mu; }
const std::vector<double> &Coupler::shear_rate() const { return impl_->fields.gamma; }
std::vector<double> Coupler::cell_velocity() const
{
  std::vector<double> uc;
  impl_->grid.cell_velocity(impl_->fields.u, uc);
  return uc;
}
const std::vector<double> &Coupler::face_velocity(int axis) const
{
  CFDDEM_CHECK(axis >= 0 && axis < 3, ConfigError, "face_velocity: axis must be 0, 1 or 2, got " << axis);
  return impl_->fields.u[axis];
}

}    // namespace cfddem
