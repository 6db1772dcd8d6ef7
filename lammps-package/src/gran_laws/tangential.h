// Tangential law `tangential mindlin kt|NULL xgammat mu` (Mindlin 1949, as LAMMPS pair granular
// computes it): a history spring (spring.h) of stiffness k_t = kt a, damping coefficient
// xgammat c_n (c_n that of the normal damping law) and Coulomb limit mu F_crit (normal.h).
// kt (Pa, > 0) is the stiffness per unit contact radius, NULL for 8 G* with
// G* = [2(2 - nu_i)(1 + nu_i)/E_i + 2(2 - nu_j)(1 + nu_j)/E_j]^-1; xgammat >= 0, mu >= 0.
// The sliding velocity is that of the contact point:
//   v_t = v_r - (v_r.n) n - n x (R_i w_i + R_j w_j),  v_r = v_i - v_j.
// Mixing of two types: kt NULL on both 8 G* of the two materials, else the geometric mean of
// the types' kt (a NULL one taken as 8 G* of its material); xgammat and mu geometric mean.
// History: 3 values, the displacement, odd when the two atoms of the pair swap places.
#ifndef CFDDEM_GRAN_LAWS_TANGENTIAL_H
#define CFDDEM_GRAN_LAWS_TANGENTIAL_H

#include "gran_jkr_bond_kernels.h"
#include "gran_laws/common.h"
#include "gran_laws/spring.h"

#include <string>

namespace cfddem {
namespace gran {

enum TangentialModel { TANGENTIAL_MINDLIN = 0 };

// As given on pair_coeff, with the material (E, nu) of its normal law.
struct MindlinInput {
  int model = -1;
  double kt = -1.0;    // < 0: NULL
  double xgammat = 0.0, mu = 0.0;
};

struct Mindlin {
  static constexpr const char *kName = "mindlin";
  static constexpr const char *kValues = "kt|NULL xgammat mu";
  static constexpr int kHistory = 3;
  static constexpr double kSwapSign = -1.0;

  double kt = 0.0;         // stiffness per unit contact radius (Pa)
  double xgammat = 0.0;    // damping relative to the normal damping
  double mu = 0.0;         // friction coefficient

  bool operator==(const Mindlin &o) const
  {
    return kt == o.kt && xgammat == o.xgammat && mu == o.mu;
  }

  // kt is checked as it is read (NULL or > 0), the others here.
  static std::string check(const MindlinInput &in)
  {
    return first_error({in.kt == -1.0 ? std::string() : check_positive(in.kt, "tangential stiffness kt (Pa)"),
                        check_nonnegative(in.xgammat, "tangential damping xgammat"),
                        check_nonnegative(in.mu, "friction coefficient mu")});
  }

  // 8 G* of one material when kt is NULL.
  static double stiffness_of(const MindlinInput &in, double e, double nu)
  {
    return in.kt > 0.0 ? in.kt : 8.0 * effective_shear_modulus(e, nu, e, nu);
  }
  static Mindlin of(const MindlinInput &in, double e, double nu)
  {
    return {stiffness_of(in, e, nu), in.xgammat, in.mu};
  }
  // Two types (materials e_i nu_i and e_j nu_j). mixed_kt: the kt of the mixed input, NULL
  // (-1) when both are.
  static Mindlin mix(const MindlinInput &i, double e_i, double nu_i, const MindlinInput &j,
                     double e_j, double nu_j, double *mixed_kt)
  {
    Mindlin m;
    if (i.kt > 0.0 || j.kt > 0.0) {
      m.kt = geometric_mean(stiffness_of(i, e_i, nu_i), stiffness_of(j, e_j, nu_j));
      *mixed_kt = m.kt;
    } else {
      m.kt = 8.0 * effective_shear_modulus(e_i, nu_i, e_j, nu_j);
      *mixed_kt = -1.0;
    }
    m.xgammat = geometric_mean(i.xgammat, j.xgammat);
    m.mu = geometric_mean(i.mu, j.mu);
    return m;
  }

  // The stiffness and damping coefficient of a contact of radius a whose normal damping
  // coefficient is damp_n (the twisting law takes them too).
  double stiffness(double a) const { return kt * a; }
  double damping(double damp_n) const { return xgammat * damp_n; }

  // The kernel: contact normal n, relative velocity vr = v_i - v_j and its normal part vn,
  // wr = R_i w_i + R_j w_j, contact radius a, normal damping coefficient damp_n, F_crit;
  // s the stored displacement (3, updated); fs the force on i (3).
  template <bool UPDATE, bool VECTOR>
  __attribute__((always_inline)) inline void force(const double *n, const double *vr, double vn,
                                                   const double *wr, double a, double damp_n,
                                                   double fncrit, double step,
                                                   double frame_epsilon, double *s,
                                                   double *fs) const
  {
    const double vt[3] = {vr[0] - n[0] * vn - (n[2] * wr[1] - n[1] * wr[2]),
                          vr[1] - n[1] * vn - (n[0] * wr[2] - n[2] * wr[0]),
                          vr[2] - n[2] * vn - (n[1] * wr[0] - n[0] * wr[1])};
    history_spring<3, AT_REST_NO_FORCE, UPDATE, VECTOR>(s, n, vt, step, stiffness(a), damping(damp_n),
                                                mu * fncrit, frame_epsilon, fs);
  }
};

}    // namespace gran
}    // namespace cfddem

#endif
