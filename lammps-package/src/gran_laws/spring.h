// The history spring the tangential, rolling and twisting laws share. The contact stores an
// elastic displacement s: a vector in the tangent plane (tangential and rolling, 3 values) or
// a twist angle about the normal (twisting, 1 value). Each step
//   1. a vector s is turned back into the current tangent plane, keeping its length (skipped
//      when its normal part is negligible: |s.n| k <= frame_epsilon F_c, as pair granular);
//   2. s += v dt (v the relative velocity of the law: sliding, rolling or twist rate);
//   3. the trial force (or torque) F = -k s - c v;
//   4. Coulomb limit: if |F| > F_c, F is scaled to F_c in its own direction and s is reset so
//      that -k s - c v gives that force. A spring with nothing stored (s = 0, only damping) then
//      gives no force for the tangential and rolling laws (AT_REST_NO_FORCE, as pair granular)
//      and the limited force for the twisting law (AT_REST_LIMITED).
// Steps 1-2 only when UPDATE (not during setup). With VECTOR both sides of every choice are
// computed and one is selected, so that a loop over contacts has no branch and vectorises;
// without, the rotation and the limit are computed only where they apply (a contact seen one
// at a time). Both forms give the same result.
#ifndef CFDDEM_GRAN_LAWS_SPRING_H
#define CFDDEM_GRAN_LAWS_SPRING_H

#include <cmath>

namespace cfddem {
namespace gran {

enum SpringAtRest { AT_REST_NO_FORCE = 0, AT_REST_LIMITED = 1 };

// s: stored displacement (N values, updated), n: contact normal (3 values, read when N = 3),
// v: relative velocity of the law (N), step: time step (s), k: stiffness, c: damping
// coefficient, fcrit: the Coulomb limit, frame_epsilon: see step 1; force: F (N values).
template <int N, int AT_REST, bool UPDATE, bool VECTOR>
__attribute__((always_inline)) inline void history_spring(double *s, const double *n,
                                                          const double *v, double step, double k,
                                                          double c, double fcrit,
                                                          double frame_epsilon, double *force)
{
  static_assert(N == 1 || N == 3, "a spring is a tangent-plane vector or a twist angle");
  if (UPDATE) {
    if constexpr (N == 3) {
      const double sn = s[0] * n[0] + s[1] * n[1] + s[2] * n[2];
      const bool rotate = std::fabs(sn) * k > frame_epsilon * fcrit;
      if (VECTOR || rotate) {
        const double mag2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
        double p[N];
        for (int d = 0; d < N; d++) p[d] = s[d] - sn * n[d];
        const double prj2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        const double stretch = std::sqrt(mag2 / prj2);
        const double scale = prj2 > 0.0 ? stretch : 0.0;
        for (int d = 0; d < N; d++) s[d] = rotate ? p[d] * scale : s[d];
      }
    }
    for (int d = 0; d < N; d++) s[d] += v[d] * step;
  }
  double fsq = 0.0;
  for (int d = 0; d < N; d++) {
    force[d] = -k * s[d] - c * v[d];
    fsq += force[d] * force[d];
  }
  const bool slide = fsq > fcrit * fcrit;
  if (VECTOR || slide) {
    double stored_sum = 0.0;
    for (int d = 0; d < N; d++) stored_sum += std::fabs(s[d]);
    const bool stored = AT_REST == AT_REST_LIMITED || stored_sum != 0.0;
    const double limit = fcrit / std::sqrt(fsq);
    const double lim0 = stored ? limit : 0.0;
    const double ratio = slide ? lim0 : 1.0;
    const double k_inv = 1.0 / k;
    const bool reset = slide & stored;
    for (int d = 0; d < N; d++) {
      force[d] *= ratio;
      s[d] = reset ? -(force[d] + c * v[d]) * k_inv : s[d];
    }
  }
}

}    // namespace gran
}    // namespace cfddem

#endif
