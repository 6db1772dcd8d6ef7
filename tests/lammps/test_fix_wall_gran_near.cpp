// fix wall/gran/near against LAMMPS's fix wall/gran with the same arguments: forces, torques,
// positions, velocities and spins the same bits over runs in which atoms come into and leave
// contact with two plane walls and the neighbor lists are built again, for the contact
// models with history (granular hertz/material with Mindlin friction; granular jkr with
// rolling and twisting; hertz/history); the near list really leaves atoms out; the walls it
// cannot serve (wiggle) run LAMMPS's loop; a restart file written with fix wall/gran gives
// fix wall/gran/near the contact history.
#include "helpers/gran_pair_helpers.h"
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using cfddem_test::LammpsInstance;
using cfddem_test::PerAtom;

namespace {

constexpr int kNx = 8, kNy = 4, kNz = 1;
constexpr int kAtoms = kNx * kNy * kNz;
constexpr double kSpacing = 1.98e-3;    // the packing's

// The packing between walls at x = 0 and x = kNx spacing, each touching its row of spheres,
// the spheres moving at up to 0.2 m/s (a neighbor skin of 0.2 mm is crossed within a few
// hundred steps of 1e-6 s, so the lists are built again and contacts open and close).
std::string scene(const std::string &style, const std::string &model, const std::string &extra = "")
{
  std::ostringstream hi;
  hi.precision(17);
  hi << kNx * kSpacing;
  return gran_test::packing_setup(kNx, kNy, kNz, true, 0.2, "f p p") +
         "pair_style granular\n"
         "pair_coeff * * hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.5\n"
         "fix lo all " + style + " " + model + " xplane 0.0 NULL " + extra + "\n" +
         "fix hi all " + style + " " + model + " xplane NULL " + hi.str() + " " + extra + "\n";
}

struct State {
  PerAtom x, v, omega, f, torque;
  double visited = 0.0;    // atoms the last force loop of fix lo visited (wall/gran/near)
};

State state_of(LammpsInstance &lmp, bool near)
{
  State s{lmp.per_atom("x"), lmp.per_atom("v"), lmp.per_atom("omega"), lmp.per_atom("f"),
          lmp.per_atom("torque")};
  if (near) s.visited = lmp.equal("f_lo");
  return s;
}

State run_scene(const std::string &style, const std::string &model, int steps,
                const std::string &extra = "")
{
  LammpsInstance lmp;
  lmp.commands(scene(style, model, extra));
  lmp.command("run " + std::to_string(steps));
  return state_of(lmp, style == "wall/gran/near");
}

void expect_same_bits(const PerAtom &ours, const PerAtom &theirs, const std::string &what)
{
  ASSERT_EQ(ours.size(), theirs.size()) << what;
  for (const auto &[tag, value] : theirs)
    for (int a = 0; a < 3; a++)
      EXPECT_EQ(ours.at(tag)[a], value[a]) << what << " of atom " << tag << ", component " << a;
}

void expect_same_state(const State &ours, const State &theirs)
{
  expect_same_bits(ours.x, theirs.x, "x");
  expect_same_bits(ours.v, theirs.v, "v");
  expect_same_bits(ours.omega, theirs.omega, "omega");
  expect_same_bits(ours.f, theirs.f, "f");
  expect_same_bits(ours.torque, theirs.torque, "torque");
}

// Neighbor list builds of a run, from the log LAMMPS writes ("Neighbor list builds = N").
int list_builds(const std::string &log)
{
  const auto at = log.rfind("Neighbor list builds = ");
  return at == std::string::npos ? -1 : std::stoi(log.substr(at + 23));
}

void compare_model(const std::string &model)
{
  const int steps = 1500;
  const State theirs = run_scene("wall/gran", model, steps);
  const State ours = run_scene("wall/gran/near", model, steps);
  // not vacuous: the walls pushed (x forces at the box faces) and the near list left atoms out
  EXPECT_GT(ours.visited, 0.0);
  EXPECT_LT(ours.visited, kAtoms);
  expect_same_state(ours, theirs);
}

}    // namespace

TEST(FixWallGranNear, SameBitsAsWallGranHertzMaterialMindlin)
{
  compare_model("granular hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.5");
}

TEST(FixWallGranNear, SameBitsAsWallGranJkrRollingTwisting)
{
  compare_model("granular jkr 1e6 0.5 0.3 0.05 damping viscoelastic tangential mindlin NULL 1.0 "
                "0.5 rolling sds 1e3 1e2 0.1 twisting marshall");
}

TEST(FixWallGranNear, SameBitsAsWallGranHertzHistory)
{
  compare_model("hertz/history 2e5 NULL 50 NULL 0.5 1");
}

// The run builds the neighbor lists again (so the near list is made again mid-run), and the
// atoms come into and leave contact with the walls: counted from a run with the log on.
TEST(FixWallGranNear, TheComparedRunsRebuildListsAndChangeContacts)
{
  const std::string run =
      scene("wall/gran/near",
            "granular hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.5") +
      "thermo 100\nthermo_style custom step f_lo\nrun 1500\n";
  const auto result = cfddem_test::run_lmp(run, {}, 1, 120);
  ASSERT_EQ(result.exit_code, 0) << result.output();
  std::ifstream log(result.workdir + "/log.lammps");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_GT(list_builds(text.str()), 2) << text.str();
  // the atoms visited by the lo wall's loop change over the run (the near list follows them)
  std::istringstream lines(text.str());
  std::string line;
  double first = -1.0, lo = 1e300, hi = -1e300;
  bool table = false;
  while (std::getline(lines, line)) {
    if (line.rfind("   Step", 0) == 0 || line.rfind("Step", 0) == 0) {
      table = true;
      continue;
    }
    if (table && line.rfind("Loop time", 0) == 0) break;
    if (!table) continue;
    std::istringstream row(line);
    double step = 0.0, visited = 0.0;
    if (!(row >> step >> visited)) continue;
    if (first < 0) first = visited;
    lo = std::fmin(lo, visited);
    hi = std::fmax(hi, visited);
  }
  EXPECT_GT(first, 0.0);
  EXPECT_LT(hi, kAtoms);
  EXPECT_GT(hi, lo) << text.str();
  std::remove((result.workdir + "/log.lammps").c_str());
}

// A wiggling wall moves: the fix runs LAMMPS's own loop over every atom of the group.
TEST(FixWallGranNear, WigglingWallRunsTheLoopOverEveryAtom)
{
  const std::string model =
      "granular hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.5";
  const State theirs = run_scene("wall/gran", model, 500, "wiggle x 2e-5 1e-4");
  const State ours = run_scene("wall/gran/near", model, 500, "wiggle x 2e-5 1e-4");
  EXPECT_EQ(ours.visited, kAtoms);
  expect_same_state(ours, theirs);
}

// A restart file written with fix wall/gran: fix wall/gran/near of the same ID takes its
// contact history and continues as fix wall/gran would.
TEST(FixWallGranNear, TakesTheContactHistoryOfAWallGranRestart)
{
  const std::string model =
      "granular hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL 1.0 0.5";
  const std::string dir = cfddem_test::make_temp_dir("wall_gran_near");
  const std::string file = dir + "/walls.restart";
  {
    LammpsInstance lmp;
    lmp.commands(scene("wall/gran", model));
    lmp.command("run 600");
    lmp.command("write_restart " + file);
  }
  auto continued = [&](const std::string &style, const std::string &lo_id) {
    LammpsInstance lmp;
    lmp.command("read_restart " + file);
    lmp.commands("neighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\ncomm_modify vel yes\n"
                 "fix integrate all nve/sphere\n");
    std::ostringstream hi;
    hi.precision(17);
    hi << kNx * kSpacing;
    lmp.command("fix " + lo_id + " all " + style + " " + model + " xplane 0.0 NULL");
    lmp.command("fix hi all " + style + " " + model + " xplane NULL " + hi.str());
    lmp.command("run 600");
    return State{lmp.per_atom("x"), lmp.per_atom("v"), lmp.per_atom("omega"),
                 lmp.per_atom("f"), lmp.per_atom("torque")};
  };
  const State theirs = continued("wall/gran", "lo");
  const State ours = continued("wall/gran/near", "lo");
  expect_same_state(ours, theirs);
  // not vacuous: a wall of another ID starts without the history, and that shows
  const State fresh = continued("wall/gran/near", "lo_new");
  EXPECT_GT(gran_test::max_rel_diff(fresh.f, theirs.f), 1e-9);
  std::remove(file.c_str());
}
