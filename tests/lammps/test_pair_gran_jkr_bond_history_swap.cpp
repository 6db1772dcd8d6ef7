// Rolling and twisting history must survive a pair changing owner (atom sorting swaps the
// local order of i and j): the rolling displacement R* (w_i - w_j) x n and the twist angle
// (w_i - w_j).n do not change sign under i <-> j, unlike the tangential displacement.
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using cfddem_test::LammpsInstance;

namespace {

// Two bonded spheres, atom 1 spinning about y (twist) and z (roll); returns the torque on
// atom 1 at the end of a 50-step run and right after re-setup, with or without re-sorting.
struct Torques {
  double before[3];
  double after[3];
};

Torques torques_across_setup(bool resort)
{
  LammpsInstance lmp;
  lmp.commands(R"(
units si
atom_style sphere
atom_modify map array sort 0 0
boundary f f f
newton off
comm_modify vel yes
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 1 box
create_atoms 1 single 0 0.00099 0 units box
create_atoms 1 single 0 -0.00099 0 units box
set type 1 diameter 0.002 density 2650
pair_style gran/jkr/bond
pair_coeff * * jkr 1e6 0.0 0.3 1.0 tangential mindlin NULL 0.0 0.5 rolling sds 1e3 0.0 0.1 twisting marshall
neighbor 0.0005 bin
neigh_modify every 1 delay 0 check no
timestep 1e-6
fix integ all nve/sphere
pair_modify bond/form yes
set atom 1 omega 0 5 3
run 0 post no
compute tq all property/atom tqx tqy tqz
variable tq1 equal c_tq[1][1]
variable tq2 equal c_tq[1][2]
variable tq3 equal c_tq[1][3]
thermo_style custom step v_tq1 v_tq2 v_tq3
thermo 50
run 50 post no
)");
  Torques t{};
  for (int a = 0; a < 3; ++a) t.before[a] = lmp.equal("v_tq" + std::to_string(a + 1));
  if (resort) lmp.command("atom_modify sort 1 0.0005");
  lmp.command("run 0 post no");
  for (int a = 0; a < 3; ++a) t.after[a] = lmp.equal("v_tq" + std::to_string(a + 1));
  return t;
}

}    // namespace

TEST(PairGranJkrBondHistorySwap, TorqueIsContinuousWhenSortingSwapsThePair)
{
  const Torques plain = torques_across_setup(false);
  const Torques sorted = torques_across_setup(true);
  double scale = 0.0;
  for (double v : plain.before) scale = std::fmax(scale, std::fabs(v));
  ASSERT_GT(scale, 0.0) << "the spinning pair must carry a rolling/twisting torque";
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(plain.after[a], plain.before[a], 1e-9 * scale) << "axis " << a;
    EXPECT_NEAR(sorted.after[a], plain.before[a], 1e-9 * scale) << "axis " << a << " after the swap";
  }
}
