// fix cfd/coupling: a mobile bed held by the DEM gets the full drag (coupler/README.md, "Drag
// over the interval"). Dense guar bed (lattice 2 mm, void fraction 0.476, beta dt_CFD/m ~ 4):
// the inlet pressure of a bed held by fix setforce 0 0 0 AFTER the coupling fix, or by stiff
// springs (fix spring/self), must approach the frozen bed's (plain beta), which the old held
// beta_eff (u - v) missed by half (965 vs 1787 Pa). A setforce BEFORE the coupling fix zeroes
// the other forces only: the particles then move freely under the drag.
#include "fix_cfd_coupling.h"
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using cfddem_test::LammpsInstance;

namespace {

const char *kBed = "units si\n"
                   "atom_style sphere\n"
                   "atom_modify map array\n"
                   "boundary f f f\n"
                   "region box block 0 0.024 0 0.012 0 0.012 units box\n"
                   "create_box 1 box\n"
                   "lattice sc 0.002 origin 0.5 0.5 0.5\n"
                   "create_atoms 1 region box\n"
                   "set type 1 diameter 0.002 density 2650\n"
                   "timestep 1e-5\n";

std::string coupling(bool frozen)
{
  return std::string("fix cfd all cfd/coupling every 10 grid 4 2 2 density 1000 rheology powerlaw 11 0.41 "
                     "drag powerlaw forces drag inlet xhi velocity 1e-3 outlet xlo frozen ") +
         (frozen ? "yes\n" : "no\n");
}

// Inlet pressure (Pa) after `steps` DEM steps with the given fixes before/after the coupling fix.
double inlet_pressure(const std::string &before, bool frozen, const std::string &after, int steps)
{
  LammpsInstance lmp;
  lmp.commands(kBed);
  lmp.commands(before + coupling(frozen) + after);
  lmp.command("run " + std::to_string(steps) + " post no");
  return lmp.equal("f_cfd[1]");
}

}    // namespace

TEST(FixCfdCouplingHeld, BedHeldBySetforceGetsTheFrozenPressure)
{
  const double frozen = inlet_pressure("", true, "", 400);
  const double held = inlet_pressure("fix nve all nve/sphere\n", false, "fix hold all setforce 0 0 0\n", 400);
  std::printf("inlet pressure: frozen yes %.6g Pa, held by setforce after the fix %.6g Pa (ratio %.5f)\n", frozen,
              held, held / frozen);
  EXPECT_GT(frozen, 1000);
  EXPECT_NEAR(held / frozen, 1.0, 1e-2);
}

TEST(FixCfdCouplingHeld, BedHeldBySpringsGetsTheFrozenPressure)
{
  const double frozen = inlet_pressure("", true, "", 600);
  const double held = inlet_pressure("fix nve all nve/sphere\n", false,
                                     "fix hold all spring/self 2000\nfix damp all viscous 0.05\n", 600);
  std::printf("inlet pressure: frozen yes %.6g Pa, held by spring/self 2000 N/m %.6g Pa (ratio %.5f)\n", frozen,
              held, held / frozen);
  EXPECT_NEAR(held / frozen, 1.0, 2e-2);
}

// setforce before the coupling fix: the fluid force is the only force, so the bed is carried
// along (free particles, beta_eff) and the inlet pressure falls far below the held value.
TEST(FixCfdCouplingHeld, SetforceBeforeTheFixLeavesTheBedFree)
{
  const double frozen = inlet_pressure("", true, "", 400);
  const double free_bed = inlet_pressure("fix hold all setforce 0 0 0\nfix nve all nve/sphere\n", false, "", 400);
  std::printf("inlet pressure: frozen yes %.6g Pa, setforce before the fix (free bed) %.6g Pa\n", frozen, free_bed);
  EXPECT_LT(free_bed, 0.5 * frozen);
}

// A restart in the middle of a coupling interval (step 25, every 10) of a spring-held bed: the
// per-atom sums of the non-fluid force (which vary every step here) go into the restart file,
// so the continuation is bit-identical. Without them the inlet pressure at step 30 differs
// (measured 1359.80 vs 1345.53 Pa with the sums zeroed on read).
TEST(FixCfdCouplingHeld, MidIntervalRestartKeepsTheForceSums)
{
  const std::string dir = cfddem_test::make_temp_dir("cfd_held_restart_");
  const std::string restart = dir + "/held.restart";
  const std::string fixes = "fix nve all nve/sphere\n" + coupling(false) + "fix hold all spring/self 2000\n";
  auto record = [](LammpsInstance &lmp, std::vector<double> &p) {
    for (int k = 0; k < 4; ++k) {
      lmp.command("run 10 post no");
      p.push_back(lmp.equal("f_cfd[1]"));
    }
  };
  std::vector<double> straight, restarted;
  {
    LammpsInstance lmp;
    lmp.commands(kBed);
    lmp.commands(fixes);
    lmp.command("run 25 post no");
    record(lmp, straight);
  }
  {
    LammpsInstance lmp;
    lmp.commands(kBed);
    lmp.commands(fixes);
    lmp.command("run 25 post no");
    lmp.command("write_restart " + restart);
  }
  {
    LammpsInstance lmp;
    lmp.command("read_restart " + restart);
    lmp.commands(fixes);
    record(lmp, restarted);
  }
  ASSERT_EQ(straight.size(), restarted.size());
  for (size_t k = 0; k < straight.size(); ++k) EXPECT_EQ(straight[k], restarted[k]) << "after step " << 35 + 10 * k;
  EXPECT_GT(straight.back(), 1000);
}

// The non-fluid force is summed in post_force when no later fix changes f there (spring/self
// before the coupling fix), else at end_of_step (spring/self after it). Both must give the same
// interval means: the inlet pressure histories agree to round-off (the only difference is the
// order in which the two forces are added to f).
TEST(FixCfdCouplingHeld, NonFluidForceIsTheSameWhereverItIsSummed)
{
  auto history = [](const std::string &before, const std::string &after) {
    LammpsInstance lmp;
    lmp.commands(kBed);
    lmp.commands("fix nve all nve/sphere\n" + before + coupling(false) + after);
    std::vector<double> p;
    for (int k = 0; k < 6; ++k) {
      lmp.command("run 15 post no");
      p.push_back(lmp.equal("f_cfd[1]"));
    }
    return p;
  };
  const std::string spring = "fix hold all spring/self 2000\n";
  const std::vector<double> in_post_force = history(spring, "");
  const std::vector<double> at_end_of_step = history("", spring);
  ASSERT_EQ(in_post_force.size(), at_end_of_step.size());
  for (size_t k = 0; k < in_post_force.size(); ++k)
    EXPECT_NEAR(in_post_force[k], at_end_of_step[k], 1e-9 * std::fabs(at_end_of_step[k])) << "row " << k;
  EXPECT_GT(at_end_of_step.back(), 500);
}
