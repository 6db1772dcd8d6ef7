// Rolling (sds) and twisting (marshall) resistance of pair gran/jkr/bond on two spheres
// held at a fixed overlap and spun at a constant relative rate (no time integration, so
// positions and spins stay put while the pair history accumulates), against closed forms
// written here (Luding 2008; Wang et al. 2015; Marshall 2009):
//   rolling:  v_r = R* |w_1 - w_2| (spin normal to the contact), F_r = k_R xi + gamma_R v_r
//             with xi = v_r t, limited to mu_R F_crit; torque R* F_r, opposing the rolling;
//   twisting: k_tw = kt a^2/2, kt = 8 G* a, torque k_tw theta (theta = relative twist
//             angle), limited to 2/3 a mu F_crit;
// F_crit = |F_ne + 6 pi gamma R*| for bonded JKR contacts, |F_ne| for unbonded ones. Both
// limits are Coulomb-like: the torque saturates there, and after the spin reverses it
// unloads along the elastic line from the limit. The same sequences against LAMMPS
// `pair granular` (jkr, rolling sds, twisting marshall), which has both models in this
// version.
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace {

using cfddem_test::LammpsInstance;

constexpr double kR = 1e-3, kE = 1e6, kNu = 0.3, kGamma = 1.0, kMu = 0.5;
constexpr double kRollK = 1e3, kRollGamma = 2e-3, kRollMu = 0.1;    // N/m, N s/m, -
constexpr double kDt = 1e-6;
const double kReff = 0.5 * kR;
const double kEeff = jkr_test::effective_modulus(kE, kNu, kE, kNu);
const double kGeff = jkr_test::effective_shear_modulus(kE, kNu, kE, kNu);
const double kPulloff = jkr_test::pulloff_distance(kReff, kEeff, kGamma);
const double kDelta = 2.0 * kPulloff;    // overlap of the pair (m)

std::string coeff()
{
  std::ostringstream s;
  s << std::setprecision(17) << "jkr " << kE << " 0.0 " << kNu << ' ' << kGamma
    << " damping viscoelastic tangential mindlin NULL 0.0 " << kMu << " rolling sds " << kRollK
    << ' ' << kRollGamma << ' ' << kRollMu << " twisting marshall";
  return s.str();
}

// Contact radius and F_crit of the pair at kDelta, from the closed forms.
struct ClosedForm {
  double a, fcrit;
};
ClosedForm closed_form(bool bonded, double delta = kDelta)
{
  if (!bonded) {
    const double a = std::sqrt(kReff * delta);
    return {a, jkr_test::hertz_force(delta, kReff, kEeff)};
  }
  const double a = jkr_test::contact_radius(delta, kReff, kEeff, kGamma);
  const double fne = jkr_test::force_of_radius(a, kReff, kEeff, kGamma);
  return {a, std::fabs(fne + 2.0 * jkr_test::pulloff_force(kReff, kGamma))};
}

struct SpinPair {
  LammpsInstance lmp;
  // bond: bonded pair of gran/jkr/bond (pair granular jkr is always cohesive)
  SpinPair(const std::string &style, bool bond)
  {
    std::ostringstream s;
    s << std::setprecision(17)
      << "units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
      << "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n"
      << "create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single " << 2 * kR - kDelta
      << " 0 0 units box\nset group all diameter " << 2 * kR << "\nset group all density 2650\n"
      << "pair_style " << style << "\npair_coeff * * " << coeff() << "\n"
      << "neighbor 2e-4 bin\nneigh_modify every 1 delay 0 check no\ntimestep " << kDt << "\n";
    lmp.commands(s.str());
    if (bond && style == "gran/jkr/bond") lmp.command("pair_modify bond/form yes");
    lmp.command("run 0 post no");
  }
  void spin(const std::array<double, 3> &w1, const std::array<double, 3> &w2)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "set atom 1 omega " << w1[0] << ' ' << w1[1] << ' ' << w1[2]
      << "\nset atom 2 omega " << w2[0] << ' ' << w2[1] << ' ' << w2[2] << "\n";
    lmp.commands(s.str());
  }
  // Torque on atom 1 after `steps` more steps; checks the torque on 2 is its opposite and
  // no force other than the normal one acts.
  std::array<double, 3> run(int steps)
  {
    lmp.command("run " + std::to_string(steps) + " post no");
    const auto t = lmp.per_atom("torque");
    const auto f = lmp.per_atom("f");
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.at(2)[k], -t.at(1)[k], 1e-12 * norm(t.at(1)) + 1e-30);
    EXPECT_EQ(f.at(1)[1], 0.0);
    EXPECT_EQ(f.at(1)[2], 0.0);
    return t.at(1);
  }
  void overlap(double delta)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "set atom 2 x " << 2 * kR - delta;
    lmp.command(s.str());
  }
  static double norm(const std::array<double, 3> &v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
};

// Torque on atom 1 about the spin axis after each stage of: load for n_half steps (half
// the limit), on to saturation, reverse the spin for n_half steps, on to the opposite limit.
std::vector<double> twist_sequence(SpinPair &sys, double w, int n_half)
{
  std::vector<double> out;
  sys.spin({w, 0, 0}, {0, 0, 0});
  out.push_back(sys.run(n_half)[0]);
  out.push_back(sys.run(3 * n_half)[0]);
  sys.spin({-w, 0, 0}, {0, 0, 0});
  out.push_back(sys.run(n_half)[0]);
  out.push_back(sys.run(5 * n_half)[0]);
  return out;
}

std::vector<double> roll_sequence(SpinPair &sys, double w, int n_half)
{
  std::vector<double> out;
  sys.spin({0, 0, w}, {0, 0, -w});    // equal radii: no sliding at the contact, pure rolling
  out.push_back(sys.run(n_half)[2]);
  out.push_back(sys.run(3 * n_half)[2]);
  sys.spin({0, 0, -w}, {0, 0, w});
  out.push_back(sys.run(n_half)[2]);
  out.push_back(sys.run(5 * n_half)[2]);
  return out;
}

void check_twist(bool bonded)
{
  const ClosedForm cf = closed_form(bonded);
  const double k_twist = 0.5 * (8.0 * kGeff * cf.a) * cf.a * cf.a;
  const double limit = 2.0 / 3.0 * cf.a * kMu * cf.fcrit;
  const int n_half = 50;
  // the elastic torque reaches half the limit after n_half steps
  const double w = 0.5 * limit / (k_twist * n_half * kDt);
  SpinPair sys("gran/jkr/bond", bonded);
  const auto t = twist_sequence(sys, w, n_half);
  // spin +w about x with n = -x: the twist angle is -w t, the torque on 1 opposes w
  EXPECT_NEAR(t[0], -0.5 * limit, 1e-9 * limit);
  EXPECT_NEAR(t[1], -limit, 1e-9 * limit);
  EXPECT_NEAR(t[2], -0.5 * limit, 1e-9 * limit);    // unloads from the limit, not from zero
  EXPECT_NEAR(t[3], limit, 1e-9 * limit);
}

void check_roll(bool bonded)
{
  const ClosedForm cf = closed_form(bonded);
  const double limit = kReff * kRollMu * cf.fcrit;    // torque
  const int n_half = 50;
  // R* F_r = R* (k_R v_r t + gamma_R v_r), v_r = 2 w R*: half the limit after n_half steps
  const double w = 0.5 * kRollMu * cf.fcrit / (2.0 * kReff * (kRollK * n_half * kDt + kRollGamma));
  SpinPair sys("gran/jkr/bond", bonded);
  const auto t = roll_sequence(sys, w, n_half);
  EXPECT_NEAR(t[0], -0.5 * limit, 1e-9 * limit);
  EXPECT_NEAR(t[1], -limit, 1e-9 * limit);
  // reversed: elastic part from the limit minus k_R v_r (n_half dt), damping now opposite
  const double v_r = 2.0 * w * kReff;
  const double after = -limit + kReff * (kRollK * v_r * n_half * kDt) + kReff * 2.0 * kRollGamma * v_r;
  EXPECT_NEAR(t[2], after, 1e-9 * limit);
  EXPECT_NEAR(t[3], limit, 1e-9 * limit);
}

// At the limit, the overlap shrinks (the limit drops) and the spin reverses slightly: the
// contact slips back to the new, smaller limit and keeps resisting the twist or roll it
// carries, as a Coulomb slider does; it does not jump to the opposite limit. The first run
// after the change starts with LAMMPS's setup force call (no history increment), where the
// stored twist exceeds the new limit before the reversed spin has moved it at all.
// Returns the torque about the spin axis one step after the reversal, and the new limit.
std::pair<double, double> unload_then_reverse(const std::string &style, bool bonded, bool roll)
{
  const ClosedForm cf = closed_form(bonded);
  SpinPair sys(style, bonded);
  const int axis = roll ? 2 : 0;
  double w;
  if (roll) {
    w = kRollMu * cf.fcrit / (2.0 * kReff * (kRollK * 50 * kDt + kRollGamma));
    sys.spin({0, 0, w}, {0, 0, -w});
  } else {
    w = 2.0 / 3.0 * kMu * cf.fcrit / (4.0 * kGeff * cf.a * cf.a * 50 * kDt);
    sys.spin({w, 0, 0}, {0, 0, 0});
  }
  const double loaded = sys.run(200)[axis];
  const double limit = roll ? kReff * kRollMu * cf.fcrit : 2.0 / 3.0 * cf.a * kMu * cf.fcrit;
  EXPECT_NEAR(loaded, -limit, 1e-9 * limit);
  const double delta = 0.8 * kDelta;
  const ClosedForm cf2 = closed_form(bonded, delta);
  const double limit2 = roll ? kReff * kRollMu * cf2.fcrit : 2.0 / 3.0 * cf2.a * kMu * cf2.fcrit;
  EXPECT_LT(limit2, 0.95 * limit);
  sys.overlap(delta);
  const double slow = 1e-3 * w;
  if (roll)
    sys.spin({0, 0, -slow}, {0, 0, slow});
  else
    sys.spin({-slow, 0, 0}, {0, 0, 0});
  return {sys.run(1)[axis], limit2};
}

void check_unload_then_reverse(bool bonded, bool roll)
{
  const auto [t, limit2] = unload_then_reverse("gran/jkr/bond", bonded, roll);
  // one step of the slow reverse spin unloads by less than 1e-4 of the limit
  EXPECT_LT(t, -(1.0 - 1e-4) * limit2) << (roll ? "rolling" : "twisting");
  EXPECT_GT(t, -limit2 * (1.0 + 1e-9)) << (roll ? "rolling" : "twisting");
}

TEST(PairGranJkrBondRollingTwisting, TwistAtTheLimitKeepsItsSignWhenTheLimitDropsAndTheSpinReverses)
{
  check_unload_then_reverse(true, false);
  check_unload_then_reverse(false, false);
}

TEST(PairGranJkrBondRollingTwisting, RollingAtTheLimitKeepsItsSignWhenTheLimitDropsAndTheSpinReverses)
{
  check_unload_then_reverse(true, true);
  check_unload_then_reverse(false, true);
}

// Where the styles differ: pair granular (29 Sep 2021) takes the slip direction of Marshall
// twisting from the sign of the twist rate, so in the case above its twisting torque jumps
// to the opposite limit (its rolling limit keeps the sign, as ours). If a later LAMMPS
// changes this, this test fails and the doc page's note must change.
TEST(PairGranJkrBondRollingTwisting, PairGranularTwistFlipsToTheOppositeLimitThere)
{
  const auto [t, limit2] = unload_then_reverse("granular", true, false);
  EXPECT_NEAR(t, limit2, 1e-9 * limit2);
  const auto [tr, rlimit2] = unload_then_reverse("granular", true, true);
  EXPECT_LT(tr, -(1.0 - 1e-4) * rlimit2);
}

TEST(PairGranJkrBondRollingTwisting, BondedTwistSaturatesAtTwoThirdsAMuFcrit) { check_twist(true); }
TEST(PairGranJkrBondRollingTwisting, UnbondedTwistSaturatesAtTheHertzLimit) { check_twist(false); }
TEST(PairGranJkrBondRollingTwisting, BondedRollingSaturatesAtRMuRFcrit) { check_roll(true); }
TEST(PairGranJkrBondRollingTwisting, UnbondedRollingSaturatesAtTheHertzLimit) { check_roll(false); }

TEST(PairGranJkrBondRollingTwisting, BondedSequencesEqualPairGranular)
{
  const ClosedForm cf = closed_form(true);
  const double w_twist = 2.0 / 3.0 * kMu * cf.fcrit / (4.0 * kGeff * cf.a * cf.a * 100 * kDt);
  const double w_roll = kRollMu * cf.fcrit / (2.0 * kReff * (kRollK * 100 * kDt + kRollGamma));
  for (bool roll : {false, true}) {
    SpinPair ours("gran/jkr/bond", true), ref("granular", true);
    const auto a = roll ? roll_sequence(ours, w_roll, 50) : twist_sequence(ours, w_twist, 50);
    const auto b = roll ? roll_sequence(ref, w_roll, 50) : twist_sequence(ref, w_twist, 50);
    for (std::size_t k = 0; k < a.size(); ++k)
      EXPECT_NEAR(a[k], b[k], 1e-10 * std::fabs(b[k])) << (roll ? "rolling" : "twisting") << " stage " << k;
  }
}

}    // namespace
