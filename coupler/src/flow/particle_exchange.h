// The particle side of the coupling (coupler/README.md "Drag over the interval",
// "Continuity"): the particles of this process, their mapping to cells (void fraction), the
// drag coefficients and the exchange terms they give the fluid (K, Kv, phi_h in FlowFields),
// the interval-mean drag and the other fluid forces they get back, and the solid flux of the
// implicit continuity (solid_flux.h, its functions in solid_flux.cpp).
//
// Per particle i over the coupling interval dt (particle_forces.h):
//   D_i = beta_eff,i (u(x_i) - v_i) - o_i + hold_i V_i (grad p' - grad p_old),
//   o_i = (1 - beta_eff,i/beta_i) F_nd,i,  hold_i = 1 - beta_eff,i/beta_i,
// F_nd the explicit non-drag force (the DEM's other force of the last interval, buoyancy, the
// viscous force and the pressure-gradient force at the start of the step). The fluid takes
// exactly -D: K = sum w beta_eff / V on its diagonal, the rest in Kv and phi_h, spread with the
// transpose of the interpolations the particles see (third law to round-off).
#ifndef CFDDEM_FLOW_PARTICLE_EXCHANGE_H
#define CFDDEM_FLOW_PARTICLE_EXCHANGE_H

#include "cfddem/coupler.h"
#include "cfddem/drag.h"
#include "cfddem/rheology.h"
#include "cfddem/void_fraction.h"
#include "flow/boundary_conditions.h"
#include "flow/fields.h"
#include "flow/solid_flux.h"
#include "flow/viscous_stress.h"

#include <algorithm>
#include <vector>

namespace cfddem {
namespace flow {

struct ParticleExchange {
  // Everything but the particle state is kept by reference (the Coupler's; must outlive this).
  ParticleExchange(const CouplerConfig &cfg, const MacGrid &grid, const BoundaryConditions &bcs,
                   const ViscousStencil &viscous, FlowFields &fl, const DragModel &drag, const Rheology &rheology,
                   const VoidFractionModel &vfmodel, CouplerCounters &counters);

  const CouplerConfig &cfg;
  const MacGrid &grid;
  const BoundaryConditions &bcs;
  const ViscousStencil &viscous;
  FlowFields &fl;
  const DragModel *drag;
  const Rheology *rheology;
  const VoidFractionModel *vfmodel;
  CouplerCounters &counters;
  bool implicit;    // cfg.continuity == "implicit"
  bool implicit_continuity() const { return implicit; }

  // Sums over processes (Coupler::set_reduction); nullptr: one process (or a divided grid,
  // whose sums go over its communicator: MacGrid::sum).
  Reduction *reduction = nullptr;
  bool shared() const { return reduction || grid.divided(); }
  void reduce(double *values, std::size_t n) const
  {
    if (grid.divided())
      grid.sum(values, static_cast<int>(n));
    else if (reduction)
      reduction->sum(values, n);
  }
  // A cell field of the own particles' contributions (ncomp per cell) summed over the
  // processes: by the Reduction over the whole grid, or on a divided grid the halo deposits
  // added into their owners' cells and the sums refilled into the halo.
  void reduce_cells(double *values, int ncomp) const;
  // smooth_field over cfg.smooth_length, the halo refilled after each sweep on a divided grid.
  void smooth(std::vector<double> &field) const;

  // Coupler::set_particles: checks (ConfigError naming the particle) and keeps the arrays.
  void set_particles(int n, const double *x, const double *v, const double *radius, const double *mass,
                     bool positions_changed, const double *other_force);
  // Before a step: what every process must agree on (remap, particle count, those outside).
  void agree_on_step();

  // Particles (this process's own when a Reduction divides them among processes).
  int np = 0;
  long np_total = 0;         // over all processes, at the last advance()
  long outside_local = 0;    // centres outside the grid box at the last set_particles
  long outside = 0;          // ... over all processes (advance())
  // set_particle_history has been called: the DEM code keeps the per-particle history.
  bool external_history = false;
  std::vector<double> px, pv, pr, pm;
  bool have_mass = false;
  bool need_map = true;
  bool mapped_once = false;     // alpha holds a mapped field (false: the first map has no history)
  long clips = 0;               // cells clipped at alpha_min by the last mapping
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
  // The same held pressure-gradient force seen from the fluid is fl.phf: per face, the
  // solid-volume coefficient phi_h with which the fluid momentum carries it,
  // -(alpha + phi_h) grad p, spread with the transpose of the cell-centre gradient
  // interpolation (force_fields), so fluid and particles exchange exactly opposite momentum.
  // Empty when the step holds no pressure-gradient force (gradp off, frozen, no drag).
  // Only the change of the gradient over the step is implicit: the gradient of the pressure at
  // the start of the step, g_old (faces: gface_old, cells: gradp_cell until force_fields
  // renews it, particles: gpart_old), is part of the explicit non-drag force, so a bed held by
  // contacts keeps its frozen-bed pressure exactly (the held gradp then cancels particle by
  // particle, before any spreading).
  // gface_now: the face gradients of the current p (force_fields), gface_old those of the
  // start of the step.
  std::vector<double> gface_old[3], gface_now[3], gpart_old;
  // The face velocities at the start of the step (before this step's inlet values: the ones
  // ucell holds) and u at the particles from them: the start state of the deferred
  // corrections that put the drag (drag_coefficients) and the solid response of the implicit
  // continuity (solid_flux.cpp) in particle form at steady state.
  std::vector<double> u_start[3], up_start;
  std::vector<double> scratch_dc, scratch_fdc;
  void start_gradient();    // gface_old from the last step's gface_now (computed before the first)
  // grad p at every face (boundary values included) and its cell-centre values: per axis the
  // faces weighted by cell_gradient_weights (3 per cell, zero for axes beyond dims).
  void face_gradients(const std::vector<double> &pp, std::vector<double> (&gface)[3]) const;
  void cell_gradient(const std::vector<double> (&gface)[3], std::vector<double> &gcell) const;
  std::vector<double> gradp_cell, divtau_cell;    // 3 * cells, for particle forces
  std::vector<double> kcell;    // 4 * cells: K and K v (x, y, z) per cell volume
  // Per-particle scratch, kept to avoid large allocations (page faults) every step.
  mutable std::vector<double> scratch_up, scratch_f;
  bool drag_current = false;    // scratch_f holds the drag of the last advance() (drag_exchange)
  std::vector<double> scratch_vp, scratch_fnd, scratch_dtp, scratch_cells;
  mutable std::vector<double> scratch_gpp;    // grad p at the particles (particle_drag)
  std::vector<double> scratch_diam, scratch_slip, scratch_ap, scratch_beta;    // drag_coefficients
  MomentumExchange exchange;    // of the last step

  // Steps of advance().
  void map_particles();    // weights and void fraction (only when positions changed)
  // Exchange coefficients K, Kv and (implicit continuity) the solid-flux cell sums of this
  // pass, in one loop over the particles. new_step: recompute what is fixed over a step
  // (volumes, alpha at the particles, the non-drag force F_nd of the last interval), which
  // later Picard passes of the same step reuse.
  void drag_coefficients(double dt, bool new_step);
  void non_drag_force();    // scratch_fnd = F_nd, the explicit non-drag force (mobile particles only)
  // fl.phf from the cell sums cells[ncomp c + comp] = sum_i w_ic hold_i V_i.
  void held_pressure_faces(const double *cells, int ncomp, int comp);
  // gradp and div(tau) at the cells from the current fields (the forces on the particles).
  void force_fields();
  // The drag of every particle after the step and the momentum both sides exchanged.
  void drag_exchange(double dt);
  void particle_drag(std::vector<double> &fd) const;

  // Coupler's per-particle results (the own particles).
  void forces(double *f) const;
  void drag_coefficients_out(double *beta) const;
  void effective_drag_coefficients_out(double *beta_eff_out) const;

  // Continuity (solid_flux.cpp): cfg.continuity "implicit" (mixture flux with the predicted
  // solid velocity) or "lagged" (d(alpha)/dt of the last mapping).
  SolidFlux solid;
  // What the solid-flux kernel (solid_particle_terms, solid_flux.h) reads of this pass's
  // particles: beta_eff, drag_offset, hold_frac and the start-of-step values.
  SolidTermSources solid_term_sources(double dt) const;
  // Face coefficients g, q, mob of this pass from solid.cq (filled by drag_coefficients).
  void solid_flux_coefficients(double dt);
  void record_particle_history();               // set_particles: F_other from the last interval
  // F_other/m of particle i from its history: velocity held_v and drag + gradp held_f handed
  // out at the last particle_forces (solid.accel, 3 values).
  void particle_accel(std::size_t i, const double *held_v, const double *held_f, double inv_dt);
  // particle_forces: where to store the drag + gradp handed out (3n), nullptr if not needed.
  double *hold_forces_begin() const;
  void save_solid_history(std::vector<double> &state) const;
  std::size_t load_solid_history(const std::vector<double> &state, std::size_t pos);
  void particle_history(double *h) const;
  void set_particle_history(const double *h);
};

}    // namespace flow
}    // namespace cfddem

#endif
