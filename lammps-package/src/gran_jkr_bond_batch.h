// Batched contact kernel of pair gran/jkr/bond for the case the paper's scenes use: one set of
// contact coefficients for every type pair, no rolling, no twisting. The pair style walks the
// neighbor list and copies the touching pairs into a Batch (structure of arrays); the two
// loops here then compute the contact radius and the forces of the whole batch with no
// branch per pair (both sides of each choice are computed, then one is selected), so the
// compiler vectorises them across pairs; the pair style adds the
// results to the atoms. Each pair takes the steps of the per-pair kernel
// (gran_jkr_bond_contact.h): JKR for bonded pairs, Hertz otherwise, damping, Mindlin tangential
// force with history, rotated into the current tangent plane, Coulomb limit.
#ifndef CFDDEM_GRAN_JKR_BOND_BATCH_H
#define CFDDEM_GRAN_JKR_BOND_BATCH_H

#include "gran_jkr_bond_contact.h"

#include <cmath>

namespace cfddem {
namespace gran {

// The laws shared by all pairs of a batch.
struct BatchCoeffs {
  PairLaws laws;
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
    const Overlap o = overlap_of(b.rsq[k], b.radi[k], b.radj[k]);
    const double reff = o.r_eff;
    const double rd = o.delta * reff;
    const double kr2 = 2.0 * c.laws.normal.kr_unit * reff;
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
    b.r[k] = o.r;
    b.reff[k] = reff;
    b.delta[k] = o.delta;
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
    const double nrm[3] = {b.dx[k] * rinv, b.dy[k] * rinv, b.dz[k] * rinv};
    const double delta = b.delta[k];
    const double vr[3] = {b.vr1[k], b.vr2[k], b.vr3[k]};
    const double vn = vr[0] * nrm[0] + vr[1] * nrm[1] + vr[2] * nrm[2];
    const NormalForce nf = normal_force<DAMPING, true>(c.laws, b.reff[k], delta, b.bonded[k] != 0.0,
                                                 b.xs[k], vn, b.mnum[k] / b.mden[k]);
    const double wr[3] = {b.wr1[k], b.wr2[k], b.wr3[k]};
    double s[3] = {b.h1[k], b.h2[k], b.h3[k]};
    double fs[3];
    c.laws.tangential.force<UPDATE, true>(nrm, vr, vn, wr, nf.a, nf.damp, nf.fncrit, c.step,
                                    c.frame_epsilon, s, fs);
    b.h1[k] = s[0];
    b.h2[k] = s[1];
    b.h3[k] = s[2];

    b.fx[k] = nrm[0] * nf.fntot + fs[0];
    b.fy[k] = nrm[1] * nf.fntot + fs[1];
    b.fz[k] = nrm[2] * nf.fntot + fs[2];
    double tor[3];
    tangential_torque(nrm, fs, tor);
    const double arm_i = b.radi[k] - 0.5 * delta;
    const double arm_j = b.radj[k] - 0.5 * delta;
    b.ti1[k] = -arm_i * tor[0];
    b.ti2[k] = -arm_i * tor[1];
    b.ti3[k] = -arm_i * tor[2];
    b.tj1[k] = -arm_j * tor[0];
    b.tj2[k] = -arm_j * tor[1];
    b.tj3[k] = -arm_j * tor[2];
  }
}

}    // namespace gran
}    // namespace cfddem

#endif
