// Normal contact laws. pair gran/jkr/bond takes one per type pair, named as in LAMMPS pair
// granular:
//   jkr E eta_n0 nu gamma   JKR (Johnson, Kendall & Roberts 1971) while the pair is bonded,
//                           Hertz (gamma = 0, no cohesion) otherwise; bondable when gamma > 0
//   hertz/material E eta_n0 nu
//                           Hertz (Hertz 1882), never bonded
// E Young's modulus (Pa, > 0), eta_n0 the coefficient of the damping law (damping.h), nu
// Poisson ratio (-1 < nu < 0.5), gamma surface energy per surface (J/m^2, >= 0; work of
// adhesion 2 gamma). fix wall/servo uses the Hertz force of the same law against a wall.
//   Hertz: a = sqrt(R* delta), F = 4/3 E* a delta
//   JKR:   delta = a^2/R* - 2 sqrt(pi gamma a/E*), F = 4 E* a^3/(3 R*) - 4 sqrt(pi gamma E* a^3)
//          (gran_jkr_bond_kernels.h; its root x = sqrt(a) is solved by the caller)
// The Coulomb limit of the tangential, rolling and twisting laws is proportional to
//   F_crit = |F_ne + 2 F_pulloff|  (jkr, bonded: F_pulloff = 3 pi gamma R*)
//   F_crit = |F_ne + F_damp|       (hertz/material, as pair granular: with the damping force)
//   F_crit = |F_ne|                (jkr, not bonded)
// Mixing of two types: E* = [(1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j]^-1, gamma geometric mean;
// both types must use the same law. History: 2 values, the bond state (1 bonded, 0 not) and the
// root sqrt(a) of the last step (a warm start for the next step's JKR root, not a state).
#ifndef CFDDEM_GRAN_LAWS_NORMAL_H
#define CFDDEM_GRAN_LAWS_NORMAL_H

#include "gran_jkr_bond_kernels.h"
#include "gran_laws/common.h"

#include <cmath>
#include <cstring>
#include <string>

namespace cfddem {
namespace gran {

// Hertz: contact radius a = sqrt(R* delta), elastic force 4/3 E* a delta (e43 = 4/3 E*), and
// its stiffness dF/d(delta) = 2 E* a.
inline double hertz_contact_radius(double r_eff, double delta) { return std::sqrt(r_eff * delta); }
inline double hertz_force(double e43, double a, double delta) { return e43 * a * delta; }
inline double hertz_stiffness(double e_eff, double a) { return 2.0 * e_eff * a; }

enum NormalModel { NORMAL_JKR = 0, NORMAL_HERTZ_MATERIAL = 1 };
constexpr int kNormalModels = 2;
// History values of a pair: bond state, root guess.
constexpr int kNormalHistory = 2;

// A normal law as given on pair_coeff.
struct NormalInput {
  int model = -1;
  double e = 0.0, eta = 0.0, nu = 0.0, gamma = 0.0;
};

struct NormalLawSpec {
  const char *name;
  const char *values;    // the names of its coefficients, in order
};
inline const NormalLawSpec &normal_spec(int model)
{
  static const NormalLawSpec specs[kNormalModels] = {{"jkr", "E eta_n0 nu gamma"},
                                                     {"hertz/material", "E eta_n0 nu"}};
  return specs[model];
}
inline int normal_model(const char *name)
{
  for (int m = 0; m < kNormalModels; m++)
    if (std::strcmp(name, normal_spec(m).name) == 0) return m;
  return -1;
}
constexpr int normal_value_count(int model) { return model == NORMAL_JKR ? 4 : 3; }

// The input from its values (normal_value_count of them, in the order of normal_spec).
inline NormalInput normal_input(int model, const double *v)
{
  NormalInput in;
  in.model = model;
  in.e = v[0];
  in.eta = v[1];
  in.nu = v[2];
  in.gamma = model == NORMAL_JKR ? v[3] : 0.0;
  return in;
}

inline std::string check_poisson(double nu)
{
  return nu > -1.0 && nu < 0.5
      ? std::string()
      : fmt::format("Poisson ratio nu must be in (-1, 0.5), got {}", nu);
}
// The ranges of E, nu and gamma (eta_n0 belongs to the damping law: check_damping).
inline std::string check_normal(const NormalInput &in)
{
  return first_error({check_positive(in.e, "Young's modulus E (Pa)"), check_poisson(in.nu),
                      check_nonnegative(in.gamma, "surface energy gamma (J/m^2)")});
}

// The kernel's coefficients of a type pair.
struct NormalLaw {
  double e_eff = 0.0;           // E* (Pa)
  double e43 = 0.0;             // 4/3 E*
  double gamma = 0.0;           // surface energy (J/m^2); 0 for hertz/material
  double kr_unit = 0.0;         // sqrt(pi gamma / E*): kR / R* of the JKR root
  double kr4_e = 0.0;           // 4 kr_unit E*: cohesive force per (contact radius)^(3/2)
  double shift_unit = 0.0;      // 6 pi gamma: twice the pull-off force per unit R*
  double pulloff_unit = 0.0;    // pull-off distance / R*^(1/3)
  double crit_damp = 0.0;       // 1 if the Coulomb limit includes the damping force
  int bondable = 0;             // jkr with gamma > 0

  bool operator==(const NormalLaw &o) const
  {
    return e_eff == o.e_eff && e43 == o.e43 && gamma == o.gamma && kr_unit == o.kr_unit &&
        kr4_e == o.kr4_e && shift_unit == o.shift_unit && pulloff_unit == o.pulloff_unit &&
        crit_damp == o.crit_damp && bondable == o.bondable;
  }

  // A pair given on pair_coeff (one material), or two types mixed.
  static NormalLaw of(const NormalInput &in)
  {
    return make(in.model, effective_modulus(in.e, in.nu, in.e, in.nu), in.gamma);
  }
  static NormalLaw mix(const NormalInput &i, const NormalInput &j)
  {
    return make(i.model, effective_modulus(i.e, i.nu, j.e, j.nu), geometric_mean(i.gamma, j.gamma));
  }
  // A particle against a wall of Young's modulus e_wall and Poisson ratio nu_wall: Hertz.
  static NormalLaw wall(double e, double nu, double e_wall, double nu_wall)
  {
    return make(NORMAL_HERTZ_MATERIAL, effective_modulus(e, nu, e_wall, nu_wall), 0.0);
  }

  // Separation beyond contact at which a bonded pair of effective radius r_eff lets go (m).
  double pulloff(double r_eff) const { return pulloff_unit * std::cbrt(r_eff); }

  // The root x = sqrt(a) of a bonded pair: Newton from the last step's root (guess, 0: none),
  // the closed form where that does not settle.
  double bonded_root(double r_eff, double delta, double guess) const
  {
    const double kr = kr_unit * r_eff;
    double xs = guess > 0.0 ? jkr_sqrt_contact_radius_newton(delta * r_eff, kr, guess) : 0.0;
    if (xs == 0.0) xs = jkr_sqrt_contact_radius(delta * r_eff, kr);
    return xs;
  }

 private:
  static NormalLaw make(int model, double e_eff, double gamma_given)
  {
    NormalLaw c;
    c.e_eff = e_eff;
    c.e43 = 4.0 / 3.0 * e_eff;
    c.gamma = model == NORMAL_JKR ? gamma_given : 0.0;
    c.bondable = (model == NORMAL_JKR && c.gamma > 0.0) ? 1 : 0;
    c.kr_unit = std::sqrt(kPi * c.gamma / c.e_eff);
    c.kr4_e = 4.0 * c.kr_unit * c.e_eff;
    c.shift_unit = 6.0 * kPi * c.gamma;
    c.pulloff_unit = c.bondable ? jkr_pulloff_distance(1.0, c.e_eff, c.gamma) : 0.0;
    c.crit_damp = model == NORMAL_HERTZ_MATERIAL ? 1.0 : 0.0;
    return c;
  }
};

}    // namespace gran
}    // namespace cfddem

#endif
