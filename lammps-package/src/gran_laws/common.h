// What the contact laws of gran_laws/ have in common: effective radius and mass of two bodies
// (a wall is a body of infinite radius and mass), the mixing rule of most coefficients, and the
// range checks every law uses for its coefficients. A check returns an empty string when the
// value is accepted, else the message naming the coefficient and what is accepted; the style
// that reads the coefficients adds its own prefix (the command and keyword) and stops.
#ifndef CFDDEM_GRAN_LAWS_COMMON_H
#define CFDDEM_GRAN_LAWS_COMMON_H

#include "fmt/format.h"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>

namespace cfddem {
namespace gran {

// Effective radius and mass of two bodies (m, kg); a wall is kWall (infinite), so that for a
// wall contact R* = R and m* = m of the particle.
constexpr double kWall = std::numeric_limits<double>::infinity();
inline double effective_radius(double r1, double r2)
{
  return r2 == kWall ? r1 : r1 == kWall ? r2 : r1 * r2 / (r1 + r2);
}
inline double effective_mass(double m1, double m2)
{
  return m2 == kWall ? m1 : m1 == kWall ? m2 : m1 * m2 / (m1 + m2);
}

// The mixing rule of a coefficient of two types that has no rule of its own (as LAMMPS pair
// granular mixes damping, cohesion and friction coefficients).
inline double geometric_mean(double a, double b) { return std::sqrt(a * b); }

inline std::string check_positive(double v, const char *name)
{
  return v > 0.0 ? std::string() : fmt::format("{} must be > 0, got {}", name, v);
}
inline std::string check_nonnegative(double v, const char *name)
{
  return v >= 0.0 ? std::string() : fmt::format("{} must be >= 0, got {}", name, v);
}
// The first non-empty message of several checks.
inline std::string first_error(std::initializer_list<std::string> messages)
{
  for (const std::string &m : messages)
    if (!m.empty()) return m;
  return std::string();
}

}    // namespace gran
}    // namespace cfddem

#endif
