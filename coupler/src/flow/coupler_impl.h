// State of cfddem::Coupler (private to the library). See coupler/README.md for the numerics.
#ifndef CFDDEM_COUPLER_IMPL_H
#define CFDDEM_COUPLER_IMPL_H

#include "cfddem/coupler.h"
#include "cfddem/drag.h"
#include "cfddem/void_fraction.h"
#include "flow/flow_kernels.h"
#include "flow/solid_flux.h"
#include "flow/viscous_stress.h"

#include <algorithm>

#include <memory>
#include <vector>

namespace cfddem {

struct Coupler::Impl {
  explicit Impl(const CouplerConfig &c);

  CouplerConfig cfg;
  Grid g;
  int dims = 3;                 // 2 when nz == 1: no z velocity, no z derivatives
  std::array<double, 3> h{};    // cell size per axis (m)
  double vol = 0;               // cell volume (m^3)
  flow::FaceLayout layout[3];
  std::vector<std::size_t> face_column[3];    // per face of layout[a]: its cell with coordinate a = 0

  std::unique_ptr<Rheology> rheology;
  std::unique_ptr<DragModel> drag;
  std::unique_ptr<VoidFractionModel> vfmodel;
  std::unique_ptr<PressureSolver> solver;
  PressureProblem problem;

  // Cell fields.
  std::vector<double> alpha, alpha_prev, p, mu, gamma;
  // Face fields per axis (layout[a]).
  std::vector<double> u[3];          // interstitial velocity normal to the face (m/s)
  std::vector<char> fixed[3];        // 1: prescribed (wall or velocity inlet)
  std::vector<double> af[3], afold[3], A[3], K[3], Kv[3], muf[3];
  // Per box face, per cell of that face (2D index over the two tangential axes): inflow
  // fraction of the velocity inlet patch, and whether u tangential to the face is held at 0.
  std::vector<double> inlet_frac[6];
  std::vector<char> tangential_noslip[6];
  flow::ViscousStencil viscous;    // the div(tau) stencils (reads tangential_noslip)

  // Momentum system of one component (rebuilt per step): row scaling s * (A/alpha) + BC on
  // the diagonal, couplings to the + neighbour along each axis.
  std::vector<double> diag, coef[3], rhs, cg_r, cg_z, cg_d, cg_q;
  // The lagged transposed part of div(tau) per face (layout[a]), per volume (N/m^3).
  std::vector<double> viscous_transposed[3];

  // Particles (this process's own when a Reduction divides them among processes).
  int np = 0;
  long np_total = 0;         // over all processes, at the last advance()
  long outside_local = 0;    // centres outside the grid box at the last set_particles
  long outside = 0;          // ... over all processes (advance())
  // Sums over processes (set_reduction); nullptr: one process.
  Reduction *reduction = nullptr;
  void reduce(double *values, std::size_t n) const
  {
    if (reduction) reduction->sum(values, n);
  }
  // set_particle_history has been called: the DEM code keeps the per-particle history.
  bool external_history = false;
  std::vector<double> px, pv, pr, pm;
  bool have_mass = false;
  bool need_map = true;
  bool mapped_once = false;     // alpha holds a mapped field (false: the first map has no history)
  ParticleCellWeights w;
  std::vector<double> beta_eff;    // per particle, of the last step (kg/s)
  std::vector<double> pother;      // 3n: non-fluid force given to set_particles (N), empty = 0
  // 3n: (1 - beta_eff/beta) F_nd of the last step (N), F_nd = pother + the viscous and
  // buoyancy forces (the explicit part of the non-drag force).
  std::vector<double> drag_offset;
  // Per particle: 1 - beta_eff/beta of the last step, the share of the pressure-gradient force
  // -V grad p (new pressure) that the drag takes up. The drag on both sides is
  // D = beta_eff (u - v) - drag_offset + hold_frac V grad p (particle_forces.h).
  std::vector<double> hold_frac;
  // The same held pressure-gradient force seen from the fluid: per face of layout[a], the
  // solid-volume coefficient phi_h (dimensionless) with which the fluid momentum carries it,
  // -(alpha + phi_h) grad p. Spread with the transpose of the cell-centre gradient
  // interpolation (force_fields), so fluid and particles exchange exactly opposite momentum.
  // Empty when the step holds no pressure-gradient force (gradp off, frozen, no drag).
  // Only the change of the gradient over the step is implicit: the gradient of the pressure at
  // the start of the step, g_old (faces: gface_old, cells: gradp_cell until force_fields
  // renews it, particles: gpart_old), is part of the explicit non-drag force, so a bed held by
  // contacts keeps its frozen-bed pressure exactly (the held gradp then cancels particle by
  // particle, before any spreading).
  std::vector<double> phf[3];
  // gface_now: the face gradients of the current p (force_fields), gface_old those of the
  // start of the step.
  std::vector<double> gface_old[3], gface_now[3], gpart_old;
  // The face velocities at the start of the step (before this step's inlet values: the ones
  // ucell holds) and u at the particles from them: the start state of the deferred
  // corrections that put the drag (drag_coefficients) and the solid response of the implicit
  // continuity (solid_flux.cpp) in particle form at steady state.
  std::vector<double> u_start[3], up_start;
  std::vector<double> scratch_dc, scratch_fdc;
  bool gradp_held() const { return !phf[0].empty(); }
  void start_gradient();    // gface_old from the last step's gface_now (computed before the first)
  // grad p at every face (boundary values included) and its cell-centre values: per axis the
  // faces weighted by cell_gradient_weights (3 per cell, zero for axes beyond dims).
  void face_gradients(const std::vector<double> &pp, std::vector<double> (&gface)[3]) const;
  void cell_gradient(const std::vector<double> (&gface)[3], std::vector<double> &gcell) const;
  double pressure_coefficient(int a, std::size_t f) const { return af[a][f] + (phf[0].empty() ? 0.0 : phf[a][f]); }
  std::vector<double> ucell, gradp_cell, divtau_cell;    // 3 * cells, for particle forces
  std::vector<double> kcell;    // 4 * cells: K and K v (x, y, z) per cell volume
  // Per-particle scratch, kept to avoid large allocations (page faults) every step.
  mutable std::vector<double> scratch_up, scratch_f;
  bool drag_current = false;    // scratch_f holds the drag of the last advance() (drag_exchange)
  std::vector<double> scratch_vp, scratch_fnd, scratch_dtp, scratch_cells;
  mutable std::vector<double> scratch_gpp;    // grad p at the particles (particle_drag)
  std::vector<double> scratch_diam, scratch_slip, scratch_ap, scratch_beta;    // drag_coefficients
  // Initial guess of the momentum CG per axis when not empty (a later Picard pass starts from
  // the previous pass's velocity, closer than the old one); otherwise u itself.
  std::vector<double> momentum_guess[3];

  // Per velocity-inlet box face, per cell of that face (face_cells_index): the pressure on
  // the face itself from the face's momentum balance (inlet_face_pressures).
  std::vector<double> inlet_face_p[6];
  // Velocities of the prescribed inlet faces before this step's inlet values (for the inertia
  // of the face balance).
  std::vector<double> inlet_u_old[6];
  void save_inlet_velocities();
  void inlet_face_pressures(double dt);

  // Diagnostics.
  double t = 0;
  SolveStats stats;
  long clips = 0;
  double cont_residual = 0, rhs_norm = 0;
  mutable CouplerTimers timers;
  mutable CouplerCounters counters;
  MomentumExchange exchange;

  // Geometry helpers.
  int face_cells_index(Face f, int i, int j, int k) const;    // index into inlet_frac[f]
  double face_area(int axis) const { return vol / h[axis]; }

  // Steps of advance() (flow_step.cpp).
  void map_particles();
  // Picard stop test after a pass: the velocity moved by at most picard_tol of the largest
  // speed from u_eval, the velocity the pass's beta and mu were evaluated at.
  bool picard_converged(const std::vector<double> (&u_eval)[3]) const;
  void apply_inlet_values();
  void face_averages();    // both of:
  void face_void_fractions();
  void face_viscosity();
  // Exchange coefficients K, Kv and (implicit continuity) the solid-flux cell sums of this
  // pass, in one loop over the particles. new_step: recompute what is fixed over a step
  // (volumes, alpha at the particles, the non-drag force F_nd of the last interval), which
  // later Picard passes of the same step reuse.
  void drag_coefficients(double dt, bool new_step);
  void non_drag_force();    // scratch_fnd = F_nd, the explicit non-drag force (mobile particles only)
  // The faces f0 (lower) and f1 (upper) of the cell idx along axis a and their weights in the
  // cell-centre pressure gradient: 1/2 each, or 1 on the open face beside a prescribed one.
  void cell_gradient_weights(int a, const int idx[3], std::size_t &f0, std::size_t &f1, double &w0,
                             double &w1) const;
  // phf from the cell sums cells[ncomp c + comp] = sum_i w_ic hold_i V_i.
  void held_pressure_faces(const double *cells, int ncomp, int comp);
  void shear_rate_and_viscosity();
  void momentum_predictor(double dt);
  void build_momentum_system(int a, double dt);
  void solve_momentum_component(int a);
  void apply_momentum(int a, const std::vector<double> &x, std::vector<double> &y) const;
  void pressure_correction(double dt);
  // Continuity (solid_flux.cpp): cfg.continuity "implicit" (mixture flux with the predicted
  // solid velocity) or "lagged" (d(alpha)/dt of the last mapping).
  flow::SolidFlux solid;
  bool implicit = true;    // cfg.continuity == "implicit", set once (per face and cell below)
  bool implicit_continuity() const { return implicit; }
  // The flow::kSolidComponents per-particle terms of particle i (volume V) spread to cells;
  // uses beta_eff[i] and drag_offset of this pass.
  void solid_particle_terms(std::size_t i, double V, double dt, double *q) const;
  // Face coefficients g, q, mob of this pass from solid.cq (filled by drag_coefficients).
  void solid_flux_coefficients(double dt);
  double pressure_conductance(int a, std::size_t f) const;
  double continuity_defect(int i, int j, int k, double dt) const;    // 1/s, at the current u, p
  void record_particle_history();               // set_particles: F_other from the last interval
  // F_other/m of particle i from its history: velocity held_v and drag + gradp held_f handed
  // out at the last particle_forces (solid.accel, 3 values).
  void particle_accel(std::size_t i, const double *held_v, const double *held_f, double inv_dt);
  // particle_forces: where to store the drag + gradp handed out (3n), nullptr if not needed.
  double *hold_forces_begin() const;
  void save_solid_history(std::vector<double> &state) const;
  std::size_t load_solid_history(const std::vector<double> &state, std::size_t pos);
  void cell_velocity(std::vector<double> &uc) const;
  void force_fields();
  void drag_exchange(double dt);
  double face_pressure_gradient(int a, std::size_t f, int ia, const std::vector<double> &pp,
                                bool with_bc_values) const;
  void particle_drag(std::vector<double> &fd) const;
  // The cell of face f of layout[a] with the coordinate along a replaced by ia_cell.
  std::size_t face_to_cell(int a, std::size_t f, int ia_cell) const
  {
    return face_column[a][f] + static_cast<std::size_t>(ia_cell) * flow::cell_stride(g, a);
  }
  double divergence(int i, int j, int k) const;    // div(alpha u) of a cell (1/s)
};

// Inline: called per particle in the loop of drag_coefficients (flow_step.cpp), where the
// tests of what is present are loop-invariant.
inline void Coupler::Impl::solid_particle_terms(std::size_t i, double V, double dt, double *q) const
{
  const flow::SolidFlux &s = solid;
  const bool history = s.accel.size() == 3 * static_cast<std::size_t>(np);
  // Immobile particles (no mass given) keep their velocity: E = 1, no response.
  // dt/m once per particle: one division instead of five (they bounded this loop).
  const double dt_m = have_mass ? dt / pm[i] : 0.0;
  double relax = 0, mobility = 0;
  if (have_mass) {
    relax = std::min(1.0, beta_eff[i] * dt_m);    // 1 - E_i (particle_forces.h), to round-off
    // The drag takes up hold_frac of the held pressure-gradient force; the particle moves
    // with the rest, r = beta_eff/beta of it (v(dt) in particle_forces.h).
    if (cfg.force_gradp) mobility = (hold_frac.size() == beta_eff.size() ? 1 - hold_frac[i] : 1.0) * V * dt_m;
  }
  q[0] = V;
  q[1] = V * relax;
  // The held-drag offset (1 - beta_eff/beta) F_nd is part of the drag the particle gets; its
  // start-of-step gradp part is replaced by the implicit one (mob).
  const bool gold = have_mass && gpart_old.size() == 3 * static_cast<std::size_t>(np) && hold_frac.size() == beta_eff.size();
  // The response to u and grad p at the particle, (1 - E) u(x_i) - mob grad p(x_i), is taken at
  // the faces (g u_f - mob grad p_f) so the pressure equation keeps its 5-point form. Its value
  // at the start of the step is added here in particle form and subtracted in face form
  // (solid_flux_coefficients): only the change over the step is in face form, so a bed held at
  // rest is predicted at rest cell by cell, whatever E.
  const bool ustart = up_start.size() == 3 * static_cast<std::size_t>(np);
  for (int k = 0; k < 3; ++k) {
    const double off = have_mass ? drag_offset[3 * i + k] + (gold ? hold_frac[i] * V * gpart_old[3 * i + k] : 0.0) : 0.0;
    double start = 0;
    if (ustart) start += relax * up_start[3 * i + k];
    if (gold) start -= mobility * gpart_old[3 * i + k];
    q[2 + k] = V * ((1 - relax) * pv[3 * i + k] + (history ? dt * s.accel[3 * i + k] : 0.0) -
                    (have_mass ? off * dt_m : 0.0) + start);
  }
  q[5] = V * mobility;
}

}    // namespace cfddem

#endif
