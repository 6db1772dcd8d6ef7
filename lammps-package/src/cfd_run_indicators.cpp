#include "cfd_run_indicators.h"

#include "cfddem/coupler.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cfddem {

namespace {
// Above these the coupling interval is longer than the flow or the grains allow: the fluid
// moves more than a cell per interval (the explicit terms of the step lose accuracy), or a
// particle crosses more than half a cell (its void fraction jumps between mappings).
constexpr double kFluidCourantLimit = 1.0;
constexpr double kParticleCourantLimit = 0.5;

std::string num(double v)
{
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}
}    // namespace

ParticleFigures ParticleFigures::local(const Coupler &c, int n, const double *v, const double *beta_over_m)
{
  ParticleFigures p;
  const int dims = c.grid().is2d() ? 2 : 3;
  double v2 = 0;
  for (int i = 0; i < n; ++i) {
    double s2 = 0;
    for (int a = 0; a < dims; ++a) s2 += v[3 * i + a] * v[3 * i + a];
    v2 = std::max(v2, s2);
  }
  p.speed_max = std::sqrt(v2);
  if (beta_over_m)
    for (int i = 0; i < n; ++i) p.beta_over_m_max = std::max(p.beta_over_m_max, beta_over_m[i]);
  p.drag_floor = static_cast<double>(c.drag_slip_floor_hits());
  p.drag_cap = static_cast<double>(c.drag_cap_hits());
  return p;
}

void RunIndicators::reset(const Coupler &c, const ParticleFigures &p)
{
  *this = RunIndicators();
  start_shear_ = c.rheology_clamped_low() + c.rheology_clamped_high();
  start_floor_ = static_cast<long>(p.drag_floor);
  start_cap_ = static_cast<long>(p.drag_cap);
}

void RunIndicators::record(const Coupler &c, double T, const ParticleFigures &p, int picard_limit)
{
  ++steps;
  const SolveStats &s = c.last_solve();
  pressure_residual_max = std::max(pressure_residual_max, s.residual);
  pressure_iterations_max = std::max(pressure_iterations_max, s.iterations);
  if (!s.converged) ++pressure_unconverged;
  const double rhs = c.pressure_rhs_norm();
  if (rhs > 0) continuity_max = std::max(continuity_max, c.continuity_residual() / rhs);
  const CouplerCounters &k = c.counters();
  picard_max = std::max(picard_max, k.last_picard_passes);
  if (c.nonlinear() && picard_limit > 1 && k.last_picard_passes >= picard_limit) ++picard_at_limit;
  clipped_cells_max = std::max(clipped_cells_max, c.void_fraction_clips());
  outside_max = std::max(outside_max, c.particles_outside());
  shear_clamps = c.rheology_clamped_low() + c.rheology_clamped_high() - start_shear_;
  drag_floor = static_cast<long>(p.drag_floor) - start_floor_;
  drag_cap = static_cast<long>(p.drag_cap) - start_cap_;

  const Grid &g = c.grid();
  const int dims = g.is2d() ? 2 : 3;
  double hmin = g.h(0);
  for (int a = 1; a < dims; ++a) hmin = std::min(hmin, g.h(a));
  for (int a = 0; a < dims; ++a) {
    double umax = 0;
    for (double u : c.face_velocity(a)) umax = std::max(umax, std::abs(u));
    fluid_courant = std::max(fluid_courant, umax * T / g.h(a));
  }
  particle_courant = std::max(particle_courant, p.speed_max * T / hmin);
  drag_number = std::max(drag_number, p.beta_over_m_max * T);
}

void RunIndicators::note_momentum(int iterations, int maxiter)
{
  momentum_iterations_max = std::max(momentum_iterations_max, iterations);
  momentum_maxiter = maxiter;
}

std::string RunIndicators::summary(const std::string &fix_id, double tol) const
{
  std::ostringstream o;
  o << "fix cfd/coupling " << fix_id << " indicators over this run (" << steps
    << " fluid steps):\n"
    << "  pressure solve: largest relative residual " << num(pressure_residual_max) << " (tol "
    << num(tol) << "), at most " << pressure_iterations_max << " iterations, "
    << pressure_unconverged << " not converged; continuity residual at most "
    << num(continuity_max) << " of its right-hand side\n"
    << "  momentum solve: at most " << momentum_iterations_max << " iterations in a step (maxiter "
    << momentum_maxiter << " per solve); Picard passes at most " << picard_max
    << ", " << picard_at_limit << " step(s) used every pass allowed\n"
    << "  bounds: " << shear_clamps << " shear-rate clamp(s), " << drag_floor
    << " drag slip-floor and " << drag_cap << " drag-cap hit(s), at most " << clipped_cells_max
    << " cell(s) at alpha_min, at most " << outside_max << " particle(s) outside the grid\n"
    << "  coupling interval T: fluid max|u| T/h " << num(fluid_courant) << " (limit "
    << num(kFluidCourantLimit) << "), particles max|v| T/h " << num(particle_courant)
    << " (limit " << num(kParticleCourantLimit) << "), drag max beta T/m " << num(drag_number)
    << "\n";
  return o.str();
}

std::string RunIndicators::warnings(double tol) const
{
  std::ostringstream o;
  auto add = [&o](const std::string &w) { o << (o.tellp() > 0 ? "; " : "") << w; };
  if (pressure_unconverged > 0)
    add(std::to_string(pressure_unconverged) + " pressure solve(s) did not converge, "
        "relative residual up to " + num(pressure_residual_max) + " (tol " + num(tol) + ")");
  if (fluid_courant > kFluidCourantLimit)
    add("the fluid moved up to " + num(fluid_courant) + " cells per coupling interval (over " +
        num(kFluidCourantLimit) + "): use a smaller every");
  if (particle_courant > kParticleCourantLimit)
    add("particles moved up to " + num(particle_courant) + " cells per coupling interval (over " +
        num(kParticleCourantLimit) + "): use a smaller every");
  if (outside_max > 0) add(std::to_string(outside_max) + " particle(s) outside the fluid grid");
  return o.str();
}

std::string cell_size_warning(const Grid &g, double d_max, double smooth_length)
{
  const int dims = g.is2d() ? 2 : 3;
  double hmin = g.h(0);
  for (int a = 1; a < dims; ++a) hmin = std::min(hmin, g.h(a));
  if (!(d_max > 0) || hmin >= d_max || smooth_length >= d_max) return "";
  return "fluid cells of " + num(hmin) + " m are finer than the largest particle (diameter " +
         num(d_max) + " m) and the smoothing length " + num(smooth_length) +
         " m is shorter: cell void fractions will jump as single particles cross them; use "
         "cells of at least one diameter (about 3 for the unresolved drag laws) or smooth >= " +
         num(d_max) + " m";
}

}    // namespace cfddem
