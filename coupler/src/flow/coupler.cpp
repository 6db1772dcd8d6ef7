// Stub of cfddem::Coupler so that dependants compile; replaced by the flow solver.
#include "cfddem/coupler.h"

namespace cfddem {

const char *boundary_type_name(BoundaryCondition::Type t)
{
  static const char *const names[] = {"wall/noslip", "wall/slip", "outlet", "inlet/velocity", "inlet/pressure"};
  return names[static_cast<int>(t)];
}

struct Coupler::Impl {
  CouplerConfig config;
  SolveStats stats;
  CouplerTimers timers;
  CouplerCounters counters;
  MomentumExchange exchange;
  std::vector<double> alpha, p, mu, gamma, u[3];
  int n = 0;
};

Coupler::Coupler(const CouplerConfig &config) : impl_(new Impl)
{
  impl_->config = config;
  const std::size_t nc = config.grid.cells();
  impl_->alpha.assign(nc, 1.0);
  impl_->p.assign(nc, 0.0);
  impl_->mu.assign(nc, 0.0);
  impl_->gamma.assign(nc, 0.0);
}
Coupler::~Coupler() = default;
const CouplerConfig &Coupler::config() const { return impl_->config; }
const Grid &Coupler::grid() const { return impl_->config.grid; }
void Coupler::set_particles(int n, const double *, const double *, const double *, const double *, bool)
{
  impl_->n = n;
}
void Coupler::advance(double) {}
void Coupler::set_inlet_value(Face f, double value)
{
  BoundaryCondition &bc = impl_->config.bc[static_cast<int>(f)];
  CFDDEM_CHECK(bc.type == BoundaryCondition::InletVelocity || bc.type == BoundaryCondition::InletPressure,
               ConfigError, "set_inlet_value: face " << face_name(f) << " has no inlet");
  CFDDEM_CHECK(bc.type != BoundaryCondition::InletVelocity || value >= 0, ConfigError,
               "set_inlet_value: inlet velocity on " << face_name(f) << " must be >= 0, got " << value);
  bc.value = value;
}
void Coupler::particle_forces(double *f) const
{
  for (int i = 0; i < 3 * impl_->n; ++i) f[i] = 0;
}
double Coupler::inlet_pressure() const { return 0; }
double Coupler::inlet_flow() const { return 0; }
double Coupler::outlet_flow() const { return 0; }
double Coupler::face_flow(Face) const { return 0; }
double Coupler::mean_pressure(const std::array<double, 3> &, const std::array<double, 3> &) const { return 0; }
const SolveStats &Coupler::last_solve() const { return impl_->stats; }
double Coupler::max_viscosity() const { return 0; }
double Coupler::min_void_fraction() const { return 1; }
long Coupler::void_fraction_clips() const { return 0; }
long Coupler::rheology_clamped_low() const { return 0; }
long Coupler::rheology_clamped_high() const { return 0; }
double Coupler::continuity_residual() const { return 0; }
const CouplerTimers &Coupler::timers() const { return impl_->timers; }
const CouplerCounters &Coupler::counters() const { return impl_->counters; }
const MomentumExchange &Coupler::momentum_exchange() const { return impl_->exchange; }
double Coupler::time() const { return 0; }
const std::vector<double> &Coupler::void_fraction() const { return impl_->alpha; }
const std::vector<double> &Coupler::pressure() const { return impl_->p; }
const std::vector<double> &Coupler::viscosity() const { return impl_->mu; }
const std::vector<double> &Coupler::shear_rate() const { return impl_->gamma; }
std::vector<double> Coupler::cell_velocity() const { return std::vector<double>(3 * impl_->config.grid.cells(), 0.0); }
const std::vector<double> &Coupler::face_velocity(int axis) const { return impl_->u[axis]; }
void Coupler::save_state(std::vector<double> &state) const { state.clear(); }
void Coupler::load_state(const std::vector<double> &) {}
void Coupler::write_vtk(const std::string &) const {}

PvdWriter::PvdWriter(std::string pvd_path) : path_(std::move(pvd_path)) {}
void PvdWriter::add(double time, const std::string &vti_file) { entries_.emplace_back(time, vti_file); }
void PvdWriter::write() const {}

}    // namespace cfddem
