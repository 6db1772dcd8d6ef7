// One touching pair of pair gran/jkr/bond: the contact laws of its type pair and the steps
// that both of the style's kernels take for it, the per-pair kernel (any sub-models) and the
// batched one (gran_jkr_bond_batch.h: one set of coefficients, no rolling or twisting). Each
// step is written once here: the overlap, the normal force with its damping and Coulomb
// limit, and the tangential force (gran_laws/tangential.h). The batched kernel takes them in
// their VECTOR form, with both sides of every choice computed and one selected, so that its
// loops have no branch and vectorise.
#ifndef CFDDEM_GRAN_JKR_BOND_CONTACT_H
#define CFDDEM_GRAN_JKR_BOND_CONTACT_H

#include "gran_contact_laws.h"

#include <cmath>

namespace cfddem {
namespace gran {

// The laws of a type pair, in SI units, as the kernels take them.
struct PairLaws {
  NormalLaw normal;
  double eta = 0.0;    // prefactor of the damping law (damping.h; tsuji: converted)
  Mindlin tangential;
  RollingSds rolling;

  bool operator==(const PairLaws &o) const
  {
    return normal == o.normal && eta == o.eta && tangential == o.tangential &&
        rolling == o.rolling;
  }
};

// Distance r, R* and overlap delta of two spheres at squared distance rsq (m^2).
struct Overlap {
  double r, r_eff, delta;
};
__attribute__((always_inline)) inline Overlap overlap_of(double rsq, double radi, double radj)
{
  const double r = std::sqrt(rsq);
  const double radsum = radi + radj;
  return {r, radi * radj / radsum, radsum - r};
}

// What the normal law gives a touching pair: contact radius a (m), elastic force F_ne (N,
// repulsive > 0), damping coefficient (kg/s), total normal force and the force F_crit of the
// Coulomb limits (normal.h).
struct NormalForce {
  double a, fne, damp, fntot, fncrit;
};

// JKR from its root xs when bonded (NormalLaw::bonded_root; not read otherwise), Hertz
// otherwise; vn the normal relative speed (m/s), m_eff m* (kg; not read by velocity damping).
// VECTOR: both laws computed and one selected (no branch, for the batched loops); otherwise
// only the pair's own.
template <int DAMPING, bool VECTOR>
__attribute__((always_inline)) inline NormalForce normal_force(const PairLaws &c, double r_eff,
                                                               double delta, bool bonded,
                                                               double xs, double vn,
                                                               double m_eff)
{
  const NormalLaw &nl = c.normal;
  double a, fne, fcrit_shift;
  auto jkr = [&](double &a_jkr, double &fne_jkr) {
    a_jkr = xs * xs;
    fne_jkr = nl.e43 * a_jkr * a_jkr * a_jkr / r_eff - nl.kr4_e * (a_jkr * xs);
  };
  auto hertz = [&](double &a_hertz, double &fne_hertz) {
    const double dr = delta * r_eff;
    a_hertz = std::sqrt(dr > 0.0 ? dr : 0.0);    // clipped: no branch
    fne_hertz = hertz_force(nl.e43, a_hertz, delta);
  };
  if (VECTOR) {
    double a_jkr, fne_jkr, a_hertz, fne_hertz;
    jkr(a_jkr, fne_jkr);
    hertz(a_hertz, fne_hertz);
    a = bonded ? a_jkr : a_hertz;
    fne = bonded ? fne_jkr : fne_hertz;
  } else if (bonded)
    jkr(a, fne);
  else
    hertz(a, fne);
  fcrit_shift = bonded ? nl.shift_unit * r_eff : 0.0;
  const double damp = normal_damping<DAMPING>(c.eta, m_eff, a, nl.e43);
  const double fdamp = -damp * vn;
  return {a, fne, damp, fne + fdamp, std::fabs(fne + fcrit_shift + nl.crit_damp * fdamp)};
}

// The torque n x F_t of a tangential force (the torque on each atom is minus its lever arm,
// R - delta/2, times this).
__attribute__((always_inline)) inline void tangential_torque(const double *n, const double *fs,
                                                             double *tor)
{
  tor[0] = n[1] * fs[2] - n[2] * fs[1];
  tor[1] = n[2] * fs[0] - n[0] * fs[2];
  tor[2] = n[0] * fs[1] - n[1] * fs[0];
}

}    // namespace gran
}    // namespace cfddem

#endif
