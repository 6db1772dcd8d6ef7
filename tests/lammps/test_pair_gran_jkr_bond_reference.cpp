// LAMMPS-style reference test of pair gran/jkr/bond: a bonded periodic packing stretched
// until bonds break; forces and torques after setup and after N steps against the stored
// reference (tests/lammps/reference/pair_gran_jkr_bond.ref; CFDDEM_REGENERATE=1 rewrites
// it), identical with newton on and off, and continued exactly across
// write_restart/read_restart.
#include "helpers/gran_pair_helpers.h"

#include "atom.h"
#include "comm.h"
#include "lammps.h"
#include "neighbor.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

using gran_test::Lmp;
using gran_test::max_rel_diff;
using gran_test::PerAtom;

const std::string kReference =
    std::string(CFDDEM_TEST_DATA_DIR) + "/lammps/reference/pair_gran_jkr_bond.ref";
constexpr int kSteps = 1500;

const std::string kCoeff = "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";

// Bonded packing, then the periodic box stretched along x (strain rate 20 1/s) so that bonds
// break on the way.
void setup(Lmp &lmp, bool newton)
{
  lmp.cmds(gran_test::packing_setup(4, 4, 3, newton, 1e-3));
  lmp.cmds(gran_test::pair_lines("gran/jkr/bond", kCoeff));
  lmp.cmds("pair_modify bond/form yes\ncompute bonds all gran/bonds\n"
           "thermo_style custom step c_bonds[1] c_bonds[2]\nthermo 100\nrun 0\n"
           "fix stretch all deform 1 x erate 20 remap x\n");
}

PerAtom bond_counts(Lmp &lmp)
{
  return {{0, {lmp.equal("c_bonds[1]"), lmp.equal("c_bonds[2]"), 0.0}}};
}

std::map<std::string, PerAtom> record(bool newton)
{
  Lmp lmp;
  setup(lmp, newton);
  std::map<std::string, PerAtom> out;
  lmp.cmd("run 0");
  out["f_setup"] = lmp.per_atom("f");
  out["t_setup"] = lmp.per_atom("torque");
  out["bonds_setup"] = bond_counts(lmp);
  lmp.cmd("run " + std::to_string(kSteps));
  out["f_run"] = lmp.per_atom("f");
  out["t_run"] = lmp.per_atom("torque");
  out["x_run"] = lmp.per_atom("x");
  out["bonds_run"] = bond_counts(lmp);
  return out;
}

void expect_blocks_equal(const std::map<std::string, PerAtom> &a,
                         const std::map<std::string, PerAtom> &b, double tol)
{
  ASSERT_EQ(a.size(), b.size());
  for (const auto &[name, block] : b) {
    ASSERT_TRUE(a.count(name)) << name;
    if (name.rfind("bonds", 0) == 0)
      EXPECT_EQ(a.at(name).at(0), block.at(0)) << name;
    else
      EXPECT_LT(max_rel_diff(a.at(name), block), tol) << name;
  }
}

TEST(PairGranJkrBondReference, ForcesMatchStoredReference)
{
  const auto now = record(true);
  // the scenario exercises both regimes: bonds at setup, some broken by the end
  const auto &setup_bonds = now.at("bonds_setup").at(0);
  const auto &run_bonds = now.at("bonds_run").at(0);
  EXPECT_GT(setup_bonds[0], 80.0);
  EXPECT_EQ(setup_bonds[1], 0.0);
  EXPECT_GT(run_bonds[1], 5.0);
  EXPECT_GT(run_bonds[0], 0.0);
  EXPECT_EQ(run_bonds[0] + run_bonds[1], setup_bonds[0]);

  if (std::getenv("CFDDEM_REGENERATE")) {
    gran_test::write_reference(kReference, now);
    GTEST_SKIP() << "reference regenerated: " << kReference;
  }
  ASSERT_TRUE(std::filesystem::exists(kReference)) << "missing " << kReference
                                                   << " (run with CFDDEM_REGENERATE=1)";
  expect_blocks_equal(now, gran_test::read_reference(kReference), 1e-9);
}

TEST(PairGranJkrBondReference, NewtonOnAndOffAgree)
{
  expect_blocks_equal(record(false), record(true), 1e-9);
}

TEST(PairGranJkrBondReference, RestartContinuesExactly)
{
  const std::string dir = std::filesystem::temp_directory_path() / "gran_jkr_bond_restart";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/packing.restart";
  const int first = kSteps / 2, second = kSteps - first;

  PerAtom f_restart, t_restart, f_end, x_end;
  double cut_uninterrupted = 0.0;
  PerAtom bonds_restart, bonds_end;
  {
    Lmp lmp;
    setup(lmp, true);
    lmp.cmd("run " + std::to_string(first));
    lmp.cmd("write_restart " + file);
    lmp.cmd("run 0");
    f_restart = lmp.per_atom("f");
    t_restart = lmp.per_atom("torque");
    bonds_restart = bond_counts(lmp);
    cut_uninterrupted = lmp.get()->comm->get_comm_cutoff();
    lmp.cmd("run " + std::to_string(second));
    f_end = lmp.per_atom("f");
    x_end = lmp.per_atom("x");
    bonds_end = bond_counts(lmp);
  }
  ASSERT_GT(bonds_restart.at(0)[1], 0.0) << "some bonds should have broken before the restart";
  {
    Lmp lmp;
    lmp.cmds("read_restart " + file + "\n"
             "comm_modify vel yes\nneighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\n"
             "fix integrate all nve/sphere\nfix stretch all deform 1 x erate 20 remap x\n"
             "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\nrun 0\n");
    EXPECT_DOUBLE_EQ(lmp.get()->comm->get_comm_cutoff(), cut_uninterrupted);
    EXPECT_GT(lmp.get()->atom->nghost, 0) << "no ghost atoms after read_restart";
    EXPECT_LT(max_rel_diff(lmp.per_atom("f"), f_restart), 1e-13);
    EXPECT_LT(max_rel_diff(lmp.per_atom("torque"), t_restart), 1e-13);
    EXPECT_EQ(bond_counts(lmp).at(0), bonds_restart.at(0));
    lmp.cmd("run " + std::to_string(second));
    EXPECT_LT(max_rel_diff(lmp.per_atom("f"), f_end), 1e-11);
    EXPECT_LT(max_rel_diff(lmp.per_atom("x"), x_end), 1e-14);
    EXPECT_EQ(bond_counts(lmp).at(0), bonds_end.at(0));
  }
  std::filesystem::remove_all(dir);
}

}    // namespace
