// Normal damping laws, named as LAMMPS pair granular names them (`damping NAME`). The damping
// force is -c v_n, v_n the normal relative speed (approach negative), with the coefficient c
// (kg/s) of normal_damping():
//   velocity       c = eta
//   mass_velocity  c = eta m*
//   viscoelastic   c = eta a m*                         (the default)
//   tsuji          c = eta sqrt(m* 4/3 E* a),  eta = tsuji_damping_from_restitution(e)
// eta is the eta_n0 of the normal law's coefficients, except for tsuji, where the coefficient
// given is the restitution coefficient e of a binary collision, 0 < e <= 1 (Tsuji et al. 1992),
// converted once. m* effective mass (kg), a contact radius (m), E* effective modulus (Pa).
// Mixing of two types: each type's eta (tsuji: converted from its e), then the geometric mean.
// No history.
#ifndef CFDDEM_GRAN_LAWS_DAMPING_H
#define CFDDEM_GRAN_LAWS_DAMPING_H

#include "gran_jkr_bond_kernels.h"
#include "gran_laws/common.h"

#include <cmath>
#include <cstring>
#include <string>

namespace cfddem {
namespace gran {

enum Damping { DAMPING_VELOCITY = 0, DAMPING_MASS_VELOCITY, DAMPING_VISCOELASTIC, DAMPING_TSUJI };
constexpr int kDampingLaws = 4;
constexpr const char *kDampingNames = "velocity, mass_velocity, viscoelastic or tsuji";

inline const char *damping_name(int law)
{
  static const char *const names[kDampingLaws] = {"velocity", "mass_velocity", "viscoelastic",
                                                  "tsuji"};
  return names[law];
}
// The law of a name, -1 if there is none (the caller reports it with kDampingNames).
inline int damping_law(const char *name)
{
  for (int law = 0; law < kDampingLaws; law++)
    if (std::strcmp(name, damping_name(law)) == 0) return law;
  return -1;
}

// The range of the coefficient given with a law (eta_n0, or e for tsuji).
inline std::string check_damping(int law, double eta_n0)
{
  if (law == DAMPING_TSUJI)
    return eta_n0 > 0.0 && eta_n0 <= 1.0
        ? std::string()
        : fmt::format("with damping tsuji eta_n0 is the coefficient of restitution and must be in "
                      "(0, 1], got {}",
                      eta_n0);
  return check_nonnegative(eta_n0, "damping eta_n0");
}

// The prefactor eta of the law from the coefficient given.
inline double damping_prefactor(int law, double eta_n0)
{
  return law == DAMPING_TSUJI ? tsuji_damping_from_restitution(eta_n0) : eta_n0;
}
inline double mix_damping_prefactor(int law, double eta_i, double eta_j)
{
  return std::sqrt(damping_prefactor(law, eta_i) * damping_prefactor(law, eta_j));
}

// The kernel: c (kg/s) from the prefactor eta, m*, a and e43 = 4/3 E*.
template <int DAMPING> inline double normal_damping(double eta, double m_eff, double a, double e43)
{
  if (DAMPING == DAMPING_VELOCITY) return eta;
  if (DAMPING == DAMPING_MASS_VELOCITY) return eta * m_eff;
  if (DAMPING == DAMPING_VISCOELASTIC) return eta * (a * m_eff);
  return eta * std::sqrt(m_eff * e43 * a);
}

}    // namespace gran
}    // namespace cfddem

#endif
