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
// per-atom velocities at the start of the interval, from which the non-fluid force of the
// interval is measured, go into the restart file, so the continuation is bit-identical.
TEST(FixCfdCouplingHeld, MidIntervalRestartKeepsTheIntervalStart)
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

// The non-fluid force is measured from the velocity change over the interval, so the order of
// the fixes does not matter: a spring/self before or after the coupling fix gives the same
// inlet pressure history to round-off (the forces are added to f in a different order).
TEST(FixCfdCouplingHeld, NonFluidForceDoesNotDependOnTheFixOrder)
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
  const std::vector<double> before = history(spring, "");
  const std::vector<double> after = history("", spring);
  ASSERT_EQ(before.size(), after.size());
  for (size_t k = 0; k < before.size(); ++k)
    EXPECT_NEAR(before[k], after[k], 1e-9 * std::fabs(after[k])) << "row " << k;
  EXPECT_GT(after.back(), 500);
}

// A bed that no fix integrates (frozen no, no fix nve) does not move: its velocity does not
// change, so the measured non-fluid force is minus the fluid force (held) and the drag is the
// full beta: the inlet pressure is the frozen bed's.
TEST(FixCfdCouplingHeld, BedWithoutTimeIntegrationIsHeld)
{
  const double frozen = inlet_pressure("", true, "", 400);
  const double unintegrated = inlet_pressure("", false, "", 400);
  std::printf("inlet pressure: frozen yes %.8g Pa, not integrated (frozen no) %.8g Pa\n", frozen, unintegrated);
  EXPECT_NEAR(unintegrated / frozen, 1.0, 1e-6);
}
