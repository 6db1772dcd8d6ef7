// The contact laws of lammps-package/src/gran_laws/ as parts, without LAMMPS: each law's
// coefficient checks (the message names the coefficient and what is accepted), its mixing
// rule for two types against the closed forms of helpers/jkr_closed_forms.h, its number of
// history values, and the history spring shared by the tangential, rolling and twisting laws
// (turned into the tangent plane at constant length, Coulomb limit in the trial direction with
// the stored displacement reset to match).
#include "gran_contact_laws.h"
#include "helpers/jkr_closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace cfddem::gran;

bool says(const std::string &message, const std::string &text)
{
  return message.find(text) != std::string::npos;
}

TEST(GranLaws, ChecksNameTheCoefficientAndTheRange)
{
  const NormalInput good{NORMAL_JKR, 1e6, 0.0, 0.3, 1.0};
  EXPECT_EQ(check_normal(good), "");
  NormalInput bad = good;
  bad.e = 0.0;
  EXPECT_TRUE(says(check_normal(bad), "Young's modulus E (Pa) must be > 0, got 0")) << check_normal(bad);
  bad = good;
  bad.nu = 0.5;
  EXPECT_TRUE(says(check_normal(bad), "Poisson ratio nu must be in (-1, 0.5), got 0.5"));
  bad.nu = -1.0;
  EXPECT_TRUE(says(check_normal(bad), "Poisson ratio nu must be in (-1, 0.5)"));
  bad = good;
  bad.gamma = -1.0;
  EXPECT_TRUE(says(check_normal(bad), "surface energy gamma (J/m^2) must be >= 0"));

  EXPECT_EQ(check_damping(DAMPING_VISCOELASTIC, 0.0), "");
  EXPECT_TRUE(says(check_damping(DAMPING_VELOCITY, -1.0), "damping eta_n0 must be >= 0"));
  EXPECT_EQ(check_damping(DAMPING_TSUJI, 1.0), "");
  for (double e : {0.0, 1.5, -0.2})
    EXPECT_TRUE(says(check_damping(DAMPING_TSUJI, e), "coefficient of restitution and must be in (0, 1]")) << e;
  EXPECT_EQ(damping_law("tsuji"), DAMPING_TSUJI);
  EXPECT_EQ(damping_law("viscous"), -1);

  EXPECT_EQ(Mindlin::check({TANGENTIAL_MINDLIN, -1.0, 1.0, 0.5}), "");    // kt NULL
  EXPECT_TRUE(says(Mindlin::check({TANGENTIAL_MINDLIN, 0.0, 1.0, 0.5}), "tangential stiffness kt (Pa) must be > 0"));
  EXPECT_TRUE(says(Mindlin::check({TANGENTIAL_MINDLIN, -1.0, -1.0, 0.5}), "tangential damping xgammat must be >= 0"));
  EXPECT_TRUE(says(Mindlin::check({TANGENTIAL_MINDLIN, -1.0, 1.0, -0.5}), "friction coefficient mu must be >= 0"));

  // rolling coefficients are checked only when the law is on
  EXPECT_EQ(RollingSds::check({ROLL_NONE, 0.0, 0.0, 0.0}), "");
  EXPECT_TRUE(says(RollingSds::check({ROLL_SDS, 0.0, 0.1, 0.1}), "rolling stiffness kR must be > 0"));
  EXPECT_TRUE(says(RollingSds::check({ROLL_SDS, 1.0, -0.1, 0.1}), "rolling damping gammaR must be >= 0"));
  EXPECT_TRUE(says(RollingSds::check({ROLL_SDS, 1.0, 0.1, -0.1}), "rolling friction muR must be >= 0"));
}

TEST(GranLaws, MixingRules)
{
  const NormalInput a{NORMAL_JKR, 1e6, 0.0, 0.3, 1.0}, b{NORMAL_JKR, 4e6, 0.0, 0.2, 0.25};
  const NormalLaw ab = NormalLaw::mix(a, b);
  const double e_eff = jkr_test::effective_modulus(1e6, 0.3, 4e6, 0.2);
  EXPECT_NEAR(ab.e_eff, e_eff, 1e-12 * e_eff);
  EXPECT_NEAR(ab.gamma, 0.5, 1e-15);    // sqrt(1 x 0.25)
  EXPECT_EQ(ab.bondable, 1);
  EXPECT_NEAR(ab.pulloff(1e-3), jkr_pulloff_distance(1e-3, e_eff, 0.5), 1e-12 * ab.pulloff(1e-3));
  // one material: the mix of a type with itself is the type's own law
  EXPECT_TRUE(NormalLaw::of(a).e_eff == jkr_test::effective_modulus(1e6, 0.3, 1e6, 0.3));
  // hertz/material: no cohesion, never bondable, the Coulomb limit with the damping force
  const NormalLaw hm = NormalLaw::of({NORMAL_HERTZ_MATERIAL, 1e6, 0.0, 0.3, 0.0});
  EXPECT_EQ(hm.gamma, 0.0);
  EXPECT_EQ(hm.bondable, 0);
  EXPECT_EQ(hm.crit_damp, 1.0);

  // tangential: NULL on both -> 8 G* of the two materials; one given -> geometric mean of the
  // given kt and 8 G* of the other type's material
  const double g_ab = jkr_test::effective_shear_modulus(1e6, 0.3, 4e6, 0.2);
  double mixed_kt = 0.0;
  const Mindlin both_null = Mindlin::mix({TANGENTIAL_MINDLIN, -1.0, 1.0, 0.5}, 1e6, 0.3,
                                         {TANGENTIAL_MINDLIN, -1.0, 0.25, 0.125}, 4e6, 0.2, &mixed_kt);
  EXPECT_NEAR(both_null.kt, 8.0 * g_ab, 1e-12 * g_ab);
  EXPECT_EQ(mixed_kt, -1.0);
  EXPECT_NEAR(both_null.xgammat, 0.5, 1e-15);
  EXPECT_NEAR(both_null.mu, std::sqrt(0.5 * 0.125), 1e-15);
  const Mindlin one_given = Mindlin::mix({TANGENTIAL_MINDLIN, 3e6, 1.0, 0.5}, 1e6, 0.3,
                                         {TANGENTIAL_MINDLIN, -1.0, 1.0, 0.5}, 4e6, 0.2, &mixed_kt);
  const double kt_b = 8.0 * jkr_test::effective_shear_modulus(4e6, 0.2, 4e6, 0.2);
  EXPECT_NEAR(one_given.kt, std::sqrt(3e6 * kt_b), 1e-12 * one_given.kt);
  EXPECT_EQ(mixed_kt, one_given.kt);

  // damping: tsuji converts each restitution coefficient first, then the geometric mean
  EXPECT_NEAR(mix_damping_prefactor(DAMPING_TSUJI, 0.5, 0.9),
              std::sqrt(tsuji_damping_from_restitution(0.5) * tsuji_damping_from_restitution(0.9)), 1e-15);
  EXPECT_NEAR(mix_damping_prefactor(DAMPING_VISCOELASTIC, 4.0, 9.0), 6.0, 1e-14);

  const RollingInput r = RollingSds::mix({ROLL_SDS, 1.0, 4.0, 0.25}, {ROLL_SDS, 4.0, 1.0, 1.0});
  EXPECT_NEAR(r.kroll, 2.0, 1e-15);
  EXPECT_NEAR(r.gammaroll, 2.0, 1e-15);
  EXPECT_NEAR(r.muroll, 0.5, 1e-15);
}

TEST(GranLaws, HistoryValues)
{
  // the pair's layout: tangential, rolling, twisting, then the normal law's bond state and guess
  EXPECT_EQ(Mindlin::kHistory, 3);
  EXPECT_EQ(RollingSds::kHistory, 3);
  EXPECT_EQ(TwistingMarshall::kHistory, 1);
  EXPECT_EQ(kNormalHistory, 2);
  EXPECT_EQ(Mindlin::kSwapSign, -1.0);
  EXPECT_EQ(RollingSds::kSwapSign, 1.0);
  EXPECT_EQ(TwistingMarshall::kSwapSign, 1.0);
}

// Each for both forms of the spring: VECTOR (no branch, the batched kernel) and not.
template <bool VECTOR> void spring_turns_into_the_tangent_plane_at_constant_length()
{
  const double n[3] = {0.0, 0.0, 1.0};
  double s[3] = {3e-6, 0.0, 4e-6};    // length 5e-6, partly along the normal
  const double v[3] = {0.0, 0.0, 0.0};
  double f[3];
  history_spring<3, AT_REST_NO_FORCE, true, VECTOR>(s, n, v, 1e-5, 1e3, 0.0, 1.0, 1e-10, f);
  EXPECT_NEAR(s[0], 5e-6, 1e-20);
  EXPECT_EQ(s[1], 0.0);
  EXPECT_EQ(s[2], 0.0);
  EXPECT_NEAR(f[0], -5e-3, 1e-17);    // below the limit: the spring force
  // not during setup (UPDATE false): nothing turned, nothing added
  double s0[3] = {3e-6, 0.0, 4e-6};
  history_spring<3, AT_REST_NO_FORCE, false, VECTOR>(s0, n, v, 1e-5, 1e3, 0.0, 1.0, 1e-10, f);
  EXPECT_EQ(s0[0], 3e-6);
  EXPECT_EQ(s0[2], 4e-6);
}

template <bool VECTOR> void spring_coulomb_limit_keeps_the_trial_direction()
{
  const double n[3] = {0.0, 0.0, 1.0};
  const double k = 2e3, c = 0.5, fcrit = 1e-3;
  const double v[3] = {1e-3, -2e-3, 0.0};
  double s[3] = {4e-6, 3e-6, 0.0};
  double f[3];
  history_spring<3, AT_REST_NO_FORCE, false, VECTOR>(s, n, v, 1e-5, k, c, fcrit, 1e-10, f);
  const double trial[3] = {-k * 4e-6 - c * v[0], -k * 3e-6 - c * v[1], 0.0};
  const double trial_mag = std::hypot(trial[0], trial[1]);
  ASSERT_GT(trial_mag, fcrit);
  EXPECT_NEAR(std::hypot(f[0], f[1]), fcrit, 1e-15);
  EXPECT_NEAR(f[0] / fcrit, trial[0] / trial_mag, 1e-13);
  EXPECT_NEAR(f[1] / fcrit, trial[1] / trial_mag, 1e-13);
  // the stored displacement gives the limited force: -k s - c v = F
  for (int d = 0; d < 2; d++) EXPECT_NEAR(-k * s[d] - c * v[d], f[d], 1e-15) << d;

  // nothing stored: no force for the tangential and rolling laws, the limited one for twisting
  double rest[3] = {0.0, 0.0, 0.0};
  history_spring<3, AT_REST_NO_FORCE, false, VECTOR>(rest, n, v, 1e-5, k, 10.0, fcrit, 1e-10, f);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], 0.0);
  EXPECT_EQ(rest[0], 0.0);
  double angle = 0.0, torque = 0.0;
  const double rate = 2.0;
  history_spring<1, AT_REST_LIMITED, false, VECTOR>(&angle, nullptr, &rate, 1e-5, k, 10.0, fcrit, 0.0, &torque);
  EXPECT_NEAR(torque, -fcrit, 1e-18);
  EXPECT_NEAR(-k * angle - 10.0 * rate, torque, 1e-15 * 10.0 * rate);    // the sum of two terms of 20
}

TEST(GranLaws, SpringTurnsIntoTheTangentPlaneAtConstantLength)
{
  spring_turns_into_the_tangent_plane_at_constant_length<true>();
  spring_turns_into_the_tangent_plane_at_constant_length<false>();
}

TEST(GranLaws, SpringCoulombLimitKeepsTheTrialDirection)
{
  spring_coulomb_limit_keeps_the_trial_direction<true>();
  spring_coulomb_limit_keeps_the_trial_direction<false>();
}

}    // namespace
