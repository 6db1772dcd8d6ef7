// pair gran/jkr/bond on 1 and 2 MPI ranks (lmp_cfddem under mpirun): the stretched bonded
// packing gives the same force and position checksums and the same bond counts, with newton
// on and off. Bonds break during the run while a uniform drift carries the atoms across the
// sub-domain boundaries, so bond states migrate between ranks.
#include "helpers/gran_pair_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

namespace {

std::string input(bool newton)
{
  return gran_test::packing_setup(6, 4, 3, newton, 1e-3) +
      gran_test::pair_lines("gran/jkr/bond",
                            "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5") +
      "pair_modify bond/form yes\ncompute bonds all gran/bonds\nrun 0\n"
      "fix stretch all deform 1 x erate 20 remap x\n"
      // a uniform drift of 2 m/s carries every atom 3 mm (1.5 spacings, half a sub-domain)
      // along x during the run, so bonded pairs migrate between the ranks
      "velocity all set 2.0 NULL NULL sum yes units box\n"
      "run 1500\n"
      "variable fw atom (fx+2*fy+3*fz)*id\nvariable fa atom abs(fx)+abs(fy)+abs(fz)\n"
      "variable xw atom (x+2*y+3*z)*id\ncompute tq all property/atom tqx tqy tqz\n"
      "variable tw atom (c_tq[1]+2*c_tq[2]+3*c_tq[3])*id\n"
      "compute sums all reduce sum v_fw v_fa v_xw v_tw\n"
      "thermo_style custom step c_sums[1] c_sums[2] c_sums[3] c_sums[4] c_bonds[1] c_bonds[2]\n"
      "run 0\n"
      "print \"CHECK $(c_sums[1]:%.17e) $(c_sums[2]:%.17e) $(c_sums[3]:%.17e) "
      "$(c_sums[4]:%.17e) $(c_bonds[1]) $(c_bonds[2])\"\n";
}

std::vector<double> checksums(bool newton, int nprocs)
{
  const auto p = gran_test::run_lmp(input(newton), nprocs);
  EXPECT_EQ(p.exit_code, 0) << p.output;
  const auto at = p.output.rfind("CHECK ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no CHECK line in output:\n" << p.output;
    return {};
  }
  const std::string line = p.output.substr(at, p.output.find('\n', at) - at);
  std::cout << "ranks " << nprocs << " newton " << (newton ? "on " : "off ") << line << "\n";
  std::istringstream s(p.output.substr(at + 6));
  std::vector<double> v(6);
  for (auto &x : v) s >> x;
  return v;
}

void expect_same(const std::vector<double> &a, const std::vector<double> &b)
{
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  // force checksums are signed sums: compare to the absolute sum
  EXPECT_NEAR(a[0], b[0], 1e-8 * b[1]);
  EXPECT_NEAR(a[1], b[1], 1e-8 * b[1]);
  EXPECT_NEAR(a[2], b[2], 1e-12 * std::fabs(b[2]));
  EXPECT_NEAR(a[3], b[3], 1e-8 * std::fabs(b[3]) + 1e-20);
  EXPECT_EQ(a[4], b[4]);
  EXPECT_EQ(a[5], b[5]);
}

TEST(PairGranJkrBondRanks, OneAndTwoRanksAgree)
{
  const auto one = checksums(true, 1);
  const auto two = checksums(true, 2);
  expect_same(two, one);
  ASSERT_EQ(one.size(), 6u);
  EXPECT_GT(one[5], 0.0) << "bonds should break in this scenario";
  EXPECT_GT(one[4], 0.0);
  const auto two_off = checksums(false, 2);
  expect_same(two_off, one);
}

}    // namespace
