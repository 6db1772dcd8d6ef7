// Error paths of pair gran/jkr/bond: each bad keyword or value stops lmp_cfddem with a
// message naming it and the accepted values (never "Illegal ..."); plus the Rayleigh time
// step warning, printed once.
#include "helpers/gran_pair_helpers.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

std::string base(const std::string &pair_lines, const std::string &after = "",
                 const std::string &dt = "1e-6", const std::string &skin = "2e-4")
{
  return "units si\natom_style sphere\nboundary f f f\ncomm_modify vel yes\n"
         "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box\ncreate_box 2 box\n"
         "create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.00199 0 0 units box\n"
         "set group all diameter 2e-3\nset group all density 2650\n"
         "neighbor " + skin + " bin\ntimestep " + dt + "\n" + pair_lines + after + "run 2\n";
}

const std::string kGood = "jkr 1e6 0 0.3 1.0 tangential mindlin NULL 0.0 0.5";

struct Case {
  std::string input;
  std::string message;
};

TEST(PairGranJkrBondErrors, BadInputsNameTheProblem)
{
  const std::vector<Case> cases = {
      // Two atoms at one point: no contact normal (the forces were NaN, silently).
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + "\n", "set atom 2 x 0.0\n"),
       "atoms 1 and 2 are at the same position (0 0 0): no contact normal"},
      {base("pair_style gran/jkr/bond\npair_coeff * * hooke 1 2 tangential mindlin NULL 0 0.5\n"),
       "normal model 'hooke' is not supported (use jkr"},
      {base("pair_style gran/jkr/bond\npair_coeff * * dmt 1e6 0 0.3 1 tangential mindlin NULL 0 0.5\n"),
       "normal model 'dmt' is not supported"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " damping foo\n"),
       "unknown damping model 'foo' (use velocity, mass_velocity, viscoelastic or tsuji)"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 0 0.3 1.0 tangential linear_history 1 0 0.5\n"),
       "tangential model 'linear_history' is not supported (use tangential mindlin"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " rolling spin 1 2 3\n"),
       "unknown rolling model 'spin' (use none or sds"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " twisting sds 1 2 3\n"),
       "twisting model 'sds' is not supported (use none or marshall)"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " bogus 3\n"),
       "unknown keyword 'bogus' (accepted: jkr E eta_n0 nu gamma"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 0 0.3\n"),
       "'jkr' needs 4 values (E eta_n0 nu gamma)"},
      // a missing value: the sub-model and the values it expects, not LAMMPS's bare
      // "Expected floating point parameter"
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 1e7 0.3 tangential mindlin NULL 1.0 0.5\n"),
       "'jkr' expects 4 values (E eta_n0 nu gamma): gamma is 'tangential', not a number (a value missing?)"},
      {base("pair_style gran/jkr/bond\npair_coeff * * hertz/material 1e6 0.3 tangential mindlin NULL 1.0 0.5\n"),
       "'hertz/material' expects 3 values (E eta_n0 nu): nu is 'tangential', not a number"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 0 0.3 1.0 tangential mindlin NULL 0.5 rolling sds 1 2 3\n"),
       "'tangential mindlin' expects 3 values (kt|NULL xgammat mu): mu is 'rolling', not a number"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " rolling sds 1 0.1 twisting marshall\n"),
       "'rolling sds' expects 3 values (kR gammaR muR): muR is 'twisting', not a number"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 0 0.3 1x0 tangential mindlin NULL 0 0.5\n"),
       "gamma is '1x0', not a number"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " cutoff big\n"),
       "'cutoff' expects 1 value (VALUE): VALUE is 'big', not a number"},
      // bond/form by the cfddem command (the route that also works under pair_style hybrid)
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + "\ncfddem bond/form maybe\n"),
       "cfddem bond/form: expected one value, yes or no (got 1 value(s), first 'maybe')"},
      {base("pair_style granular\npair_coeff * * " + kGood + "\ncfddem bond/form yes\n"),
       "cfddem bond/form: needs pair_style gran/jkr/bond, alone or once as a sub-style of "
       "pair_style hybrid (current pair style: granular)"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr -1e6 0 0.3 1.0 tangential mindlin NULL 0 0.5\n"),
       "Young's modulus E (Pa) must be > 0"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 0 0.7 1.0 tangential mindlin NULL 0 0.5\n"),
       "Poisson ratio nu must be in (-1, 0.5)"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 0 0.3 1.0\n"),
       "a tangential model is required"},
      {base("pair_style gran/jkr/bond\npair_coeff * * tangential mindlin NULL 0 0.5\n"),
       "a normal model is required"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + " limit_damping\n"),
       "limit_damping is not supported"},
      {base("pair_style gran/jkr/bond\npair_coeff * * jkr 1e6 1.5 0.3 1.0 damping tsuji tangential mindlin NULL 0 0.5\n"),
       "coefficient of restitution and must be in (0, 1]"},
      {base("pair_style gran/jkr/bond 1 2\n"), "expected at most one argument"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + "\npair_modify bond/form maybe\n"),
       "pair_modify bond/form: expected yes or no, got 'maybe'"},
      {base("pair_style gran/jkr/bond\npair_coeff 1 1 " + kGood + "\npair_coeff 2 2 " + kGood +
            " damping velocity\n"),
       "types 1 and 2 use different sub-models and cannot be mixed"},
      {base("pair_style gran/jkr/bond\npair_coeff * * " + kGood + "\n", "", "1e-6", "1e-6"),
       "must exceed the JKR pull-off distance"},
  };
  for (const auto &c : cases) {
    const auto p = cfddem_test::run_lmp(c.input, {}, 1, 120, cfddem_test::Workdir::remove);
    EXPECT_EQ(p.exit_code, 1) << c.message << "\n" << p.output();
    EXPECT_NE(p.output().find(c.message), std::string::npos) << "expected: " << c.message << "\n" << p.output();
    EXPECT_EQ(p.output().find("Illegal"), std::string::npos) << p.output();
  }
}

TEST(PairGranJkrBondErrors, RayleighWarningOnceAboveThreshold)
{
  // dt_R of 2 mm, 2650 kg/m^3, E = 1 MPa, nu = 0.3 spheres is about 2.9e-4 s
  const std::string pair = "pair_style gran/jkr/bond\npair_coeff * * " + kGood + "\n";
  const auto warned = cfddem_test::run_lmp(base(pair, "run 1\n", "1e-4"), {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_EQ(warned.exit_code, 0) << warned.output();
  const std::string text = "exceeds 0.3 of the Rayleigh time step";
  const auto first = warned.output().find(text);
  EXPECT_NE(first, std::string::npos) << warned.output();
  EXPECT_EQ(warned.output().find(text, first + 1), std::string::npos) << "printed more than once";
  const std::string accuracy = "exceeds 0.2 of the Rayleigh time step";
  EXPECT_EQ(warned.output().find(accuracy), std::string::npos) << "one warning: " << warned.output();
  // 6.5e-5 s (0.22 of it): stable, but the accuracy warning, once
  const auto coarse = cfddem_test::run_lmp(base(pair, "run 1\n", "6.5e-5"), {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_EQ(coarse.exit_code, 0) << coarse.output();
  EXPECT_EQ(coarse.output().find(text), std::string::npos) << coarse.output();
  const auto at = coarse.output().find(accuracy);
  EXPECT_NE(at, std::string::npos) << coarse.output();
  EXPECT_EQ(coarse.output().find(accuracy, at + 1), std::string::npos) << "printed more than once";
  // 5e-5 s (0.17 of it, the recommended step): neither
  const auto quiet = cfddem_test::run_lmp(base(pair, "", "5e-5"), {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_EQ(quiet.exit_code, 0) << quiet.output();
  EXPECT_EQ(quiet.output().find(text), std::string::npos) << quiet.output();
  EXPECT_EQ(quiet.output().find(accuracy), std::string::npos) << quiet.output();
}

// A cutoff below the contact distance leaves contacts without ghost atoms: warned once.
TEST(PairGranJkrBondErrors, ShortCutoffWarnsOnce)
{
  const std::string text = "is below their contact distance";
  const auto warned = cfddem_test::run_lmp(base("pair_style gran/jkr/bond 0.001\npair_coeff * * " + kGood + "\n", "run 1\n"), {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_EQ(warned.exit_code, 0) << warned.output();
  const auto first = warned.output().find(text);
  EXPECT_NE(first, std::string::npos) << warned.output();
  EXPECT_EQ(warned.output().find(text, first + 1), std::string::npos) << "printed more than once";
  const auto quiet = cfddem_test::run_lmp(base("pair_style gran/jkr/bond 0.003\npair_coeff * * " + kGood + "\n"), {}, 1, 120, cfddem_test::Workdir::remove);
  EXPECT_EQ(quiet.exit_code, 0) << quiet.output();
  EXPECT_EQ(quiet.output().find(text), std::string::npos) << quiet.output();
}

}    // namespace
