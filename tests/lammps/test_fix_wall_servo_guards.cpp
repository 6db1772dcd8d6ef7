// fix wall/servo guards that warn rather than stop: a restart of a wall redefined on another
// face, a time step near the wall contact's limit, a fixed gain too large for the contact
// stiffness, a vmax that steps deep into the particles; and degenerate geometry (a particle
// exactly on the wall plane, point particles) that must give finite stresses.
// The stopping guards (stacked, crossed and passing walls, particles behind the wall, a time
// step past the limit) are error cases in test_errors.cpp.
#include "helpers/lammps_runner.h"

#include "atom.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

using cfddem_test::LammpsInstance;
using cfddem_test::last_printed;

namespace {

int count_of(const std::string &text, const std::string &what)
{
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// One 2 mm sphere in a 10 x 10 x 2 mm box, at rest and not integrated.
const char *kOneSphere = R"(
units si
atom_style sphere
atom_modify map array
boundary f f f
region box block 0 0.01 0 0.01 0 0.002
create_box 1 box
create_atoms 1 single 0.003 0.005 0.001
set atom * diameter 0.002
set atom * density 2650
timestep 1e-5
)";

// A ylo wall moved in by a run, written to a restart file and redefined after read_restart
// under the same ID: on face xlo it must not take the y position (the wall would start inside
// the sample on the wrong axis); on its own face it continues, and says what changed.
TEST(FixWallServoGuards, RestartOnAnotherFaceIsIgnoredWithAWarning)
{
  const std::string input = std::string(kOneSphere) +
                            "fix w all wall/servo ylo 1000 particle 1e6 0.3 vmax 0.5\n"
                            "run 500\n"
                            "print \"BEFORE $(f_w[1]:%.15g)\"\n"
                            "write_restart servo.restart\n"
                            "clear\n"
                            "cfddem register\n"
                            "read_restart servo.restart\n"
                            "fix w all wall/servo xlo 1000 particle 1e6 0.3\n"
                            "print \"XLO $(f_w[1]:%.15g)\"\n"
                            "fix w all wall/servo ylo 2000 particle 1e6 0.3 position 0.001\n"
                            "print \"YLO $(f_w[1]:%.15g)\"\n";
  const auto result = cfddem_test::run_lmp(input, {}, 1, 120);
  const std::string out = result.output();
  ASSERT_EQ(result.exit_code, 0) << out;
  const double before = last_printed(out, "BEFORE");
  ASSERT_GT(before, 0.001) << "the wall did not move, the test would be vacuous\n" << out;
  EXPECT_EQ(last_printed(out, "XLO"), 0.0) << out;
  EXPECT_NE(out.find("WARNING: fix wall/servo w: the restart file holds the state of a wall on "
                     "face ylo, this fix is on face xlo: the stored position and speed are "
                     "ignored and the wall starts at 0 m"),
            std::string::npos)
      << out;
  EXPECT_DOUBLE_EQ(last_printed(out, "YLO"), before) << out;
  EXPECT_NE(out.find("WARNING: fix wall/servo w: keyword 'position 0.001' is overridden by the "
                     "restart position"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("fix wall/servo w: continuing on face ylo from the restart at"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("; target was 1000 Pa"), std::string::npos) << out;
}

// The time step against the wall contact's Rayleigh-type estimate (2.79e-4 s for 2 mm
// spheres of 2650 kg/m^3 at E = 1 MPa, nu = 0.3): silent below 0.3 of it, a warning naming
// the keyword and the largest safe step above (the error past it is in test_errors.cpp).
TEST(FixWallServoGuards, TimestepNearTheWallContactLimitWarns)
{
  const double dt_rayleigh =
      M_PI * 0.001 * std::sqrt(2650.0 / (1e6 / 2.6)) / (0.1631 * 0.3 + 0.8766);
  for (double fraction : {0.25, 0.5}) {
    const std::string input = std::string(kOneSphere) + "timestep " +
                              std::to_string(fraction * dt_rayleigh) +
                              "\nfix w all wall/servo xlo 1000 particle 1e6 0.3\nrun 0\nrun 0\n";
    const auto result = cfddem_test::run_lmp(input, {}, 1, 60);
    const std::string out = result.output();
    ASSERT_EQ(result.exit_code, 0) << out;
    const auto at = out.find("WARNING: fix wall/servo w: timestep");
    if (fraction < 0.3) {
      EXPECT_EQ(at, std::string::npos) << out;
      continue;
    }
    ASSERT_NE(at, std::string::npos) << out;
    EXPECT_EQ(count_of(out, "WARNING: fix wall/servo w: timestep"), 1) << "once, not per run";
    const std::string line = out.substr(at, out.find('\n', at) - at);
    EXPECT_NE(line.find("of the wall contact for 'particle 1e6 0.3'"), std::string::npos) << line;
    const std::regex safe("use timestep <= ([-+0-9.eE]+) s");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(line, m, safe)) << line;
    // the step suggested is rounded down, so that it passes the check itself
    EXPECT_LE(std::stod(m[1]), 0.3 * dt_rayleigh) << line;
    EXPECT_NEAR(std::stod(m[1]), 0.3 * dt_rayleigh, 1e-3 * dt_rayleigh) << line;
  }
}

// gain G on a sphere held in front of the wall, face area (2 r)^2: the stress error changes by
// 1 - G k dt/A per step, k = 900 N/m at SIGMA = 1000 Pa. G = 2e-3 m/(s Pa) gives
// G k dt/A = 0.45 and settles; G = 5e-2 gives 11: the wall rings between the vmax limits
// (+-2 m/s) instead of settling, which must be reported, once.
TEST(FixWallServoGuards, UnstableFixedGainIsReported)
{
  for (double gain : {2e-3, 5e-2}) {
    const std::string input = std::string(kOneSphere) +
                              "timestep 1e-6\n"
                              "fix w all wall/servo xlo 1000 particle 1e7 0.3 area 4e-6 "
                              "position 0.00199 vmax 2 gain " + std::to_string(gain) + "\n"
                              "thermo_style custom step f_w[1] f_w[2]\nthermo 100\n"
                              "run 3000\nprint \"STRESS $(f_w[2]:%.10g)\"\n";
    const auto result = cfddem_test::run_lmp(input, {}, 1, 60);
    const std::string out = result.output();
    ASSERT_EQ(result.exit_code, 0) << out;
    const double stress = last_printed(out, "STRESS");
    const int warnings = count_of(out, "WARNING: fix wall/servo w: gain");
    if (gain < 1e-2) {
      EXPECT_EQ(warnings, 0) << out;
      EXPECT_NEAR(stress, 1000.0, 1.0) << out;
      continue;
    }
    EXPECT_GT(std::abs(stress - 1000.0), 100.0) << "the gain did not misbehave:\n" << out;
    EXPECT_EQ(warnings, 1) << out;
    EXPECT_NE(out.find("and the wall oscillates with growing amplitude (use gain auto, or gain <"),
              std::string::npos)
        << out;
  }
}

TEST(FixWallServoGuards, VmaxSteppingDeepIntoTheParticlesWarns)
{
  for (const char *vmax : {"1", "10"}) {
    const auto result = cfddem_test::run_lmp(
        std::string(kOneSphere) + "fix w all wall/servo xlo 1000 particle 1e6 0.3 vmax " + vmax +
            "\nrun 0\n",
        {}, 1, 60);
    const std::string out = result.output();
    ASSERT_EQ(result.exit_code, 0) << out;
    const bool warned = out.find("WARNING: fix wall/servo w: vmax " + std::string(vmax) +
                                 " m/s moves the wall by") != std::string::npos;
    EXPECT_EQ(warned, std::string(vmax) == "10") << out;
    if (warned)
      EXPECT_NE(out.find("(use vmax <= 2 m/s, or vmax auto = 0.1775 m/s)"), std::string::npos) << out;
  }
}

// Settings that do nothing said so: a wall that crosses the whole box without finding a
// particle (warned once, not per step), alpha with a fixed gain; and vmax auto is logged.
TEST(FixWallServoGuards, WallWithNothingInFrontAndIgnoredAlphaWarn)
{
  const auto result = cfddem_test::run_lmp(
      std::string(kOneSphere) +
          "group none empty\n"
          "fix a none wall/servo xlo 1000 particle 1e6 0.3 vmax 0.5 area box\n"
          "fix b all wall/servo ylo 1000 particle 1e6 0.3 alpha 0.3 gain 1e-5 area box\n"
          "run 3000\n",
      {}, 1, 60);
  const std::string out = result.output();
  ASSERT_EQ(result.exit_code, 0) << out;
  EXPECT_EQ(count_of(out, "WARNING: fix wall/servo a: the xlo wall has crossed the box to the "
                          "opposite face (x = 0.01 m) at step "),
            1)
      << out;
  EXPECT_NE(out.find("without touching a particle of group none: there is no sample in front"),
            std::string::npos)
      << out;
  EXPECT_EQ(count_of(out, "WARNING: fix wall/servo a:"), 1) << out;    // nothing else on a
  EXPECT_EQ(count_of(out, "WARNING: fix wall/servo b: keyword 'alpha' has no effect with a "
                          "fixed gain"),
            1)
      << out;
  // A speed of the material (0.05 r_min/dt_c), whatever the time step.
  EXPECT_NE(out.find("fix wall/servo b: vmax auto = 0.1775 m/s (0.05 x smallest radius 0.001 m / "
                     "critical time step 0.0002818 s of the wall contact)"),
            std::string::npos)
      << out;
}

// In 2d the face area of `area auto` takes the box's arbitrary z extent: said, and not with a
// fixed area.
TEST(FixWallServoGuards, TwoDimensionalAreaIsExplained)
{
  for (const char *area : {"auto", "1e-5"}) {
    const auto result = cfddem_test::run_lmp(
        std::string("units si\ndimension 2\natom_style sphere\nboundary f f p\n"
                    "region box block 0 0.01 0 0.01 -0.5 0.5\ncreate_box 1 box\n"
                    "create_atoms 1 single 0.0009 0.005 0\nset atom * diameter 0.002\n"
                    "set atom * density 2650\ntimestep 1e-5\n"
                    "fix a all wall/servo xlo 1000 particle 1e6 0.3 hold yes area ") +
            area + "\nrun 0\n",
        {}, 1, 60);
    const std::string out = result.output();
    ASSERT_EQ(result.exit_code, 0) << out;
    const bool warned = out.find("WARNING: fix wall/servo a: in 2d the face area auto includes "
                                 "the box's z extent 1 m") != std::string::npos;
    EXPECT_EQ(warned, std::string(area) == "auto") << out;
  }
}

// Viscoelastic damping too strong for the time step: c dt/m = eta_n0 a dt > 1 reverses the
// approach speed in one step. A sphere thrown at the held wall at 0.05 m/s: with eta_n0 = 1e7
// it leaves slower than it came, silently; with 1e10 (c dt/m = 2.2 at its first contact) it
// leaves faster, and both the setup estimate and the contact itself (once) are reported.
TEST(FixWallServoGuards, DampingTooStrongForTheTimestepIsReported)
{
  for (const char *eta : {"1e7", "1e10"}) {
    const auto result = cfddem_test::run_lmp(
        std::string(kOneSphere) +
            "set atom 1 x 0.0012\nvelocity all set -0.05 0 0\nfix nve all nve/sphere\n"
            "fix w all wall/servo xlo 1000 particle 1e6 0.3 damping " + eta + " hold yes\n"
            "run 800\nprint \"VX $(vx[1]:%.10g)\"\n",
        {}, 1, 60);
    const std::string out = result.output();
    ASSERT_EQ(result.exit_code, 0) << out;
    const double rebound = last_printed(out, "VX");
    ASSERT_GT(rebound, 0.0) << out;
    const bool strong = std::string(eta) == "1e10";
    EXPECT_EQ(rebound > 0.05, strong) << "rebound speed " << rebound << "\n" << out;
    EXPECT_EQ(count_of(out, "WARNING: fix wall/servo w: damping 1e+10 1/(m s) is too strong for "
                            "timestep 1e-05 s"),
              strong ? 1 : 0)
        << out;
    EXPECT_EQ(count_of(out, "WARNING: fix wall/servo w: 1 wall contact(s) at step"), strong ? 1 : 0)
        << out;
    if (strong) EXPECT_NE(out.find("(use damping <= 1e+09,"), std::string::npos) << out;
  }
  // A sphere pressed into the wall and not integrated keeps its overdamped contact: still one
  // warning per run, not one per step.
  const auto held = cfddem_test::run_lmp(
      std::string(kOneSphere) +
          "fix w all wall/servo xlo 1000 particle 1e6 0.3 damping 1e10 position 0.0025 hold yes\n"
          "run 20\nrun 20\n",
      {}, 1, 60);
  ASSERT_EQ(held.exit_code, 0) << held.output();
  EXPECT_EQ(count_of(held.output(), "WARNING: fix wall/servo w: 1 wall contact(s) at step"), 2)
      << held.output();
}

// Degenerate geometry: the sphere's centre exactly on the wall plane (overlap = radius) gives
// the Hertz force at that overlap, finite; a point particle (radius 0) on the plane gives none,
// and vmax auto takes the smallest radius > 0.
TEST(FixWallServoGuards, ParticleOnTheWallPlaneGivesAFiniteStress)
{
  LammpsInstance lmp;
  lmp.commands(kOneSphere);
  lmp.commands("create_atoms 1 single 0.003 0.002 0.001\n"
               "set atom 2 diameter 0\n"
               "fix w all wall/servo xlo 1000 particle 1e6 0.3 position 0.003 hold yes\n"
               "run 0");
  const double R = 0.001, estar = 1e6 / (2.0 * (1.0 - 0.09));
  const double expected = 4.0 / 3.0 * estar * std::sqrt(R) * std::pow(R, 1.5);
  const double stress = lmp.fix_vector("w", 2);
  ASSERT_TRUE(std::isfinite(stress));
  EXPECT_NEAR(lmp.fix_vector("w", 4), expected, 1e-12 * expected);
  EXPECT_NEAR(stress, expected / (0.01 * 0.002), 1e-9 * stress);
  EXPECT_EQ(lmp.fix_vector("w", 7), 1.0);
  double **f = lmp.lmp()->atom->f;
  const int i1 = lmp.local_index(1), i2 = lmp.local_index(2);
  ASSERT_GE(i1, 0);
  ASSERT_GE(i2, 0);
  EXPECT_NEAR(f[i1][0], expected, 1e-12 * expected);
  EXPECT_EQ(f[i2][0], 0.0);
  lmp.commands("fix_modify w hold no\nrun 1 post no");
  EXPECT_LT(lmp.fix_vector("w", 6), 0.0);    // the stress is above target: the wall backs off
  EXPECT_TRUE(std::isfinite(lmp.fix_vector("w", 2)));
}

}    // namespace
