// Contact laws shared by pair gran/jkr/bond and fix wall/servo, so that a particle pressed
// against a wall and against another particle follow the same physics. Each law is an inline
// function of the contact's effective quantities; a wall is the limit of a sphere of infinite
// radius and mass, so for a wall contact R* = R and m* = m of the particle.
// Notation: E* effective modulus (Pa), e43 = 4/3 E*, R* effective radius (m), delta overlap (m),
// a contact radius (m), m* effective mass (kg), eta the damping prefactor of the damping law.
#ifndef CFDDEM_GRAN_CONTACT_LAWS_H
#define CFDDEM_GRAN_CONTACT_LAWS_H

#include "gran_jkr_bond_kernels.h"

#include <cmath>
#include <limits>

namespace cfddem {
namespace gran {

// Effective radius and mass of two bodies; a wall is kWall (infinite).
constexpr double kWall = std::numeric_limits<double>::infinity();
inline double effective_radius(double r1, double r2)
{
  return r2 == kWall ? r1 : r1 == kWall ? r2 : r1 * r2 / (r1 + r2);
}
inline double effective_mass(double m1, double m2)
{
  return m2 == kWall ? m1 : m1 == kWall ? m2 : m1 * m2 / (m1 + m2);
}

// Hertz (Hertz 1882): contact radius a = sqrt(R* delta), elastic force 4/3 E* a delta.
inline double hertz_contact_radius(double r_eff, double delta) { return std::sqrt(r_eff * delta); }
inline double hertz_force(double e43, double a, double delta) { return e43 * a * delta; }
// dF/d(delta) of the Hertz force, 2 E* a (E* = e_eff).
inline double hertz_stiffness(double e_eff, double a) { return 2.0 * e_eff * a; }

// Normal damping laws, as pair granular names them. The damping force is -c v_n with the
// coefficient c (kg/s) returned by normal_damping():
//   velocity       c = eta
//   mass_velocity  c = eta m*
//   viscoelastic   c = eta a m*
//   tsuji          c = eta sqrt(m* 4/3 E* a), eta = tsuji_damping_from_restitution(e)
enum Damping { DAMPING_VELOCITY = 0, DAMPING_MASS_VELOCITY, DAMPING_VISCOELASTIC, DAMPING_TSUJI };

template <int DAMPING> inline double normal_damping(double eta, double m_eff, double a, double e43)
{
  if (DAMPING == DAMPING_VELOCITY) return eta;
  if (DAMPING == DAMPING_MASS_VELOCITY) return eta * m_eff;
  if (DAMPING == DAMPING_VISCOELASTIC) return eta * (a * m_eff);
  return eta * std::sqrt(m_eff * e43 * a);
}

// The same, the law chosen at run time (for code outside the force kernels).
inline double normal_damping(int damping, double eta, double m_eff, double a, double e43)
{
  switch (damping) {
    case DAMPING_VELOCITY: return normal_damping<DAMPING_VELOCITY>(eta, m_eff, a, e43);
    case DAMPING_MASS_VELOCITY: return normal_damping<DAMPING_MASS_VELOCITY>(eta, m_eff, a, e43);
    case DAMPING_VISCOELASTIC: return normal_damping<DAMPING_VISCOELASTIC>(eta, m_eff, a, e43);
    default: return normal_damping<DAMPING_TSUJI>(eta, m_eff, a, e43);
  }
}

}    // namespace gran
}    // namespace cfddem

#endif
