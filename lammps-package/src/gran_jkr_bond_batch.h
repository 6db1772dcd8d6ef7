// Batched contact kernel of pair gran/jkr/bond for the case the paper's scenes use: one set of
// contact coefficients for every type pair, no rolling, no twisting. The pair style keeps the
// neighbor pairs of the current neighbor list, with their history, in a ContactList
// (structure of arrays, list order) from one list build to the next, and runs the loops here
// over batches of consecutive pairs of it: batch_pairs gathers the atoms' data of each pair
// and tests contact; batch_contact_radius and batch_forces compute the contact radius, the
// forces and the history with no branch per pair (both sides of each choice are computed,
// then one is selected), so the compiler vectorises them across pairs. Pairs not in contact
// ride along in the batch, marked inactive: their history is left as it is and the pair style
// adds only the active pairs' forces to the atoms. Each pair takes the steps of the per-pair
// kernel (gran_jkr_bond_contact.h): JKR for bonded pairs, Hertz otherwise, damping, Mindlin
// tangential force with history, rotated into the current tangent plane, Coulomb limit.
#ifndef CFDDEM_GRAN_JKR_BOND_BATCH_H
#define CFDDEM_GRAN_JKR_BOND_BATCH_H

#include "gran_jkr_bond_contact.h"

#include <cmath>
#include <cstddef>
#include <vector>

namespace cfddem {
namespace gran {

// The laws shared by all pairs of a batch.
struct BatchCoeffs {
  PairLaws laws;
  double step;             // time step (s)
  double frame_epsilon;    // skip re-projections of the tangential history below this
};

constexpr int kBatchSize = 64;

// The neighbor pairs of one neighbor list build with their history (the per-pair values of
// the history fix: touch flag, tangential displacement, bond state, root guess). The pair
// style copies them in after each build and back before the history fix needs them
// (migration, restart files, the end of a run). The pairs that had history at the build come
// first, then those that had none, each part in list order: bonded grains barely move, so the
// second part stays apart until the next build, and its batches, where no pair touches, skip
// the contact physics (the pair style tests them with their positions only). slot[q] is the
// position of the q-th pair of the neighbor list.
struct ContactList {
  std::vector<int> i, j;
  std::vector<double> touch;              // 1: the pair has history (touching or bonded)
  std::vector<double> h1, h2, h3;         // tangential displacement
  std::vector<double> bonded, guess;      // bond state (1/0), previous root (0: none)
  std::vector<double> reff, meff;         // R* and m* of the pair, at the list build
  std::vector<int> slot;                  // neighbor list order -> position here
  std::size_t with_history = 0;           // pairs of the first part

  void resize(std::size_t n)
  {
    for (std::vector<int> *a : {&i, &j, &slot}) a->resize(n);
    for (std::vector<double> *a : {&touch, &h1, &h2, &h3, &bonded, &guess, &reff, &meff}) a->resize(n);
  }
  std::size_t size() const { return i.size(); }
  std::size_t bytes() const { return i.capacity() * (3 * sizeof(int) + 8 * sizeof(double)); }
};

// The per-atom arrays the batch reads (x, v, omega: 3 values per atom).
struct BatchAtoms {
  const double *x, *v, *omega, *radius;
};

// One batch of consecutive pairs of the contact list. Filled by batch_pairs, then the loops.
struct alignas(64) Batch {
  // batch_pairs(): separation x_i - x_j, its square, radii, relative velocity v_i - v_j,
  // R_i w_i + R_j w_j, 1 for pairs in contact (R* and m* are the contact list's, set at the
  // list build)
  // (the pair style also sets it for bonded pairs within the pull-off distance)
  double dx[kBatchSize], dy[kBatchSize], dz[kBatchSize], rsq[kBatchSize];
  double radi[kBatchSize], radj[kBatchSize];
  double vr1[kBatchSize], vr2[kBatchSize], vr3[kBatchSize];
  double wr1[kBatchSize], wr2[kBatchSize], wr3[kBatchSize];
  double active[kBatchSize];
  // contact_radius(): distance, R*, overlap, sqrt of the JKR contact radius (the guess for
  // unbonded pairs), and 1 where the warm start did not settle (the caller solves those) or
  // the distance is 0
  double r[kBatchSize], reff[kBatchSize], delta[kBatchSize], xs[kBatchSize];
  double unsettled[kBatchSize];
  // forces(): force on i (on j: minus), torques on i and j
  double fx[kBatchSize], fy[kBatchSize], fz[kBatchSize];
  double ti1[kBatchSize], ti2[kBatchSize], ti3[kBatchSize];
  double tj1[kBatchSize], tj2[kBatchSize], tj3[kBatchSize];
};

// The atoms' data of pairs (ci[k], cj[k]), first <= k < n, and whether they touch. Returns the number
// of pairs that have history (touch) but no longer touch: the caller decides whether those
// still interact (bonded within the pull-off distance) or are released.
__attribute__((always_inline)) inline int batch_pairs(Batch &b, const BatchAtoms &a,
                                                      const int *__restrict ci,
                                                      const int *__restrict cj,
                                                      const double *__restrict touch, int n,
                                                      int first = 0)
{
  const double *__restrict x = a.x;
  const double *__restrict v = a.v;
  const double *__restrict omega = a.omega;
  const double *__restrict radius = a.radius;
  int apart = 0;
#pragma GCC ivdep
  for (int k = first; k < n; k++) {
    const std::ptrdiff_t i3 = 3 * static_cast<std::ptrdiff_t>(ci[k]);
    const std::ptrdiff_t j3 = 3 * static_cast<std::ptrdiff_t>(cj[k]);
    const double delx = x[i3] - x[j3], dely = x[i3 + 1] - x[j3 + 1], delz = x[i3 + 2] - x[j3 + 2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    const double radi = radius[ci[k]], radj = radius[cj[k]];
    b.dx[k] = delx;
    b.dy[k] = dely;
    b.dz[k] = delz;
    b.rsq[k] = rsq;
    b.radi[k] = radi;
    b.radj[k] = radj;
    b.vr1[k] = v[i3] - v[j3];
    b.vr2[k] = v[i3 + 1] - v[j3 + 1];
    b.vr3[k] = v[i3 + 2] - v[j3 + 2];
    b.wr1[k] = radi * omega[i3] + radj * omega[j3];
    b.wr2[k] = radi * omega[i3 + 1] + radj * omega[j3 + 1];
    b.wr3[k] = radi * omega[i3 + 2] + radj * omega[j3 + 2];
    const double radsum = radi + radj;
    const bool touching = rsq < radsum * radsum;
    b.active[k] = touching ? 1.0 : 0.0;
    apart += (!touching & (touch[k] != 0.0)) ? 1 : 0;
  }
  return apart;
}

// Whether any of the pairs (ci[k], cj[k]), first <= k < n, touches or has history: the test of
// batch_pairs from the positions and radii alone, for batches of pairs that were apart at the
// last list build (when none is, the batch has nothing to compute).
__attribute__((always_inline)) inline bool batch_any_contact(const BatchAtoms &a,
                                                             const int *__restrict ci,
                                                             const int *__restrict cj,
                                                             const double *__restrict touch,
                                                             int n, int first = 0)
{
  const double *__restrict x = a.x;
  const double *__restrict radius = a.radius;
  int any = 0;
#pragma GCC ivdep
  for (int k = first; k < n; k++) {
    const std::ptrdiff_t i3 = 3 * static_cast<std::ptrdiff_t>(ci[k]);
    const std::ptrdiff_t j3 = 3 * static_cast<std::ptrdiff_t>(cj[k]);
    const double delx = x[i3] - x[j3], dely = x[i3 + 1] - x[j3 + 1], delz = x[i3 + 2] - x[j3 + 2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    const double radsum = radius[ci[k]] + radius[cj[k]];
    any |= ((rsq < radsum * radsum) | (touch[k] != 0.0)) ? 1 : 0;
  }
  return any != 0;
}

// Distance, R*, overlap and, for bonded pairs, the root x = sqrt(a) of
// x^4 - 2 kR x - R* delta = 0 (gran_jkr_bond_kernels.h) by three Newton steps from the previous
// root (two do not settle in most pairs of the benchmark). Accepting |dx| < 1e-9 x after the
// last step leaves a relative error below
// 3e-18 (see jkr_sqrt_contact_radius_newton). Pairs without a previous root, off the stable
// branch or not settled are marked unsettled, and so are pairs at distance 0 (no normal; the
// caller stops with an error). Returns the number of unsettled pairs.
__attribute__((always_inline)) inline int batch_contact_radius(Batch &b,
                                                               const double *__restrict bonded_in,
                                                               const double *__restrict guess,
                                                               const double *__restrict reff_list,
                                                               int n, const BatchCoeffs c)
{
  int unsettled = 0;
#pragma GCC ivdep
  for (int k = 0; k < n; k++) {
    const Overlap o = overlap_of(b.rsq[k], b.radi[k], b.radj[k]);
    const double reff = reff_list[k];
    const double rd = o.delta * reff;
    const double kr2 = 2.0 * c.laws.normal.kr_unit * reff;
    const double x0 = guess[k];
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
    const bool active = b.active[k] != 0.0;
    const bool bonded = active & (bonded_in[k] != 0.0);
    const bool settled =
        (x0 > 0.0) & (slope0 > 0.0) & (slope1 > 0.0) & (slope2 > 0.0) & (std::fabs(dx) < 1e-9 * x);
    b.r[k] = o.r;
    b.reff[k] = reff;
    b.delta[k] = o.delta;
    b.xs[k] = bonded ? x : x0;
    const bool redo = (bonded & !settled) | (active & (b.rsq[k] == 0.0));
    b.unsettled[k] = redo ? 1.0 : 0.0;
    unsettled += redo ? 1 : 0;
  }
  return unsettled;
}

// Forces and torques of the batch from the contact radii; advances the tangential history of
// the active pairs when UPDATE (not during setup); stores the roots as the next guesses and
// the touch flags (1 for the active pairs, 0 for the others).
template <int DAMPING, bool UPDATE>
__attribute__((always_inline)) inline void batch_forces(Batch &b, double *__restrict h1,
                                                        double *__restrict h2,
                                                        double *__restrict h3,
                                                        const double *__restrict bonded,
                                                        double *__restrict guess,
                                                        double *__restrict touch,
                                                        const double *__restrict meff, int n,
                                                        const BatchCoeffs c)
{
#pragma GCC ivdep
  for (int k = 0; k < n; k++) {
    const double rinv = 1.0 / b.r[k];
    const double nrm[3] = {b.dx[k] * rinv, b.dy[k] * rinv, b.dz[k] * rinv};
    const double delta = b.delta[k];
    const double vr[3] = {b.vr1[k], b.vr2[k], b.vr3[k]};
    const double vn = vr[0] * nrm[0] + vr[1] * nrm[1] + vr[2] * nrm[2];
    const NormalForce nf = normal_force<DAMPING, true>(c.laws, b.reff[k], delta, bonded[k] != 0.0,
                                                       b.xs[k], vn, meff[k]);
    const double wr[3] = {b.wr1[k], b.wr2[k], b.wr3[k]};
    double s[3] = {h1[k], h2[k], h3[k]};
    double fs[3];
    c.laws.tangential.force<UPDATE, true>(nrm, vr, vn, wr, nf.a, nf.damp, nf.fncrit, c.step,
                                    c.frame_epsilon, s, fs);
    const bool active = b.active[k] != 0.0;
    h1[k] = active ? s[0] : h1[k];
    h2[k] = active ? s[1] : h2[k];
    h3[k] = active ? s[2] : h3[k];
    guess[k] = b.xs[k];
    touch[k] = b.active[k];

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
