// Batched contact kernel of pair gran/jkr/bond for the case the paper's scenes use: one set of
// contact coefficients for every type pair, no rolling, no twisting. The pair style walks the
// neighbor list and copies the touching pairs into a Batch (structure of arrays); the two
// loops here then compute the contact radius and the forces of the whole batch with no
// branch per pair (both sides of each choice are computed, then one is selected), so the
// compiler vectorises them across pairs; the pair style adds the
// results to the atoms. The physics is that of PairGranJKRBond::compute_kernel (see the doc
// page): JKR for bonded pairs, Hertz otherwise, damping, Mindlin tangential force with
// history, rotated into the current tangent plane, Coulomb limit.
#ifndef CFDDEM_GRAN_JKR_BOND_BATCH_H
#define CFDDEM_GRAN_JKR_BOND_BATCH_H

#include "gran_contact_laws.h"

#include <cmath>

namespace cfddem {
namespace gran {

// Contact coefficients shared by all pairs of a batch (SI units; see PairGranJKRBond::Contact).
struct BatchCoeffs {
  double e43, eta, kr_unit, kr4_e, shift_unit, kt, xgammat, mu, crit_damp;
  double step;             // time step (s)
  double frame_epsilon;    // skip re-projections of the tangential history below this
};

constexpr int kBatchSize = 64;

// One batch of touching pairs. Inputs are filled by the pair style, the rest by the loops.
struct alignas(64) Batch {
  // inputs: separation x_i - x_j, its square, radii, relative velocity v_i - v_j,
  // R_i w_i + R_j w_j, effective mass as numerator and denominator, bond state (1/0),
  // previous contact-radius root (0: none), tangential history
  double dx[kBatchSize], dy[kBatchSize], dz[kBatchSize], rsq[kBatchSize];
  double radi[kBatchSize], radj[kBatchSize];
  double vr1[kBatchSize], vr2[kBatchSize], vr3[kBatchSize];
  double wr1[kBatchSize], wr2[kBatchSize], wr3[kBatchSize];
  double mnum[kBatchSize], mden[kBatchSize];
  double bonded[kBatchSize], guess[kBatchSize];
  double h1[kBatchSize], h2[kBatchSize], h3[kBatchSize];    // updated in place
  // contact_radius(): distance, R*, overlap, sqrt of the JKR contact radius (the guess for
  // unbonded pairs), and 1 where the warm start did not settle (the caller solves those) or
  // the distance is 0
  double r[kBatchSize], reff[kBatchSize], delta[kBatchSize], xs[kBatchSize];
  double unsettled[kBatchSize];
  // forces(): force on i (on j: minus), torques on i and j
  double fx[kBatchSize], fy[kBatchSize], fz[kBatchSize];
  double ti1[kBatchSize], ti2[kBatchSize], ti3[kBatchSize];
  double tj1[kBatchSize], tj2[kBatchSize], tj3[kBatchSize];
  // where the results go (used by the pair style only)
  int i[kBatchSize], j[kBatchSize];
  double *hist[kBatchSize];
};

// Distance, R*, overlap and, for bonded pairs, the root x = sqrt(a) of
// x^4 - 2 kR x - R* delta = 0 (gran_jkr_bond_kernels.h) by three Newton steps from the previous
// root (two do not settle in most pairs of the benchmark). Accepting |dx| < 1e-9 x after the
// last step leaves a relative error below
// 3e-18 (see jkr_sqrt_contact_radius_newton). Pairs without a previous root, off the stable
// branch or not settled are marked unsettled, and so are pairs at distance 0 (no normal; the
// caller stops with an error). Returns the number of unsettled pairs.
__attribute__((always_inline)) inline int batch_contact_radius(Batch &b, int n, const BatchCoeffs c)
{
  int unsettled = 0;
  for (int k = 0; k < n; k++) {
    const double r = std::sqrt(b.rsq[k]);
    const double radsum = b.radi[k] + b.radj[k];
    const double reff = b.radi[k] * b.radj[k] / radsum;
    const double delta = radsum - r;
    const double rd = delta * reff;
    const double kr2 = 2.0 * c.kr_unit * reff;
    const double x0 = b.guess[k];
    double x = x0 > 0.0 ? x0 : 1.0;
    double x2 = x * x;
    const double slope0 = 4.0 * x2 * x - kr2;
    x -= (x2 * x2 - kr2 * x - rd) / slope0;
    x2 = x * x;
    const double slope1 = 4.0 * x2 * x - kr2;
    x -= (x2 * x2 - kr2 * x - rd) / slope1;
    x2 = x * x;
    const double slope2 = 4.0 * x2 * x - kr2;
    const double dx = (x2 * x2 - kr2 * x - rd) / slope2;
    x -= dx;
    const bool bonded = b.bonded[k] != 0.0;
    const bool settled =
        (x0 > 0.0) & (slope0 > 0.0) & (slope1 > 0.0) & (slope2 > 0.0) & (std::fabs(dx) < 1e-9 * x);
    b.r[k] = r;
    b.reff[k] = reff;
    b.delta[k] = delta;
    b.xs[k] = bonded ? x : x0;
    const bool redo = (bonded & !settled) | (b.rsq[k] == 0.0);
    b.unsettled[k] = redo ? 1.0 : 0.0;
    unsettled += redo ? 1 : 0;
  }
  return unsettled;
}

// Forces and torques of the batch from the contact radii; advances the tangential history
// when UPDATE (not during setup).
template <int DAMPING, bool UPDATE>
__attribute__((always_inline)) inline void batch_forces(Batch &b, int n, const BatchCoeffs c)
{
  for (int k = 0; k < n; k++) {
    const double rinv = 1.0 / b.r[k];
    const double nx = b.dx[k] * rinv, ny = b.dy[k] * rinv, nz = b.dz[k] * rinv;
    const double reff = b.reff[k];
    const double delta = b.delta[k];
    const bool bonded = b.bonded[k] != 0.0;

    // normal elastic force: JKR when bonded, Hertz otherwise
    const double xs = b.xs[k];
    const double a_jkr = xs * xs;
    const double dr = delta * reff;
    const double a_hertz = std::sqrt(dr > 0.0 ? dr : 0.0);    // Hertz, clipped: no branch
    const double a = bonded ? a_jkr : a_hertz;
    const double fne_jkr = c.e43 * a_jkr * a_jkr * a_jkr / reff - c.kr4_e * (a_jkr * xs);
    const double fne_hertz = hertz_force(c.e43, a_hertz, delta);
    const double fne = bonded ? fne_jkr : fne_hertz;
    const double fcrit_shift = bonded ? c.shift_unit * reff : 0.0;

    const double vr1 = b.vr1[k], vr2 = b.vr2[k], vr3 = b.vr3[k];
    const double vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
    const double meff = b.mnum[k] / b.mden[k];
    const double damp_prefactor = normal_damping<DAMPING>(c.eta, meff, a, c.e43);
    const double fdamp = -damp_prefactor * vnnr;
    const double fntot = fne + fdamp;
    const double fncrit = std::fabs(fne + fcrit_shift + c.crit_damp * fdamp);

    // tangential relative velocity
    const double wr1 = b.wr1[k], wr2 = b.wr2[k], wr3 = b.wr3[k];
    const double vtr1 = vr1 - nx * vnnr - (nz * wr2 - ny * wr3);
    const double vtr2 = vr2 - ny * vnnr - (nx * wr3 - nz * wr1);
    const double vtr3 = vr3 - nz * vnnr - (ny * wr1 - nx * wr2);

    const double fscrit = c.mu * fncrit;
    const double kt = c.kt * a;
    const double damp_t = c.xgammat * damp_prefactor;
    double h1 = b.h1[k], h2 = b.h2[k], h3 = b.h3[k];
    if (UPDATE) {
      // rotate the stored displacement into the current tangent plane, same length
      const double rsht = h1 * nx + h2 * ny + h3 * nz;
      const bool rotate = std::fabs(rsht) * kt > c.frame_epsilon * fscrit;
      const double mag2 = h1 * h1 + h2 * h2 + h3 * h3;
      const double p1 = h1 - rsht * nx, p2 = h2 - rsht * ny, p3 = h3 - rsht * nz;
      const double prj2 = p1 * p1 + p2 * p2 + p3 * p3;
      const double stretch = std::sqrt(mag2 / prj2);
      const double scale = prj2 > 0.0 ? stretch : 0.0;
      h1 = (rotate ? p1 * scale : h1) + vtr1 * c.step;
      h2 = (rotate ? p2 * scale : h2) + vtr2 * c.step;
      h3 = (rotate ? p3 * scale : h3) + vtr3 * c.step;
    }
    double fs1 = -kt * h1 - damp_t * vtr1;
    double fs2 = -kt * h2 - damp_t * vtr2;
    double fs3 = -kt * h3 - damp_t * vtr3;
    // Coulomb limit: scale the force to mu F_crit and the history to match
    const double fs_sq = fs1 * fs1 + fs2 * fs2 + fs3 * fs3;
    const bool slide = fs_sq > fscrit * fscrit;
    const bool stored = std::fabs(h1) + std::fabs(h2) + std::fabs(h3) != 0.0;
    const double limit = fscrit / std::sqrt(fs_sq);
    const double lim0 = stored ? limit : 0.0;
    const double ratio = slide ? lim0 : 1.0;
    const double kt_inv = 1.0 / kt;
    const bool reset = slide & stored;
    fs1 *= ratio;
    fs2 *= ratio;
    fs3 *= ratio;
    b.h1[k] = reset ? -(fs1 + damp_t * vtr1) * kt_inv : h1;
    b.h2[k] = reset ? -(fs2 + damp_t * vtr2) * kt_inv : h2;
    b.h3[k] = reset ? -(fs3 + damp_t * vtr3) * kt_inv : h3;

    b.fx[k] = nx * fntot + fs1;
    b.fy[k] = ny * fntot + fs2;
    b.fz[k] = nz * fntot + fs3;
    const double tor1 = ny * fs3 - nz * fs2;
    const double tor2 = nz * fs1 - nx * fs3;
    const double tor3 = nx * fs2 - ny * fs1;
    const double arm_i = b.radi[k] - 0.5 * delta;
    const double arm_j = b.radj[k] - 0.5 * delta;
    b.ti1[k] = -arm_i * tor1;
    b.ti2[k] = -arm_i * tor2;
    b.ti3[k] = -arm_i * tor3;
    b.tj1[k] = -arm_j * tor1;
    b.tj2[k] = -arm_j * tor2;
    b.tj3[k] = -arm_j * tor3;
  }
}

}    // namespace gran
}    // namespace cfddem

#endif
