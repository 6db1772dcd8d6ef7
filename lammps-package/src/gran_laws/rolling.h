// Rolling resistance `rolling none | sds kR gammaR muR` (the spring-dashpot-slider of LAMMPS
// pair granular, rolling velocity of Wang et al. 2015): a history spring (spring.h) of
// stiffness kR (N/m, > 0), damping gammaR (kg/s, >= 0) and Coulomb limit muR F_crit (muR >= 0),
// driven by the rolling velocity v_roll = R* (w_i - w_j) x n; the torque on i is
// R* n x F_roll (on j the same). Mixing of two types: geometric means. History: 3 values,
// even when the two atoms of the pair swap places (both factors of v_roll change sign).
#ifndef CFDDEM_GRAN_LAWS_ROLLING_H
#define CFDDEM_GRAN_LAWS_ROLLING_H

#include "gran_laws/common.h"
#include "gran_laws/spring.h"

#include <string>

namespace cfddem {
namespace gran {

enum RollingModel { ROLL_NONE = 0, ROLL_SDS };

struct RollingInput {
  int model = ROLL_NONE;
  double kroll = 0.0, gammaroll = 0.0, muroll = 0.0;
};

struct RollingSds {
  static constexpr const char *kName = "sds";
  static constexpr const char *kValues = "kR gammaR muR";
  static constexpr int kHistory = 3;
  static constexpr double kSwapSign = 1.0;

  double kroll = 0.0, gammaroll = 0.0, muroll = 0.0;

  bool operator==(const RollingSds &o) const
  {
    return kroll == o.kroll && gammaroll == o.gammaroll && muroll == o.muroll;
  }
  static std::string check(const RollingInput &in)
  {
    if (in.model != ROLL_SDS) return std::string();
    return first_error({check_positive(in.kroll, "rolling stiffness kR"),
                        check_nonnegative(in.gammaroll, "rolling damping gammaR"),
                        check_nonnegative(in.muroll, "rolling friction muR")});
  }
  static RollingSds of(const RollingInput &in) { return {in.kroll, in.gammaroll, in.muroll}; }
  static RollingInput mix(const RollingInput &i, const RollingInput &j)
  {
    return {i.model, geometric_mean(i.kroll, j.kroll), geometric_mean(i.gammaroll, j.gammaroll),
            geometric_mean(i.muroll, j.muroll)};
  }

  // The kernel: normal n, relative spin dw = w_i - w_j, R*, F_crit; s the stored displacement
  // (3, updated); torque: the torque on i (3).
  template <bool UPDATE, bool VECTOR>
  __attribute__((always_inline)) inline void torque(const double *n, const double *dw,
                                                    double r_eff, double fncrit, double step,
                                                    double frame_epsilon, double *s,
                                                    double *torque) const
  {
    const double v[3] = {r_eff * (dw[1] * n[2] - dw[2] * n[1]),
                         r_eff * (dw[2] * n[0] - dw[0] * n[2]),
                         r_eff * (dw[0] * n[1] - dw[1] * n[0])};
    double fr[3];
    history_spring<3, AT_REST_NO_FORCE, UPDATE, VECTOR>(s, n, v, step, kroll, gammaroll,
                                                muroll * fncrit, frame_epsilon, fr);
    torque[0] = r_eff * (n[1] * fr[2] - n[2] * fr[1]);
    torque[1] = r_eff * (n[2] * fr[0] - n[0] * fr[2]);
    torque[2] = r_eff * (n[0] * fr[1] - n[1] * fr[0]);
  }
};

}    // namespace gran
}    // namespace cfddem

#endif
