// Twisting resistance `twisting none | marshall` (Marshall 2009, as LAMMPS pair granular
// takes it): a history spring (spring.h) on the twist angle about the normal, driven by the
// twist rate (w_i - w_j).n, with the stiffness, damping and limit taken from the Mindlin
// contact (tangential.h): k = 0.5 k_t a^2, c = 0.5 c_t a^2, limit 2/3 a mu F_crit. At the
// limit the torque keeps the direction of the trial torque (as the tangential and rolling
// limits do; pair granular takes the sign of the twist rate instead, which flips it when the
// limit drops or the spin reverses at the limit). No coefficients, so nothing to mix.
// History: 1 value, even when the two atoms of the pair swap places.
#ifndef CFDDEM_GRAN_LAWS_TWISTING_H
#define CFDDEM_GRAN_LAWS_TWISTING_H

#include "gran_laws/spring.h"

namespace cfddem {
namespace gran {

enum TwistingModel { TWIST_NONE = 0, TWIST_MARSHALL };

struct TwistingMarshall {
  static constexpr const char *kName = "marshall";
  static constexpr int kHistory = 1;
  static constexpr double kSwapSign = 1.0;

  // The kernel: normal n, relative spin dw = w_i - w_j, contact radius a, the Mindlin
  // stiffness k_t and damping coefficient c_t of the contact, mu, F_crit; s the twist angle
  // (updated); torque: the torque on i (3).
  template <bool UPDATE, bool VECTOR>
  __attribute__((always_inline)) static inline void torque(const double *n, const double *dw,
                                                           double a, double kt, double damp_t,
                                                           double mu, double fncrit,
                                                           double step, double *s,
                                                           double *torque)
  {
    const double rate = dw[0] * n[0] + dw[1] * n[1] + dw[2] * n[2];
    const double k = 0.5 * kt * a * a;
    const double c = 0.5 * damp_t * a * a;
    const double limit = 2.0 / 3.0 * a * mu * fncrit;
    double mt;
    history_spring<1, AT_REST_LIMITED, UPDATE, VECTOR>(s, nullptr, &rate, step, k, c, limit, 0.0, &mt);
    torque[0] = mt * n[0];
    torque[1] = mt * n[1];
    torque[2] = mt * n[2];
  }
};

}    // namespace gran
}    // namespace cfddem

#endif
