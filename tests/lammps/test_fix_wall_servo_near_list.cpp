// fix wall/servo's near list at its limits. (1) Spheres at rest, so that no neighbor list is built,
// and a wall closing in on them at its full speed, so that the list is made again only each
// time the wall has travelled half a skin. Between two of those the wall comes half a skin
// closer, so the list must hold every sphere within a skin of it (a list of those within a
// quarter skin would miss the spheres between a quarter and a half skin away, which the wall
// then reaches unseen). The spheres stand in a row whose distances from the wall are
// staggered by 13 um over 130 um, so some always lie in that band when the list is made. The
// forces, positions and wall state must be those of the loop over every atom ('neigh_modify
// check no' selects it), bit for bit. (2) Spheres grown by fix adapt (below).
#include "helpers/lammps_runner.h"

#include "atom.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

using cfddem_test::LammpsInstance;

namespace {

constexpr int kSpheres = 10;

struct State {
  std::vector<double> x, v;
  double position = 0, stress = 0, contacts = 0;
};

State run(bool near_list, double skin)
{
  LammpsInstance lmp;
  std::string s = "units si\natom_style sphere\natom_modify map array\nboundary f f f\n"
                  "region box block 0 0.02 0 0.03 0 0.002\ncreate_box 1 box\n";
  char line[160];
  for (int k = 0; k < kSpheres; ++k) {
    std::snprintf(line, sizeof line, "create_atoms 1 single %.9g %.9g 0.001\n", 0.004 + 13e-6 * k,
                  0.0015 + 0.0027 * k);
    s += line;
  }
  std::snprintf(line, sizeof line, "neighbor %.9g bin\n", skin);
  s += "set atom * diameter 0.002\nset atom * density 2650\n" + std::string(line) +
       std::string(near_list ? "" : "neigh_modify every 1 delay 0 check no\n") +
       "timestep 1e-5\nfix nve all nve/sphere\n"
       // gain 1 m/(s Pa): at vmax (0.2 m/s, 2 um per step) until the spheres push back
       "fix lo all wall/servo xlo 1000 particle 1e6 0.3 gain 1 vmax 0.2 area 6e-5\n"
       "thermo_style custom step f_lo[1] f_lo[7]\n"
       "run 2000";
  lmp.commands(s);
  State st;
  for (int tag = 1; tag <= kSpheres; ++tag) {
    const int i = lmp.local_index(tag);
    for (int a = 0; a < 3; ++a) {
      st.x.push_back(lmp.lmp()->atom->x[i][a]);
      st.v.push_back(lmp.lmp()->atom->v[i][a]);
    }
  }
  st.position = lmp.fix_vector("lo", 1);
  st.stress = lmp.fix_vector("lo", 2);
  st.contacts = lmp.fix_vector("lo", 7);
  return st;
}

}    // namespace

TEST(FixWallServoNearList, WallAtFullSpeedOnSpheresAtRestSeesEveryContact)
{
  for (double skin : {2e-4, 1e-4}) {
    const State near = run(true, skin), every = run(false, skin);
    std::printf("skin %g m: wall at %.6g m, stress %.6g Pa, %g contacts (near list: %.6g m, %.6g Pa, %g)\n", skin,
                every.position, every.stress, every.contacts, near.position, near.stress, near.contacts);
    // not vacuous: the wall travelled many skins and pushed every sphere
    ASSERT_GT(every.position, 0.0025);
    for (int k = 0; k < kSpheres; ++k) EXPECT_GT(every.v[3 * k], 0.0) << "sphere " << k + 1 << " was not pushed";
    EXPECT_EQ(near.position, every.position) << "skin " << skin;
    EXPECT_EQ(near.stress, every.stress) << "skin " << skin;
    EXPECT_EQ(near.contacts, every.contacts) << "skin " << skin;
    for (std::size_t k = 0; k < every.x.size(); ++k) {
      EXPECT_EQ(near.x[k], every.x[k]) << "skin " << skin << ", sphere " << k / 3 + 1 << " axis " << k % 3;
      EXPECT_EQ(near.v[k], every.v[k]) << "skin " << skin << ", sphere " << k / 3 + 1 << " axis " << k % 3;
    }
  }
}

// A fix adapt that grows the spheres within a run: a sphere that was beyond a skin of the
// wall when the list was made reaches it by growing, without moving, so no list build follows;
// the fix then loops over every atom. Held wall at xlo, spheres at rest 0.5 mm from it,
// diameters grown from 2 to 3.2 mm: they touch it at 3 mm and the wall pushes them off.
TEST(FixWallServoNearList, SpheresGrownByFixAdaptReachTheWall)
{
  auto run_grow = [](bool near_list) {
    LammpsInstance lmp;
    lmp.commands("units si\natom_style sphere 1\natom_modify map array\nboundary f f f\n"
                 "region box block 0 0.02 0 0.03 0 0.004\ncreate_box 1 box\n"
                 "create_atoms 1 single 0.0015 0.005 0.002\n"
                 "create_atoms 1 single 0.00152 0.015 0.002\n"
                 "set atom * diameter 0.002\nset atom * density 2650\n"
                 "neighbor 0.0002 bin\n" +
                 std::string(near_list ? "" : "neigh_modify every 1 delay 0 check no\n") +
                 "timestep 1e-5\nfix nve all nve/sphere\n"
                 "variable dgrow equal 0.002+0.0012*step/2000\n"
                 "fix grow all adapt 1 atom diameter v_dgrow\n"
                 "fix lo all wall/servo xlo 1000 particle 1e6 0.3 hold yes area 6e-5\n"
                 "run 2000");
    State st;
    for (int tag = 1; tag <= 2; ++tag) {
      const int i = lmp.local_index(tag);
      for (int a = 0; a < 3; ++a) {
        st.x.push_back(lmp.lmp()->atom->x[i][a]);
        st.v.push_back(lmp.lmp()->atom->v[i][a]);
      }
    }
    st.stress = lmp.fix_vector("lo", 2);
    st.contacts = lmp.fix_vector("lo", 7);
    return st;
  };
  const State near = run_grow(true), every = run_grow(false);
  std::printf("grown spheres: wall stress %.6g Pa, %g contacts (near list: %.6g Pa, %g)\n", every.stress,
              every.contacts, near.stress, near.contacts);
  // not vacuous: both spheres reached the wall by growing and were pushed off it
  ASSERT_GT(every.v[0], 0.0) << "sphere 1 did not reach the wall";
  ASSERT_GT(every.v[3], 0.0) << "sphere 2 did not reach the wall";
  EXPECT_EQ(near.stress, every.stress);
  EXPECT_EQ(near.contacts, every.contacts);
  for (std::size_t k = 0; k < every.x.size(); ++k) {
    EXPECT_EQ(near.x[k], every.x[k]) << k;
    EXPECT_EQ(near.v[k], every.v[k]) << k;
  }
}
