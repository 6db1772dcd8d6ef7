// While every bond holds, pair gran/jkr/bond must give the forces of LAMMPS pair granular
// with the same pair_coeff line (same liblammps, same packing): after setup and along a short
// trajectory. Unbonded contacts are compared with pair granular hertz/material (and with jkr
// at gamma = 0, whose closed form in pair granular loses about half the digits).
#include "helpers/gran_pair_helpers.h"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

namespace {

using gran_test::Lmp;
using gran_test::max_rel_diff;

const std::string kJkr =
    "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";

struct Snapshot {
  gran_test::PerAtom f, t, x, v, w;
};

Snapshot snapshot(Lmp &lmp)
{
  return {lmp.per_atom("f"), lmp.per_atom("torque"), lmp.per_atom("x"), lmp.per_atom("v"),
          lmp.per_atom("omega")};
}

// Runs the packing with a style; returns the state after setup and after `steps`.
std::pair<Snapshot, Snapshot> trajectory(const std::string &style, const std::string &coeff,
                                         bool bond, int steps, bool newton = true,
                                         double *intact = nullptr)
{
  Lmp lmp;
  lmp.cmds(gran_test::packing_setup(5, 5, 4, newton));
  lmp.cmds(gran_test::pair_lines(style, coeff));
  if (bond) lmp.cmd("pair_modify bond/form yes");
  if (intact) lmp.cmds("compute bonds all gran/bonds\nthermo_style custom step c_bonds[1]\n");
  lmp.cmd("run 0");
  Snapshot setup = snapshot(lmp);
  if (intact) *intact = lmp.equal("c_bonds[1]");
  lmp.cmd("run " + std::to_string(steps));
  return {setup, snapshot(lmp)};
}

void expect_same(const Snapshot &a, const Snapshot &b, double tol, const char *when)
{
  std::cout << when << ": max relative difference force " << max_rel_diff(a.f, b.f)
            << " torque " << max_rel_diff(a.t, b.t) << " position " << max_rel_diff(a.x, b.x)
            << "\n";
  EXPECT_LT(max_rel_diff(a.f, b.f), tol) << when << ": force";
  EXPECT_LT(max_rel_diff(a.t, b.t), tol) << when << ": torque";
  EXPECT_LT(max_rel_diff(a.v, b.v), tol) << when << ": velocity";
  EXPECT_LT(max_rel_diff(a.w, b.w), tol) << when << ": spin";
  EXPECT_LT(max_rel_diff(a.x, b.x), 1e-14) << when << ": position";
}

TEST(PairGranJkrBondVsGranular, BondedPackingMatchesJkrMindlin)
{
  double intact = 0.0;
  auto ours = trajectory("gran/jkr/bond", kJkr, true, 300, true, &intact);
  auto ref = trajectory("granular", kJkr, false, 300);
  // the packing has contacts to compare (about 3 per particle) and forces that matter
  EXPECT_GT(intact, 150.0);
  expect_same(ours.first, ref.first, 1e-10, "setup");
  expect_same(ours.second, ref.second, 1e-10, "after 300 steps");
  // the trajectory moved and changed the forces, so the second check is not the first again
  EXPECT_GT(max_rel_diff(ours.second.f, ours.first.f), 1e-3);
}

TEST(PairGranJkrBondVsGranular, BondedPackingMatchesWithNewtonOff)
{
  auto ours = trajectory("gran/jkr/bond", kJkr, true, 200, false);
  auto ref = trajectory("granular", kJkr, false, 200, false);
  expect_same(ours.first, ref.first, 1e-10, "setup");
  expect_same(ours.second, ref.second, 1e-10, "after 200 steps");
}

TEST(PairGranJkrBondVsGranular, OtherDampingRollingAndTwistingMatch)
{
  for (const std::string coeff :
       {"jkr 1e6 0.5 0.3 1.0 damping tsuji tangential mindlin NULL 1.0 0.5",
        "jkr 1e6 0.01 0.3 1.0 damping velocity tangential mindlin 5e5 0.5 0.4",
        "jkr 1e6 1e4 0.3 1.0 damping mass_velocity tangential mindlin NULL 1.0 0.5",
        "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5 "
        "rolling sds 50.0 1e-3 0.1 twisting marshall"}) {
    auto ours = trajectory("gran/jkr/bond", coeff, true, 200);
    auto ref = trajectory("granular", coeff, false, 200);
    SCOPED_TRACE(coeff);
    expect_same(ours.first, ref.first, 1e-10, "setup");
    expect_same(ours.second, ref.second, 1e-10, "after 200 steps");
  }
}

TEST(PairGranJkrBondVsGranular, UnbondedContactsAreHertzMindlin)
{
  const std::string hertz =
      "hertz/material 1e6 1e7 0.3 damping viscoelastic tangential mindlin NULL 1.0 0.5";
  auto ours = trajectory("gran/jkr/bond", hertz, true, 200);
  auto ref = trajectory("granular", hertz, false, 200);
  expect_same(ours.first, ref.first, 1e-10, "setup");
  expect_same(ours.second, ref.second, 1e-10, "after 200 steps");

  // unbonded jkr contacts are JKR at gamma = 0; pair granular's closed form of it takes a
  // square root of a cancelled difference, so agreement is only to about 1e-8 there
  const std::string jkr0 = "jkr 1e6 1e7 0.3 0.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";
  auto ours0 = trajectory("gran/jkr/bond", kJkr, false, 200);
  auto ref0 = trajectory("granular", jkr0, false, 200);
  EXPECT_LT(max_rel_diff(ours0.first.f, ref0.first.f), 1e-6);
  EXPECT_LT(max_rel_diff(ours0.second.f, ref0.second.f), 1e-6);
  // and cohesion matters here: the bonded packing's forces differ
  auto bonded = trajectory("gran/jkr/bond", kJkr, true, 0);
  EXPECT_GT(max_rel_diff(bonded.first.f, ours0.first.f), 1e-2);
}

}    // namespace
