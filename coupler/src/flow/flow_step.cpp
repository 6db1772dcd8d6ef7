// One fluid step of cfddem::Coupler on the MAC grid (coupler/README.md, "Numerics"):
//   1. void fraction from the particles (skipped when positions did not change)
//   2. viscosity from the lagged shear rate (non-Newtonian only)
//   3. exchange coefficients K = sum_i w_ic beta_eff,i / V_cell, spread to faces, the
//      explicit held-drag source sum_i w_ic (1 - beta_eff,i/beta_i) F_nd,i / V_cell (in Kv) and
//      the held share phi_h of the pressure-gradient force, so the fluid takes exactly minus
//      the interval-mean drag D_i (particle_forces.h)
//   4. momentum predictor, implicit in drag and in the Laplacian part of the viscous stress,
//      with the old pressure gradient and the transposed part at the lagged velocity
//      (momentum.h, viscous_stress.h)
//   5. pressure increment: -div(alpha^2/A grad dp) = -(div(alpha u*) + d(alpha)/dt) ("lagged"),
//      or the mixture form div(alpha u + phi v_s) = 0 with the predicted solid velocity
//      ("implicit", default; solid_flux.h, pressure_step.h)
//   6. correction u = u* - ((alpha + phi_h)/A) grad dp, p += dp: discrete continuity to solver
//      tolerance.
// Steps 2-6 run picard_passes times for a nonlinear drag or rheology, each pass from the old
// state with beta and mu taken at the previous pass's velocity. Each step is one call to the
// part that does it; this file is only the order.
#include "flow/coupler_impl.h"

#include "flow/viscosity.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cfddem {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}    // namespace

void Coupler::advance(double dt)
{
  Impl &m = *impl_;
  CFDDEM_CHECK(std::isfinite(dt) && dt > 0, ConfigError, "coupler: time step must be > 0 s, got " << dt);
  flow::FlowFields &f = m.fields;
  flow::ParticleExchange &particles = m.particles;
  const int dims = m.grid.dims;

  // 1. Void fraction (all processes remap together when any particle moved).
  auto t0 = Clock::now();
  particles.agree_on_step();
  particles.map_particles();
  m.timers.mapping += seconds_since(t0);

  // The old state, which every Picard pass starts from.
  const long clamped_before[2] = {m.rheology->clamped_low, m.rheology->clamped_high};
  const int passes = nonlinear() ? m.cfg.picard_passes : 1;
  std::vector<double> u_old[3], p_old;
  if (passes > 1) {
    for (int a = 0; a < dims; ++a) u_old[a] = f.u[a];
    p_old = f.p;
  }
  f.face_void_fractions(m.grid);    // alpha is fixed over the step; mu changes per pass
  m.grid.fill_faces(f.af);
  m.grid.fill_faces(f.afold);
  particles.start_gradient();
  m.bcs.save_inlet_velocities(f.u);
  if (m.cfg.force_drag)
    for (int a = 0; a < dims; ++a) particles.u_start[a] = f.u[a];    // the velocity ucell holds
  int pass = 0;
  for (; pass < passes; ++pass) {
    // 2. mu from the velocity of the previous pass (the old one in pass 0); drag_coefficients
    // takes the slip from ucell, likewise. Later passes then restart from the old state.
    t0 = Clock::now();
    flow::shear_rate_and_viscosity(m.grid, m.viscous, *m.rheology, m.cfg, f, m.counters);
    m.grid.fill_cells(f.mu.data());
    m.grid.fill_cells(f.gamma.data());
    if (pass > 0) {
      m.momentum.set_pass_velocity(f.u);
      for (int a = 0; a < dims; ++a) f.u[a] = u_old[a];
      f.p = p_old;
    }
    f.face_viscosity(m.grid);
    m.grid.fill_faces(f.muf);
    m.bcs.apply_inlet_values(f.u, f.af);
    // 3. Exchange coefficients (and the solid flux sums of the implicit continuity).
    particles.drag_coefficients(dt, pass == 0);
    // 4. Momentum predictor.
    m.momentum.predict(dt, f, m.counters.momentum_iterations);
    m.timers.momentum += seconds_since(t0);

    // 5-6. Pressure increment and correction.
    t0 = Clock::now();
    if (m.pressure.implicit()) particles.solid_flux_coefficients(dt);
    m.pressure.project(dt, f, particles.solid, m.counters.pressure_iterations);
    m.grid.cell_velocity(f.u, f.ucell);
    m.grid.fill_cells(f.ucell, 3);
    m.timers.pressure += seconds_since(t0);
    // Converged when this pass moved the velocity little from the one beta and mu were
    // evaluated at (the old velocity in pass 0, the previous pass's later).
    if (pass + 1 < passes) {
      bool converged = m.picard_converged(pass == 0 ? u_old : m.momentum.pass_velocity());
      if (particles.reduction) {
        // The same on every process (the fields are), made certain: the passes decide how
        // many reductions follow.
        double open = converged ? 0.0 : 1.0;
        particles.reduction->sum(&open, 1);
        converged = open == 0;
      }
      if (converged) {
        ++pass;
        break;
      }
    }
  }
  if (!m.rheology->newtonian()) {
    // This step's bound hits over the processes (each counted the cells it owns).
    double hits[2] = {static_cast<double>(m.rheology->clamped_low - clamped_before[0]),
                      static_cast<double>(m.rheology->clamped_high - clamped_before[1])};
    m.grid.sum(hits, 2);
    for (int b = 0; b < 2; ++b) m.clamped[b] += std::lround(hits[b]);
  }
  m.bcs.inlet_face_pressures(dt, m.cfg.density, f.u, f.af, f.afold, f.A, f.Kv, f.p);
  m.counters.last_picard_passes = pass;
  m.counters.picard_passes += m.counters.last_picard_passes;
  m.momentum.clear_pass_velocity();

  // The fluid forces on the particles and the drag both sides exchanged.
  t0 = Clock::now();
  particles.force_fields();    // the drag's held share of gradp uses the new gradient
  particles.drag_exchange(dt);
  m.timers.forces += seconds_since(t0);

  for (double v : f.p)
    CFDDEM_CHECK(std::isfinite(v), SolverError, "coupler: non-finite pressure after step at t = " << m.t << " s");
  for (int a = 0; a < dims; ++a)
    for (double v : f.u[a])
      CFDDEM_CHECK(std::isfinite(v), SolverError, "coupler: non-finite velocity after step at t = " << m.t << " s");
  m.t += dt;
  ++m.counters.steps;
}

bool Coupler::Impl::picard_converged(const std::vector<double> (&u_eval)[3]) const
{
  if (cfg.picard_tol <= 0) return false;
  double change = 0, speed = 0;
  for (int a = 0; a < grid.dims; ++a) {
    const std::vector<double> &un = fields.u[a], &ue = u_eval[a];
    for (std::size_t f = 0; f < un.size(); ++f) {
      if (!grid.owns_face(a, f)) continue;
      change = std::max(change, std::abs(un[f] - ue[f]));
      speed = std::max(speed, std::abs(un[f]));
    }
  }
  // The largest over the processes of a divided grid (every process then takes the same turn).
  return grid.max(change) <= cfg.picard_tol * grid.max(speed);
}

}    // namespace cfddem
