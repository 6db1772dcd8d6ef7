// fix cfd/coupling reports when the power-law drag runs into its bounds (vector elements 23,
// 24): a bed at rest in fluid at rest has zero slip, which for n < 1 is the slip floor.
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

using cfddem_test::run_lmp;

namespace {

std::string bed_input(const std::string &rheology)
{
  return R"lmp(
units si
atom_style sphere
boundary f f f
region box block 0 0.024 0 0.024 0 0.002
create_box 1 box
lattice sc 0.004 origin 0.5 0.5 0.25
create_atoms 1 box
set type 1 diameter 0.002 density 2650
comm_modify vel yes
timestep 1e-5
fix integ all nve/sphere
fix flat all setforce NULL NULL 0
fix cfd all cfd/coupling every 10 grid 4 4 1 density 1000 rheology )lmp" +
         rheology + R"lmp( drag powerlaw forces drag outlet xlo
run 20
print "HITS $(f_cfd[23]) $(f_cfd[24])"
)lmp";
}

bool read_hits(const std::string &out, double &floor_hits, double &cap_hits)
{
  const auto at = out.find("\nHITS ");
  return at != std::string::npos &&
         std::sscanf(out.c_str() + at, "\nHITS %lf %lf", &floor_hits, &cap_hits) == 2;
}

}    // namespace

TEST(FixCfdCouplingBounds, ZeroSlipPowerLawHitsTheFloorNewtonianNever)
{
  double floor_hits = -1, cap_hits = -1;
  auto guar = run_lmp(bed_input("powerlaw 11.0 0.41"));
  ASSERT_EQ(guar.exit_code, 0) << guar.output();
  ASSERT_TRUE(read_hits(guar.output(), floor_hits, cap_hits)) << guar.output();
  EXPECT_GT(floor_hits, 0.0);    // 36 particles at zero slip, every drag evaluation
  EXPECT_EQ(cap_hits, 0.0);

  auto newtonian = run_lmp(bed_input("newtonian 3.0"));
  ASSERT_EQ(newtonian.exit_code, 0) << newtonian.output();
  ASSERT_TRUE(read_hits(newtonian.output(), floor_hits, cap_hits)) << newtonian.output();
  EXPECT_EQ(floor_hits, 0.0);
  EXPECT_EQ(cap_hits, 0.0);
}
