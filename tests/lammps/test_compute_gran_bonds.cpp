// compute gran/bonds: a chain of four bonded particles; pulling the last one away breaks one
// bond: global [1] intact, [2] broken, per-atom broken counts; the same with newton off and
// across a periodic boundary (a pair seen through its own image is counted once).
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include "atom.h"
#include "lammps.h"
#include "modify.h"
#include "compute.h"

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>

namespace {

// Chain along x: atoms 1..4 spaced by 1.99 mm (2 mm spheres, overlapping).
std::string chain(bool newton, bool periodic)
{
  std::ostringstream s;
  s << std::setprecision(17) << "units si\natom_style sphere\natom_modify map array\n"
    << "boundary " << (periodic ? "p" : "f") << " f f\nnewton " << (newton ? "on" : "off")
    << "\ncomm_modify vel yes\n";
  // periodic: box length 4 spacings, so atoms 4 and 1 also touch through the boundary
  if (periodic)
    s << "region box block 0 0.00796 -0.01 0.01 -0.01 0.01 units box\n";
  else
    s << "region box block -0.01 0.02 -0.01 0.01 -0.01 0.01 units box\n";
  s << "create_box 1 box\n";
  for (int k = 0; k < 4; k++) s << "create_atoms 1 single " << 0.001 + 0.00199 * k << " 0 0 units box\n";
  s << "set group all diameter 2e-3\nset group all density 2650\n"
    << "pair_style gran/jkr/bond\n"
    << "pair_coeff * * jkr 1e6 0.0 0.3 1.0 tangential mindlin NULL 0.0 0.5\n"
    << "neighbor 2e-4 bin\ntimestep 1e-6\ncompute bonds all gran/bonds\n"
    << "thermo_style custom step c_bonds[1] c_bonds[2]\n"
    << "pair_modify bond/form yes\nrun 0\n";
  return s.str();
}

std::vector<double> per_atom_broken(cfddem_test::LammpsInstance &lmp)
{
  auto *c = lmp.lmp()->modify->compute[lmp.lmp()->modify->find_compute("bonds")];
  c->compute_peratom();
  std::vector<double> out(5, -1.0);
  for (int i = 0; i < lmp.lmp()->atom->nlocal; i++) out[lmp.lmp()->atom->tag[i]] = c->vector_atom[i];
  return out;
}

void check_chain(bool newton, bool periodic)
{
  cfddem_test::LammpsInstance lmp;
  lmp.commands(chain(newton, periodic));
  const double bonds0 = periodic ? 4.0 : 3.0;
  EXPECT_EQ(lmp.equal("c_bonds[1]"), bonds0);
  EXPECT_EQ(lmp.equal("c_bonds[2]"), 0.0);
  // move atom 3 by +(pull-off + margin): bond 2-3 breaks, 3-4 compresses but stays
  const double reff = 0.5e-3, eeff = 1e6 / (2 * (1 - 0.09));
  std::ostringstream mv;
  mv << std::setprecision(17) << "set atom 3 x "
     << 0.001 + 0.00199 * 2 + 0.00001 + jkr_test::pulloff_distance(reff, eeff, 1.0) + 1e-6;
  lmp.command(mv.str());
  lmp.command("run 0");
  EXPECT_EQ(lmp.equal("c_bonds[1]"), bonds0 - 1.0);
  EXPECT_EQ(lmp.equal("c_bonds[2]"), 1.0);
  const auto broken = per_atom_broken(lmp);
  EXPECT_EQ(broken[1], 0.0);
  EXPECT_EQ(broken[2], 1.0);
  EXPECT_EQ(broken[3], 1.0);
  EXPECT_EQ(broken[4], 0.0);
}

TEST(ComputeGranBonds, ChainNewtonOn) { check_chain(true, false); }
TEST(ComputeGranBonds, ChainNewtonOff) { check_chain(false, false); }
TEST(ComputeGranBonds, PeriodicRingNewtonOn) { check_chain(true, true); }
TEST(ComputeGranBonds, PeriodicRingNewtonOff) { check_chain(false, true); }

TEST(ComputeGranBonds, RequiresPairGranJkrBond)
{
  const auto p = cfddem_test::run_lmp("units si\natom_style sphere\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n"
      "create_atoms 1 single 0.5 0.5 0.5\nset group all diameter 0.01\ncomm_modify vel yes\n"
      "pair_style granular\npair_coeff * * hertz/material 1e6 0 0.3 tangential linear_nohistory 0 0\n"
      "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1]\nrun 0\n", {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_NE(p.exit_code, 0);
  EXPECT_NE(p.output().find("compute gran/bonds requires pair_style gran/jkr/bond"), std::string::npos)
      << p.output();
}

TEST(ComputeGranBonds, RejectsArguments)
{
  const auto p = cfddem_test::run_lmp("units si\natom_style sphere\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n"
      "compute bonds all gran/bonds extra\n", {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_NE(p.exit_code, 0);
  EXPECT_NE(p.output().find("compute gran/bonds: takes no arguments"), std::string::npos) << p.output();
}

}    // namespace
