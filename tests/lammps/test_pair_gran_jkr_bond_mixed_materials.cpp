// Two materials (E, nu, surface energy gamma, damping, friction) in a few particles of two
// types and radii, with bonded contacts of all three type pairs (1-1, 1-2, 2-2) and, made after
// the bonding, unbonded contacts of all three. Forces and torques after setup and after 150 steps
// are compared with LAMMPS's own `pair granular` run in the same test on the same particles:
// - bonded contacts against `jkr ... tangential mindlin` (cohesive, as ours while bonded);
// - unbonded contacts against `hertz/material` with the same coefficients (ours are Hertz
//   without cohesion). Pair granular cannot tell bonded from unbonded pairs, so in its run the
//   late particles get types of their own (3: material 2, 4: material 1) whose pairs are
//   hertz/material; the masses come from the radii and density, not the type.
// The 1-2 pair is either mixed by our style from the 1 1 and 2 2 lines or given explicitly.
// Pair granular of this LAMMPS version cannot mix (its init_one leaves the sub-model choice
// of a mixed pair unset, see the doc page), so its 1 2 line holds our documented mixing rule
// written out: E* = [(1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2]^-1 and kt = 8 G* of the two
// materials, gamma, the damping coefficient (tsuji: after the conversion from restitution),
// xgammat and mu by geometric mean. Pair granular's own rule for a NULL kt (the geometric mean
// of the types' 8 G*) differs on purpose; the test checks that this difference is seen.
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using cfddem_test::LammpsInstance;
using gran_test::max_rel_diff;
using gran_test::PerAtom;

struct Material {
  double E, eta, nu, gamma, xgammat, mu;
};

struct Case {
  const char *name;
  const char *damping;
  Material m1, m2;
  bool explicit_12;
  Material m12;    // the explicit 1 2 line (single material), when explicit_12
};

std::ostream &operator<<(std::ostream &out, const Case &c) { return out << c.name; }

const Case kCases[] = {
    {"mixed_viscoelastic", "viscoelastic", {1e6, 1e7, 0.3, 1.0, 1.0, 0.5},
     {4e6, 2e7, 0.2, 0.5, 0.8, 0.4}, false, {}},
    {"mixed_tsuji", "tsuji", {1e6, 0.5, 0.3, 1.0, 1.0, 0.5}, {4e6, 0.8, 0.2, 0.5, 0.8, 0.4},
     false, {}},
    {"explicit_viscoelastic", "viscoelastic", {1e6, 1e7, 0.3, 1.0, 1.0, 0.5},
     {4e6, 2e7, 0.2, 0.5, 0.8, 0.4}, true, {2.5e6, 1.5e7, 0.25, 0.7, 0.9, 0.45}},
};

constexpr double kR1 = 1.0e-3, kR2 = 1.3e-3;    // m, radii of types 1 and 2
constexpr double kOverlap = 1.2e-5;             // m
// The late atoms are pushed out of contact (a quarter of a Hertz period is about 400 steps).
// Near the release their contacts slide, where the Coulomb limits of the two styles differ on
// purpose (unbonded jkr pairs: mu |F_ne|; hertz/material: mu |F_ne + F_nd|); the comparison
// stops well before.
constexpr int kSteps = 150;

double geo(double a, double b) { return std::sqrt(a * b); }

double tsuji(double cor)
{
  double c = 1.0, sum = 0.0;
  const double k[] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  for (double ki : k) sum += ki * c, c *= cor;
  return sum;
}

// The restitution coefficient whose tsuji damping is d (the polynomial falls on (0, 1]).
double tsuji_inverse(double d)
{
  double lo = 1e-6, hi = 1.0;
  for (int it = 0; it < 200; it++) {
    const double mid = 0.5 * (lo + hi);
    (tsuji(mid) > d ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string num(double v)
{
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// Words after "pair_coeff I J" for one material; kt < 0: NULL.
std::string words(const char *normal, const Material &m, const char *damping, double kt = -1.0)
{
  const bool jkr = std::string(normal) == "jkr";
  return std::string(normal) + " " + num(m.E) + " " + num(m.eta) + " " + num(m.nu) +
      (jkr ? " " + num(m.gamma) : "") + " damping " + damping + " tangential mindlin " +
      (kt > 0.0 ? num(kt) : "NULL") + " " + num(m.xgammat) + " " + num(m.mu);
}

// The mixed 1-2 pair of our rule, as one material: E_12 = 2 (1 - nu^2) E* with nu = 0.3, and
// kt given. kt_rule: 8 G* of the two materials (ours) or pair granular's geometric mean.
struct Mixed {
  Material m;
  double kt;
};

Mixed mixed(const Case &c, bool lammps_kt_rule = false)
{
  const Material &a = c.m1, &b = c.m2;
  const double nu = 0.3;
  Mixed x;
  x.m.E = 2.0 * (1.0 - nu * nu) * jkr_test::effective_modulus(a.E, a.nu, b.E, b.nu);
  x.m.nu = nu;
  x.m.eta = std::string(c.damping) == "tsuji" ? tsuji_inverse(geo(tsuji(a.eta), tsuji(b.eta)))
                                              : geo(a.eta, b.eta);
  x.m.gamma = geo(a.gamma, b.gamma);
  x.m.xgammat = geo(a.xgammat, b.xgammat);
  x.m.mu = geo(a.mu, b.mu);
  x.kt = lammps_kt_rule
      ? geo(8.0 * jkr_test::effective_shear_modulus(a.E, a.nu, a.E, a.nu),
            8.0 * jkr_test::effective_shear_modulus(b.E, b.nu, b.E, b.nu))
      : 8.0 * jkr_test::effective_shear_modulus(a.E, a.nu, b.E, b.nu);
  return x;
}

// Atom, type, radius, position. Bonded cluster: 1-2, 2-3, 1-4 (type pair 1-2), 1-6 (1-1),
// 4-5 (2-2). Late atoms, apart at the bonding, then moved into contact: 7 with 3 (1-2), 8 with
// 5 (2-2), 9 with 6 (1-1).
struct Atom {
  int type;
  double r, x, y;
};

std::vector<Atom> atoms()
{
  const double d = kOverlap;
  const double x2 = kR1 + kR2 - d, x3 = x2 + kR2 + kR1 - d, y4 = kR1 + kR2 - d;
  const double y5 = y4 + 2 * kR2 - d, x6 = -(2 * kR1 - d);
  return {{1, kR1, 0, 0},
          {2, kR2, x2, 0},
          {1, kR1, x3, 0},
          {2, kR2, 0, y4},
          {2, kR2, 0, y5},
          {1, kR1, x6, 0},
          {2, kR2, x3 + kR1 + kR2 - 0.8 * d, 0},
          {2, kR2, 0, y5 + 2 * kR2 - 0.9 * d},
          {1, kR1, x6 - 2 * kR1 + 1.1 * d, 0}};
}

// late: where the late atoms are (apart: 5 mm further out, or in contact); ntypes and the types
// of the late atoms (reference: 3 and 4)
std::string setup(int ntypes, bool late_own_types, bool late_apart)
{
  std::ostringstream s;
  s << std::setprecision(17)
    << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton on\n"
    << "comm_modify vel yes\nregion box block -0.02 0.02 -0.02 0.02 -0.01 0.01 units box\n"
    << "create_box " << ntypes << " box\n";
  const auto list = atoms();
  for (size_t k = 0; k < list.size(); k++) {
    const Atom &a = list[k];
    const bool late = k >= 6;
    int type = a.type;
    if (late && late_own_types) type = a.type == 2 ? 3 : 4;
    const double shift = late && late_apart ? 5e-3 : 0.0;
    const double x = a.x + (a.x > 0 ? shift : a.x < 0 ? -shift : 0.0);
    const double y = a.y + (a.y > 0 ? shift : 0.0);
    s << "create_atoms " << type << " single " << x << ' ' << y << " 0 units box\n"
      << "set atom " << k + 1 << " diameter " << 2 * a.r << "\n";
  }
  s << "set group all density 2650\n"
    // small velocities and spins, from the atom ID
    << "variable h atom sin(id*12.9898+1.0)*43758.5453\nvariable u atom 2*(v_h-floor(v_h))-1\n"
    << "variable vx atom 1e-3*v_u\nvariable vy atom -7e-4*v_u\nvariable vz atom 5e-4*v_u*v_u\n"
    << "variable wx atom 0.8*v_u\nvariable wy atom -v_u\nvariable wz atom 0.6*v_u*v_u\n"
    << "neighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\ntimestep 1e-6\n"
    << "fix integrate all nve/sphere\n";
  return s.str();
}

std::string velocities()
{
  return "velocity all set v_vx v_vy v_vz\nset group all omega v_wx v_wy v_wz\n";
}

struct Snapshot {
  PerAtom f, t, x;
};

Snapshot snap(LammpsInstance &lmp) { return {lmp.per_atom("f"), lmp.per_atom("torque"), lmp.per_atom("x")}; }

// Ours: two types, bond the cluster, then move the late atoms into contact.
std::pair<Snapshot, Snapshot> ours(const Case &c, double *intact, double *broken)
{
  LammpsInstance lmp;
  lmp.commands(setup(2, false, true));
  std::string lines = "pair_style gran/jkr/bond\npair_coeff 1 1 " + words("jkr", c.m1, c.damping) +
      "\npair_coeff 2 2 " + words("jkr", c.m2, c.damping) + "\n";
  if (c.explicit_12) lines += "pair_coeff 1 2 " + words("jkr", c.m12, c.damping) + "\n";
  lmp.commands(lines);
  lmp.commands("pair_modify bond/form yes\ncompute bonds all gran/bonds\n"
               "thermo_style custom step c_bonds[1] c_bonds[2]\nrun 0 post no\n");
  EXPECT_EQ(lmp.equal("c_bonds[1]"), 5.0) << "the cluster's five contacts bond";
  // the late atoms into contact (their bonded neighbours do not move)
  const auto list = atoms();
  std::ostringstream s;
  s << std::setprecision(17);
  for (size_t k = 6; k < list.size(); k++)
    s << "set atom " << k + 1 << " x " << list[k].x << " y " << list[k].y << "\n";
  lmp.commands(s.str() + velocities() + "run 0 post no\n");
  const Snapshot start = snap(lmp);
  lmp.command("run " + std::to_string(kSteps) + " post no");
  *intact = lmp.equal("c_bonds[1]");
  *broken = lmp.equal("c_bonds[2]");
  return {start, snap(lmp)};
}

// Pair granular: jkr for the bonded type pairs, hertz/material for every pair with a late atom.
std::pair<Snapshot, Snapshot> reference(const Case &c, bool lammps_kt_rule = false)
{
  LammpsInstance lmp;
  lmp.commands(setup(4, true, false) + velocities());
  const Mixed x = mixed(c, lammps_kt_rule);
  const Material &m12 = c.explicit_12 ? c.m12 : x.m;
  const double kt12 = c.explicit_12 ? -1.0 : x.kt;
  lmp.commands("pair_style granular\n"
               "pair_coeff * * " + words("hertz/material", c.m1, c.damping) + "\n"
               "pair_coeff 1 1 " + words("jkr", c.m1, c.damping) + "\n"
               "pair_coeff 2 2 " + words("jkr", c.m2, c.damping) + "\n"
               "pair_coeff 1 2 " + words("jkr", m12, c.damping, kt12) + "\n"
               // late atom 7 (type 3, material 2) on atom 3 (type 1), 8 (type 3) on 5 (type 2),
               // 9 (type 4, material 1) on 6 (type 1)
               "pair_coeff 1 3 " + words("hertz/material", m12, c.damping, kt12) + "\n"
               "pair_coeff 2 3 " + words("hertz/material", c.m2, c.damping) + "\n"
               "pair_coeff 1 4 " + words("hertz/material", c.m1, c.damping) + "\n"
               "run 0 post no\n");
  const Snapshot start = snap(lmp);
  lmp.command("run " + std::to_string(kSteps) + " post no");
  return {start, snap(lmp)};
}

void expect_same(const Snapshot &a, const Snapshot &b, const std::string &when)
{
  const double df = max_rel_diff(a.f, b.f), dt = max_rel_diff(a.t, b.t);
  std::cout << when << ": max relative difference force " << df << " torque " << dt << "\n";
  EXPECT_LT(df, 1e-10) << when;
  EXPECT_LT(dt, 1e-10) << when;
  EXPECT_LT(max_rel_diff(a.x, b.x), 1e-14) << when;
}

class PairGranJkrBondMixedMaterials : public ::testing::TestWithParam<Case> {};

TEST_P(PairGranJkrBondMixedMaterials, BondedAndUnbondedContactsMatchPairGranular)
{
  const Case &c = GetParam();
  double intact = 0.0, broken = 0.0;
  const auto mine = ours(c, &intact, &broken);
  EXPECT_EQ(intact, 5.0) << "every bond holds (pair granular is the reference only then)";
  EXPECT_EQ(broken, 0.0);
  // the late atoms touch: their forces are not zero
  for (int id = 7; id <= 9; id++)
    EXPECT_GT(std::fabs(mine.first.f.at(id)[0]) + std::fabs(mine.first.f.at(id)[1]), 1e-5) << id;
  const auto ref = reference(c);
  expect_same(mine.first, ref.first, std::string(c.name) + " setup");
  expect_same(mine.second, ref.second, std::string(c.name) + " after the run");
  for (int id = 7; id <= 9; id++)
    EXPECT_GT(std::fabs(mine.second.f.at(id)[0]) + std::fabs(mine.second.f.at(id)[1]), 1e-5)
        << "atom " << id << " still touches at the end";
  if (!c.explicit_12) {
    // pair granular's own rule for a NULL kt (geometric mean of 8 G*) gives other torques
    const auto lammps_rule = reference(c, true);
    const double dt = max_rel_diff(mine.second.t, lammps_rule.second.t);
    std::cout << c.name << ": torques with pair granular's kt mixing differ by " << dt << "\n";
    EXPECT_GT(dt, 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, PairGranJkrBondMixedMaterials, ::testing::ValuesIn(kCases),
                         [](const auto &info) { return std::string(info.param.name); });

}    // namespace
