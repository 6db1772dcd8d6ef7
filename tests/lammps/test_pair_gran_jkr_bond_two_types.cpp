// Two particle types of different E, nu, surface energy gamma and damping, with only
// `pair_coeff 1 1` and `pair_coeff 2 2` given, so pair gran/jkr/bond mixes the 1-2 pair:
//   E* = [(1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2]^-1, kt = 8 G* of the two materials,
//   gamma, eta_n0, xgammat, mu by geometric mean.
// Checked (a) on two particles of unequal radii against the JKR closed forms of
// helpers/jkr_closed_forms.h with the mixed E*, gamma and R* (force across compression and
// tension, pull-off force and release at the mixed pull-off distance), and (b) on a bonded
// two-type packing: an explicit 1 2 line holding the mixed values (a single material with
// E_12 = 2 (1 - nu_12^2) E*, kt = 8 G*) gives the forces the style mixes. The same packing
// against LAMMPS `pair granular` given that line is the style case two_types_mixed.
// (c) checks that pair granular given the explicit 1 2 line is the JKR contact of the mixed
// materials, which is what makes the style case a valid reference. Pair granular is not run without that
// line: in this LAMMPS version (29 Sep 2021) its init_one mixes the coefficients of a type pair
// without its own pair_coeff but never sets the sub-model choice for it (the arrays holding it
// stay as allocated), so the mixed pair's force depends on whatever memory held, came out as
// Hertz or Hooke forces of the wrong size on one machine and crashed on another. The doc
// page's note on mixing says so.
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using cfddem_test::LammpsInstance;
using gran_test::max_rel_diff;

struct Material {
  double E, nu, gamma, eta, xgammat, mu;
};
const Material kType1{1e6, 0.3, 1.0, 1e7, 1.0, 0.5};
const Material kType2{4e6, 0.2, 0.5, 2e7, 0.8, 0.4};

double geo(double a, double b) { return std::sqrt(a * b); }
const double kEmix = jkr_test::effective_modulus(kType1.E, kType1.nu, kType2.E, kType2.nu);
const double kGmix = jkr_test::effective_shear_modulus(kType1.E, kType1.nu, kType2.E, kType2.nu);
const double kGammaMix = geo(kType1.gamma, kType2.gamma);

std::string coeff_words(const Material &m)
{
  std::ostringstream s;
  s << std::setprecision(17) << "jkr " << m.E << ' ' << m.eta << ' ' << m.nu << ' ' << m.gamma
    << " damping viscoelastic tangential mindlin NULL " << m.xgammat << ' ' << m.mu;
  return s.str();
}

// The mixed 1-2 pair written out as one material: E_12 = 2 (1 - nu^2) E* with nu = 0.3.
std::string mixed_words()
{
  const double nu = 0.3;
  std::ostringstream s;
  s << std::setprecision(17) << "jkr " << 2.0 * (1.0 - nu * nu) * kEmix << ' '
    << geo(kType1.eta, kType2.eta) << ' ' << nu << ' ' << kGammaMix
    << " damping viscoelastic tangential mindlin " << 8.0 * kGmix << ' '
    << geo(kType1.xgammat, kType2.xgammat) << ' ' << geo(kType1.mu, kType2.mu);
  return s.str();
}

std::string per_type_lines(const std::string &style, bool explicit_mixed)
{
  std::string s = "pair_style " + style + "\npair_coeff 1 1 " + coeff_words(kType1) +
      "\npair_coeff 2 2 " + coeff_words(kType2) + "\n";
  if (explicit_mixed) s += "pair_coeff 1 2 " + mixed_words() + "\n";
  return s;
}

// ---- (a) two particles, type 1 (R = 1 mm) and type 2 (R = 1.5 mm) ----

constexpr double kR1 = 1.0e-3, kR2 = 1.5e-3;
const double kReff = jkr_test::effective_radius(kR1, kR2);

struct Pair12 {
  LammpsInstance lmp;
  explicit Pair12(const std::string &style_lines, double delta0)
  {
    std::ostringstream s;
    s << std::setprecision(17)
      << "units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
      << "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 2 box\n"
      << "create_atoms 1 single 0 0 0 units box\ncreate_atoms 2 single " << kR1 + kR2 - delta0
      << " 0 0 units box\nset atom 1 diameter " << 2 * kR1 << "\nset atom 2 diameter " << 2 * kR2
      << "\nset group all density 2650\n" << style_lines
      << "neighbor 2e-4 bin\ntimestep 1e-7\n";
    lmp.commands(s.str());
  }
  // Normal force on atom 1 along -x at overlap delta, repulsive positive (N).
  double force_at(double delta)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "set atom 2 x " << kR1 + kR2 - delta;
    lmp.command(s.str());
    lmp.command("run 0");
    return -lmp.per_atom("f").at(1)[0];
  }
};

TEST(PairGranJkrBondTwoTypes, MixedPairIsJkrWithMixedModulusSurfaceEnergyAndRadius)
{
  const double po = jkr_test::pulloff_distance(kReff, kEmix, kGammaMix);
  Pair12 sys(per_type_lines("gran/jkr/bond", false) + "compute bonds all gran/bonds\n"
             "thermo_style custom step c_bonds[1] c_bonds[2]\n", 0.5 * po);
  sys.lmp.command("pair_modify bond/form yes");
  sys.lmp.command("run 0");
  ASSERT_EQ(sys.lmp.equal("c_bonds[1]"), 1.0);
  for (double ratio : {8.0, 2.0, 0.5, 0.0, -0.5, -0.9, -0.999}) {
    const double delta = ratio * po;
    const double expected = jkr_test::force_of_overlap(delta, kReff, kEmix, kGammaMix);
    EXPECT_NEAR(sys.force_at(delta), expected, 1e-9 * std::fabs(expected) + 1e-14) << ratio;
  }
  // pull-off force 3 pi gamma R* just inside the mixed pull-off distance, released beyond
  const double fpo = jkr_test::pulloff_force(kReff, kGammaMix);
  EXPECT_NEAR(sys.force_at(-po * (1.0 - 1e-6)), -fpo, 1e-4 * fpo);
  EXPECT_EQ(sys.lmp.equal("c_bonds[1]"), 1.0);
  EXPECT_EQ(sys.force_at(-po * (1.0 + 1e-6)), 0.0);
  EXPECT_EQ(sys.lmp.equal("c_bonds[2]"), 1.0);
  // broken: Hertz with the mixed E* and no cohesion
  const double delta = 0.4 * po;
  EXPECT_NEAR(sys.force_at(delta), jkr_test::hertz_force(delta, kReff, kEmix),
              1e-12 * jkr_test::hertz_force(delta, kReff, kEmix));
}

TEST(PairGranJkrBondTwoTypes, PairGranularGivenTheMixedLineIsTheMixedJkrContact)
{
  Pair12 given(per_type_lines("granular", true), 0.0);
  for (double ratio : {8.0, 2.0, 0.5, -0.5}) {
    const double delta = ratio * jkr_test::pulloff_distance(kReff, kEmix, kGammaMix);
    const double jkr = jkr_test::force_of_overlap(delta, kReff, kEmix, kGammaMix);
    EXPECT_NEAR(given.force_at(delta), jkr, 1e-9 * std::fabs(jkr)) << ratio;
  }
}

// ---- (b) the explicit 1 2 line of the mixed values is what the style mixes ----
// (the bonded two-type packing against pair granular given that line is the style case
// style_cases/two_types_mixed.case)

gran_test::PerAtom forces_after(const std::string &style_lines, int steps)
{
  LammpsInstance lmp;
  lmp.commands(gran_test::packing_setup(5, 5, 4, true, 1e-3, "p p p", 2));
  lmp.commands(style_lines);
  lmp.command("pair_modify bond/form yes");
  lmp.command("run " + std::to_string(steps));
  return lmp.per_atom("f");
}

TEST(PairGranJkrBondTwoTypes, ExplicitMixedLineChangesNothingAndTheTypesMatter)
{
  const auto mixed = forces_after(per_type_lines("gran/jkr/bond", false), 300);
  const auto given = forces_after(per_type_lines("gran/jkr/bond", true), 300);
  EXPECT_LT(max_rel_diff(given, mixed), 1e-10);
  // one material for both types differs
  const auto one = forces_after(gran_test::pair_lines("gran/jkr/bond", coeff_words(kType1)), 0);
  EXPECT_GT(max_rel_diff(one, forces_after(per_type_lines("gran/jkr/bond", false), 0)), 1e-2);
}

}    // namespace
