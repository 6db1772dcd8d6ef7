// fix wall/servo and pair gran/jkr/bond share their normal and damping laws
// (gran_laws/normal.h and damping.h): a wall is a sphere of infinite radius and mass. One sphere pressed
// against a held wall, and the same sphere pressed against a frozen sphere of radius 1 m of the
// same material (pair gran/jkr/bond, hertz/material, frictionless), each at the same overlap
// and normal speed, against the closed form
//   F = 4/3 E* sqrt(R* delta) delta - c v,  c = eta_n0 a m* (viscoelastic) or
//   eta(e) sqrt(m* 4/3 E* a) (tsuji),  a = sqrt(R* delta),
// with R* = R and m* = m for the wall, R* = R R2/(R + R2) and m* = m (the other sphere frozen)
// for the pair. With viscoelastic damping both parts of the force scale with a, so the pair's
// force is the wall's times sqrt(R*/R) exactly.
#include "helpers/gran_pair_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace {

using cfddem_test::LammpsInstance;

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 1e-3;        // m, the sphere
constexpr double kBig = 1.0;       // m, the frozen sphere standing in for the wall
constexpr double kDelta = 2e-5;    // m, overlap
constexpr double kSpeed = -0.03;   // m/s, velocity along x (towards the wall at x = 0)
constexpr double kE = 1e6, kNu = 0.3, kDensity = 2650.0;

double tsuji(double cor)
{
  double c = 1.0, sum = 0.0;
  const double k[] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  for (double ki : k) sum += ki * c, c *= cor;
  return sum;
}

struct Damping {
  const char *name;
  const char *wall_words;    // fix wall/servo damping keyword
  const char *pair_words;    // eta_n0 and damping for pair_coeff
  double eta;                // the damping prefactor of the law
  bool tsuji;
};

std::ostream &operator<<(std::ostream &out, const Damping &d) { return out << d.name; }

const Damping kDampings[] = {
    {"viscoelastic", "damping 2e6", "2e6 0.3 damping viscoelastic", 2e6, false},
    {"tsuji", "damping tsuji 0.6", "0.6 0.3 damping tsuji", tsuji(0.6), true},
};

std::string num(double v)
{
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// Closed form of the normal force on the sphere along +x (N).
double closed_form(const Damping &d, double r_eff)
{
  const double estar = kE / (2.0 * (1.0 - kNu * kNu));
  const double m = kDensity * 4.0 / 3.0 * kPi * kR * kR * kR;
  const double a = std::sqrt(r_eff * kDelta);
  const double c = d.tsuji ? d.eta * std::sqrt(m * 4.0 / 3.0 * estar * a) : d.eta * a * m;
  return 4.0 / 3.0 * estar * a * kDelta - c * kSpeed;
}

std::string sphere(const std::string &box)
{
  return "units si\natom_style sphere\natom_modify map array\nboundary f f f\n"
         "comm_modify vel yes\nregion box block " + box + " units box\ncreate_box 1 box\n"
         "create_atoms 1 single " + num(kR - kDelta) + " 0 0 units box\n"
         "set atom 1 diameter " + num(2 * kR) + "\nset atom 1 density " + num(kDensity) + "\n"
         "velocity all set " + num(kSpeed) + " 0 0 units box\ntimestep 1e-7\n";
}

double wall_force(const Damping &d)
{
  LammpsInstance lmp;
  lmp.commands(sphere("0 0.01 -0.005 0.005 -0.005 0.005") +
               "fix w all wall/servo xlo 1000 particle " + num(kE) + " " + num(kNu) + " wall " +
               num(kE) + " " + num(kNu) + " " + d.wall_words + " hold yes\nrun 0 post no\n");
  return lmp.per_atom("f").at(1)[0];
}

double pair_force(const Damping &d)
{
  LammpsInstance lmp;
  lmp.commands(sphere("-1.1 0.01 -1.1 1.1 -1.1 1.1") + "create_atoms 1 single " + num(-kBig) +
               " 0 0 units box\nset atom 2 diameter " + num(2 * kBig) + "\nset atom 2 density " +
               num(kDensity) + "\ngroup big id 2\nvelocity big set 0 0 0 units box\nfix hold big freeze\n"
               "pair_style gran/jkr/bond\npair_coeff * * hertz/material " + num(kE) + " " +
               d.pair_words + " tangential mindlin NULL 0 0\nneighbor 1e-4 bin\n"
               "run 0 post no\n");
  return lmp.per_atom("f").at(1)[0];
}

class WallAndPairLaws : public ::testing::TestWithParam<Damping> {};

TEST_P(WallAndPairLaws, WallIsTheSphereOfInfiniteRadius)
{
  const Damping &d = GetParam();
  const double wall = wall_force(d), pair = pair_force(d);
  const double r_pair = kR * kBig / (kR + kBig);
  const double wall_cf = closed_form(d, kR), pair_cf = closed_form(d, r_pair);
  std::cout << d.name << ": wall " << wall << " N (closed form " << wall_cf << "), pair with R2 = "
            << kBig << " m " << pair << " N (closed form " << pair_cf << ")\n";
  EXPECT_NEAR(wall, wall_cf, 1e-12 * std::fabs(wall_cf));
  // the overlap of the pair is a difference of metre-sized distances: 1e-16 m of 2e-5 m
  EXPECT_NEAR(pair, pair_cf, 1e-9 * std::fabs(pair_cf));
  // the pair tends to the wall as R2 grows: here within R/R2
  EXPECT_NEAR(pair, wall, kR / kBig * std::fabs(wall));
  if (!d.tsuji) EXPECT_NEAR(pair, wall * std::sqrt(r_pair / kR), 1e-9 * std::fabs(wall));
}

INSTANTIATE_TEST_SUITE_P(Damping, WallAndPairLaws, ::testing::ValuesIn(kDampings),
                         [](const auto &info) { return std::string(info.param.name); });

}    // namespace
