// fix cfd/coupling: the interval-mean drag under a constant non-fluid force, checked on each
// interval where it is exact. A grain without contacts, pushed by fix addforce from rest
// through a viscous fluid: the fix gives it the exact drag of every DEM step, and over an
// interval whose non-fluid force F was the same in the interval before, the impulse of those
// per-step forces equals the impulse the coupler predicted at the interval's start and took
// from the fluid, T D with D = beta_eff (w - v0) - (1 - beta_eff/beta) F_mean. The velocity
// the fix pulls the grain to does not depend on F_mean, so a wrongly measured F_mean shows
// here as the fluid being given a different impulse from the grain's. The applied impulse is
// read from the grain's own momentum: m (v(s1) - v(s0)) - F T between the velocities seen at
// the two fluid steps (after the first half kick of the step, where the fix measures).
// Cases: one run; runs split in the middle of intervals (each run's setup falls inside an
// interval); read_restart inside the first interval after the setup (which counts half a kick
// fewer); read_restart with a smaller coupling interval, so that the next run's setup does a
// fluid step and starts an interval. At every 1, 10 and 25.
#include "fix_cfd_coupling.h"
#include "helpers/lammps_runner.h"

#include "cfddem/coupler.h"

#include "atom.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using cfddem_test::LammpsInstance;
using LAMMPS_NS::FixCfdCoupling;

namespace {

// The constant non-fluid force (N): of the order of the grain's weight in water, along every
// axis so that no component is special.
constexpr std::array<double, 3> kPush{3e-5, -2e-5, -6e-5};

std::string grain_setup()
{
  return "units si\n"
         "atom_style sphere\n"
         "atom_modify map array\n"
         "boundary f f f\n"
         "region box block 0 0.06 0 0.06 0 0.18 units box\n"
         "create_box 1 box\n"
         "create_atoms 1 single 0.031 0.029 0.091\n"
         "set type 1 diameter 0.002 density 2650\n"
         "timestep 1e-5\n";
}

// The fixes (again after read_restart). Newtonian fluid, mu = 1 Pa s: beta dt_CFD/m is 0.017
// at every 1 and 0.42 at every 25, so the held share 1 - beta_eff/beta of F_mean matters.
std::string grain_fixes(int every)
{
  char buf[160];
  std::snprintf(buf, sizeof buf, "fix push all addforce %.17g %.17g %.17g\n", kPush[0], kPush[1], kPush[2]);
  return "fix move all nve\n" + std::string(buf) + "fix cfd all cfd/coupling every " + std::to_string(every) +
      " grid 3 3 9 density 1000 rheology newtonian 1.0 drag difelice forces drag outlet zhi\n";
}

FixCfdCoupling *coupling_fix(LammpsInstance &lmp)
{
  const int ifix = lmp.lmp()->modify->find_fix("cfd");
  return ifix < 0 ? nullptr : dynamic_cast<FixCfdCoupling *>(lmp.lmp()->modify->fix[ifix]);
}

// A row of fix vector "rec" at every step: step, v of the grain, the fluid force applied at the
// step, the drag impulse predicted for the interval from the last fluid step, fluid steps done
// (all through equal-style variables: fix vector takes no mix of extensive and intensive).
const char *kRecorder = "variable st equal step\n"
                        "variable vx equal vx[1]\n"
                        "variable vy equal vy[1]\n"
                        "variable vz equal vz[1]\n"
                        "compute fl all reduce sum f_cfd[1] f_cfd[2] f_cfd[3]\n"
                        "variable fx equal c_fl[1]\n"
                        "variable fy equal c_fl[2]\n"
                        "variable fz equal c_fl[3]\n"
                        "variable jx equal f_cfd[13]\n"
                        "variable jy equal f_cfd[14]\n"
                        "variable jz equal f_cfd[15]\n"
                        "variable nf equal f_cfd[19]\n"
                        "fix rec all vector 1 v_st v_vx v_vy v_vz v_fx v_fy v_fz v_jx v_jy v_jz v_nf\n";

// A fluid step: the velocity the fix measured there (after the step's first half kick) and the
// drag impulse T D the coupler predicted for the interval it starts (N s).
struct Mark {
  long step = -1;
  std::array<double, 3> v_measured{};
  std::array<double, 3> predicted{};
};

// The fluid steps the recorder saw after the instance's last run. A fluid step done in a run's
// setup is marked with the velocity at setup (the fix measures the full-step velocity there).
std::vector<Mark> fluid_steps(LammpsInstance &lmp, long setup_step)
{
  const int ifix = lmp.lmp()->modify->find_fix("rec");
  EXPECT_GE(ifix, 0);
  std::vector<Mark> marks;
  if (ifix < 0) return marks;
  LAMMPS_NS::Fix *rec = lmp.lmp()->modify->fix[ifix];
  const double dt = lmp.lmp()->update->dt, mass = lmp.lmp()->atom->rmass[0];
  double done = -1;
  for (int r = 0; r < rec->size_array_rows; ++r) {
    // a new fluid step, or one the setup of the recorder's first run did
    const bool first = r == 0;
    if (rec->compute_array(r, 10) == done) continue;
    done = rec->compute_array(r, 10);
    Mark m;
    m.step = static_cast<long>(rec->compute_array(r, 0));
    if (first && m.step != setup_step) continue;
    const double half_kick = m.step == setup_step ? 0.0 : 0.5 * dt / mass;
    for (int a = 0; a < 3; ++a) {
      m.v_measured[a] = rec->compute_array(r, 1 + a) - half_kick * (kPush[a] + rec->compute_array(r, 4 + a));
      m.predicted[a] = rec->compute_array(r, 7 + a);
    }
    marks.push_back(m);
  }
  return marks;
}

// Every interval between consecutive fluid steps except the one starting at start_skip (an
// interval that began at a setup, whose F_mean was not measured): the drag impulse the grain
// got, m (v1 - v0) - F T, equals the one predicted at its start, relative to |F| T. Returns
// the intervals checked.
int check_intervals(LammpsInstance &lmp, const std::vector<Mark> &marks, long start_skip, const std::string &what)
{
  const double dt = lmp.lmp()->update->dt, mass = lmp.lmp()->atom->rmass[0];
  int checked = 0;
  double worst = 0;
  for (size_t k = 0; k + 1 < marks.size(); ++k) {
    const Mark &from = marks[k], &to = marks[k + 1];
    if (from.step == start_skip) continue;
    const double span = static_cast<double>(to.step - from.step) * dt;
    for (int a = 0; a < 3; ++a) {
      const double applied = mass * (to.v_measured[a] - from.v_measured[a]) - kPush[a] * span;
      const double scale = std::abs(kPush[a]) * span;
      worst = std::max(worst, std::abs(applied - from.predicted[a]) / scale);
      EXPECT_NEAR(applied, from.predicted[a], 1e-9 * scale)
          << what << ", axis " << a << ", interval " << from.step << " -> " << to.step << ": applied drag impulse "
          << applied << " N s (" << applied / scale << " of F T), predicted " << from.predicted[a];
    }
    ++checked;
  }
  std::printf("%s: %d intervals, |applied - predicted| at most %.2e of |F| T\n", what.c_str(), checked, worst);
  return checked;
}

std::string run(int steps) { return "run " + std::to_string(steps) + " post no"; }

class IntervalMean : public ::testing::TestWithParam<int> {};

}    // namespace

// One run of six intervals (the first began at the setup: the F_mean it measures counts half a
// kick fewer), then runs stopped in the middle of an interval (each later run's setup falls
// inside one). A grain that really moves: its drag at the end is a good part of F.
TEST_P(IntervalMean, OneRunAndRunsStoppedInsideIntervals)
{
  const int every = GetParam();
  LammpsInstance lmp;
  lmp.commands(grain_setup());
  lmp.commands(grain_fixes(every));
  lmp.commands(kRecorder);
  lmp.command(run(0));
  lmp.command(run(6 * every));
  const int split = every > 1 ? 3 : 1;
  lmp.command(run(split));
  lmp.command(run(2 * every - split));
  lmp.command(run(every));
  const std::vector<Mark> marks = fluid_steps(lmp, 0);
  ASSERT_EQ(marks.size(), 10u);
  EXPECT_EQ(check_intervals(lmp, marks, 0, "every " + std::to_string(every) + ", runs"), 8);
  const double drag = marks.back().predicted[2] / (every * lmp.lmp()->update->dt);
  EXPECT_GT(drag / -kPush[2], 0.05) << "the grain should move and take a drag";
}

// write_restart inside the first interval after the setup (at its middle; with every 1 right
// after the setup): the continuation measures that interval as the uninterrupted run does.
TEST_P(IntervalMean, RestartInsideTheFirstInterval)
{
  const int every = GetParam();
  const int half = every / 2;
  const std::string restart = cfddem_test::make_temp_dir("cfd_interval_mean_") + "/first.restart";
  {
    LammpsInstance lmp;
    lmp.commands(grain_setup());
    lmp.commands(grain_fixes(every));
    lmp.command(run(0));
    if (half > 0) lmp.command(run(half));
    lmp.command("write_restart " + restart);
  }
  LammpsInstance lmp;
  lmp.command("read_restart " + restart);
  lmp.commands(grain_fixes(every));
  lmp.commands(kRecorder);
  lmp.command(run(4 * every - half));
  const std::vector<Mark> marks = fluid_steps(lmp, -1);
  ASSERT_EQ(marks.size(), 4u);
  EXPECT_EQ(marks.front().step, every);
  EXPECT_EQ(check_intervals(lmp, marks, -1, "every " + std::to_string(every) + ", restart at " + std::to_string(half)),
            3);
}

INSTANTIATE_TEST_SUITE_P(Every, IntervalMean, ::testing::Values(1, 10, 25),
                         [](const ::testing::TestParamInfo<int> &info) {
                           return "every" + std::to_string(info.param);
                         });

// read_restart with a coupling interval half the file's, past the next fluid step of the new
// schedule: the setup of the next run does a fluid step and starts an interval there (not
// checked: its F_mean was measured at the setup); the interval after it measures its F_mean over
// an interval begun at a setup. From every 2, 10, 25 to 1, 5, 12.
class IntervalMeanRestartShorter : public ::testing::TestWithParam<int> {};

TEST_P(IntervalMeanRestartShorter, SetupFluidStepAfterReadRestart)
{
  const int every = GetParam(), shorter = every / 2;
  const std::string restart = cfddem_test::make_temp_dir("cfd_interval_mean_") + "/shorter.restart";
  const long at = every + shorter;
  {
    LammpsInstance lmp;
    lmp.commands(grain_setup());
    lmp.commands(grain_fixes(every));
    lmp.command(run(0));
    lmp.command(run(static_cast<int>(at)));
    lmp.command("write_restart " + restart);
  }
  LammpsInstance lmp;
  lmp.command("read_restart " + restart);
  lmp.commands(grain_fixes(shorter));
  lmp.commands(kRecorder);
  lmp.command(run(4 * shorter));
  const std::vector<Mark> marks = fluid_steps(lmp, at);
  ASSERT_EQ(marks.size(), 5u);
  EXPECT_EQ(marks.front().step, at) << "the setup should do a fluid step";
  EXPECT_EQ(check_intervals(lmp, marks, at, "every " + std::to_string(every) + " -> " + std::to_string(shorter)), 3);
}

INSTANTIATE_TEST_SUITE_P(Every, IntervalMeanRestartShorter, ::testing::Values(2, 10, 25),
                         [](const ::testing::TestParamInfo<int> &info) {
                           return "every" + std::to_string(info.param);
                         });
