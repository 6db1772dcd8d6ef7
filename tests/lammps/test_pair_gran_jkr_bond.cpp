// pair gran/jkr/bond on two (or three) particles against closed forms written in the test
// (helpers/jkr_closed_forms.h, not the style's kernel): the JKR force-overlap relation
// across compression and tension, breakage exactly at the JKR pull-off distance with the
// pull-off force just before, Hertz without cohesion after breakage and for pairs that were
// never bonded. The kernel functions of gran_jkr_bond_kernels.h and the batch loops of
// gran_jkr_bond_batch.h (here in the build of the test: SSE2, which the pair style uses on CPUs
// without AVX2) are checked against the same closed forms.
#include "gran_jkr_bond_batch.h"
#include "gran_jkr_bond_kernels.h"
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <iomanip>

namespace {

constexpr double kRadius = 1e-3;     // m
constexpr double kE = 1e6;           // Pa
constexpr double kNu = 0.3;
constexpr double kGamma = 1.0;       // J/m^2
const double kReff = 0.5 * kRadius;
const double kEeff = kE / (2.0 * (1.0 - kNu * kNu));    // E* of one material

double pulloff() { return jkr_test::pulloff_distance(kReff, kEeff, kGamma); }
double pulloff_force() { return jkr_test::pulloff_force(kReff, kGamma); }
double jkr_force(double delta) { return jkr_test::force_of_overlap(delta, kReff, kEeff, kGamma); }
double hertz_of(double delta) { return jkr_test::hertz_force(delta, kReff, kEeff); }

std::string two_particles(double separation, const std::string &extra = "")
{
  std::ostringstream s;
  s << std::setprecision(17)
    << "units si\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n"
    << "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 1 box\n"
    << "create_atoms 1 single 0 0 0 units box\n"
    << "create_atoms 1 single " << separation << " 0 0 units box\n"
    << "create_atoms 1 single 0.008 0 0 units box\n"
    << "set group all diameter " << 2 * kRadius << "\nset group all density 2650\n"
    << "pair_style gran/jkr/bond\n"
    << "pair_coeff * * jkr " << kE << " 0.0 " << kNu << " " << kGamma
    << " tangential mindlin NULL 0.0 0.5\n"
    << "neighbor 2e-4 bin\ntimestep 1e-6\ncompute bonds all gran/bonds\n"
    << "thermo_style custom step c_bonds[1] c_bonds[2]\n" << extra;
  return s.str();
}

struct TwoBody {
  cfddem_test::LammpsInstance lmp;
  explicit TwoBody(double separation) { lmp.commands(two_particles(separation)); }
  void place(int id, double x)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "set atom " << id << " x " << x;
    lmp.command(s.str());
  }
  // Normal force on atom 1 from atom 2 along +x, repulsive positive (N).
  double normal_force()
  {
    lmp.command("run 0");
    return -lmp.per_atom("f").at(1)[0];
  }
  double intact() { return lmp.equal("c_bonds[1]"); }
  double broken() { return lmp.equal("c_bonds[2]"); }
};

TEST(JkrClosedForms, PulloffPointIsTheForceMinimum)
{
  // the test's own forms agree with each other: at a_c the force is -3 pi gamma R and the
  // overlap -delta_po, and a_c is where dF/da = 0
  const double a_c = jkr_test::pulloff_radius(kReff, kEeff, kGamma);
  EXPECT_NEAR(jkr_test::force_of_radius(a_c, kReff, kEeff, kGamma), -pulloff_force(), 1e-12 * pulloff_force());
  EXPECT_NEAR(jkr_test::overlap_of_radius(a_c, kReff, kEeff, kGamma), -pulloff(), 1e-12 * pulloff());
  const double h = 1e-6 * a_c;
  const double slope = (jkr_test::force_of_radius(a_c + h, kReff, kEeff, kGamma) -
                        jkr_test::force_of_radius(a_c - h, kReff, kEeff, kGamma)) / (2 * h);
  EXPECT_LT(std::fabs(slope) * a_c, 1e-6 * pulloff_force());
  // the paper's material: 2 mm spheres, E = 1 MPa, nu = 0.3, gamma = 1 J/m^2 -> 14.5 um
  EXPECT_NEAR(pulloff(), 1.453e-5, 0.001e-5);
}

TEST(JkrKernels, MatchTheClosedForms)
{
  using namespace cfddem::gran;
  EXPECT_NEAR(effective_modulus(kE, kNu, kE, kNu), kEeff, 1e-12 * kEeff);
  EXPECT_NEAR(effective_modulus(1e6, 0.3, 4e6, 0.2), jkr_test::effective_modulus(1e6, 0.3, 4e6, 0.2), 1e-9);
  EXPECT_NEAR(effective_shear_modulus(1e6, 0.3, 4e6, 0.2),
              jkr_test::effective_shear_modulus(1e6, 0.3, 4e6, 0.2), 1e-9);
  EXPECT_NEAR(jkr_pulloff_distance(kReff, kEeff, kGamma), pulloff(), 1e-13 * pulloff());
  EXPECT_NEAR(jkr_pulloff_force(kReff, kGamma), pulloff_force(), 1e-13 * pulloff_force());
  for (double ratio : {-0.9999, -0.9, -0.5, 0.0, 0.3, 1.0, 5.0, 50.0, 500.0}) {
    const double delta = ratio * pulloff();
    const double a = jkr_contact_radius(delta, kReff, kEeff, kGamma);
    const double a_ref = jkr_test::contact_radius(delta, kReff, kEeff, kGamma);
    EXPECT_NEAR(a, a_ref, 1e-11 * a_ref) << ratio;
    EXPECT_NEAR(jkr_overlap(a_ref, kReff, kEeff, kGamma), delta, 1e-12 * kReff) << ratio;
    const double f_ref = jkr_test::force_of_radius(a_ref, kReff, kEeff, kGamma);
    EXPECT_NEAR(jkr_normal_force(a_ref, kReff, kEeff, kGamma), f_ref, 1e-12 * std::fabs(f_ref) + 1e-15) << ratio;
  }
}

TEST(JkrKernels, WarmStartedNewtonGivesTheClosedFormRoot)
{
  using namespace cfddem::gran;
  const double kr = std::sqrt(kPi * kGamma / kEeff) * kReff;
  for (double ratio : {-0.999, -0.5, 0.0, 1.0, 20.0}) {
    const double rd = ratio * pulloff() * kReff;
    const double exact = std::sqrt(jkr_test::contact_radius(ratio * pulloff(), kReff, kEeff, kGamma));
    for (double offset : {1e-6, -1e-4, 1e-2}) {
      const double x = jkr_sqrt_contact_radius_newton(rd, kr, exact * (1.0 + offset));
      EXPECT_NEAR(x, exact, 1e-12 * exact) << ratio << " " << offset;
    }
  }
  // a start on the unstable branch (below the minimum of the overlap) is refused
  EXPECT_EQ(jkr_sqrt_contact_radius_newton(0.0, kr, 0.3 * std::cbrt(0.5 * kr)), 0.0);
}

// Pairs along x at rest: the batch gives the JKR force (bonded, warm-started or not settled),
// the Hertz force (unbonded), and a sliding contact held at mu F_crit with its history reset.
TEST(JkrKernels, BatchLoopsMatchTheClosedForms)
{
  using namespace cfddem::gran;
  const double mu = 0.5;
  PairLaws laws;
  laws.normal.e_eff = kEeff;
  laws.normal.e43 = 4.0 / 3.0 * kEeff;
  laws.normal.kr_unit = std::sqrt(kPi * kGamma / kEeff);
  laws.normal.kr4_e = 4.0 * std::sqrt(kPi * kGamma / kEeff) * kEeff;
  laws.normal.shift_unit = 6.0 * kPi * kGamma;
  laws.tangential = {8.0 * kEeff, 1.0, mu};
  const BatchCoeffs c{laws, 1e-5, 1e-10};
  const double ratios[] = {-0.9, -0.3, 0.0, 0.5, 2.0, 10.0, 40.0, 3.0, 1.0};
  const int n = 9;
  Batch b{};
  // the pair history, as the contact list holds it
  double bonded[n], guess[n], touch[n], h1[n] = {}, h2[n] = {}, h3[n] = {};
  // R* and m* of each pair, as the contact list holds them
  double reff[n], meff[n];
  for (int k = 0; k < n; k++) {
    const double delta = ratios[k] * pulloff();
    const double r = 2.0 * kRadius - delta;
    b.dx[k] = r;
    b.rsq[k] = r * r;
    b.radi[k] = b.radj[k] = kRadius;
    reff[k] = kRadius * kRadius / (2.0 * kRadius);
    meff[k] = 0.5;
    b.active[k] = 1.0;
    bonded[k] = k < 7 ? 1.0 : 0.0;
    touch[k] = 1.0;
    // warm start 1e-4 off for most, none for pair 1 (left to the caller)
    const double exact = std::sqrt(jkr_test::contact_radius(delta, kReff, kEeff, kGamma));
    guess[k] = k == 1 ? 0.0 : exact * (1.0 + 1e-4);
  }
  h2[6] = 1.0;    // far beyond the Coulomb limit: slides
  batch_contact_radius(b, bonded, guess, reff, n, c);
  EXPECT_EQ(b.unsettled[1], 1.0);
  b.xs[1] = std::sqrt(jkr_test::contact_radius(ratios[1] * pulloff(), kReff, kEeff, kGamma));
  batch_forces<2, true>(b, h1, h2, h3, bonded, guess, touch, meff, n, c);
  for (int k = 0; k < n; k++) {
    const double delta = ratios[k] * pulloff();
    const double f_ref = k < 7 ? jkr_force(delta) : hertz_of(delta);
    if (k != 1) EXPECT_EQ(b.unsettled[k], 0.0) << k;
    EXPECT_NEAR(b.fx[k], f_ref, 1e-12 * std::fabs(f_ref) + 1e-15) << k;
    EXPECT_NEAR(b.reff[k], kReff, 1e-15) << k;
  }
  // sliding: |F_t| = mu |F_ne + 2 F_pulloff| and k_t xi = -F_t (no tangential velocity)
  const double fcrit = mu * std::fabs(jkr_force(ratios[6] * pulloff()) + 2.0 * pulloff_force());
  EXPECT_NEAR(std::fabs(b.fy[6]), fcrit, 1e-12 * fcrit);
  const double kt = c.laws.tangential.kt * b.xs[6] * b.xs[6];
  EXPECT_NEAR(h2[6], -b.fy[6] / kt, 1e-12 * std::fabs(h2[6]));
  EXPECT_EQ(guess[1], b.xs[1]);    // the roots are the next step's guesses
  EXPECT_NEAR(b.tj3[6], b.ti3[6], 1e-15 * std::fabs(b.ti3[6]));
}

TEST(PairGranJkrBond, BondedNormalForceIsJkrInCompressionAndTension)
{
  TwoBody sys(2 * kRadius - 0.2 * pulloff());
  // bond/form mixed with a generic pair_modify keyword, which goes on to LAMMPS
  sys.lmp.command("pair_modify shift no bond/form yes");
  sys.normal_force();
  ASSERT_EQ(sys.intact(), 1.0);
  for (double ratio : {5.0, 2.0, 1.0, 0.2, 0.0, -0.3, -0.7, -0.95, -0.999}) {
    const double delta = ratio * pulloff();
    sys.place(2, 2 * kRadius - delta);
    const double expected = jkr_force(delta);
    EXPECT_NEAR(sys.normal_force(), expected, 1e-9 * std::fabs(expected) + 1e-14) << ratio;
    EXPECT_EQ(sys.intact(), 1.0) << ratio;
  }
  EXPECT_EQ(sys.broken(), 0.0);
}

TEST(PairGranJkrBond, BreaksAtPulloffDistanceThenHertzWithoutCohesion)
{
  TwoBody sys(2 * kRadius - 0.5 * pulloff());
  sys.lmp.command("pair_modify bond/form yes");
  sys.normal_force();
  // just inside the pull-off separation: bonded, force at the pull-off force
  sys.place(2, 2 * kRadius + pulloff() * (1.0 - 1e-6));
  EXPECT_NEAR(sys.normal_force(), -pulloff_force(), 1e-4 * pulloff_force());
  EXPECT_EQ(sys.intact(), 1.0);
  EXPECT_EQ(sys.broken(), 0.0);
  // just beyond: broken for good
  sys.place(2, 2 * kRadius + pulloff() * (1.0 + 1e-6));
  EXPECT_EQ(sys.normal_force(), 0.0);
  EXPECT_EQ(sys.intact(), 0.0);
  EXPECT_EQ(sys.broken(), 1.0);
  // back to a shallow overlap and in tension again: Hertz, no cohesion
  const double delta = 0.3 * pulloff();
  sys.place(2, 2 * kRadius - delta);
  const double hertz = hertz_of(delta);
  EXPECT_NEAR(sys.normal_force(), hertz, 1e-12 * hertz);
  sys.place(2, 2 * kRadius + 0.5 * pulloff());
  EXPECT_EQ(sys.normal_force(), 0.0);
  // a new bond/form while the broken pair touches again does not re-bond it
  sys.place(2, 2 * kRadius - delta);
  sys.lmp.command("pair_modify bond/form yes");
  EXPECT_NEAR(sys.normal_force(), hertz, 1e-12 * hertz);
  EXPECT_EQ(sys.intact(), 0.0);
  EXPECT_EQ(sys.broken(), 1.0);
}

TEST(PairGranJkrBond, BreakageSurvivesSeparationBeyondNeighborRange)
{
  TwoBody sys(2 * kRadius - 0.5 * pulloff());
  sys.lmp.command("pair_modify bond/form yes");
  sys.normal_force();
  sys.place(2, 2 * kRadius + 2.0 * pulloff());
  sys.normal_force();
  ASSERT_EQ(sys.broken(), 1.0);
  sys.place(2, 0.004);    // far outside the neighbor list: the pair history is gone
  sys.normal_force();
  const double delta = 0.3 * pulloff();
  sys.place(2, 2 * kRadius - delta);
  sys.lmp.command("pair_modify bond/form yes");
  const double hertz = hertz_of(delta);
  EXPECT_NEAR(sys.normal_force(), hertz, 1e-12 * hertz);
  EXPECT_EQ(sys.intact(), 0.0);
}

TEST(PairGranJkrBond, NeverBondedPairIsHertzWithoutCohesion)
{
  const double delta = 0.4 * pulloff();
  TwoBody sys(2 * kRadius - delta);
  const double hertz = hertz_of(delta);
  EXPECT_NEAR(sys.normal_force(), hertz, 1e-12 * hertz);
  sys.place(2, 2 * kRadius + 0.2 * pulloff());
  EXPECT_EQ(sys.normal_force(), 0.0);
  // bond/form while apart bonds nothing; the later contact stays Hertz
  sys.lmp.command("pair_modify bond/form yes");
  sys.normal_force();
  sys.place(2, 2 * kRadius - delta);
  EXPECT_NEAR(sys.normal_force(), hertz, 1e-12 * hertz);
  sys.place(2, 2 * kRadius + 0.2 * pulloff());
  EXPECT_EQ(sys.normal_force(), 0.0);
  EXPECT_EQ(sys.intact(), 0.0);
  EXPECT_EQ(sys.broken(), 0.0);
}

TEST(PairGranJkrBond, ContactsMadeAfterBondFormDoNotBond)
{
  TwoBody sys(2 * kRadius - 0.3 * pulloff());
  sys.lmp.command("pair_modify bond/form yes");
  sys.normal_force();
  ASSERT_EQ(sys.intact(), 1.0);
  // atom 3 comes into contact with atom 2 later
  const double x2 = 2 * kRadius - 0.3 * pulloff();
  const double delta = 0.3 * pulloff();
  sys.place(3, x2 + 2 * kRadius - delta);
  sys.lmp.command("run 0");
  const double hertz = hertz_of(delta);
  EXPECT_NEAR(sys.lmp.per_atom("f").at(3)[0], hertz, 1e-12 * hertz);
  EXPECT_EQ(sys.intact(), 1.0);
  sys.place(3, x2 + 2 * kRadius + 0.2 * pulloff());
  sys.lmp.command("run 0");
  EXPECT_EQ(sys.lmp.per_atom("f").at(3)[0], 0.0);
}

}    // namespace
