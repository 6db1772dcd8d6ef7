// fix wall/servo while the wall moves, against a sphere at rest (no time integration): the wall
// position follows a recurrence written out here step by step,
//   x <- x + v dt,  F = F_Hertz(overlap) + c v,  v <- clamp(law(F), -vmax, vmax),
// c = eta_n0 a m (viscoelastic damping, the particle's mass for the wall): the damping force of
// a wall contact acts on the rate at which the overlap grows, the wall speed minus the
// particle's (held walls and walls without damping do not see it). The servo laws (doc page):
//   gain G:    v = G (SIGMA - F/A)
//   gain auto: v = (alpha (SIGMA - F/A) A + c v_old) / (k dt + c), k = 2 E* a the contact
//              stiffness (follow no: the contacts taken at rest); vmax towards the target
//              while nothing touches.
// Both a low and a high face, so that the sign of the normal is exercised.
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using cfddem_test::LammpsInstance;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct MovingWallCase {
  const char *face;    // xlo or xhi
};

// One 2 mm sphere at x in a 1 cm box, held (no time integration), under a servo wall on the
// given face (sigma 1000 Pa, E 1e7, nu 0.3, damping 3e6 and the given options), run for steps.
std::string one_sphere_run(const std::string &face, double x_particle, const std::string &options, int steps)
{
  return "units si\natom_style sphere\natom_modify map array\nboundary f f f\n"
         "region box block 0 0.01 0 0.01 0 0.002\ncreate_box 1 box\n"
         "create_atoms 1 single " + std::to_string(x_particle) + " 0.005 0.001\n"
         "set atom * diameter 0.002\nset atom * density 2650\ntimestep 1e-6\n"
         "fix w all wall/servo " + face +
         " 1000 particle 1e7 0.3 damping 3e6 " + options + "\nrun " + std::to_string(steps) + " post no";
}

class MovingWall : public ::testing::TestWithParam<MovingWallCase> {};

TEST_P(MovingWall, DampingActsOnTheWallSpeed)
{
  const bool high = std::string(GetParam().face) == "xhi";
  const double R = 0.001, E = 1e7, nu = 0.3, sigma = 1000.0, A = 4e-6, G = 2e-4, dt = 1e-6;
  const double eta = 3e6, rho = 2650.0, L = 0.01;    // L: the box along x
  const double gap0 = 1e-5;    // the sphere 10 um from the wall at the start
  // as LAMMPS reads it from the create_atoms line
  const double x_particle = std::stod(std::to_string(high ? L - R - gap0 : R + gap0));
  const double normal = high ? -1.0 : 1.0;    // from the wall into the sample
  const double estar = 1.0 / (2.0 * (1.0 - nu * nu) / E);    // wall of the particle's material
  const double mass = rho * 4.0 / 3.0 * kPi * R * R * R;
  const double vmax = 1.0;    // m/s, above G SIGMA
  auto force_at = [&](double wall, double speed) {
    const double delta = R - (x_particle - wall) * normal;    // overlap
    if (delta <= 0) return 0.0;
    const double a = std::sqrt(R * delta);
    return 4.0 / 3.0 * estar * a * delta + eta * a * mass * speed;
  };
  auto speed_for = [&](double force) { return std::clamp(G * (sigma - force / A), -vmax, vmax); };
  // Each length in one run from the start (a run's setup evaluates the force again with the
  // speed just chosen, which the damping term sees).
  for (const int steps : {60, 100, 200, 1000}) {
    LammpsInstance lmp;
    lmp.commands(one_sphere_run(GetParam().face, x_particle, "gain 2e-4 area 4e-6 vmax 1", steps));
    double wall = high ? L : 0.0, v = speed_for(force_at(wall, 0.0)), force = 0.0;
    double damping_share = 0.0;    // the largest damping part of the wall force seen
    for (int k = 0; k < steps; ++k) {
      wall += normal * v * dt;
      force = force_at(wall, v);
      if (force > 0) damping_share = std::max(damping_share, (force - force_at(wall, 0.0)) / force);
      v = speed_for(force);
    }
    EXPECT_NEAR(lmp.fix_vector("w", 1), wall, 1e-12 * R) << "step " << steps;
    EXPECT_NEAR(lmp.fix_vector("w", 4), force, 1e-9 * sigma * A) << "step " << steps;
    EXPECT_NEAR(lmp.fix_vector("w", 6), v, 1e-9 * G * sigma) << "step " << steps;
    // the case tests something: the wall touched early and damping was a sizeable part of the
    // force on the way in; at the end the stress has settled on the target
    if (steps == 100) EXPECT_GT(damping_share, 0.05);
    if (steps == 1000) EXPECT_NEAR(lmp.fix_vector("w", 2), sigma, 1e-6 * sigma);
  }
}

TEST_P(MovingWall, GainAutoFollowsItsLaw)
{
  const bool high = std::string(GetParam().face) == "xhi";
  const double R = 0.001, E = 1e7, nu = 0.3, sigma = 1000.0, A = 4e-6, dt = 1e-6, alpha = 0.5;
  const double eta = 3e6, rho = 2650.0, L = 0.01, vmax = 0.05;
  const double gap0 = 1e-5;
  const double x_particle = std::stod(std::to_string(high ? L - R - gap0 : R + gap0));
  const double normal = high ? -1.0 : 1.0;
  const double estar = 1.0 / (2.0 * (1.0 - nu * nu) / E);
  const double mass = rho * 4.0 / 3.0 * kPi * R * R * R;
  struct Contact {
    double force, stiffness, damping;
  };
  auto contact_at = [&](double wall, double speed) -> Contact {
    const double delta = R - (x_particle - wall) * normal;
    if (delta <= 0) return {0.0, 0.0, 0.0};
    const double a = std::sqrt(R * delta), c = eta * a * mass;
    return {4.0 / 3.0 * estar * a * delta + c * speed, 2.0 * estar * a, c};
  };
  auto next_speed = [&](const Contact &c, double v_old) {
    const double error = sigma - c.force / A;
    const double v = c.stiffness > 0 ? (alpha * error * A + c.damping * v_old) / (c.stiffness * dt + c.damping)
                                     : (error > 0 ? vmax : -vmax);
    return std::clamp(v, -vmax, vmax);
  };
  for (const int steps : {150, 230, 400, 1500}) {
    LammpsInstance lmp;
    lmp.commands(one_sphere_run(GetParam().face, x_particle, "area 4e-6 vmax 0.05", steps));
    double wall = high ? L : 0.0, v = next_speed(contact_at(wall, 0.0), 0.0);
    Contact c{0.0, 0.0, 0.0};
    int touched = -1;
    for (int k = 0; k < steps; ++k) {
      wall += normal * v * dt;
      c = contact_at(wall, v);
      if (touched < 0 && c.stiffness > 0) touched = k;
      v = next_speed(c, v);
    }
    EXPECT_NEAR(lmp.fix_vector("w", 1), wall, 1e-12 * R) << "step " << steps;
    EXPECT_NEAR(lmp.fix_vector("w", 4), c.force, 1e-9 * sigma * A) << "step " << steps;
    EXPECT_NEAR(lmp.fix_vector("w", 6), v, 1e-9 * vmax) << "step " << steps;
    // the approach at vmax took gap / vmax; at the end the stress is on the target
    if (steps == 400) EXPECT_NEAR(touched, gap0 / vmax / dt, 1.0);
    if (steps == 1500) EXPECT_NEAR(lmp.fix_vector("w", 2), sigma, 1e-6 * sigma);
  }
}

INSTANTIATE_TEST_SUITE_P(Faces, MovingWall, ::testing::Values(MovingWallCase{"xlo"}, MovingWallCase{"xhi"}),
                         [](const ::testing::TestParamInfo<MovingWallCase> &info) {
                           return std::string(info.param.face);
                         });

}    // namespace
