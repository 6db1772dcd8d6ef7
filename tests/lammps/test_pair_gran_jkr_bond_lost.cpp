// pair gran/jkr/bond: a bonded pair that leaves the neighbor list in one jump (displace_atoms,
// set atom x, change_box remap) counts as broken, is reported by compute gran/bonds and never
// bonds again, on 1 and 2 MPI ranks and across write_restart/read_restart; a bond whose partner
// atom was deleted is removed, not broken; and bonds that only move between ranks or through
// a periodic face are never taken for lost.
#include "helpers/gran_pair_helpers.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace {

// Two 2 mm spheres 1.99 mm apart (overlap 10 um), bonded by run 0. processors 2 1 1 puts them
// on different ranks when run on two.
std::string two_spheres(bool newton = true)
{
  return std::string("units si\natom_style sphere\natom_modify map array\nboundary f f f\n") +
      "newton " + (newton ? "on" : "off") + "\ncomm_modify vel yes\nprocessors * 1 1\n"
      "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n"
      "create_atoms 1 single -0.0005 0 0 units box\ncreate_atoms 1 single 0.00149 0 0 units box\n"
      "set group all diameter 2e-3\nset group all density 2650\n"
      "group two id 2\n"
      "pair_style gran/jkr/bond\n"
      "pair_coeff * * jkr 1e6 1e7 0.3 1.0 tangential mindlin NULL 1.0 0.5\n"
      "neighbor 2e-4 bin\ntimestep 1e-6\ncompute bonds all gran/bonds\n"
      "thermo_style custom step c_bonds[1] c_bonds[2]\n"
      "pair_modify bond/form yes\nrun 0\n";
}

// The rest of the last output line that starts with `label`.
std::string line_after(const std::string &output, const std::string &label)
{
  const auto at = output.rfind(label + " ");
  if (at == std::string::npos) return "(no " + label + " line)";
  return output.substr(at + label.size() + 1, output.find('\n', at) - at - label.size() - 1);
}

struct Counts {
  double intact, broken;
};

Counts counts(cfddem_test::LammpsInstance &lmp)
{
  return {lmp.equal("c_bonds[1]"), lmp.equal("c_bonds[2]")};
}

// Moves atom 2 far away by `away`, runs, moves it back by `back`, asks for bonds again.
void check_jump(const std::string &away, const std::string &back, bool newton)
{
  cfddem_test::LammpsInstance lmp;
  lmp.commands(two_spheres(newton));
  Counts c = counts(lmp);
  ASSERT_EQ(c.intact, 1.0);
  ASSERT_EQ(c.broken, 0.0);
  lmp.commands(away + "\nrun 0\n");
  c = counts(lmp);
  EXPECT_EQ(c.intact, 0.0) << away;
  EXPECT_EQ(c.broken, 1.0) << away << ": the bond vanished without being counted as broken";
  lmp.commands(back + "\npair_modify bond/form yes\nrun 0\n");
  c = counts(lmp);
  EXPECT_EQ(c.intact, 0.0) << "a broken pair bonded again after " << away;
  EXPECT_EQ(c.broken, 1.0);
}

TEST(PairGranJkrBondLost, DisplaceAtomsCountsAsBroken)
{
  check_jump("displace_atoms two move 0.005 0 0 units box",
             "displace_atoms two move -0.005 0 0 units box", true);
}

TEST(PairGranJkrBondLost, DisplaceAtomsNewtonOff)
{
  check_jump("displace_atoms two move 0.005 0 0 units box",
             "displace_atoms two move -0.005 0 0 units box", false);
}

TEST(PairGranJkrBondLost, SetAtomXCountsAsBroken)
{
  check_jump("set atom 2 x 0.006", "set atom 2 x 0.00149", true);
}

TEST(PairGranJkrBondLost, ChangeBoxRemapCountsAsBroken)
{
  // scaling the box by 3 about its centre moves the atoms 6 mm apart
  check_jump("change_box all x scale 3 remap", "change_box all x scale 0.333333333333333333 remap",
             true);
}

// Between the jump and the next run a restart file is written and read: the lost bond is
// found after read_restart, and the broken pair stays broken in a later restart.
TEST(PairGranJkrBondLost, AcrossRestart)
{
  const std::string dir = cfddem_test::make_temp_dir("bonds_lost");
  {
    cfddem_test::LammpsInstance lmp;
    lmp.commands(two_spheres());
    lmp.commands("displace_atoms two move 0.005 0 0 units box\nwrite_restart " + dir + "/jumped.restart\n");
  }
  {
    cfddem_test::LammpsInstance lmp;
    lmp.commands("read_restart " + dir + "/jumped.restart\ncomm_modify vel yes\nneighbor 2e-4 bin\n"
                 "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\nrun 0\n");
    Counts c = counts(lmp);
    EXPECT_EQ(c.intact, 0.0);
    EXPECT_EQ(c.broken, 1.0) << "the bond lost before write_restart was not counted after read_restart";
    lmp.commands("write_restart " + dir + "/broken.restart\n");
  }
  {
    cfddem_test::LammpsInstance lmp;
    lmp.commands("read_restart " + dir + "/broken.restart\ncomm_modify vel yes\nneighbor 2e-4 bin\n"
                 "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\n"
                 "set atom 2 x 0.00149\n"
                 "pair_modify bond/form yes\nrun 0\n");
    Counts c = counts(lmp);
    EXPECT_EQ(c.intact, 0.0) << "the broken pair bonded again after read_restart";
    EXPECT_EQ(c.broken, 1.0);
  }
}

// Deleting an atom removes its bonds: they are neither intact nor broken.
TEST(PairGranJkrBondLost, DeletedPartnerIsNotBroken)
{
  cfddem_test::LammpsInstance lmp;
  lmp.commands(two_spheres());
  lmp.commands("delete_atoms group two compress no\nrun 0\n");
  const Counts c = counts(lmp);
  EXPECT_EQ(c.intact, 0.0);
  EXPECT_EQ(c.broken, 0.0);
}

// delete_atoms renumbers the atom IDs the bonds are keyed by unless told 'compress no': that is
// warned (the bonds of renumbered atoms are lost), and 'compress no' removes exactly the bonds
// of the deleted atom, none counted as broken and no warning. On 1 and 2 ranks.
TEST(PairGranJkrBondLost, DeleteAtomsCompress)
{
  const std::string warning = "atom IDs changed since the bonds were recorded";
  for (int nprocs : {1, 2})
    for (const char *compress : {"yes", "no"}) {
      const std::string in = gran_test::packing_setup(6, 3, 3, true, 0.0) +
          gran_test::pair_lines("gran/jkr/bond", "jkr 1e6 1e7 0.3 1.0 tangential mindlin NULL 1.0 0.5") +
          "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\n"
          "pair_modify bond/form yes\nrun 0\nprint \"BONDS0 $(c_bonds[1]) $(c_bonds[2])\"\n"
          "group one id 8\ndelete_atoms group one compress " + compress + "\nrun 0\n"
          "print \"BONDS1 $(c_bonds[1]) $(c_bonds[2])\"\n";
      const auto p = cfddem_test::run_lmp(in, {}, nprocs, 120, cfddem_test::Workdir::remove);
      ASSERT_EQ(p.exit_code, 0) << p.output();
      const std::string tag = std::to_string(nprocs) + " ranks, compress " + compress;
      std::istringstream before(line_after(p.output(), "BONDS0")), after(line_after(p.output(), "BONDS1"));
      double intact0 = 0, broken0 = -1, intact1 = 0, broken1 = -1;
      before >> intact0 >> broken0;
      after >> intact1 >> broken1;
      EXPECT_EQ(intact0, 3.0 * 6 * 3 * 3) << tag;    // 6 axial bonds per atom, each shared
      EXPECT_EQ(broken1, 0.0) << tag;
      if (std::string(compress) == "yes") {
        EXPECT_NE(p.output().find(warning), std::string::npos) << tag << "\n" << p.output();
      } else {
        EXPECT_EQ(p.output().find(warning), std::string::npos) << tag << "\n" << p.output();
        EXPECT_EQ(intact1, intact0 - 6.0) << tag;
      }
    }
}

// Atom 1 bonded to atom 2; atom 3 near atom 1 (gap 0.1 mm, inside the skin), never bonded.
// delete_atoms of atom 2 with 'compress yes' moves atom 3 into its slot and gives it ID 2, the
// ID atom 1 recorded for its bond: the bond must not pass to atom 3, and it is warned. (One
// rank, newton off: the list then holds the pair as 1-3, from the side of the stale record.)
TEST(PairGranJkrBondLost, RenumberedAtomDoesNotInheritABond)
{
  const std::string warning = "atom IDs changed since the bonds were recorded";
  for (const char *compress : {"yes", "no"}) {
    const std::string in = std::string(
        "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\n"
        "comm_modify vel yes\nregion box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\n"
        "create_box 1 box\ncreate_atoms 1 single 0 0 0 units box\n"
        "create_atoms 1 single 0.00199 0 0 units box\ncreate_atoms 1 single 0 0.0021 0 units box\n"
        "set group all diameter 2e-3\nset group all density 2650\npair_style gran/jkr/bond\n"
        "pair_coeff * * jkr 1e6 1e7 0.3 1.0 tangential mindlin NULL 1.0 0.5\n"
        "neighbor 2e-4 bin\ntimestep 1e-6\ncompute bonds all gran/bonds\n"
        "thermo_style custom step c_bonds[1] c_bonds[2]\npair_modify bond/form yes\nrun 0\n"
        "print \"BONDS0 $(c_bonds[1]) $(c_bonds[2])\"\n"
        "group gone id 2\ndelete_atoms group gone compress ") + compress + "\nrun 0\n"
        "print \"BONDS1 $(c_bonds[1]) $(c_bonds[2])\"\n";
    const auto p = cfddem_test::run_lmp(in, {}, 1, 120, cfddem_test::Workdir::remove);
    ASSERT_EQ(p.exit_code, 0) << p.output();
    EXPECT_EQ(line_after(p.output(), "BONDS0"), "1 0") << compress;
    EXPECT_EQ(line_after(p.output(), "BONDS1"), "0 0") << "compress " << compress;
    EXPECT_EQ(p.output().find(warning) != std::string::npos, std::string(compress) == "yes")
        << "compress " << compress << "\n" << p.output();
  }
}

// On two ranks (the spheres on different ones), newton on and off: the same counts.
std::string ranks_input(bool newton)
{
  return two_spheres(newton) +
      "print \"BONDS0 $(c_bonds[1]) $(c_bonds[2])\"\n"
      "displace_atoms two move 0.005 0 0 units box\nrun 0\n"
      "print \"BONDS1 $(c_bonds[1]) $(c_bonds[2])\"\n"
      "displace_atoms two move -0.005 0 0 units box\npair_modify bond/form yes\nrun 0\n"
      "print \"BONDS2 $(c_bonds[1]) $(c_bonds[2])\"\n";
}

TEST(PairGranJkrBondLost, TwoRanks)
{
  for (bool newton : {true, false}) {
    const auto p = cfddem_test::run_lmp(ranks_input(newton), {}, 2, 120, cfddem_test::Workdir::remove);
    ASSERT_EQ(p.exit_code, 0) << p.output();
    const std::string tag = newton ? "newton on" : "newton off";
    EXPECT_EQ(line_after(p.output(), "BONDS0"), "1 0") << tag;
    EXPECT_EQ(line_after(p.output(), "BONDS1"), "0 1") << tag;
    EXPECT_EQ(line_after(p.output(), "BONDS2"), "0 1") << tag;
    EXPECT_NE(p.output().find("1 bonded pair(s) left the neighbor list at once"), std::string::npos)
        << tag << "\n" << p.output();
    EXPECT_EQ(p.output().find("atom IDs changed"), std::string::npos) << tag << "\n" << p.output();
  }
}

// A bonded periodic packing that drifts as a whole (no relative motion, so no bond can break)
// across the rank boundary and a periodic face, with many neighbor list rebuilds: every bond
// stays intact and none is reported broken, on 1 and 2 ranks, newton on and off.
TEST(PairGranJkrBondLost, MigrationIsNotLoss)
{
  for (int nprocs : {1, 2})
    for (bool newton : {true, false}) {
      const std::string in = gran_test::packing_setup(6, 3, 3, newton, 0.0) +
          gran_test::pair_lines("gran/jkr/bond", "jkr 1e6 1e7 0.3 1.0 tangential mindlin NULL 1.0 0.5") +
          "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\n"
          "pair_modify bond/form yes\nrun 0\nprint \"BONDS0 $(c_bonds[1]) $(c_bonds[2])\"\n"
          "velocity all set 2.0 0.5 0.0 units box\nset group all omega 0 0 0\n"
          "run 3000\nprint \"BONDS1 $(c_bonds[1]) $(c_bonds[2])\"\n";
      const auto p = cfddem_test::run_lmp(in, {}, nprocs, 120, cfddem_test::Workdir::remove);
      ASSERT_EQ(p.exit_code, 0) << p.output();
      const std::string tag = std::to_string(nprocs) + " ranks, newton " + (newton ? "on" : "off");
      const std::string before = line_after(p.output(), "BONDS0");
      std::istringstream s(before);
      double intact = 0.0, broken = -1.0;
      s >> intact >> broken;
      EXPECT_GT(intact, 100.0) << tag << ": " << before;
      EXPECT_EQ(broken, 0.0) << tag;
      EXPECT_EQ(line_after(p.output(), "BONDS1"), before) << tag;
      EXPECT_EQ(p.output().find("WARNING: pair gran/jkr/bond"), std::string::npos) << tag << "\n"
                                                                               << p.output();
      // the drift of 6 mm rebuilds the lists about every 50 steps
      EXPECT_GE(std::stoi(line_after(p.output(), "Neighbor list builds =")), 30) << tag;
    }
}

}    // namespace
