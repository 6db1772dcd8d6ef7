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

#include <algorithm>
#include <cstddef>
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

// The per-particle inputs of solid_particle_terms (3n arrays x, y, z per particle); nullptr
// where the step has none. Loop-invariant: built once per pass.
struct SolidTermSources {
  double dt = 0;                    // coupling interval (s)
  bool mobile = false;              // masses given (immobile particles keep their velocity)
  bool gradp = false;               // the pressure-gradient force is on
  const double *mass = nullptr;     // kg (mobile)
  const double *beta_eff = nullptr; // kg/s
  const double *hold = nullptr;     // 1 - beta_eff/beta, the held share of gradp
  const double *v = nullptr;        // velocities given (m/s, 3n)
  const double *offset = nullptr;   // held-drag offsets (1 - beta_eff/beta) F_nd (N, 3n)
  const double *accel = nullptr;    // F_other/m of the history (m/s^2, 3n)
  const double *u_start = nullptr;  // u at the particles at the start of the step (m/s, 3n)
  const double *g_old = nullptr;    // grad p at the particles at the start of the step (Pa/m, 3n)
};

// The kSolidComponents terms particle i (volume V, m^3) gives the cells (times its weights):
// V, V (1 - E), V (E v + dt a_other - dt o/m) (x, y, z; with the start-of-step response in
// particle form) and V dt/m, whose solid-volume means make g, q and mob of the face flux.
// Inline: called per particle in the loop of ParticleExchange::drag_coefficients, where the
// tests of what is present are loop-invariant.
inline void solid_particle_terms(const SolidTermSources &s, std::size_t i, double V, double *q)
{
  // Immobile particles (no mass given) keep their velocity: E = 1, no response.
  // dt/m once per particle: one division instead of five (they bounded this loop).
  const double dt_m = s.mobile ? s.dt / s.mass[i] : 0.0;
  double relax = 0, mobility = 0;
  if (s.mobile) {
    relax = std::min(1.0, s.beta_eff[i] * dt_m);    // 1 - E_i (particle_forces.h), to round-off
    // The drag takes up hold of the held pressure-gradient force; the particle moves with the
    // rest, r = beta_eff/beta of it (v(dt) in particle_forces.h).
    if (s.gradp) mobility = (s.hold ? 1 - s.hold[i] : 1.0) * V * dt_m;
  }
  q[0] = V;
  q[1] = V * relax;
  // The held-drag offset (1 - beta_eff/beta) F_nd is part of the drag the particle gets; its
  // start-of-step gradp part is replaced by the implicit one (mob).
  const bool gold = s.mobile && s.g_old && s.hold;
  // The response to u and grad p at the particle, (1 - E) u(x_i) - mob grad p(x_i), is taken at
  // the faces (g u_f - mob grad p_f) so the pressure equation keeps its 5-point form. Its value
  // at the start of the step is added here in particle form and subtracted in face form
  // (solid_flux_coefficients): only the change over the step is in face form, so a bed held at
  // rest is predicted at rest cell by cell, whatever E.
  for (int k = 0; k < 3; ++k) {
    const double off = s.mobile ? s.offset[3 * i + k] + (gold ? s.hold[i] * V * s.g_old[3 * i + k] : 0.0) : 0.0;
    double start = 0;
    if (s.u_start) start += relax * s.u_start[3 * i + k];
    if (gold) start -= mobility * s.g_old[3 * i + k];
    q[2 + k] = V * ((1 - relax) * s.v[3 * i + k] + (s.accel ? s.dt * s.accel[3 * i + k] : 0.0) -
                    (s.mobile ? off * dt_m : 0.0) + start);
  }
  q[5] = V * mobility;
}

}    // namespace flow
}    // namespace cfddem

#endif
