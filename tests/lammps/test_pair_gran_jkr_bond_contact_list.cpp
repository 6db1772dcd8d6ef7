// The batched kernel of pair gran/jkr/bond keeps its pairs and their history in a contact
// list from one neighbor list build to the next and writes the history back only when the
// history fix needs it. These tests compare it with the per-pair kernel, which reads and
// writes the history fix's arrays at every step, in the same scene: the per-pair kernel runs
// when the type pairs do not all share one set of coefficients, so its runs define a second
// atom type with other coefficients and no atoms. Cases: pairs that come into contact and
// bonds that break between two list builds (no build in the compared window), a drifting
// periodic packing with several list builds (history carried across each), a restart
// written after such a run, the bond counts read during a run, and two MPI ranks with atoms
// migrating between them.
#include "helpers/gran_pair_helpers.h"

#include "lammps.h"
#include "neighbor.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>

namespace {

using cfddem_test::LammpsInstance;
using gran_test::max_rel_diff;
using cfddem_test::PerAtom;

const std::string kCoeff =
    "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";
// type 2 (no atoms) only makes the coefficients non-uniform, which selects the per-pair kernel
const std::string kOtherCoeff =
    "jkr 2e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5";
// FMA in the batched loops: the kernels differ in the last bits, which grow along a run
constexpr double kTolerance = 1e-10;

enum class Kernel { Batched, PerPair };
const char *name(Kernel k) { return k == Kernel::Batched ? "batched" : "per-pair"; }

// packing_setup with two atom types declared (all atoms of type 1) and the pair style.
std::string setup(int nx, int ny, int nz, bool newton, double speed, const std::string &boundary,
                  Kernel kernel)
{
  std::string s = gran_test::packing_setup(nx, ny, nz, newton, speed, boundary);
  const std::string one = "create_box 1 box";
  s.replace(s.find(one), one.size(), "create_box 2 box");
  s += "pair_style gran/jkr/bond\n";
  if (kernel == Kernel::Batched) s += "pair_coeff * * " + kCoeff + "\n";
  else s += "pair_coeff 1 1 " + kCoeff + "\npair_coeff 2 2 " + kOtherCoeff + "\n";
  return s;
}

struct State {
  PerAtom f, t, x;
  double intact = 0.0, broken = 0.0;
  long long builds = 0;    // neighbor list builds so far
};

State state(LammpsInstance &lmp)
{
  return {lmp.per_atom("f"), lmp.per_atom("torque"), lmp.per_atom("x"), lmp.equal("c_bonds[1]"),
          lmp.equal("c_bonds[2]"), static_cast<long long>(lmp.lmp()->neighbor->ncalls)};
}

void expect_same(const State &batched, const State &per_pair, const std::string &when)
{
  std::cout << when << ": max relative difference force " << max_rel_diff(batched.f, per_pair.f)
            << " torque " << max_rel_diff(batched.t, per_pair.t) << "; bonds intact "
            << batched.intact << " / " << per_pair.intact << ", broken " << batched.broken
            << " / " << per_pair.broken << "\n";
  ASSERT_EQ(batched.f.size(), per_pair.f.size()) << when;
  EXPECT_LT(max_rel_diff(batched.f, per_pair.f), kTolerance) << when << ": force";
  EXPECT_LT(max_rel_diff(batched.t, per_pair.t), kTolerance) << when << ": torque";
  EXPECT_LT(max_rel_diff(batched.x, per_pair.x), 1e-14) << when << ": position";
  EXPECT_EQ(batched.intact, per_pair.intact) << when << ": intact bonds";
  EXPECT_EQ(batched.broken, per_pair.broken) << when << ": broken bonds";
}

// A 4 x 4 x 2 block (boundary f f f), bonded at step 0, whose upper layer is then lifted 60 um:
// its contacts with the lower layer open by 40 um, beyond the pull-off distance (15 um), so
// their bonds break at the next force call and the pairs stay in the neighbor list apart, with
// no history at the next list build, after which no build comes. Sent
// down at 0.4 m/s, they touch again after about 100 steps, as Hertz contacts. Two atoms of the
// lower layer are pulled apart sideways fast enough to break their bond. With a skin of 0.4 mm
// the lists are not built again within the 150 steps.
std::string approach(Kernel kernel)
{
  return setup(4, 4, 2, true, 1e-3, "f f f", kernel) +
      "neighbor 4e-4 bin\n"
      "compute bonds all gran/bonds\n"
      "thermo_style custom step c_bonds[1] c_bonds[2]\n"
      "pair_modify bond/form yes\nrun 0\n"
      "group upper id 17:32\n"
      "displace_atoms upper move 0 0 6e-5 units box\n"
      "velocity upper set NULL NULL -0.4 sum yes units box\n"
      "group left id 6\ngroup right id 7\n"
      "velocity left set -0.5 NULL NULL units box\n"
      "velocity right set 0.5 NULL NULL units box\n";
}

TEST(PairGranJkrBondContactList, ContactsFormAndBondsBreakBetweenListBuilds)
{
  State before[2], after[2];
  double upper_force[2] = {0.0, 0.0};
  for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
    LammpsInstance lmp;
    lmp.commands(approach(k));
    lmp.command("run 0");    // releases the opened pairs (their bonds break)
    lmp.command("run 0");    // builds the lists with those pairs apart, without history
    before[int(k)] = state(lmp);
    // the compared window: no list build in it
    lmp.command("run 150 pre no post no");
    after[int(k)] = state(lmp);
    upper_force[int(k)] = lmp.equal("fcm(upper,z)");
    EXPECT_EQ(after[int(k)].builds, before[int(k)].builds) << name(k) << ": a list build";
  }
  // the layers touch again (16 Hertz contacts at up to 20 um overlap push the upper layer up
  // by about 0.02 N), and bonds broke
  std::cout << "force on the upper layer " << upper_force[0] << " / " << upper_force[1] << " N\n";
  EXPECT_GT(upper_force[1], 1e-3) << "the upper layer did not come into contact";
  EXPECT_NEAR(upper_force[0], upper_force[1], kTolerance * upper_force[1]);
  EXPECT_GT(after[0].broken, before[0].broken) << "no bond broke";
  expect_same(before[0], before[1], "after setup");
  expect_same(after[0], after[1], "after 150 steps without a list build");
}

// The 4 x 4 x 2 block (boundary f f f), its upper layer sheared along x at 0.5 m/s over the
// lower one: the tangential force of the contacts between the layers grows to the Coulomb limit
// within some 20 steps (unbonded: F_crit = |F_ne|) or 60 (bonded, F_crit = |F_ne + 2 F_pulloff|),
// and they slide from then on, while the contacts within each layer do not: the batched
// kernel's Coulomb limit (and the history reset at it) against the per-pair kernel's.
TEST(PairGranJkrBondContactList, SlidingContactsHeldAtTheCoulombLimit)
{
  for (const bool bonded : {false, true}) {
    State after[2];
    for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
      LammpsInstance lmp;
      lmp.commands(setup(4, 4, 2, true, 1e-3, "f f f", k) + "neighbor 4e-4 bin\n" +
                   "compute bonds all gran/bonds\n" +
                   "thermo_style custom step c_bonds[1] c_bonds[2]\n" +
                   (bonded ? "pair_modify bond/form yes\n" : "") + "run 0\n" +
                   "group upper id 17:32\n"
                   "velocity upper set 0.5 NULL NULL sum yes units box\n");
      lmp.command("run 150 pre no post no");
      after[int(k)] = state(lmp);
    }
    if (bonded) EXPECT_GT(after[0].intact, 0.0) << "no bond";
    expect_same(after[0], after[1],
                std::string(bonded ? "bonded" : "unbonded") + ", sheared 150 steps");
  }
}

// Radii and masses that change between two list builds (fix adapt setting every diameter to
// 2 mm and growing it by 2 % over 150 steps, masses with them; a skin of 0.4 mm: no list build in the run). The
// batched kernel keeps R* and m* of its pairs from the list build; with a fix adapt present it
// must form them again at every step, as the per-pair kernel does.
TEST(PairGranJkrBondContactList, RadiiGrownByFixAdaptBetweenListBuilds)
{
  for (const bool bonded : {false, true}) {
    State after[2];
    for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
      std::string s = setup(4, 4, 2, true, 1e-3, "f f f", k);
      const std::string style = "atom_style sphere\n";
      s.replace(s.find(style), style.size(), "atom_style sphere 1\n");    // radii may change
      LammpsInstance lmp;
      lmp.commands(s + "neighbor 4e-4 bin\n" + "compute bonds all gran/bonds\n" +
                   "thermo_style custom step c_bonds[1] c_bonds[2]\n" +
                   (bonded ? "pair_modify bond/form yes\n" : "") + "run 0\n" +
                   "variable dnew equal 2.0e-3*(1.0+0.02*elapsed/150)\n"
                   "fix grow all adapt 1 atom diameter v_dnew\n");
      lmp.command("run 150");
      after[int(k)] = state(lmp);
      EXPECT_EQ(after[int(k)].builds, after[0].builds) << name(k) << ": list builds";
    }
    if (bonded) EXPECT_GT(after[0].intact, 0.0) << "no bond";
    expect_same(after[0], after[1],
                std::string(bonded ? "bonded" : "unbonded") + ", diameters grown 2 % in 150 steps");
  }
}

// A 6 x 6 x 3 periodic packing drifting at 1 m/s along x (0.5 along y) with a 0.1 mm skin:
// the lists are built again every 50 steps or so while atoms cross the periodic faces.
std::string drift(Kernel kernel)
{
  return setup(6, 6, 3, true, 1e-2, "p p p", kernel) +
      "neighbor 1e-4 bin\n"
      "compute bonds all gran/bonds\n"
      "thermo_style custom step c_bonds[1] c_bonds[2]\n"
      "pair_modify bond/form yes\n"
      "velocity all set 1.0 0.5 NULL sum yes units box\n"
      "group kicked id 40\n"
      "velocity kicked set NULL NULL 3.0 sum yes units box\n"
      // intact bonds sampled during the run, before its end writes the history back
      "fix sample all vector 100 c_bonds[1]\n";
}

TEST(PairGranJkrBondContactList, HistoryCarriedAcrossListBuildsAndRestart)
{
  State mid[2], cont[2];
  double sampled[2][3];
  const std::string tmp = std::filesystem::temp_directory_path() / "cfddem_contact_list_";
  for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
    const std::string restart = tmp + name(k) + ".restart";
    {
      LammpsInstance lmp;
      lmp.commands(drift(k));
      lmp.command("run 300");
      mid[int(k)] = state(lmp);
      for (int n = 0; n < 3; n++) sampled[int(k)][n] = lmp.equal("f_sample[" + std::to_string(n + 1) + "]");
      EXPECT_GE(mid[int(k)].builds, 4) << name(k) << ": too few list builds to test";
      lmp.command("write_restart " + restart);
    }
    LammpsInstance lmp;
    lmp.commands("read_restart " + restart + "\n"
             "comm_modify vel yes\nneighbor 1e-4 bin\nneigh_modify delay 0 every 1 check yes\n"
             "timestep 1e-6\nfix integrate all nve/sphere\n"
             "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\n");
    lmp.command("run 100");
    cont[int(k)] = state(lmp);
    std::filesystem::remove(restart);
  }
  EXPECT_GT(mid[0].broken, 0.0) << "no bond broke";
  for (int n = 0; n < 3; n++)
    EXPECT_EQ(sampled[0][n], sampled[1][n]) << "intact bonds sampled during the run, sample " << n + 1;
  expect_same(mid[0], mid[1], "after 300 steps with list builds");
  expect_same(cont[0], cont[1], "restarted, 100 steps more");
}

// The drifting packing on two ranks: atoms migrate between the ranks at the list builds.
TEST(PairGranJkrBondContactList, TwoRanksWithMigration)
{
  std::map<std::string, PerAtom> dumps[2];
  const std::string dir = std::filesystem::temp_directory_path();
  for (Kernel k : {Kernel::Batched, Kernel::PerPair}) {
    const std::string dump = dir + "/cfddem_contact_list_" + name(k) + ".dump";
    const cfddem_test::RunResult p = cfddem_test::run_lmp(
        drift(k) + "run 300\nwrite_dump all custom " + dump +
            " id fx fy fz tqx tqy tqz modify format float %.17g sort id\n"
            "print \"BONDS $(c_bonds[1]) $(c_bonds[2])\"\n",
        {}, 2, 120, cfddem_test::Workdir::remove);
    ASSERT_EQ(p.exit_code, 0) << p.output();
    dumps[int(k)] = gran_test::read_dump(dump);
    std::filesystem::remove(dump);
  }
  for (const char *col : {"fx", "tqx"}) {
    const double d = max_rel_diff(dumps[0][col], dumps[1][col]);
    std::cout << col << ": max relative difference " << d << "\n";
    EXPECT_LT(d, kTolerance) << col;
  }
}

}    // namespace
