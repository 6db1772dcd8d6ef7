// The batched kernel of pair gran/jkr/bond skips the batches of its contact list's second part
// (pairs without history at the last list build) where no pair touches or has history, testing
// four pairs at a time and the pairs a batch leaves over one by one. Pairs of that part that
// come into contact, are bonded and are pulled apart again, all between two list builds, must
// still get their forces: the contact force from the first step they touch, and, once bonded
// and stretched beyond touching (within the pull-off distance), the bond's JKR tension. Ten
// pairs of grains side by side (one batch of ten: eight tested four at a time, two left over),
// each pair closing head-on. Compared with the per-pair kernel (a second atom type with other
// coefficients and no atoms selects it), which reads and writes the history fix's arrays at
// every step, at several moments of a window in which no list is built. (The bond/form pass
// makes the contact list again, so the bonded pairs are in its first part by then; these
// tests were not seen failing with the skip test's history check removed, which that makes
// harmless, but guard the forces of that path as a whole.)
#include "helpers/gran_pair_helpers.h"

#include "lammps.h"
#include "neighbor.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>
#include <string>

namespace {

using cfddem_test::LammpsInstance;
using cfddem_test::PerAtom;
using gran_test::max_rel_diff;

constexpr int kPairs = 10;
const std::string kCoeff = "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";
const std::string kOtherCoeff = "jkr 2e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";

enum class Kernel { Batched, PerPair };

// Pair k (1..10) of grains 2k-1, 2k along x at y = 3 + 5 (k - 1) mm, gap gap(k) between their
// surfaces, closing at 0.2 m/s if it moves (else at rest).
template <class Gap, class Moves> std::string scene(Kernel kernel, Gap gap, Moves moves)
{
  std::string s = "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton on\n"
                  "comm_modify vel yes\nregion box block 0 0.02 0 0.052 0 0.004 units box\ncreate_box 2 box\n";
  char line[200];
  for (int k = 1; k <= kPairs; ++k) {
    const double y = 0.003 + 0.005 * (k - 1);
    std::snprintf(line, sizeof line,
                  "create_atoms 1 single %.12g %.12g 0.002 units box\n"
                  "create_atoms 1 single %.12g %.12g 0.002 units box\n",
                  0.01 - 1e-3 - 0.5 * gap(k), y, 0.01 + 1e-3 + 0.5 * gap(k), y);
    s += line;
  }
  s += "set group all diameter 0.002\nset group all density 2650\n";
  for (int k = 1; k <= kPairs; ++k)
    if (moves(k)) {
      std::snprintf(line, sizeof line, "set atom %d vx 0.1\nset atom %d vx -0.1\n", 2 * k - 1, 2 * k);
      s += line;
    }
  s += "neighbor 4e-4 bin\nneigh_modify delay 0 every 1 check yes\n"
       "timestep 1e-6\nfix integrate all nve/sphere\n"
       "pair_style gran/jkr/bond\n";
  if (kernel == Kernel::Batched) s += "pair_coeff * * " + kCoeff + "\n";
  else s += "pair_coeff 1 1 " + kCoeff + "\npair_coeff 2 2 " + kOtherCoeff + "\n";
  s += "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\n";
  return s;
}

struct State {
  PerAtom f, x, v;
  double intact = 0, broken = 0, gap_mean = 0;
  long long builds = 0;
};

State state(LammpsInstance &lmp)
{
  State s{lmp.per_atom("f"), lmp.per_atom("x"), lmp.per_atom("v"), lmp.equal("c_bonds[1]"),
          lmp.equal("c_bonds[2]"), 0.0, static_cast<long long>(lmp.lmp()->neighbor->ncalls)};
  for (int k = 0; k < kPairs; ++k) s.gap_mean += (s.x[2 * k + 2][0] - s.x[2 * k + 1][0] - 2e-3) / kPairs;
  return s;
}

void expect_same(const State &b, const State &p, const std::string &when)
{
  std::cout << when << ": mean gap " << p.gap_mean * 1e6 << " um, bonds " << p.intact << " intact, " << p.broken
            << " broken; batched vs per-pair: force " << max_rel_diff(b.f, p.f) << ", position "
            << max_rel_diff(b.x, p.x) << "\n";
  ASSERT_EQ(b.f.size(), p.f.size());
  EXPECT_LT(max_rel_diff(b.f, p.f), 1e-10) << when << ": force";
  EXPECT_LT(max_rel_diff(b.x, p.x), 1e-14) << when << ": position";
  EXPECT_LT(max_rel_diff(b.v, p.v), 1e-10) << when << ": velocity";
  EXPECT_EQ(b.intact, p.intact) << when;
  EXPECT_EQ(b.broken, p.broken) << when;
}

}    // namespace

// Gaps of 20, 18, ..., 2 um: the last pairs of the list touch first, so for 20 steps only the
// pairs the batch leaves over touch; then one pair after another.
TEST(PairGranJkrBondContactListApart, PairsComingIntoContactOneAfterAnother)
{
  State at[2][3];
  for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
    LammpsInstance lmp;
    lmp.commands(scene(k, [](int p) { return 2e-6 * (kPairs + 1 - p); }, [](int) { return true; }));
    lmp.command("run 0");    // the list build: every pair apart, without history
    lmp.command("run 25 pre no post no");
    at[int(k)][0] = state(lmp);
    lmp.command("run 15 pre no post no");
    at[int(k)][1] = state(lmp);
    lmp.command("run 80 pre no post no");
    at[int(k)][2] = state(lmp);
    EXPECT_EQ(at[int(k)][2].builds, at[int(k)][0].builds) << "a list build in the window";
  }
  const char *moments[] = {"25 steps (pairs 9, 10 touch)", "40 steps", "120 steps (all touch)"};
  for (int m = 0; m < 3; ++m) expect_same(at[0][m], at[1][m], moments[m]);
  EXPECT_LT(at[1][2].gap_mean, -5e-6) << "the pairs should be in contact";
}

// Pairs that approach from 4 um together, are bonded and are sent apart at 0.2 m/s: they part
// together beyond touching (to 12 um), held by their bonds, and come back. All ten pairs (the
// batch is skipped unless its four-at-a-time part sees the history), or only the two the batch
// leaves over (then that part sees nothing and the left-over pairs decide); the other pairs
// then stay at rest 100 um apart.
TEST(PairGranJkrBondContactListApart, BondedPairsPartedBeyondTouchingKeepTheirTension)
{
  for (int first : {1, 9}) {
    State at[2][4];
    for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
      LammpsInstance lmp;
      lmp.commands(scene(
          k, [first](int p) { return p >= first ? 4e-6 : 1e-4; }, [first](int p) { return p >= first; }));
      lmp.command("run 0");
      lmp.command("run 60 pre no post no");
      lmp.command("pair_modify bond/form yes");
      lmp.command("run 1 pre no post no");
      at[int(k)][0] = state(lmp);
      for (int p = first; p <= kPairs; ++p) {
        lmp.command("set atom " + std::to_string(2 * p - 1) + " vx -0.1");
        lmp.command("set atom " + std::to_string(2 * p) + " vx 0.1");
      }
      lmp.command("run 100 pre no post no");
      at[int(k)][1] = state(lmp);
      lmp.command("run 100 pre no post no");
      at[int(k)][2] = state(lmp);
      lmp.command("run 100 pre no post no");
      at[int(k)][3] = state(lmp);
      EXPECT_EQ(at[int(k)][3].builds, at[int(k)][0].builds) << "a list build in the window";
    }
    const std::string pairs = first == 1 ? "all pairs" : "pairs 9 and 10";
    const char *moments[] = {"bonded", "100 steps apart", "200 steps apart", "300 steps apart"};
    for (int m = 0; m < 4; ++m) expect_same(at[0][m], at[1][m], pairs + ", " + moments[m]);
    // not vacuous: bonded, parted beyond touching 200 steps later and still held
    const int moving = kPairs + 1 - first;
    EXPECT_EQ(at[1][0].intact, moving) << pairs;
    const State &apart = at[1][2];
    for (int p = first; p <= kPairs; ++p) {
      const double gap = apart.x.at(2 * p).at(0) - apart.x.at(2 * p - 1).at(0) - 2e-3;
      EXPECT_GT(gap, 5e-6) << pairs << ": pair " << p << " should be apart, held by its bond";
    }
    EXPECT_EQ(at[1][3].intact, moving) << pairs << ": the bonds should hold";
  }
}
