// Closed forms of the JKR / Hertz contact used by pair gran/jkr/bond (and by its tests).
// Notation: E = E* the effective modulus (Pa), R = R* the effective radius (m), gamma the
// surface energy per surface (J/m^2; work of adhesion 2 gamma), delta the overlap (m,
// negative in tension), a the contact radius (m).
//   JKR (Johnson, Kendall & Roberts 1971):
//     delta = a^2/R - 2 sqrt(pi gamma a / E)
//     F     = 4 E a^3 / (3 R) - 4 sqrt(pi gamma E a^3)        (repulsive > 0)
//     pull-off force 3 pi gamma R, pull-off overlap -delta_po,
//     delta_po = (3 pi^2 gamma^2 R / (16 E^2))^(1/3)
//   Hertz is gamma = 0: a = sqrt(R delta), F = 4 E a^3 / (3 R).
#ifndef CFDDEM_GRAN_JKR_BOND_KERNELS_H
#define CFDDEM_GRAN_JKR_BOND_KERNELS_H

#include <cmath>

namespace cfddem {
namespace gran {

constexpr double kPi = 3.14159265358979323846;

// E* of two materials (E in Pa, nu Poisson ratio).
inline double effective_modulus(double e1, double nu1, double e2, double nu2)
{
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

// G* of two materials, G* = [2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2]^-1 (Mindlin 1949).
inline double effective_shear_modulus(double e1, double nu1, double e2, double nu2)
{
  return 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2);
}

// Overlap delta(a) of a JKR contact: the forward relation, used to test the inverse.
inline double jkr_overlap(double a, double r_eff, double e_eff, double gamma)
{
  return a * a / r_eff - 2.0 * std::sqrt(kPi * gamma * a / e_eff);
}

// Normal force F(a) of a JKR contact (N, repulsive positive).
inline double jkr_normal_force(double a, double r_eff, double e_eff, double gamma)
{
  const double a3 = a * a * a;
  return 4.0 * e_eff * a3 / (3.0 * r_eff) - 4.0 * std::sqrt(kPi * gamma * e_eff * a3);
}

// Contact radius a(delta) of a JKR contact, closed form. With x = sqrt(a) the overlap
// relation is the depressed quartic x^4 - 2 k R x - R delta = 0, k = sqrt(pi gamma/E).
// Ferrari: x^4 - 2kRx - R delta = (x^2 + m)^2 - 2m (x + kR/(2m))^2 when m is the real
// root of the resolvent cubic m^3 + P m - Q = 0, P = R delta, Q = (k R)^2 / 2, taken by
// Cardano as m = u - v with
// u^3 = Q/2 + sqrt(D), v = P/(3u), D = Q^2/4 + P^3/27. For P > 0 the difference u - v
// cancels, so it is evaluated as Q/(u^2 + uv + v^2) (u^3 - v^3 = Q). Then with s = sqrt(2m)
// x = (s + sqrt(4 k R / s - 2 m)) / 2 (jkr_sqrt_contact_radius takes R delta and kR). Valid while D >= 0, i.e. for
// delta >= -9^(1/3) delta_po, beyond the pull-off point; gamma must be > 0.
inline double jkr_sqrt_contact_radius(double r_delta, double kr)
{
  const double q = 0.5 * kr * kr;
  const double disc = std::fmax(0.0, 0.25 * q * q + r_delta * r_delta * r_delta / 27.0);
  const double u = std::cbrt(0.5 * q + std::sqrt(disc));
  const double v = r_delta / (3.0 * u);
  const double m = (r_delta > 0.0) ? q / (u * u + u * v + v * v) : u - v;
  const double s = std::sqrt(2.0 * m);
  return 0.5 * (s + std::sqrt(std::fmax(0.0, 4.0 * kr / s - 2.0 * m)));
}

// The same root by Newton's method from a nearby root x0 (the previous time step's value):
// two or three steps instead of a cube root, three square roots and three divisions. Returns
// 0 when x0 is not on the stable branch or the iteration has not settled within four
// steps; the caller then takes the closed form. Accepting |dx| < 1e-9 x leaves a relative
// error below about 2.25 (dx/x)^2 < 3e-18 (quadratic convergence, f''/(2f') <= 2.25/x on
// the stable branch).
inline double jkr_sqrt_contact_radius_newton(double r_delta, double kr, double x0)
{
  double x = x0;
  for (int it = 0; it < 4; it++) {
    const double x2 = x * x;
    const double slope = 4.0 * x2 * x - 2.0 * kr;
    if (!(slope > 0.0)) return 0.0;
    const double dx = (x2 * x2 - 2.0 * kr * x - r_delta) / slope;
    x -= dx;
    if (std::fabs(dx) < 1e-9 * x) return x;
  }
  return 0.0;
}

inline double jkr_contact_radius(double delta, double r_eff, double e_eff, double gamma)
{
  const double x = jkr_sqrt_contact_radius(r_eff * delta, std::sqrt(kPi * gamma / e_eff) * r_eff);
  return x * x;
}

// Separation beyond contact at which a JKR contact lets go (m, positive).
inline double jkr_pulloff_distance(double r_eff, double e_eff, double gamma)
{
  return std::cbrt(3.0 * kPi * kPi * gamma * gamma * r_eff / (16.0 * e_eff * e_eff));
}

// Pull-off force of a JKR contact (N, positive).
inline double jkr_pulloff_force(double r_eff, double gamma) { return 3.0 * kPi * gamma * r_eff; }

// Tsuji et al. (1992) damping coefficient from the coefficient of restitution, the
// polynomial fit used by LAMMPS pair granular "damping tsuji".
inline double tsuji_damping_from_restitution(double cor)
{
  const double c2 = cor * cor, c3 = c2 * cor, c4 = c3 * cor, c5 = c4 * cor, c6 = c5 * cor;
  return 1.2728 - 4.2783 * cor + 11.087 * c2 - 22.348 * c3 + 27.467 * c4 - 18.022 * c5 +
      4.8218 * c6;
}

// Rayleigh time step (s) of a sphere of radius r (m), density rho (kg/m^3), shear modulus
// g (Pa) and Poisson ratio nu: pi r sqrt(rho/g) / (0.1631 nu + 0.8766).
inline double rayleigh_time_step(double r, double rho, double g, double nu)
{
  return kPi * r * std::sqrt(rho / g) / (0.1631 * nu + 0.8766);
}

}    // namespace gran
}    // namespace cfddem

#endif
