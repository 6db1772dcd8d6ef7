// One fluid step of cfddem::Coupler on the MAC grid (coupler/README.md, "Numerics"):
//   1. void fraction from the particles (skipped when positions did not change)
//   2. viscosity from the lagged shear rate (non-Newtonian only)
//   3. exchange coefficients K = sum_i w_ic beta_eff,i / V_cell, spread to faces, the
//      explicit held-drag source sum_i w_ic (1 - beta_eff,i/beta_i) F_nd,i / V_cell (in Kv) and
//      the held share phi_h of the pressure-gradient force, so the fluid takes exactly minus
//      the interval-mean drag D_i (particle_forces.h)
//   4. momentum predictor, implicit in drag and in the Laplacian part of the viscous stress,
//      with the old pressure gradient and the transposed part at the lagged velocity
//      (viscous_stress.h):
//        (rho alpha/dt + K) u* - alpha div(mu grad u*)
//            = rho alpha_old u/dt + Kv - alpha grad p + alpha div(mu (grad u_lag)^T)
//   5. pressure increment: -div(alpha^2/A grad dp) = -(div(alpha u*) + d(alpha)/dt) ("lagged"),
//      or the mixture form div(alpha u + phi v_s) = 0 with the predicted solid velocity
//      ("implicit", default; solid_flux.h)
//   6. correction u = u* - ((alpha + phi_h)/A) grad dp, p += dp: discrete continuity to solver
//      tolerance.
// Steps 2-6 run picard_passes times for a nonlinear drag or rheology, each pass from the old
// state with beta and mu taken at the previous pass's velocity.
#include "flow/coupler_impl.h"

#include "cfddem/particle_forces.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cfddem {

namespace {

using BC = BoundaryCondition;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Face values along axis a of a cell field (component comp of ncomp per cell): the mean of
// the two adjacent cells, the adjacent cell's value on boundary faces.
void cells_to_faces(const Grid &g, const flow::FaceLayout &L, int a, const double *cells, int ncomp,
                    int comp, std::vector<double> &faces)
{
  const std::size_t cs = flow::cell_stride(g, a);
  for_each_face(L, [&](int i, int j, int k, std::size_t f) {
    const int idx[3] = {i, j, k};
    const int ia = idx[a];
    int c[3] = {i, j, k};
    c[a] = ia == g.n[a] ? ia - 1 : ia;
    const std::size_t cr = g.index(c[0], c[1], c[2]);
    if (ia == 0 || ia == g.n[a])
      faces[f] = cells[ncomp * cr + comp];
    else
      faces[f] = 0.5 * (cells[ncomp * (cr - cs) + comp] + cells[ncomp * cr + comp]);
  });
}

Face lo_face(int axis) { return static_cast<Face>(2 * axis); }
Face hi_face(int axis) { return static_cast<Face>(2 * axis + 1); }

}    // namespace

void Coupler::advance(double dt)
{
  Impl &m = *impl_;
  CFDDEM_CHECK(std::isfinite(dt) && dt > 0, ConfigError, "coupler: time step must be > 0 s, got " << dt);
  auto t0 = Clock::now();
  if (m.reduction) {
    // What every process must agree on before the step: whether any particle moved (all remap
    // together), the particle count and those outside the grid.
    double shared[3] = {m.need_map ? 1.0 : 0.0, static_cast<double>(m.np), static_cast<double>(m.outside_local)};
    m.reduction->sum(shared, 3);
    m.need_map = shared[0] > 0;
    m.np_total = static_cast<long>(shared[1]);
    m.outside = static_cast<long>(shared[2]);
  } else {
    m.np_total = m.np;
  }
  m.map_particles();
  m.timers.mapping += seconds_since(t0);

  const int passes = nonlinear() ? m.cfg.picard_passes : 1;
  std::vector<double> u_old[3], p_old;
  if (passes > 1) {
    for (int a = 0; a < m.dims; ++a) u_old[a] = m.u[a];
    p_old = m.p;
  }
  m.face_void_fractions();    // alpha is fixed over the step; mu changes per pass
  m.start_gradient();
  m.save_inlet_velocities();
  if (m.cfg.force_drag)
    for (int a = 0; a < m.dims; ++a) m.u_start[a] = m.u[a];    // the velocity ucell holds
  int pass = 0;
  for (; pass < passes; ++pass) {
    // mu from the velocity of the previous pass (the old one in pass 0); drag_coefficients
    // takes the slip from ucell, likewise. Later passes then restart from the old state.
    t0 = Clock::now();
    m.shear_rate_and_viscosity();
    if (pass > 0) {
      for (int a = 0; a < m.dims; ++a) {
        m.momentum_guess[a] = m.u[a];
        m.u[a] = u_old[a];
      }
      m.p = p_old;
    }
    m.face_viscosity();
    m.apply_inlet_values();
    m.drag_coefficients(dt, pass == 0);
    m.momentum_predictor(dt);
    m.timers.momentum += seconds_since(t0);

    t0 = Clock::now();
    m.pressure_correction(dt);
    m.cell_velocity(m.ucell);
    m.timers.pressure += seconds_since(t0);
    // Converged when this pass moved the velocity little from the one beta and mu were
    // evaluated at (the old velocity in pass 0, the previous pass's later).
    if (pass + 1 < passes) {
      bool converged = m.picard_converged(pass == 0 ? u_old : m.momentum_guess);
      if (m.reduction) {
        // The same on every process (the fields are), made certain: the passes decide how
        // many reductions follow.
        double open = converged ? 0.0 : 1.0;
        m.reduction->sum(&open, 1);
        converged = open == 0;
      }
      if (converged) {
        ++pass;
        break;
      }
    }
  }
  m.inlet_face_pressures(dt);
  m.counters.last_picard_passes = pass;
  m.counters.picard_passes += m.counters.last_picard_passes;

  for (auto &guess : m.momentum_guess) guess.clear();

  t0 = Clock::now();
  m.force_fields();    // the drag's held share of gradp uses the new gradient
  m.drag_exchange(dt);
  m.timers.forces += seconds_since(t0);

  for (double v : m.p)
    CFDDEM_CHECK(std::isfinite(v), SolverError, "coupler: non-finite pressure after step at t = " << m.t << " s");
  for (int a = 0; a < m.dims; ++a)
    for (double v : m.u[a])
      CFDDEM_CHECK(std::isfinite(v), SolverError, "coupler: non-finite velocity after step at t = " << m.t << " s");
  m.t += dt;
  ++m.counters.steps;
}

bool Coupler::Impl::picard_converged(const std::vector<double> (&u_eval)[3]) const
{
  if (cfg.picard_tol <= 0) return false;
  double change = 0, speed = 0;
  for (int a = 0; a < dims; ++a) {
    const std::vector<double> &un = u[a], &ue = u_eval[a];
    for (std::size_t f = 0; f < un.size(); ++f) {
      change = std::max(change, std::abs(un[f] - ue[f]));
      speed = std::max(speed, std::abs(un[f]));
    }
  }
  return change <= cfg.picard_tol * speed;
}

void Coupler::Impl::map_particles()
{
  if (!need_map) {
    alpha_prev = alpha;
    ++counters.remaps_skipped;
    return;
  }
  // compute_void_fraction (void_fraction.h) in its parts: the solid volume of the own
  // particles is summed over the processes before smoothing and clipping.
  vfmodel->map(g, np, px.data(), pr.data(), w);
  std::vector<double> solid, mapped;
  solid_fraction(g, w, pr.data(), solid);
  reduce(solid.data(), solid.size());
  smooth_field(g, cfg.smooth_length, solid);
  const VoidFractionResult r = void_fraction_from_solid(g, solid, cfg.alpha_min, mapped);
  clips = r.clipped;
  // The first mapping has no history: the bed is there from the start, d(alpha)/dt = 0.
  alpha_prev = mapped_once ? alpha : mapped;
  alpha = mapped;
  mapped_once = true;
  need_map = false;
  ++counters.remaps;
}

void Coupler::Impl::face_averages()
{
  face_void_fractions();
  face_viscosity();
}

void Coupler::Impl::face_void_fractions()
{
  for (int a = 0; a < dims; ++a) {
    cells_to_faces(g, layout[a], a, alpha.data(), 1, 0, af[a]);
    cells_to_faces(g, layout[a], a, alpha_prev.data(), 1, 0, afold[a]);
  }
}

void Coupler::Impl::face_viscosity()
{
  for (int a = 0; a < dims; ++a) cells_to_faces(g, layout[a], a, mu.data(), 1, 0, muf[a]);
}

void Coupler::Impl::apply_inlet_values()
{
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const BC &bc = cfg.bc[fi];
    const Face face = static_cast<Face>(fi);
    const int a = face_axis(face);
    if (bc.type != BC::InletVelocity || a >= dims) continue;
    const int ia = face_is_high(face) ? g.n[a] : 0;
    const double sign = face_is_high(face) ? -1.0 : 1.0;    // into the domain
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      if (idx[a] != ia) return;
      // Superficial inflow U on the covered part of the face: alpha_f u_f = U * fraction.
      u[a][f] = sign * bc.value * inlet_frac[fi][face_cells_index(face, i, j, k)] / af[a][f];
    });
  }
}

void Coupler::Impl::save_inlet_velocities()
{
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face face = static_cast<Face>(fi);
    const int a = face_axis(face);
    inlet_u_old[fi].clear();
    if (cfg.bc[fi].type != BC::InletVelocity || a >= dims) continue;
    const int ia = face_is_high(face) ? g.n[a] : 0;
    inlet_u_old[fi].assign(inlet_frac[fi].size(), 0.0);
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      if (idx[a] == ia) inlet_u_old[fi][face_cells_index(face, i, j, k)] = u[a][f];
    });
  }
}

void Coupler::Impl::inlet_face_pressures(double dt)
{
  // The momentum balance of a prescribed inlet face, solved for its pressure gradient:
  //   alpha_f grad p_f = rho (alpha_old u_old - alpha u)/dt + Kv_f - K_f u_f (- gap friction),
  // the same terms as an open face's row (viscous stress at the face left out: it is small
  // beside the drag in a bed, and the inflow is uniform across the patch). The face pressure
  // is then the adjacent cell's plus half a cell of that gradient.
  for (int fi = 0; fi < kNumFaces; ++fi) {
    const Face face = static_cast<Face>(fi);
    const int a = face_axis(face);
    inlet_face_p[fi].clear();
    if (cfg.bc[fi].type != BC::InletVelocity || a >= dims) continue;
    const bool high = face_is_high(face);
    const int ia = high ? g.n[a] : 0;
    inlet_face_p[fi].assign(inlet_frac[fi].size(), 0.0);
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      if (idx[a] != ia) return;
      const int q = face_cells_index(face, i, j, k);
      // A: the face's row diagonal of the last pass (inertia, drag, gap friction).
      const double gp =
          (cfg.density * afold[a][f] * inlet_u_old[fi][q] / dt + Kv[a][f] - A[a][f] * u[a][f]) / af[a][f];
      const double pc = p[face_to_cell(a, f, high ? ia - 1 : 0)];
      inlet_face_p[fi][q] = high ? pc + 0.5 * h[a] * gp : pc - 0.5 * h[a] * gp;
    });
  }
}

void Coupler::Impl::drag_coefficients(double dt, bool new_step)
{
  const std::size_t nc = g.cells(), n = static_cast<std::size_t>(np);
  // np_total: every process takes the same branches (its own particles may be none).
  const bool drag_on = cfg.force_drag && np_total > 0;
  const bool solid_terms = implicit_continuity() && np_total > 0;
  // Mobile particles under gradp: the drag takes up (1 - beta_eff/beta) of the pressure-gradient
  // force at the new pressure, implicitly (phf).
  const bool hold_gradp = drag_on && have_mass && cfg.force_gradp;
  beta_eff.resize(n);
  drag_offset.resize(3 * n);
  hold_frac.assign(n, 0.0);
  if (!hold_gradp)
    for (auto &v : phf) v.clear();
  if (!drag_on && new_step) {    // zero for the whole step (later passes leave them)
    std::fill(beta_eff.begin(), beta_eff.end(), 0.0);
    std::fill(drag_offset.begin(), drag_offset.end(), 0.0);
    kcell.assign(4 * nc, 0.0);
    for (int a = 0; a < dims; ++a) {
      std::fill(K[a].begin(), K[a].end(), 0.0);
      std::fill(Kv[a].begin(), Kv[a].end(), 0.0);
    }
  }
  if (!drag_on && !solid_terms) return;
  if (new_step || scratch_vp.size() != n) {
    // Fixed over the step: particle volumes and diameters, the void fraction at the particles,
    // the non-drag force of the last interval.
    scratch_vp.resize(n);
    scratch_diam.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      scratch_vp[i] = sphere_volume(pr[i]);
      scratch_diam[i] = 2 * pr[i];
    }
    if (drag_on) {
      scratch_ap.resize(n);
      interpolate_to_particles(w, alpha.data(), 1, scratch_ap.data());
      non_drag_force();
    }
  }
  // Drag in three passes over the particles: (1) the slip at each particle,
  // (2) beta of all of them (DragModel::beta_many, a vectorisable loop for the power laws)
  // and beta_eff, (3) one pass over the particles and their cell weights for everything spread
  // to cells: the exchange terms (beta_eff, beta_eff v + offset) and, for the implicit
  // continuity, the solid-flux terms that depend on them (solid_flux.cpp).
  // The drag of the start-of-step velocity in particle form, sum w beta_eff u(x_i) (3
  // components), for the deferred correction of the face-form drag K u_f.
  const int ndrag = drag_on ? (hold_gradp ? 5 : 4) + 3 : 0;
  const int idc = hold_gradp ? 5 : 4;
  const int ncomp = ndrag + (solid_terms ? flow::kSolidComponents : 0);
  constexpr int kMaxComp = 8 + flow::kSolidComponents;
  const std::size_t *woff = w.offset.data(), *wcell = w.cell.data();
  const double *wt = w.weight.data();
  if (drag_on) {
    scratch_slip.resize(n);
    scratch_beta.resize(n);
    std::vector<double> &up = scratch_up;    // u at the particles, from this pass's ucell
    up.resize(3 * n);
    interpolate_to_particles(w, ucell.data(), 3, up.data());
    if (new_step) up_start = up;    // ucell of pass 0 is the start-of-step velocity
    for (std::size_t i = 0; i < n; ++i) {
      double s2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double d = up[3 * i + k] - pv[3 * i + k];
        s2 += d * d;
      }
      scratch_slip[i] = std::sqrt(s2);
    }
    drag->beta_many(n, scratch_slip.data(), scratch_ap.data(), scratch_diam.data(), cfg.density, *rheology,
                    scratch_beta.data());
    const double *beta = scratch_beta.data();
    double *be = beta_eff.data();
    if (have_mass) {
      effective_drag_coefficients(n, beta, pm.data(), dt, be);
      // held_drag_offset and hold_frac from one held_fraction per particle (one division).
      const double *fnd = scratch_fnd.data();
      double *off = drag_offset.data(), *hf = hold_frac.data();
      for (std::size_t i = 0; i < n; ++i) {
        const double hold = held_fraction(beta[i], be[i]);
        for (int k = 0; k < 3; ++k) off[3 * i + k] = hold * fnd[3 * i + k];
        if (hold_gradp) hf[i] = hold;
      }
    } else {
      std::copy(beta, beta + n, be);
      std::fill(drag_offset.begin(), drag_offset.end(), 0.0);
    }
  }
  scratch_cells.assign(ncomp * nc, 0.0);
  double *xc = scratch_cells.data();
  const double *vp = scratch_vp.data();
  for (std::size_t i = 0; i < n; ++i) {
    double qi[kMaxComp];
    double *qs = qi;
    if (drag_on) {
      // The fluid takes -D = -beta_eff (u - v) + offset - hold V grad p = -(K u - Kv) - phi_h grad p:
      // K implicit, the offset an explicit part of Kv, phi_h with the new pressure.
      const double *off = &drag_offset[3 * i];
      qi[0] = beta_eff[i];
      for (int k = 0; k < 3; ++k) qi[1 + k] = beta_eff[i] * pv[3 * i + k] + off[k];
      if (hold_gradp) qi[4] = hold_frac[i] * vp[i];
      for (int k = 0; k < 3; ++k) qi[idc + k] = beta_eff[i] * up_start[3 * i + k];
      qs += ndrag;
    }
    if (solid_terms) solid_particle_terms(i, vp[i], dt, qs);
    for (std::size_t e = woff[i]; e < woff[i + 1]; ++e) {
      const double we = wt[e];
      double *dst = xc + ncomp * wcell[e];
      for (int k = 0; k < ncomp; ++k) dst[k] += we * qi[k];
    }
  }
  reduce(xc, ncomp * nc);    // the cell sums of every process's particles
  if (drag_on) {
    counters.drag_evaluations += np;
    kcell.resize(4 * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int k = 0; k < 4; ++k) kcell[4 * c + k] = xc[ncomp * c + k] / vol;
    if (hold_gradp) held_pressure_faces(xc, ncomp, 4);
    // Faces: half of each adjacent cell (a boundary face owns half a cell, see
    // face_volume_fraction), the same weights as the cell-centre interpolation of u, so fluid
    // and particles exchange exactly opposite momentum.
    for (int a = 0; a < dims; ++a) {
      cells_to_faces(g, layout[a], a, kcell.data(), 4, 0, K[a]);
      cells_to_faces(g, layout[a], a, kcell.data(), 4, 1 + a, Kv[a]);
    }
    // Deferred correction: the implicit drag acts on face velocities (K u_f, so the pressure
    // equation keeps its 5-point form), the particles feel beta_eff u(x_i) interpolated from
    // cells. Kv takes the difference of the two at the start-of-step velocity,
    //   Kv += K u_start,f - faces(sum w beta_eff u_start(x_i)),
    // so only the change of u over the step is in face form: at steady state the fluid takes
    // exactly the particles' drag cell by cell, whatever the coupling interval (the split
    // between implicit and held drag moves with beta_eff/beta). The correction sums to zero.
    std::vector<double> &dc = scratch_dc;
    dc.resize(3 * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int k = 0; k < 3; ++k) dc[3 * c + k] = xc[ncomp * c + idc + k] / vol;
    std::vector<double> &fdc = scratch_fdc;
    for (int a = 0; a < dims; ++a) {
      fdc.resize(layout[a].size());
      cells_to_faces(g, layout[a], a, dc.data(), 3, a, fdc);
      for (std::size_t f = 0; f < fdc.size(); ++f) Kv[a][f] += K[a][f] * u_start[a][f] - fdc[f];
    }
  }
  if (solid_terms) {
    const int first = ndrag;
    std::vector<double> &cq = solid.cq;
    cq.resize(flow::kSolidComponents * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int k = 0; k < flow::kSolidComponents; ++k)
        cq[flow::kSolidComponents * c + k] = xc[ncomp * c + first + k];
  }
}

void Coupler::Impl::non_drag_force()
{
  // The explicit part of the non-drag force on each particle over the coming interval (only
  // mobile particles use it): the DEM's other force measured over the last interval (contacts,
  // walls, gravity), the viscous force of the last state and buoyancy. The pressure-gradient
  // force is the implicit part (hold_frac, phf): taken at the new pressure, it makes the
  // interval-mean drag exact for a free grain under gradp at any coupling interval, and it
  // stays stable for mobile beds where the lagged gradient put into the drag source was not
  // (a rattling bed grew 2.4-fold in 20 steps, coupler_test_flow_mobile_bed).
  if (!have_mass) return;
  const std::size_t n = static_cast<std::size_t>(np);
  std::vector<double> &fnd = scratch_fnd;
  if (pother.size() == 3 * n)
    fnd = pother;
  else
    fnd.assign(3 * n, 0.0);
  const bool vs = cfg.force_viscous && !divtau_cell.empty();
  const bool gp = !gface_old[0].empty();
  if (gp) {
    // The pressure-gradient force at the start of the step, -V g_old (gradp_cell still holds
    // the last step's cell gradient here).
    gpart_old.resize(3 * n);
    interpolate_to_particles(w, gradp_cell.data(), 3, gpart_old.data());
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) fnd[3 * i + k] -= scratch_vp[i] * gpart_old[3 * i + k];
  } else {
    gpart_old.clear();
  }
  if (!vs && !cfg.force_buoyancy) return;
  std::vector<double> &dtp = scratch_dtp;
  if (vs) {
    dtp.resize(3 * n);
    interpolate_to_particles(w, divtau_cell.data(), 3, dtp.data());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double V = scratch_vp[i];
    double fv[3] = {0, 0, 0}, fb[3] = {0, 0, 0};
    if (vs) viscous_force(V, &dtp[3 * i], fv);
    if (cfg.force_buoyancy) buoyancy_force(cfg.density, V, cfg.gravity.data(), fb);
    for (int k = 0; k < 3; ++k) fnd[3 * i + k] += fv[k] + fb[k];
  }
}

void Coupler::Impl::start_gradient()
{
  const bool hold = cfg.force_gradp && cfg.force_drag && have_mass && np_total > 0;
  if (!hold) {
    for (auto &v : gface_old) v.clear();
    return;
  }
  // The gradients force_fields left at the end of the last step (the ones the particles felt);
  // computed here only before the first step.
  if (gface_now[0].empty() || gradp_cell.empty()) {
    face_gradients(p, gface_now);
    cell_gradient(gface_now, gradp_cell);
  }
  for (int a = 0; a < 3; ++a) std::swap(gface_old[a], gface_now[a]);
}

void Coupler::Impl::face_gradients(const std::vector<double> &pp, std::vector<double> (&gface)[3]) const
{
  for (int a = 0; a < dims; ++a) {
    gface[a].resize(layout[a].size());
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      gface[a][f] = face_pressure_gradient(a, f, idx[a], pp, true);
    });
  }
}

void Coupler::Impl::cell_gradient(const std::vector<double> (&gface)[3], std::vector<double> &gcell) const
{
  gcell.assign(3 * g.cells(), 0.0);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        const int idx[3] = {i, j, k};
        for (int a = 0; a < dims; ++a) {
          std::size_t f0, f1;
          double w0, w1;
          cell_gradient_weights(a, idx, f0, f1, w0, w1);
          gcell[3 * c + a] = w0 * gface[a][f0] + w1 * gface[a][f1];
        }
      }
}

void Coupler::Impl::cell_gradient_weights(int a, const int idx[3], std::size_t &f0, std::size_t &f1, double &w0,
                                          double &w1) const
{
  f0 = layout[a].index(idx[0], idx[1], idx[2]);
  f1 = f0 + layout[a].stride(a);
  const bool lo_wall = idx[a] == 0 && fixed[a][f0];
  const bool hi_wall = idx[a] + 1 == g.n[a] && fixed[a][f1];
  const int count = (lo_wall ? 0 : 1) + (hi_wall ? 0 : 1);
  w0 = lo_wall || count == 0 ? 0.0 : 1.0 / count;
  w1 = hi_wall || count == 0 ? 0.0 : 1.0 / count;
}

void Coupler::Impl::held_pressure_faces(const double *cells, int ncomp, int comp)
{
  // phi_h per face: the transpose of the cell-centre gradient rule, so that
  // sum_f s_f phi_h,f grad p_f V_cell = sum_i hold_i V_i grad p(x_i) exactly.
  for (int a = 0; a < dims; ++a) {
    std::vector<double> &ph = phf[a];
    ph.assign(layout[a].size(), 0.0);
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const int idx[3] = {i, j, k};
          const double pc = cells[ncomp * g.index(i, j, k) + comp] / vol;
          std::size_t f0, f1;
          double w0, w1;
          cell_gradient_weights(a, idx, f0, f1, w0, w1);
          ph[f0] += w0 * pc;
          ph[f1] += w1 * pc;
        }
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      ph[f] /= flow::face_volume_fraction(idx[a], g.n[a]);
    });
  }
}

void Coupler::Impl::shear_rate_and_viscosity()
{
  if (rheology->newtonian()) return;
  const double gap_factor = flow::hele_shaw_shear_factor(rheology->index());
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const int c[3] = {i, j, k};
        const std::size_t cell = g.index(i, j, k);
        double two_dd = 0;
        for (int a = 0; a < dims; ++a) {
          const double d = (u[a][layout[a].index(c[0] + (a == 0), c[1] + (a == 1), c[2] + (a == 2))] -
                            u[a][layout[a].index(c[0], c[1], c[2])]) /
                           h[a];
          two_dd += 2 * d * d;
        }
        // A cell whose edges are all inside the box: the edge differences without the wall
        // ghosts of edge_derivative (the same values).
        bool interior = true;
        for (int a = 0; a < dims; ++a) interior = interior && c[a] > 0 && c[a] + 2 <= g.n[a];
        for (int a = 0; a < dims; ++a)
          for (int b = a + 1; b < dims; ++b) {
            // Mean of D_ab^2 over the four cell edges parallel to the third axis.
            double s2 = 0;
            for (int ea = 0; ea < 2; ++ea)
              for (int eb = 0; eb < 2; ++eb) {
                int fa[3] = {c[0], c[1], c[2]};
                fa[a] += ea;
                fa[b] += eb;
                double dab;
                if (interior) {
                  const std::size_t fa_a = layout[a].index(fa[0], fa[1], fa[2]);
                  const std::size_t fa_b = layout[b].index(fa[0], fa[1], fa[2]);
                  dab = 0.5 * ((u[a][fa_a] - u[a][fa_a - layout[a].stride(b)]) / h[b] +
                               (u[b][fa_b] - u[b][fa_b - layout[b].stride(a)]) / h[a]);
                } else {
                  dab = 0.5 * (viscous.edge_derivative(u[a], a, b, fa) + viscous.edge_derivative(u[b], b, a, fa));
                }
                s2 += 0.25 * dab * dab;
              }
            two_dd += 4 * s2;
          }
        if (cfg.hele_shaw) {
          // Shear across the gap, added to the in-plane strain rate (flow_kernels.h).
          double s2 = 0;
          for (int a = 0; a < 2; ++a) s2 += ucell[3 * cell + a] * ucell[3 * cell + a];
          const double gg = gap_factor * std::sqrt(s2) / cfg.gap;
          two_dd += gg * gg;
        }
        gamma[cell] = std::sqrt(two_dd);
        mu[cell] = rheology->viscosity(gamma[cell]);
      }
  counters.shear_rate_evaluations += static_cast<long>(g.cells());
}

double Coupler::Impl::face_pressure_gradient(int a, std::size_t f, int ia, const std::vector<double> &pp,
                                             bool with_bc_values) const
{
  const int na = g.n[a];
  const std::size_t cs = flow::cell_stride(g, a);
  if (ia > 0 && ia < na) {
    const std::size_t cr = face_to_cell(a, f, ia);
    return (pp[cr] - pp[cr - cs]) / h[a];
  }
  const Face face = ia == 0 ? lo_face(a) : hi_face(a);
  const BC &bc = cfg.bc[static_cast<int>(face)];
  if (bc.type != BC::Outlet && bc.type != BC::InletPressure) return 0.0;
  const double pb = (with_bc_values && bc.type == BC::InletPressure) ? bc.value : 0.0;
  const std::size_t c = face_to_cell(a, f, ia == 0 ? 0 : na - 1);
  return ia == 0 ? (pp[c] - pb) / (0.5 * h[a]) : (pb - pp[c]) / (0.5 * h[a]);
}

void Coupler::Impl::build_momentum_system(int a, double dt)
{
  const flow::FaceLayout &L = layout[a];
  const std::size_t nf = L.size();
  diag.assign(nf, 0.0);
  rhs.assign(nf, 0.0);
  for (int b = 0; b < 3; ++b) coef[b].assign(nf, 0.0);
  const int na = g.n[a];
  for_each_face(L, [&](int i, int j, int k, std::size_t f) {
    // A prescribed face keeps its couplings (its value enters the neighbours' rows) but has
    // no equation of its own.
    if (fixed[a][f]) return;
    const int idx[3] = {i, j, k};
    const double s = flow::face_volume_fraction(idx[a], na);
    diag[f] += s * A[a][f] / af[a][f];
    const double gp = face_pressure_gradient(a, f, idx[a], p, true);
    // alpha div(tau) divided by alpha: the lagged transposed part enters as it is.
    rhs[f] = s * ((cfg.density * afold[a][f] * u[a][f] / dt + Kv[a][f] - af[a][f] * gp) / af[a][f] +
                  viscous_transposed[a][f]);
  });
  // The Laplacian part of -s div(tau): implicit, symmetric (viscous_stress.h).
  viscous.add_laplacian(a, mu.data(), muf[a], fixed[a], diag, coef);
  // Fixed rows are identity (apply_momentum zeroes them).
  for (std::size_t f = 0; f < nf; ++f)
    if (fixed[a][f]) diag[f] = 1.0;
}

void Coupler::Impl::apply_momentum(int a, const std::vector<double> &x, std::vector<double> &y) const
{
  viscous.apply(a, diag, coef, fixed[a], x, y);
}

void Coupler::Impl::momentum_predictor(double dt)
{
  // The transposed part of the viscous stress, div(mu (grad u)^T), lagged: at the velocity this
  // pass's mu was evaluated at (the old velocity in the first pass, the previous pass's in
  // later ones), for every component before any is solved.
  const bool later_pass = momentum_guess[0].size() == u[0].size();
  const std::vector<double>(&u_lag)[3] = later_pass ? momentum_guess : u;
  for (int a = 0; a < dims; ++a) {
    viscous_transposed[a].assign(layout[a].size(), 0.0);
    viscous.add_transposed(a, mu.data(), muf[a], u_lag, fixed[a], viscous_transposed[a]);
  }
  for (int a = 0; a < dims; ++a) {
    for_each_face(layout[a], [&](int, int, int, std::size_t f) {
      double Af = cfg.density * af[a][f] / dt + K[a][f];
      if (cfg.hele_shaw) Af += af[a][f] * 12 * muf[a][f] / (cfg.gap * cfg.gap);
      A[a][f] = Af;
    });
    build_momentum_system(a, dt);
    solve_momentum_component(a);
  }
}

void Coupler::Impl::solve_momentum_component(int a)
{
  const std::size_t nf = layout[a].size();
  std::vector<double> &x = u[a];
  // Known part: the prescribed faces; b' = rhs - A x_fixed on the unknown rows.
  std::vector<double> xfix(nf, 0.0);
  for (std::size_t f = 0; f < nf; ++f)
    if (fixed[a][f]) xfix[f] = x[f];
  apply_momentum(a, xfix, cg_q);
  double bnorm = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    rhs[f] = fixed[a][f] ? 0.0 : rhs[f] - cg_q[f];
    bnorm += rhs[f] * rhs[f];
  }
  bnorm = std::sqrt(bnorm);
  std::vector<double> xu(nf, 0.0);
  const std::vector<double> &x0 = momentum_guess[a].size() == nf ? momentum_guess[a] : x;
  if (bnorm > 0)
    for (std::size_t f = 0; f < nf; ++f)
      if (!fixed[a][f]) xu[f] = x0[f];
  apply_momentum(a, xu, cg_q);
  cg_r.resize(nf);
  cg_z.resize(nf);
  double rnorm = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    cg_r[f] = rhs[f] - cg_q[f];
    rnorm += cg_r[f] * cg_r[f];
  }
  rnorm = std::sqrt(rnorm);
  const double target = cfg.momentum_tol * bnorm;
  int it = 0;
  if (rnorm > target) {
    double rz = 0;
    for (std::size_t f = 0; f < nf; ++f) {
      cg_z[f] = cg_r[f] / diag[f];
      rz += cg_r[f] * cg_z[f];
    }
    cg_d = cg_z;
    while (rnorm > target) {
      CFDDEM_CHECK(it < cfg.momentum_maxiter, SolverError,
                   "coupler: momentum predictor (axis " << a << "): no convergence after " << it
                                                        << " iterations, residual " << rnorm / bnorm << " > tol "
                                                        << cfg.momentum_tol);
      apply_momentum(a, cg_d, cg_q);
      double dq = 0;
      for (std::size_t f = 0; f < nf; ++f) dq += cg_d[f] * cg_q[f];
      const double step = rz / dq;
      rnorm = 0;
      for (std::size_t f = 0; f < nf; ++f) {
        xu[f] += step * cg_d[f];
        cg_r[f] -= step * cg_q[f];
        rnorm += cg_r[f] * cg_r[f];
      }
      rnorm = std::sqrt(rnorm);
      CFDDEM_CHECK(std::isfinite(rnorm), SolverError, "coupler: momentum predictor (axis " << a << ") diverged");
      double rz_new = 0;
      for (std::size_t f = 0; f < nf; ++f) {
        cg_z[f] = cg_r[f] / diag[f];
        rz_new += cg_r[f] * cg_z[f];
      }
      const double beta = rz_new / rz;
      rz = rz_new;
      for (std::size_t f = 0; f < nf; ++f) cg_d[f] = cg_z[f] + beta * cg_d[f];
      ++it;
    }
  }
  counters.momentum_iterations += it;
  for (std::size_t f = 0; f < nf; ++f)
    if (!fixed[a][f]) x[f] = xu[f];
}

double Coupler::Impl::divergence(int i, int j, int k) const
{
  double div = 0;
  for (int a = 0; a < dims; ++a) {
    const int c[3] = {i, j, k};
    const std::size_t f0 = layout[a].index(c[0], c[1], c[2]);
    const std::size_t f1 = f0 + layout[a].stride(a);
    div += (af[a][f1] * u[a][f1] - af[a][f0] * u[a][f0]) / h[a];
  }
  return div;
}

void Coupler::Impl::pressure_correction(double dt)
{
  const std::size_t nc = g.cells();
  if (implicit_continuity()) solid_flux_coefficients(dt);
  std::vector<double> *cs[3] = {&problem.cx, &problem.cy, &problem.cz};
  for (int a = 0; a < 3; ++a) {
    if (a >= dims) {
      cs[a]->clear();
      continue;
    }
    cs[a]->resize(layout[a].size());
    for (std::size_t f = 0; f < layout[a].size(); ++f) (*cs[a])[f] = pressure_conductance(a, f);
  }
  solver->set_operator(problem);
  std::vector<double> b(nc), dp(nc, 0.0);
  double bn = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        b[c] = -continuity_defect(i, j, k, dt);
        bn += b[c] * b[c];
      }
  rhs_norm = std::sqrt(bn);
  if (rhs_norm > 0) {
    stats = solver->solve(b, dp);
  } else {
    stats = SolveStats();
    stats.converged = true;
  }
  counters.pressure_iterations += stats.iterations;
  for (int a = 0; a < dims; ++a)
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      if (fixed[a][f]) return;
      const int idx[3] = {i, j, k};
      u[a][f] -= pressure_coefficient(a, f) / A[a][f] * face_pressure_gradient(a, f, idx[a], dp, false);
    });
  for (std::size_t c = 0; c < nc; ++c) p[c] += dp[c];
  double rn = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double r = continuity_defect(i, j, k, dt);
        rn += r * r;
      }
  cont_residual = std::sqrt(rn);
}

void Coupler::Impl::cell_velocity(std::vector<double> &uc) const
{
  uc.assign(3 * g.cells(), 0.0);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        for (int a = 0; a < dims; ++a) {
          const std::size_t f0 = layout[a].index(i, j, k);
          uc[3 * c + a] = 0.5 * (u[a][f0] + u[a][f0 + layout[a].stride(a)]);
        }
      }
}

void Coupler::Impl::particle_drag(std::vector<double> &fd) const
{
  const std::size_t n = static_cast<std::size_t>(np);
  std::vector<double> &up = scratch_up;
  up.resize(3 * n);
  interpolate_to_particles(w, ucell.data(), 3, up.data());
  fd.resize(3 * n);
  const bool offsets = drag_offset.size() == 3 * n;
  const bool held_gp = gradp_held() && hold_frac.size() == n && !gradp_cell.empty() && gpart_old.size() == 3 * n;
  std::vector<double> &gp = scratch_gpp;
  if (held_gp) {
    gp.resize(3 * n);
    interpolate_to_particles(w, gradp_cell.data(), 3, gp.data());
  }
  const double zero[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    double vg[3] = {0, 0, 0};
    if (held_gp)
      for (int k = 0; k < 3; ++k) vg[k] = scratch_vp[i] * (gp[3 * i + k] - gpart_old[3 * i + k]);
    interval_mean_drag(beta_eff[i], &up[3 * i], &pv[3 * i], offsets ? &drag_offset[3 * i] : zero,
                       held_gp ? hold_frac[i] : 0.0, vg, &fd[3 * i]);
  }
}

void Coupler::Impl::drag_exchange(double dt)
{
  exchange = MomentumExchange();
  drag_current = false;
  if (!cfg.force_drag || np_total == 0) return;
  std::vector<double> &fd = scratch_f;
  particle_drag(fd);
  drag_current = true;
  for (int i = 0; i < np; ++i)
    for (int k = 0; k < 3; ++k) exchange.to_particles[k] += dt * fd[3 * i + k];
  reduce(exchange.to_particles.data(), 3);
  for (int a = 0; a < dims; ++a) {
    double sum = 0;
    const bool held_gp = gradp_held();
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      const double s = flow::face_volume_fraction(idx[a], g.n[a]);
      double d = K[a][f] * u[a][f] - Kv[a][f];
      if (held_gp && phf[a][f] != 0) d += phf[a][f] * (gface_now[a][f] - gface_old[a][f]);
      sum += s * d;
    });
    exchange.from_fluid[a] = dt * vol * sum;
  }
  if (dims == 2) {
    // No z momentum on a quasi-2D grid: the fluid is at rest across the gap.
    double sum = 0;
    for (std::size_t c = 0; c < g.cells(); ++c) sum -= kcell[4 * c + 3];
    exchange.from_fluid[2] = dt * vol * sum;
  }
}

void Coupler::Impl::force_fields()
{
  const std::size_t nc = g.cells();
  if (cfg.force_gradp) {
    face_gradients(p, gface_now);
    cell_gradient(gface_now, gradp_cell);
  }
  if (cfg.force_viscous) {
    // div(tau) at the faces (the full tensor, viscous_stress.h), averaged to cell centres
    // (walls excluded).
    divtau_cell.assign(3 * nc, 0.0);
    std::vector<double> divtau[3];
    viscous.stress_divergence(mu.data(), muf, fixed, u, divtau);
    for (int a = 0; a < dims; ++a) {
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) {
            const std::size_t c = g.index(i, j, k);
            const std::size_t f0 = layout[a].index(i, j, k), f1 = f0 + layout[a].stride(a);
            double sum = 0;
            int count = 0;
            for (const std::size_t f : {f0, f1}) {
              if (fixed[a][f]) continue;
              sum += divtau[a][f];
              ++count;
            }
            divtau_cell[3 * c + a] = count ? sum / count : 0.0;
          }
    }
  }
}

}    // namespace cfddem
