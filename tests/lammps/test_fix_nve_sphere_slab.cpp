// fix nve/sphere/slab against LAMMPS's own fixes: `fix setforce NULL NULL 0.0` (after every
// fix that adds forces) with `fix nve/sphere` give the same positions, velocities, spins,
// forces and torques, bit for bit, on a 3D packing whose contacts, rolling resistance and a
// frictional z wall push in every direction (so the z force the fixes drop is not zero and
// every torque component is), for the group all and for a subset of the atoms; and the
// fix's input errors.
#include "helpers/gran_pair_helpers.h"
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using cfddem_test::LammpsInstance;
using cfddem_test::PerAtom;

namespace {

// Hertz contacts with Mindlin friction and rolling resistance between 2 mm spheres moving at
// up to 0.05 m/s and spinning at up to 50 rad/s, in a box with a frictional wall at zlo.
std::string scene(bool newton)
{
  return gran_test::packing_setup(6, 4, 2, newton, 0.05, "p p f") +
         "pair_style granular\n"
         "pair_coeff * * hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL "
         "1.0 0.5 rolling sds 1e3 1e2 0.1\n"
         "fix wz all wall/gran granular hertz/material 1e6 0.5 0.3 damping tsuji tangential "
         "mindlin NULL 1.0 0.5 zplane 0.0 NULL\n";
}

// The integration of the lammps fixes or of ours, on the atoms of group (all or odd).
std::string integration(bool ours, const std::string &group)
{
  std::string s = "unfix integrate\n";
  if (group != "all") s += "group odd id 1:48:2\n";
  if (ours) return s + "fix integrate " + group + " nve/sphere/slab\n";
  return s + "fix integrate " + group + " nve/sphere\nfix zlock " + group +
         " setforce NULL NULL 0.0\n";
}

struct State {
  PerAtom x, v, omega, f, torque;
};

State state_after(bool ours, const std::string &group, int steps, double *fz_before = nullptr)
{
  LammpsInstance lmp;
  lmp.commands(scene(true) + integration(ours, group));
  lmp.command("run " + std::to_string(steps));
  if (fz_before) *fz_before = ours ? 0.0 : std::fabs(lmp.fix_vector("zlock", 3));
  return {lmp.per_atom("x"), lmp.per_atom("v"), lmp.per_atom("omega"), lmp.per_atom("f"),
          lmp.per_atom("torque")};
}

void expect_same_bits(const PerAtom &ours, const PerAtom &theirs, const std::string &what)
{
  ASSERT_EQ(ours.size(), theirs.size()) << what;
  for (const auto &[tag, value] : theirs)
    for (int a = 0; a < 3; a++)
      EXPECT_EQ(ours.at(tag)[a], value[a]) << what << " of atom " << tag << ", component " << a;
}

double max_abs(const PerAtom &values, int component)
{
  double m = 0.0;
  for (const auto &[tag, value] : values) m = std::fmax(m, std::fabs(value[component]));
  return m;
}

void compare(const std::string &group)
{
  const State start = state_after(false, group, 0);
  double fz_lammps = 0.0;
  const State theirs = state_after(false, group, 400, &fz_lammps);
  const State ours = state_after(true, group, 400);
  // not vacuous: the z force setforce removed was not zero, the spheres moved along z with
  // their own v_z, and every torque component acted
  EXPECT_GT(fz_lammps, 1e-6);
  double dz = 0.0, dw = 0.0;
  for (const auto &[tag, x] : theirs.x) dz = std::fmax(dz, std::fabs(x[2] - start.x.at(tag)[2]));
  for (const auto &[tag, w] : theirs.omega) dw = std::fmax(dw, std::fabs(w[0] - start.omega.at(tag)[0]));
  EXPECT_GT(dz, 1e-6);
  EXPECT_GT(dw, 1e-3);
  EXPECT_GT(max_abs(theirs.torque, 0), 0.0);
  EXPECT_GT(max_abs(theirs.torque, 1), 0.0);
  expect_same_bits(ours.x, theirs.x, "x");
  expect_same_bits(ours.v, theirs.v, "v");
  expect_same_bits(ours.omega, theirs.omega, "omega");
  expect_same_bits(ours.f, theirs.f, "f");
  expect_same_bits(ours.torque, theirs.torque, "torque");
}

}    // namespace

TEST(FixNVESphereSlab, SameBitsAsNveSphereWithSetforceOnGroupAll)
{
  compare("all");
}

// Half the atoms integrated (odd IDs), the others held where they are: the mask path.
TEST(FixNVESphereSlab, SameBitsAsNveSphereWithSetforceOnAGroup)
{
  compare("odd");
}

// After the setup (run 0) the z forces read zero, as setforce leaves them.
TEST(FixNVESphereSlab, SetupLeavesNoZForce)
{
  LammpsInstance lmp;
  lmp.commands(scene(true) + integration(true, "all"));
  lmp.command("run 0");
  EXPECT_EQ(max_abs(lmp.per_atom("f"), 2), 0.0);
  EXPECT_GT(max_abs(lmp.per_atom("f"), 0), 0.0);
}

TEST(FixNVESphereSlab, InputErrorsNameTheProblem)
{
  const auto unknown = cfddem_test::run_lmp(
      gran_test::packing_setup(2, 2, 1, true) + "fix slab all nve/sphere/slab disc\n", {}, 1, 60,
      cfddem_test::Workdir::remove);
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.output().find("fix nve/sphere/slab: unknown keyword 'disc'"), std::string::npos)
      << unknown.output();
  const auto atomic = cfddem_test::run_lmp(
      "units si\natom_style atomic\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
      "fix slab all nve/sphere/slab\n",
      {}, 1, 60, cfddem_test::Workdir::remove);
  EXPECT_NE(atomic.exit_code, 0);
  EXPECT_NE(atomic.output().find("fix nve/sphere/slab: requires atom style sphere"),
            std::string::npos)
      << atomic.output();
  const auto respa = cfddem_test::run_lmp(
      gran_test::packing_setup(2, 2, 1, true) +
          "pair_style granular\npair_coeff * * hertz/material 1e6 0.5 0.3 tangential linear_nohistory 0 0\n"
          "unfix integrate\nfix slab all nve/sphere/slab\nrun_style respa 2 2\nrun 1\n",
      {}, 1, 60, cfddem_test::Workdir::remove);
  EXPECT_NE(respa.exit_code, 0);
  EXPECT_NE(respa.output().find("fix nve/sphere/slab: run_style respa is not supported"),
            std::string::npos)
      << respa.output();
}
