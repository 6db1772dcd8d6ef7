// The declared keywords of fix cfd/coupling (fix_cfd_coupling_options.h), without LAMMPS: the
// doc page's table is the one the declaration generates, and the parser's answers to a
// misspelt name, a wrong count of words and values out of range.
//
// CFDDEM_UPDATE_DOC=1 rewrites the table of lammps-package/doc/fix_cfd_coupling.md from the
// declaration instead of comparing (then review the diff):
//   CFDDEM_UPDATE_DOC=1 build/tests/lammps_test_fix_cfd_coupling_options --gtest_filter='*DocPage*'
#include "fix_cfd_coupling_options.h"

#include "cfddem/coupler.h"
#include "cfddem/drag.h"
#include "cfddem/pressure_solver.h"
#include "cfddem/rheology.h"
#include "cfddem/void_fraction.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using namespace LAMMPS_NS::CfdCouplingOptions;

namespace {

const char *kDocPage = CFDDEM_TEST_DATA_DIR "/../lammps-package/doc/fix_cfd_coupling.md";
const char *kBegin = "<!-- keyword table: generated from fix_cfd_coupling_options.cpp, do not edit -->\n";
const char *kEnd = "<!-- end of the generated keyword table -->\n";

const Box kBox{{0, 0, 0}, {0.02, 0.01, 0.01}};

std::vector<std::string> split(const std::string &line)
{
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

Settings parse_line(const std::string &line) { return parse(split(line), kBox); }

// The OptionError of a line that must fail: its keyword and message.
std::pair<std::string, std::string> failure(const std::string &line)
{
  try {
    parse_line(line);
  } catch (const OptionError &e) {
    return {e.keyword(), e.what()};
  }
  ADD_FAILURE() << "no error for: " << line;
  return {};
}

const std::string kGood = "every 10 grid 4 2 2 outlet xlo ";

}    // namespace

TEST(FixCfdCouplingOptionsDocPage, TableIsTheGeneratedOne)
{
  std::ifstream in(kDocPage);
  ASSERT_TRUE(in) << kDocPage;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string page = buffer.str();
  const size_t begin = page.find(kBegin), end = page.find(kEnd);
  ASSERT_NE(begin, std::string::npos) << "marker missing in " << kDocPage << ": " << kBegin;
  ASSERT_NE(end, std::string::npos) << "marker missing in " << kDocPage << ": " << kEnd;
  const size_t from = begin + std::string(kBegin).size();
  const std::string table = page.substr(from, end - from);
  const std::string generated = markdown_table();
  if (std::getenv("CFDDEM_UPDATE_DOC")) {
    std::ofstream(kDocPage) << page.substr(0, from) << generated << page.substr(end);
    GTEST_SKIP() << "rewrote the table of " << kDocPage;
  }
  EXPECT_EQ(table, generated) << "the doc page's keyword table differs from the declaration; regenerate it with "
                                 "CFDDEM_UPDATE_DOC=1 (see the top of this test)";
}

// Every keyword and every model of the coupler's registries has its row.
TEST(FixCfdCouplingOptionsDocPage, TableHasARowPerKeywordAndModel)
{
  const std::string table = markdown_table();
  for (const auto &k : keyword_names()) EXPECT_NE(table.find("| `" + k + "` |"), std::string::npos) << k;
  for (const auto &m : cfddem::drag_models()) EXPECT_NE(table.find("| | `" + m.name), std::string::npos) << m.name;
  for (const auto &m : cfddem::rheology_models()) EXPECT_NE(table.find("| | `" + m.synopsis()), std::string::npos) << m.name;
  for (const auto &m : cfddem::void_fraction_models()) EXPECT_NE(table.find("| | `" + m.name), std::string::npos) << m.name;
  for (const auto &m : cfddem::pressure_solver_models())
    EXPECT_NE(table.find("| | `" + m.synopsis()), std::string::npos) << m.name;
  // The traits are stated with the model.
  EXPECT_NE(table.find("nonlinear in the slip, Newtonian fluids only"), std::string::npos) << table;
  EXPECT_NE(table.find("needs shear rates"), std::string::npos) << table;
}

TEST(FixCfdCouplingOptionsParse, DefaultsAreTheCouplersAndValuesLandWhereTheyBelong)
{
  const Settings d = parse_line(kGood);
  const cfddem::CouplerConfig c;
  EXPECT_EQ(d.every, 10);
  EXPECT_EQ(d.cells, (std::array<int, 3>{4, 2, 2}));
  EXPECT_EQ(d.config.density, c.density);
  EXPECT_EQ(d.config.drag, c.drag);
  EXPECT_EQ(d.config.rheology.name, c.rheology.name);
  EXPECT_EQ(d.config.solver_options.tol, c.solver_options.tol);
  EXPECT_EQ(d.config.picard_passes, c.picard_passes);
  EXPECT_EQ(d.config.bc[0].type, cfddem::BoundaryCondition::Outlet);

  const Settings s = parse_line(
      kGood + "rheology guar gmax 100 gmin 0.5 drag powerlaw/bk forces gradp drag buoyancy drag difelice inlet xhi velocity v_U "
              "patch y 0.002 0.008 wall ylo noslip voidfraction divided smooth 0.003 solver mg maxiter 50 tol 1e-6 "
              "momentum maxiter 7 picard tol 0 maxiter 3 vtk 20 out hele-shaw no gap 0.5 alpha_min 0.3 "
              "continuity lagged frozen yes gravity 0 -9.81 0");
  EXPECT_EQ(s.config.rheology.name, "guar");
  EXPECT_EQ(s.config.rheology.gamma_min, 0.5);
  EXPECT_EQ(s.config.rheology.gamma_max, 100);
  // "drag" in the forces list, then the drag keyword (drag followed by a model name).
  EXPECT_TRUE(s.config.force_drag && s.config.force_gradp && s.config.force_buoyancy && !s.config.force_viscous);
  EXPECT_EQ(s.config.drag, "difelice");
  EXPECT_EQ(s.inlet_variable[1], "U");
  EXPECT_EQ(s.config.bc[1].type, cfddem::BoundaryCondition::InletVelocity);
  EXPECT_EQ(s.config.bc[1].patch_axis, 1);
  EXPECT_EQ(s.config.bc[1].patch_hi, 0.008);
  EXPECT_EQ(s.config.bc[2].type, cfddem::BoundaryCondition::WallNoSlip);
  EXPECT_EQ(s.config.void_fraction, "divided");
  EXPECT_EQ(s.config.smooth_length, 0.003);
  EXPECT_EQ(s.config.solver, "mg");
  EXPECT_EQ(s.config.solver_options.maxiter, 50);
  EXPECT_EQ(s.config.solver_options.tol, 1e-6);
  EXPECT_EQ(s.config.momentum_maxiter, 7);
  EXPECT_EQ(s.config.picard_tol, 0);
  EXPECT_EQ(s.config.picard_passes, 3);
  EXPECT_EQ(s.vtk_every, 20);
  EXPECT_EQ(s.vtk_prefix, "out");
  EXPECT_FALSE(s.config.hele_shaw);
  EXPECT_EQ(s.config.gap, 0.5);
  EXPECT_EQ(s.config.alpha_min, 0.3);
  EXPECT_EQ(s.config.continuity, "lagged");
  EXPECT_TRUE(s.frozen);
  EXPECT_TRUE(s.gravity_given);
  EXPECT_EQ(s.config.gravity[1], -9.81);
  EXPECT_EQ(s.config.grid.nx(), 4);
}

TEST(FixCfdCouplingOptionsParse, MisspeltNamesGetTheNearestValidName)
{
  auto [kw, message] = failure(kGood + "desnity 1000");
  EXPECT_EQ(kw, "");
  EXPECT_NE(message.find("unknown keyword 'desnity' (use grid, density, rheology"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'density'?"), std::string::npos) << message;

  std::tie(kw, message) = failure(kGood + "drag difelise");
  EXPECT_EQ(kw, "drag");
  EXPECT_NE(message.find("unknown model 'difelise' (use powerlaw, powerlaw/bk or difelice); did you mean 'difelice'?"),
            std::string::npos)
      << message;

  std::tie(kw, message) = failure(kGood + "rheology powerlav 11 0.41");
  EXPECT_EQ(kw, "rheology");
  EXPECT_NE(message.find("did you mean 'powerlaw'?"), std::string::npos) << message;

  std::tie(kw, message) = failure(kGood + "solver jacobbi");
  EXPECT_NE(message.find("did you mean 'jacobi'?"), std::string::npos) << message;
  std::tie(kw, message) = failure(kGood + "voidfraction devided");
  EXPECT_NE(message.find("did you mean 'divided'?"), std::string::npos) << message;
  std::tie(kw, message) = failure(kGood + "forces drag gradq");
  EXPECT_NE(message.find("unknown force 'gradq' (use any of drag, gradp, viscous, buoyancy); did you mean 'gradp'?"),
            std::string::npos)
      << message;
  std::tie(kw, message) = failure(kGood + "wall ylo noslp");
  EXPECT_NE(message.find("did you mean 'noslip'?"), std::string::npos) << message;

  // Nothing close: no guess.
  std::tie(kw, message) = failure(kGood + "colour red");
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
  std::tie(kw, message) = failure(kGood + "drag stokes");
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
}

TEST(FixCfdCouplingOptionsParse, NearestNameIsCloseOrNothing)
{
  const std::vector<std::string> names = {"density", "drag", "grid", "gravity"};
  EXPECT_EQ(nearest_name("desnity", names), "density");    // two letters swapped: one edit
  EXPECT_EQ(nearest_name("densty", names), "density");
  EXPECT_EQ(nearest_name("dreg", names), "drag");
  EXPECT_EQ(nearest_name("darg", names), "drag");    // a swap in a short word: still one edit
  EXPECT_EQ(nearest_name("gravty", names), "gravity");
  EXPECT_EQ(nearest_name("grid", names), "grid");
  EXPECT_EQ(nearest_name("g", names), "");
  EXPECT_EQ(nearest_name("viscosity", names), "");
  EXPECT_EQ(nearest_name("", names), "");
}

TEST(FixCfdCouplingOptionsParse, WrongCountOfWordsNamesTheKeywordAndItsForm)
{
  auto [kw, message] = failure("every 10 outlet xlo grid 4 2");
  EXPECT_EQ(kw, "grid");
  EXPECT_EQ(message, "missing nz (expected 'grid nx ny nz [division D]')");

  std::tie(kw, message) = failure(kGood + "rheology powerlaw 11");
  EXPECT_EQ(kw, "rheology");
  EXPECT_EQ(message, "missing powerlaw n (expected 'rheology powerlaw K n [gmin G1] [gmax G2]')");

  std::tie(kw, message) = failure(kGood + "inlet xhi velocity 1e-3 patch y 0");
  EXPECT_EQ(kw, "inlet");
  EXPECT_EQ(message, "missing patch hi (m) (expected 'inlet FACE velocity U [patch AXIS lo hi]')");

  std::tie(kw, message) = failure("every 10 grid 4 2 2 7 outlet xlo");
  EXPECT_EQ(kw, "grid");
  EXPECT_EQ(message, "'7' is not a keyword, and 'grid nx ny nz [division D]' takes no more values");

  std::tie(kw, message) = failure(kGood + "density 1000 1200");
  EXPECT_EQ(kw, "density");
  EXPECT_EQ(message, "'1200' is not a keyword, and 'density RHO' takes no more values");

  std::tie(kw, message) = failure(kGood + "momentum");
  EXPECT_EQ(message, "expected tol T and/or maxiter M");
  std::tie(kw, message) = failure(kGood + "forces");
  EXPECT_EQ(message, "list at least one of drag, gradp, viscous, buoyancy");
  std::tie(kw, message) = failure("grid 4 2 2 outlet xlo");
  EXPECT_EQ(kw, "");
  EXPECT_NE(message.find("expected 'fix ID group cfd/coupling every N keyword values ...'"), std::string::npos);
  std::tie(kw, message) = failure("every 10 outlet xlo");
  EXPECT_EQ(message, "keyword 'grid nx ny nz [division D]' is required");
}

TEST(FixCfdCouplingOptionsParse, GridDivisionIsReplicatedOrDistributed)
{
  EXPECT_EQ(parse_line(kGood).config.grid_division, "replicated");
  EXPECT_EQ(parse_line("every 10 grid 4 2 2 division distributed outlet xlo").config.grid_division,
            "distributed");
  auto [kw, message] = failure("every 10 grid 4 2 2 division split outlet xlo");
  EXPECT_EQ(kw, "grid");
  EXPECT_NE(message.find("replicated or distributed"), std::string::npos) << message;
}

TEST(FixCfdCouplingOptionsParse, ValuesOutOfRangeStateTheRange)
{
  const std::pair<std::string, std::string> cases[] = {
      {"density -1", "RHO (kg/m^3) must be > 0, got '-1'"},
      {"density 1e999", "RHO (kg/m^3) must be a number > 0, got '1e999'"},
      {"alpha_min 1", "A must be in (0, 1), got '1'"},
      {"alpha_min 0", "A must be in (0, 1), got '0'"},
      {"rheology powerlaw 11 2.5", "powerlaw n must be in (0, 2], got '2.5'"},
      {"rheology powerlaw 11 0", "powerlaw n must be in (0, 2], got '0'"},
      {"rheology newtonian 0", "newtonian MU (Pa s) must be > 0, got '0'"},
      {"rheology guar gmin 0", "gmin G1 (1/s) must be > 0, got '0'"},
      {"smooth -1e-3", "L (m) must be >= 0, got '-1e-3'"},
      {"solver fft tol 1", "tol T must be in (0, 1), got '1'"},
      {"solver fft maxiter 0", "maxiter M must be an integer in [1, 2147483647], got '0'"},
      {"picard maxiter 21", "maxiter M (passes per fluid step) must be an integer in [1, 20], got '21'"},
      {"picard tol 1", "tol T must be in [0, 1), got '1'"},
      {"momentum tol 0", "tol T must be in (0, 1), got '0'"},
      {"inlet xhi velocity 0", "velocity U (m/s) must be in (0, 1000] (an incompressible creeping flow), got '0'"},
      {"inlet xhi pressure 2e10", "pressure P (Pa) must be within +-1e+10 (an incompressible fluid), got '2e10'"},
      {"hele-shaw yes gap 0", "gap B (m) must be > 0, got '0'"},
      {"vtk 2147483648 out", "EVERY must be an integer in [1, 2147483647], got '2147483648'"},
  };
  for (const auto &[words, expected] : cases) {
    const auto [kw, message] = failure(kGood + words);
    EXPECT_EQ(kw, split(words)[0]) << words;
    EXPECT_EQ(message, expected) << words;
  }
  // The bounds themselves where they are closed.
  EXPECT_EQ(parse_line(kGood + "rheology powerlaw 11 2").config.rheology.n, 2);
  EXPECT_EQ(parse_line(kGood + "picard tol 0 maxiter 20").config.picard_passes, 20);
  EXPECT_EQ(parse_line(kGood + "inlet xhi velocity 1000").config.bc[1].value, 1000);
  EXPECT_EQ(parse_line(kGood + "inlet xhi pressure -1e10").config.bc[1].value, -1e10);
}

// A parameter of another model of the family is refused, naming the models that take it.
TEST(FixCfdCouplingOptionsParse, ParameterOfAnotherModel)
{
  auto [kw, message] = failure(kGood + "rheology newtonian 3 gmax 10");
  EXPECT_EQ(kw, "rheology");
  EXPECT_EQ(message, "'gmax' does not apply to a newtonian fluid (it applies to powerlaw, guar or xanthan)");
  std::tie(kw, message) = failure(kGood + "inlet xhi pressure 10 patch y 0 0.01");
  EXPECT_EQ(kw, "inlet");
  EXPECT_EQ(message, "'patch' does not apply to a pressure inlet (it applies to velocity)");
}
