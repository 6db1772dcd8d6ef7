// The particle side of the coupling (particle_exchange.h): the particles, their mapping to
// cells, the drag coefficients and exchange terms of each Picard pass, the fluid forces on the
// particles. The solid flux of the implicit continuity is in solid_flux.cpp.
#include "flow/particle_exchange.h"

#include "cfddem/particle_forces.h"
#include "models/smoothing.h"
#include "parallel/halo.h"

#include <algorithm>
#include <cmath>

namespace cfddem {
namespace flow {

ParticleExchange::ParticleExchange(const CouplerConfig &config, const MacGrid &mac, const BoundaryConditions &conditions,
                                   const ViscousStencil &stencil, FlowFields &fields, const DragModel &drag_model,
                                   const Rheology &rheology_model, const VoidFractionModel &vf_model,
                                   CouplerCounters &step_counters)
    : cfg(config), grid(mac), bcs(conditions), viscous(stencil), fl(fields), drag(&drag_model),
      rheology(&rheology_model), vfmodel(&vf_model), counters(step_counters), implicit(config.continuity == "implicit")
{
}

void ParticleExchange::reduce_cells(double *values, int ncomp) const
{
  if (grid.divided()) {
    grid.halo->sum_to_owners(values, ncomp);
    grid.halo->fill(values, ncomp);
  } else {
    reduce(values, static_cast<std::size_t>(ncomp) * grid.g.cells());
  }
}

void ParticleExchange::smooth(std::vector<double> &field) const
{
  if (!grid.divided()) {
    smooth_field(grid.g, cfg.smooth_length, field);
    return;
  }
  smooth_field(grid.g, cfg.smooth_length, field, [this](std::vector<double> &v) { grid.fill_cells(v); });
}

void ParticleExchange::set_particles(int n, const double *x, const double *v, const double *radius, const double *mass,
                            bool positions_changed, const double *other_force)
{
  CFDDEM_CHECK(n >= 0, ConfigError, "coupler: particle count must be >= 0, got " << n);
  CFDDEM_CHECK(n == 0 || (x && v && radius), ConfigError, "coupler: set_particles needs x, v and radius arrays");
  double hmin = grid.h[0];
  for (int a = 1; a < 3; ++a) hmin = std::min(hmin, grid.h[a]);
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
  long n_outside = 0;
  const Grid &box = grid.whole;
  for (int i = 0; i < n; ++i) {
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && x[3 * i + a] >= box.lo[a] && x[3 * i + a] <= box.hi[a];
    if (!in) ++n_outside;
  }
  if (grid.divided()) {
    // The own particles must map into this process's cells and halo: centres within one cell
    // of the block (their weights then reach at most the outer halo layer).
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < grid.dims; ++a) {
        const bool lo_cut = !grid.box_face(static_cast<Face>(2 * a)), hi_cut = !grid.box_face(static_cast<Face>(2 * a + 1));
        const double xa = x[3 * i + a];
        CFDDEM_CHECK_PARTICLE((!lo_cut || xa >= grid.g.lo[a] + grid.h[a]) && (!hi_cut || xa <= grid.g.hi[a] - grid.h[a]),
                              i, "position " << xa << " m along axis " << a << " lies more than one cell outside this "
                                             << "process's block [" << grid.g.lo[a] + 2 * grid.h[a] << ", "
                                             << grid.g.hi[a] - 2 * grid.h[a] << "] m (grid distributed: give each "
                                             << "process the particles of its sub-domain)");
      }
  }
  outside_local = n_outside;
  if (!shared()) outside = n_outside;
  if (n != np) {
    positions_changed = true;
    beta_eff.clear();
    drag_offset.clear();
  }
  if (other_force)
    pother.assign(other_force, other_force + 3 * static_cast<std::size_t>(n));
  else
    pother.clear();
  np = n;
  px.assign(x, x + 3 * static_cast<std::size_t>(n));
  pv.assign(v, v + 3 * static_cast<std::size_t>(n));
  pr.assign(radius, radius + n);
  have_mass = mass != nullptr;
  if (mass)
    pm.assign(mass, mass + n);
  else
    pm.clear();
  if (positions_changed) need_map = true;
  drag_current = false;
  record_particle_history();
}

void ParticleExchange::agree_on_step()
{
  if (shared()) {
    // What every process must agree on before the step: whether any particle moved (all remap
    // together), the particle count and those outside the grid.
    double shared[3] = {need_map ? 1.0 : 0.0, static_cast<double>(np), static_cast<double>(outside_local)};
    reduce(shared, 3);
    need_map = shared[0] > 0;
    np_total = static_cast<long>(shared[1]);
    outside = static_cast<long>(shared[2]);
  } else {
    np_total = np;
  }
}

void ParticleExchange::map_particles()
{
  if (!need_map) {
    fl.alpha_prev = fl.alpha;
    ++counters.remaps_skipped;
    return;
  }
  // compute_void_fraction (void_fraction.h) in its parts: the solid volume of the own
  // particles is summed over the processes before smoothing and clipping.
  vfmodel->map(grid.g, np, px.data(), pr.data(), w);
  std::vector<double> solid_volume, mapped;
  solid_fraction(grid.g, w, pr.data(), solid_volume);
  reduce_cells(solid_volume.data(), 1);
  smooth(solid_volume);
  const VoidFractionResult r = void_fraction_from_solid(grid.g, solid_volume, cfg.alpha_min, mapped);
  clips = r.clipped;
  if (grid.divided()) {
    // The owned cells' clips over the processes (the rule of void_fraction_from_solid).
    double own = 0;
    for (std::size_t c = 0; c < mapped.size(); ++c)
      if (grid.owns_cell(c) && 1 - solid_volume[c] < cfg.alpha_min) ++own;
    clips = static_cast<long>(grid.sum(own));
  }
  // The first mapping has no history: the bed is there from the start, d(alpha)/dt = 0.
  fl.alpha_prev = mapped_once ? fl.alpha : mapped;
  fl.alpha = mapped;
  mapped_once = true;
  need_map = false;
  ++counters.remaps;
}

void ParticleExchange::drag_coefficients(double dt, bool new_step)
{
  const std::size_t nc = grid.g.cells(), n = static_cast<std::size_t>(np);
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
    for (auto &v : fl.phf) v.clear();
  if (!drag_on && new_step) {    // zero for the whole step (later passes leave them)
    std::fill(beta_eff.begin(), beta_eff.end(), 0.0);
    std::fill(drag_offset.begin(), drag_offset.end(), 0.0);
    kcell.assign(4 * nc, 0.0);
    for (int a = 0; a < grid.dims; ++a) {
      std::fill(fl.K[a].begin(), fl.K[a].end(), 0.0);
      std::fill(fl.Kv[a].begin(), fl.Kv[a].end(), 0.0);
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
      interpolate_to_particles(w, fl.alpha.data(), 1, scratch_ap.data());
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
    interpolate_to_particles(w, fl.ucell.data(), 3, up.data());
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
  const SolidTermSources sources = solid_terms ? solid_term_sources(dt) : SolidTermSources();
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
    if (solid_terms) solid_particle_terms(sources, i, vp[i], qs);
    for (std::size_t e = woff[i]; e < woff[i + 1]; ++e) {
      const double we = wt[e];
      double *dst = xc + ncomp * wcell[e];
      for (int k = 0; k < ncomp; ++k) dst[k] += we * qi[k];
    }
  }
  reduce_cells(xc, ncomp);    // the cell sums of every process's particles
  if (drag_on) {
    counters.drag_evaluations += np;
    kcell.resize(4 * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int k = 0; k < 4; ++k) kcell[4 * c + k] = xc[ncomp * c + k] / grid.vol;
    if (hold_gradp) held_pressure_faces(xc, ncomp, 4);
    // Faces: half of each adjacent cell (a boundary face owns half a cell, see
    // face_volume_fraction), the same weights as the cell-centre interpolation of u, so fluid
    // and particles exchange exactly opposite momentum.
    for (int a = 0; a < grid.dims; ++a) {
      grid.cells_to_faces(a, kcell.data(), 4, 0, fl.K[a]);
      grid.cells_to_faces(a, kcell.data(), 4, 1 + a, fl.Kv[a]);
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
      for (int k = 0; k < 3; ++k) dc[3 * c + k] = xc[ncomp * c + idc + k] / grid.vol;
    std::vector<double> &fdc = scratch_fdc;
    for (int a = 0; a < grid.dims; ++a) {
      fdc.resize(grid.layout[a].size());
      grid.cells_to_faces(a, dc.data(), 3, a, fdc);
      for (std::size_t f = 0; f < fdc.size(); ++f) fl.Kv[a][f] += fl.K[a][f] * u_start[a][f] - fdc[f];
    }
    grid.fill_faces(fl.K);
    grid.fill_faces(fl.Kv);
    if (hold_gradp) grid.fill_faces(fl.phf);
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

void ParticleExchange::non_drag_force()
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

void ParticleExchange::start_gradient()
{
  const bool hold = cfg.force_gradp && cfg.force_drag && have_mass && np_total > 0;
  if (!hold) {
    for (auto &v : gface_old) v.clear();
    return;
  }
  // The gradients force_fields left at the end of the last step (the ones the particles felt);
  // computed here only before the first step.
  if (gface_now[0].empty() || gradp_cell.empty()) {
    face_gradients(fl.p, gface_now);
    cell_gradient(gface_now, gradp_cell);
    grid.fill_faces(gface_now);
    grid.fill_cells(gradp_cell, 3);
  }
  for (int a = 0; a < 3; ++a) std::swap(gface_old[a], gface_now[a]);
}

void ParticleExchange::face_gradients(const std::vector<double> &pp, std::vector<double> (&gface)[3]) const
{
  for (int a = 0; a < grid.dims; ++a) {
    gface[a].resize(grid.layout[a].size());
    for_each_face(grid.layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      gface[a][f] = bcs.face_pressure_gradient(a, f, idx[a], pp, true);
    });
  }
}

void ParticleExchange::cell_gradient(const std::vector<double> (&gface)[3], std::vector<double> &gcell) const
{
  gcell.assign(3 * grid.g.cells(), 0.0);
  for (int k = 0; k < grid.g.nz(); ++k)
    for (int j = 0; j < grid.g.ny(); ++j)
      for (int i = 0; i < grid.g.nx(); ++i) {
        const std::size_t c = grid.g.index(i, j, k);
        const int idx[3] = {i, j, k};
        for (int a = 0; a < grid.dims; ++a) {
          std::size_t f0, f1;
          double w0, w1;
          bcs.cell_gradient_weights(a, idx, f0, f1, w0, w1);
          gcell[3 * c + a] = w0 * gface[a][f0] + w1 * gface[a][f1];
        }
      }
}

void ParticleExchange::held_pressure_faces(const double *cells, int ncomp, int comp)
{
  // phi_h per face: the transpose of the cell-centre gradient rule, so that
  // sum_f s_f phi_h,f grad p_f V_cell = sum_i hold_i V_i grad p(x_i) exactly.
  for (int a = 0; a < grid.dims; ++a) {
    std::vector<double> &ph = fl.phf[a];
    ph.assign(grid.layout[a].size(), 0.0);
    for (int k = 0; k < grid.g.nz(); ++k)
      for (int j = 0; j < grid.g.ny(); ++j)
        for (int i = 0; i < grid.g.nx(); ++i) {
          const int idx[3] = {i, j, k};
          const double pc = cells[ncomp * grid.g.index(i, j, k) + comp] / grid.vol;
          std::size_t f0, f1;
          double w0, w1;
          bcs.cell_gradient_weights(a, idx, f0, f1, w0, w1);
          ph[f0] += w0 * pc;
          ph[f1] += w1 * pc;
        }
    for_each_face(grid.layout[a], [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      ph[f] /= flow::face_volume_fraction(idx[a], grid.g.n[a]);
    });
  }
}

void ParticleExchange::particle_drag(std::vector<double> &fd) const
{
  const std::size_t n = static_cast<std::size_t>(np);
  std::vector<double> &up = scratch_up;
  up.resize(3 * n);
  interpolate_to_particles(w, fl.ucell.data(), 3, up.data());
  fd.resize(3 * n);
  const bool offsets = drag_offset.size() == 3 * n;
  const bool held_gp = fl.gradp_held() && hold_frac.size() == n && !gradp_cell.empty() && gpart_old.size() == 3 * n;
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

void ParticleExchange::drag_exchange(double dt)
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
  // The fluid side over the faces (cells) this process owns, summed over a divided grid.
  for (int a = 0; a < grid.dims; ++a) {
    double sum = 0;
    const bool held_gp = fl.gradp_held();
    for_each_face(grid.layout[a], [&](int i, int j, int k, std::size_t f) {
      if (!grid.owns_face(a, f)) return;
      const int idx[3] = {i, j, k};
      const double s = flow::face_volume_fraction(idx[a], grid.g.n[a]);
      double d = fl.K[a][f] * fl.u[a][f] - fl.Kv[a][f];
      if (held_gp && fl.phf[a][f] != 0) d += fl.phf[a][f] * (gface_now[a][f] - gface_old[a][f]);
      sum += s * d;
    });
    exchange.from_fluid[a] = dt * grid.vol * grid.sum(sum);
  }
  if (grid.dims == 2) {
    // No z momentum on a quasi-2D grid: the fluid is at rest across the gap.
    double sum = 0;
    for (std::size_t c = 0; c < grid.g.cells(); ++c)
      if (grid.owns_cell(c)) sum -= kcell[4 * c + 3];
    exchange.from_fluid[2] = dt * grid.vol * grid.sum(sum);
  }
}

void ParticleExchange::force_fields()
{
  const std::size_t nc = grid.g.cells();
  if (cfg.force_gradp) {
    face_gradients(fl.p, gface_now);
    cell_gradient(gface_now, gradp_cell);
    grid.fill_faces(gface_now);
    grid.fill_cells(gradp_cell, 3);
  }
  if (cfg.force_viscous) {
    // div(tau) at the faces (the full tensor, viscous_stress.h), averaged to cell centres
    // (walls excluded).
    divtau_cell.assign(3 * nc, 0.0);
    std::vector<double> divtau[3];
    viscous.stress_divergence(fl.mu.data(), fl.muf, bcs.fixed(), fl.u, divtau);
    for (int a = 0; a < grid.dims; ++a) {
      for (int k = 0; k < grid.g.nz(); ++k)
        for (int j = 0; j < grid.g.ny(); ++j)
          for (int i = 0; i < grid.g.nx(); ++i) {
            const std::size_t c = grid.g.index(i, j, k);
            const std::size_t f0 = grid.layout[a].index(i, j, k), f1 = f0 + grid.layout[a].stride(a);
            double sum = 0;
            int count = 0;
            for (const std::size_t f : {f0, f1}) {
              if (bcs.fixed()[a][f]) continue;
              sum += divtau[a][f];
              ++count;
            }
            divtau_cell[3 * c + a] = count ? sum / count : 0.0;
          }
    }
    grid.fill_cells(divtau_cell, 3);
  }
}

void ParticleExchange::forces(double *f) const
{
  const std::size_t n = static_cast<std::size_t>(np);
  const bool mapped = w.particles() == np && !need_map;
  const bool drag_on = cfg.force_drag && mapped && beta_eff.size() == n;
  const bool gradp = cfg.force_gradp && mapped && !gradp_cell.empty();
  const bool viscous_on = cfg.force_viscous && mapped && !divtau_cell.empty();
  const bool buoyancy = cfg.force_buoyancy;
  // The drag of the last advance() (drag_exchange computed it for the momentum balance).
  const bool drag_cached = drag_on && drag_current && scratch_f.size() == 3 * n;
  // The parts the implicit continuity predicts (drag + gradp) are kept for the next
  // set_particles, which measures the rest.
  double *held = hold_forces_begin();
  const bool offsets = drag_offset.size() == 3 * n;
  const std::size_t *woff = w.offset.data(), *wcell = w.cell.data();
  const double *wt = w.weight.data();
  const double *uc = fl.ucell.data(), *gpc = gradp_cell.data(), *dtc = divtau_cell.data();
  const double zero[3] = {0, 0, 0};
  // One pass over the particles and their cell weights for every force (same sums in the
  // same order as separate passes).
  for (std::size_t i = 0; i < n; ++i) {
    double up[3] = {0, 0, 0}, gp[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
    if ((drag_on && !drag_cached) || gradp || viscous_on)
      for (std::size_t e = woff[i]; e < woff[i + 1]; ++e) {
        const double we = wt[e];
        const std::size_t c = 3 * wcell[e];
        for (int k = 0; k < 3; ++k) {
          if (drag_on && !drag_cached) up[k] += we * uc[c + k];
          if (gradp) gp[k] += we * gpc[c + k];
          if (viscous_on) dv[k] += we * dtc[c + k];
        }
      }
    double fi[3] = {0, 0, 0};
    if (drag_on) {
      double fd[3];
      if (drag_cached)
        for (int k = 0; k < 3; ++k) fd[k] = scratch_f[3 * i + k];
      else {
        const bool held_gp = gradp && fl.gradp_held() && hold_frac.size() == n && gpart_old.size() == 3 * n;
        const double V = sphere_volume(pr[i]);
        double vg[3] = {0, 0, 0};
        if (held_gp)
          for (int k = 0; k < 3; ++k) vg[k] = V * (gp[k] - gpart_old[3 * i + k]);
        interval_mean_drag(beta_eff[i], up, &pv[3 * i], offsets ? &drag_offset[3 * i] : zero,
                           held_gp ? hold_frac[i] : 0.0, vg, fd);
      }
      for (int k = 0; k < 3; ++k) fi[k] += fd[k];
    }
    const double V = (gradp || viscous_on || buoyancy) ? sphere_volume(pr[i]) : 0.0;
    if (gradp) {
      double fg[3];
      pressure_gradient_force(V, gp, fg);
      for (int k = 0; k < 3; ++k) fi[k] += fg[k];
    }
    if (held)
      for (int k = 0; k < 3; ++k) held[3 * i + k] = fi[k];
    if (viscous_on) {
      double fv[3];
      viscous_force(V, dv, fv);
      for (int k = 0; k < 3; ++k) fi[k] += fv[k];
    }
    if (buoyancy) {
      double fb[3];
      buoyancy_force(cfg.density, V, cfg.gravity.data(), fb);
      for (int k = 0; k < 3; ++k) fi[k] += fb[k];
    }
    for (int k = 0; k < 3; ++k) f[3 * i + k] = fi[k];
  }
  if (gradp) counters.gradp_evaluations += np;
  if (viscous_on) counters.viscous_evaluations += np;
  if (buoyancy) counters.buoyancy_evaluations += np;
}

void ParticleExchange::drag_coefficients_out(double *beta) const
{
  const std::size_t n = static_cast<std::size_t>(np);
  const bool have = cfg.force_drag && w.particles() == np && !need_map &&
                    beta_eff.size() == n && scratch_beta.size() == n;
  for (std::size_t i = 0; i < n; ++i) beta[i] = have ? scratch_beta[i] : 0.0;
}

void ParticleExchange::effective_drag_coefficients_out(double *beta_eff_out) const
{
  const std::size_t n = static_cast<std::size_t>(np);
  const bool have = cfg.force_drag && w.particles() == np && !need_map &&
                    beta_eff.size() == n && scratch_beta.size() == n;
  for (std::size_t i = 0; i < n; ++i) beta_eff_out[i] = have ? beta_eff[i] : 0.0;
}

}    // namespace flow
}    // namespace cfddem
