// Mixture continuity with the implicitly predicted solid velocity ("continuity implicit",
// coupler/README.md "Continuity"): data kept between steps. The functions that fill it are
// members of the particle exchange (particle_exchange.h), defined in solid_flux.cpp; the
// pressure step (pressure_step.h) reads its face coefficients.
//
// Over one coupling interval dt the DEM code holds the fluid force of particle i constant, so
// its velocity at the end of the interval is exactly
//   v_i' = v_i + (dt/m_i) (beta_eff,i (u_i' - v_i) - o_i - V_i grad p' + F_other,i)
//        = (1 - E_i) u_i' + E_i v_i + dt (F_other,i - o_i)/m_i - (dt/rho_s,i) grad p',
//   o_i = (1 - beta_eff,i/beta_i) F_nd,i the held-drag offset (particle_forces.h; for a constant
//   non-drag force this is the exact v(dt) = u (1 - E) + v0 E + (F/beta)(1 - E)),
//   E_i = exp(-beta_i dt/m_i) = 1 - beta_eff,i dt/m_i,
// linear in the new fluid velocity u' and pressure p' (the gradp term only with force_gradp).
// F_other (contacts, walls, gravity, the viscous and buoyancy forces: everything but the drag
// and gradp given in the last interval) is measured over the last interval,
//   F_other,i = m_i (v_i - v_i,prev)/dt_prev - F_held,i,
// and assumed to persist: 0 for a free suspension, minus the fluid force for a bed held by
// contacts (which then stays at rest in the prediction, as it does in the DEM).
// The fluid step then solves div(alpha u' + phi v_s') = 0 instead of the lagged
// d(alpha)/dt + div(alpha u') = 0; per face, with the solid-volume means of the particles,
//   phi v_s' = g u' + q - m grad p',  g = phi (1 - E), q = phi (E v + dt (F_other - o)/m), m = phi dt/rho_s.
#ifndef CFDDEM_SOLID_FLUX_H
#define CFDDEM_SOLID_FLUX_H

#include <vector>

namespace cfddem {
namespace flow {

// Per-particle terms spread to cells: V, V (1 - E), V (E v + dt a_other - dt o/m) (x, y, z),
// V dt/m.
constexpr int kSolidComponents = 6;

struct SolidFlux {
  // Face coefficients of the solid flux of the current step (layouts as FlowFields::u[a]);
  // zero on box faces (particles do not cross them).
  std::vector<double> g[3];     // phi (1 - E)                     (dimensionless)
  std::vector<double> q[3];     // phi (E v + dt (F_other - o)/m), axis a (m/s)
  std::vector<double> mob[3];   // phi dt / rho_s                  (m^3 s/kg)
  // Per particle: F_other/m measured at the last set_particles (3n, m/s^2), and the velocities
  // given there (3n, m/s).
  std::vector<double> accel, v_given;
  // History for the next measurement: the velocities of the particles when the forces were
  // handed out, the drag + gradp part of those forces (3n each), and the interval.
  mutable std::vector<double> held_v, held_force;
  mutable bool held_valid = false;    // particle_forces() ran after the last advance()
  bool advanced = false;              // advance() ran since the last set_particles()
  // At the last set_particles: the forces of the interval that ended were handed out
  // (particle_forces after an advance, mobile particles): a history may be used.
  bool history_usable = false;
  double dt_last = 0;                 // s
  // Scratch (per particle and per cell).
  std::vector<double> cq, cfield;
};

}    // namespace flow
}    // namespace cfddem

#endif
