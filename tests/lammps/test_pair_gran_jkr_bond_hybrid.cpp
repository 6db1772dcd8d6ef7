// pair gran/jkr/bond as a sub-style of pair_style hybrid: LAMMPS's hybrid refuses the
// bond/form keyword of pair_modify (it applies every keyword to itself first), so bonds are
// formed with `cfddem bond/form yes`, which works with and without hybrid. The bonded pair then
// holds in tension exactly as with the style alone, breaks at the pull-off distance, and is
// counted by compute gran/bonds.
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace {

const char *kJkr = "jkr 1e6 1e7 0.3 1.0 tangential mindlin NULL 1.0 0.5";

// Atoms 1 and 2 (type 1) touch; atom 3 (type 2) is far from both.
std::string scene(bool hybrid)
{
  std::string s =
      "units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
      "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 2 box\n"
      "create_atoms 1 single -0.0005 0 0 units box\ncreate_atoms 1 single 0.00149 0 0 units box\n"
      "create_atoms 2 single 0 0.005 0 units box\n"
      "set group all diameter 2e-3\nset group all density 2650\n";
  if (hybrid)
    s += std::string("pair_style hybrid gran/jkr/bond granular\n"
                     "pair_coeff * * granular hertz/material 1e6 0 0.3 tangential linear_nohistory 0 0\n"
                     "pair_coeff 1 1 gran/jkr/bond ") + kJkr + "\n";
  else
    s += std::string("pair_style gran/jkr/bond\npair_coeff * * ") + kJkr + "\n";
  return s + "neighbor 2e-4 bin\ntimestep 1e-6\ncompute bonds all gran/bonds\n"
             "thermo_style custom step c_bonds[1] c_bonds[2]\ncfddem bond/form yes\nrun 0\n";
}

// x of atom 2 with a surface gap of `gap` m from atom 1
std::string move_to_gap(double gap)
{
  std::ostringstream s;
  s << std::setprecision(17) << "set atom 2 x " << -0.0005 + 0.002 + gap << "\nrun 0\n";
  return s.str();
}

TEST(PairGranJkrBondHybrid, BondFormByCfddemCommand)
{
  const double reff = 0.5e-3, eeff = 1e6 / (2 * (1 - 0.09));
  const double pulloff = jkr_test::pulloff_distance(reff, eeff, 1.0);
  cfddem_test::LammpsInstance hybrid, alone;
  hybrid.commands(scene(true));
  alone.commands(scene(false));
  EXPECT_EQ(hybrid.equal("c_bonds[1]"), 1.0);
  EXPECT_EQ(alone.equal("c_bonds[1]"), 1.0);

  // in tension within the pull-off distance the bond holds and pulls atom 2 back
  hybrid.commands(move_to_gap(0.5 * pulloff));
  alone.commands(move_to_gap(0.5 * pulloff));
  const double fx_hybrid = hybrid.per_atom("f").at(2)[0];
  const double fx_alone = alone.per_atom("f").at(2)[0];
  EXPECT_LT(fx_hybrid, 0.0) << "no cohesion: the pair was not bonded under hybrid";
  EXPECT_NEAR(fx_hybrid, fx_alone, 1e-12 * std::fabs(fx_alone));
  EXPECT_EQ(hybrid.equal("c_bonds[1]"), 1.0);

  hybrid.commands(move_to_gap(1.5 * pulloff));
  EXPECT_EQ(hybrid.equal("c_bonds[1]"), 0.0);
  EXPECT_EQ(hybrid.equal("c_bonds[2]"), 1.0);

  // cfddem bond/form no cancels a pending request
  cfddem_test::LammpsInstance cancelled;
  std::string text = scene(true);
  text.replace(text.find("cfddem bond/form yes\n"), 21, "cfddem bond/form yes\ncfddem bond/form no\n");
  cancelled.commands(text);
  EXPECT_EQ(cancelled.equal("c_bonds[1]"), 0.0);
}

}    // namespace
