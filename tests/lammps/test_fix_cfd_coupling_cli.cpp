// fix cfd/coupling through lmp_cfddem as a subprocess: every bad keyword or value stops with an
// error naming the keyword and the accepted values (the Debian LAMMPS exits on error->all), and
// a good run prints its summary and timing and writes a VTK series ParaView can open.
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

using cfddem_test::run_lmp;

namespace {

const char *kPreamble = "units si\n"
                        "atom_style sphere\n"
                        "boundary f f f\n"
                        "region box block 0 0.02 0 0.01 0 0.01 units box\n"
                        "create_box 1 box\n"
                        "create_atoms 1 single 0.005 0.005 0.005 units box\n"
                        "create_atoms 1 single 0.015 0.005 0.005 units box\n"
                        "set type 1 diameter 0.002 density 2650\n"
                        "timestep 1e-5\n";

// A valid fix line that the cases modify; 4 x 2 x 2 cells of 5 mm.
const std::string kGood = "fix cfd all cfd/coupling every 10 grid 4 2 2 outlet xlo ";

struct BadInput {
  const char *name;
  std::string fix_args;    // appended to "fix cfd all cfd/coupling "
  const char *message;     // expected in the output
  std::string extra = "";  // commands before the fix (variables)
};

// Keeps ctest's test names short (gtest appends the printed parameter).
void PrintTo(const BadInput &input, std::ostream *os)
{
  *os << input.name;
}

}    // namespace

class FixCfdCouplingErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(FixCfdCouplingErrors, StopWithAMessageNamingTheKeyword)
{
  const BadInput &c = GetParam();
  const std::string input = std::string(kPreamble) + c.extra + "fix cfd all cfd/coupling " +
      c.fix_args + "\nrun 10\n";
  const auto result = run_lmp(input, {}, 1, 60);
  EXPECT_EQ(result.exit_code, 1) << result.output();
  EXPECT_NE(result.output().find("ERROR"), std::string::npos) << result.output();
  EXPECT_NE(result.output().find(c.message), std::string::npos)
      << "expected '" << c.message << "' in:\n" << result.output();
  EXPECT_EQ(result.output().find("Segmentation"), std::string::npos);
}

const BadInput kBadInputs[] = {
    {"NoEvery", "grid 4 2 2 outlet xlo", "expected 'fix ID group cfd/coupling every N"},
    {"EveryZero", "every 0 grid 4 2 2 outlet xlo", "fix cfd/coupling every: N must be an integer in [1, 2147483647]"},
    // Integers are range-checked in full, never wrapped (4294967297 would be 1 in 32 bits).
    {"EveryWraps", "every 4294967297 grid 4 2 2 outlet xlo",
     "fix cfd/coupling every: N must be an integer in [1, 2147483647], got '4294967297'"},
    {"NoGrid", "every 10 outlet xlo", "keyword 'grid nx ny nz [division D]' is required"},
    // Two fluids on the same particles would apply the drag twice.
    {"TwoFixesOneGroup", "every 10 grid 4 2 2 outlet xlo\nfix cfd2 all cfd/coupling every 10 grid 4 2 2 outlet xlo",
     "fix cfd/coupling cfd and cfd2 both couple"},
    {"NewtonianShearBound", "every 10 grid 4 2 2 outlet xlo rheology newtonian 3 gmin 1",
     "fix cfd/coupling rheology: 'gmin' does not apply to a newtonian fluid"},
    {"TimestepZero", "every 10 grid 4 2 2 outlet xlo\ntimestep 0",
     "fix cfd/coupling cfd: the time step must be > 0 s, got 0"},
    // minimize calls no post_force of this fix: refused instead of silently skipped.
    {"Minimize", "every 10 grid 4 2 2 outlet xlo\nminimize 0 0 10 10",
     "fix cfd/coupling cfd does not take part in minimize"},
    {"GridZero", "every 10 grid 4 0 2 outlet xlo", "fix cfd/coupling grid: ny must be an integer in [1, 2147483647]"},
    {"GridWraps", "every 10 grid 4294967306 5 1 outlet xlo",
     "fix cfd/coupling grid: nx must be an integer in [1, 2147483647], got '4294967306'"},
    {"VtkWraps", "every 10 grid 4 2 2 outlet xlo vtk 4294967306 fluid",
     "fix cfd/coupling vtk: EVERY must be an integer in [1, 2147483647], got '4294967306'"},
    {"MaxiterWraps", "every 10 grid 4 2 2 outlet xlo solver fft maxiter 4294967297",
     "maxiter M must be an integer in [1, 2147483647], got '4294967297'"},
    // A misspelt keyword or model name gets the nearest valid one.
    {"KeywordHint", "every 10 grid 4 2 2 outlet xlo desnity 1000",
     "fix cfd/coupling: unknown keyword 'desnity' (use grid, density, rheology, drag, forces, inlet, outlet, wall, "
     "voidfraction, smooth, solver, momentum, picard, vtk, hele-shaw, alpha_min, continuity, frozen or gravity); "
     "did you mean 'density'?"},
    {"DragHint", "every 10 grid 4 2 2 outlet xlo drag difelise",
     "fix cfd/coupling drag: unknown model 'difelise' (use powerlaw, powerlaw/bk or difelice); did you mean "
     "'difelice'?"},
    {"RheologyHint", "every 10 grid 4 2 2 outlet xlo rheology xanthn",
     "fix cfd/coupling rheology: unknown model 'xanthn' (use newtonian MU, powerlaw K n, guar or xanthan); did you "
     "mean 'xanthan'?"},
    // Too many values: the number is not taken for a keyword.
    {"GridTooManyValues", "every 10 grid 4 2 2 2 outlet xlo",
     "fix cfd/coupling grid: '2' is not a keyword, and 'grid nx ny nz [division D]' takes no more values"},
    {"GridMissing", "every 10 grid 4 2", "fix cfd/coupling grid: missing nz (expected 'grid nx ny nz [division D]')"},
    {"UnknownKeyword", "every 10 grid 4 2 2 outlet xlo colour red",
     "unknown keyword 'colour' (use grid, density, rheology"},
    {"DensityZero", "every 10 grid 4 2 2 outlet xlo density 0",
     "fix cfd/coupling density: RHO (kg/m^3) must be > 0"},
    {"RheologyUnknown", "every 10 grid 4 2 2 outlet xlo rheology bingham 1",
     "rheology: unknown model 'bingham' (use newtonian MU, powerlaw K n"},
    {"PowerlawIndex", "every 10 grid 4 2 2 outlet xlo rheology powerlaw 11 3",
     "rheology: powerlaw n must be in (0, 2]"},
    {"PowerlawK", "every 10 grid 4 2 2 outlet xlo rheology powerlaw -1 0.5",
     "rheology: powerlaw K (Pa s^n) must be > 0"},
    {"ShearBounds", "every 10 grid 4 2 2 outlet xlo rheology powerlaw 11 0.41 gmin 10 gmax 1",
     "rheology: gmin (10) must be below gmax (1)"},
    {"NewtonianNotANumber", "every 10 grid 4 2 2 outlet xlo rheology newtonian water",
     "rheology: newtonian MU (Pa s) must be a number > 0, got 'water'"},
    {"DragUnknown", "every 10 grid 4 2 2 outlet xlo drag stokes",
     "drag: unknown model 'stokes' (use powerlaw, powerlaw/bk or difelice)"},
    {"ForceUnknown", "every 10 grid 4 2 2 outlet xlo forces drag lift",
     "forces: unknown force 'lift' (use any of drag, gradp, viscous, buoyancy)"},
    {"ForcesEmpty", "every 10 grid 4 2 2 outlet xlo forces grid 4 2 2",
     "forces: list at least one of drag, gradp, viscous, buoyancy"},
    {"InletFace", "every 10 grid 4 2 2 outlet xlo inlet top velocity 1e-3",
     "fix cfd/coupling inlet: unknown face 'top' (use xlo, xhi, ylo, yhi, zlo or zhi)"},
    {"InletNegative", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity -1e-3",
     "inlet: velocity U (m/s) must be in (0, 1000] (an incompressible creeping flow), got '-1e-3'"},
    {"InletType", "every 10 grid 4 2 2 outlet xlo inlet xhi flow 1e-3",
     "inlet: unknown inlet type 'flow' (use velocity U or pressure P)"},
    {"PatchNormal", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity 1e-3 patch x 0 0.01",
     "inlet: patch axis x is normal to face xhi"},
    {"PatchOutside", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity 1e-3 patch y 0.004 0.02",
     "inlet: patch y 0.004 0.02 must satisfy 0 <= lo < hi <= 0.01"},
    {"PatchAxis", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity 1e-3 patch w 0 0.01",
     "inlet: unknown patch axis 'w' (use x, y or z)"},
    {"FaceTwice", "every 10 grid 4 2 2 outlet xlo wall xlo slip",
     "wall: face xlo already has a boundary condition"},
    {"WallType", "every 10 grid 4 2 2 outlet xlo wall ylo sticky",
     "wall: unknown wall type 'sticky' (use noslip or slip)"},
    {"VoidFraction", "every 10 grid 4 2 2 outlet xlo voidfraction gaussian",
     "voidfraction: unknown model 'gaussian' (use centre or divided)"},
    {"SmoothNegative", "every 10 grid 4 2 2 outlet xlo voidfraction divided smooth -1",
     "voidfraction: smooth L (m) must be >= 0, got '-1'"},
    {"SmoothStandaloneNegative", "every 10 grid 4 2 2 outlet xlo smooth -0.01",
     "fix cfd/coupling smooth: L (m) must be >= 0, got '-0.01'"},
    {"SmoothStandaloneMissing", "every 10 grid 4 2 2 outlet xlo smooth",
     "fix cfd/coupling smooth: missing L (m)"},
    {"SmoothBeyondTheBox", "every 10 grid 4 2 2 outlet xlo voidfraction divided smooth 1e4",
     "smooth length must be at most the largest box extent"},
    {"Solver", "every 10 grid 4 2 2 outlet xlo solver multigrid",
     "solver: unknown solver 'multigrid' (use fft, jacobi, eigen-ic or mg)"},
    {"SolverTol", "every 10 grid 4 2 2 outlet xlo solver fft tol 2",
     "solver: tol T must be in (0, 1)"},
    {"SolverMaxiter", "every 10 grid 4 2 2 outlet xlo solver jacobi maxiter 0",
     "solver: maxiter M must be an integer in [1, 2147483647]"},
    {"MomentumTol", "every 10 grid 4 2 2 outlet xlo momentum tol 0", "momentum: tol T must be in (0, 1), got '0'"},
    {"MomentumEmpty", "every 10 grid 4 2 2 outlet xlo momentum grid 4 2 2",
     "momentum: expected tol T and/or maxiter M"},
    {"PicardTol", "every 10 grid 4 2 2 outlet xlo picard tol 1", "picard: tol T must be in [0, 1), got '1'"},
    {"PicardTolWord", "every 10 grid 4 2 2 outlet xlo picard tol often", "picard: tol T must be a number in [0, 1), got 'often'"},
    {"PicardMaxiter", "every 10 grid 4 2 2 outlet xlo picard maxiter 21",
     "picard: maxiter M (passes per fluid step) must be an integer in [1, 20], got '21'"},
    {"PicardEmpty", "every 10 grid 4 2 2 outlet xlo picard", "picard: expected tol T and/or maxiter M"},
    {"VtkEvery", "every 10 grid 4 2 2 outlet xlo vtk 15 out",
     "vtk: EVERY (15) must be a multiple of the coupling interval"},
    {"HeleShaw", "every 10 grid 4 2 1 outlet xlo hele-shaw maybe", "hele-shaw: unknown value 'maybe' (use yes or no)"},
    {"HeleShaw3D", "every 10 grid 4 2 2 outlet xlo hele-shaw yes",
     "hele-shaw: needs one cell across the gap (grid nz = 1)"},
    {"Continuity", "every 10 grid 4 2 2 outlet xlo continuity eventually",
     "continuity: unknown form 'eventually' (use implicit or lagged)"},
    {"Frozen", "every 10 grid 4 2 2 outlet xlo frozen maybe", "frozen: unknown value 'maybe' (use yes or no)"},
    {"AlphaMin", "every 10 grid 4 2 2 outlet xlo alpha_min 1.5", "alpha_min: A must be in (0, 1)"},
    {"Gravity", "every 10 grid 4 2 2 outlet xlo gravity 0 0 down",
     "gravity: GZ (m/s^2) must be a number, got 'down'"},
    {"SolverNoConvergence", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity 1e-3 solver jacobi tol 1e-12 maxiter 1",
     "fix cfd/coupling: step 0:"},
    {"InletVariableMissing", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity v_nope",
     "inlet: variable v_nope does not exist"},
    {"InletVariableStyle", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity v_s",
     "inlet: variable v_s must be equal-style", "variable s string hello\n"},
    {"InletVariableNegative", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity v_u",
     "inlet: variable v_u gave U = -0.001", "variable u equal -1e-3\n"},
    // A typing slip in an inlet value is named as such, not seen later as particles flung to
    // non-finite positions.
    {"InletVelocityHuge", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity 1e30",
     "fix cfd/coupling inlet: velocity U (m/s) must be in (0, 1000] (an incompressible creeping flow), got '1e30'"},
    {"InletPressureHuge", "every 10 grid 4 2 2 outlet xlo inlet xhi pressure -2e10",
     "fix cfd/coupling inlet: pressure P (Pa) must be within +-1e+10 (an incompressible fluid), got '-2e10'"},
    {"InletVariableHuge", "every 10 grid 4 2 2 outlet xlo inlet xhi velocity v_u",
     "inlet: variable v_u gave U = 1e+30 on face xhi at step 0 (velocity must be in [0, 1000] m/s",
     "variable u equal 1e30\n"},
    // Checked before allocating, with the memory it would take.
    {"HugeGrid", "every 10 grid 100000 100000 100000 outlet xlo",
     "coupler: grid 100000 x 100000 x 100000 (1e+15 cells) needs at least "},
    // The coupler's particle index is the tag order: the message gives the atom ID.
    {"AtomIdInParticleMessage", "every 10 grid 4 2 2 outlet xlo",
     "fix cfd/coupling: step 0: atom ID 3: diameter 0.008 m exceeds the smallest cell size 0.005 m",
     "create_atoms 1 single 0.01 0.0025 0.0025 units box\nset atom 3 diameter 0.008 density 2650\n"
     "group first id 1\ndelete_atoms group first compress no\n"},
    // The grid is an orthogonal box fixed at the fix's definition.
    {"Triclinic", "every 10 grid 4 2 2 outlet xlo",
     "fix cfd/coupling: a triclinic box is not supported (the fluid grid is an orthogonal box)",
     "change_box all triclinic\n"},
    {"TriclinicLater", "every 10 grid 4 2 2 outlet xlo\nchange_box all triclinic",
     "fix cfd/coupling cfd: a triclinic box is not supported"},
    {"ShrinkWrapped", "every 10 grid 4 2 2 outlet xlo",
     "fix cfd/coupling: the upper boundary of z is shrink-wrapped (boundary s or m)",
     "change_box all boundary f f fs\n"},
    {"BoxChanged", "every 10 grid 4 2 2 outlet xlo\nchange_box all x final 0 0.03 units box",
     "fix cfd/coupling cfd: step 0: the box along x is now [0, 0.03] m, but the fluid grid covers [0, 0.02] m"},
    // A restart keeps the models and the kind of each face; every and values may change.
    {"RestartOtherRheology",
     "every 10 grid 4 2 2 outlet xlo\nrun 10\nwrite_restart r.restart\nclear\ncfddem register\n"
     "read_restart r.restart\nfix cfd all cfd/coupling every 10 grid 4 2 2 outlet xlo rheology guar",
     "the restart file's fluid was run with other models or boundary kinds (file -> this fix): rheology "
     "newtonian -> guar."},
    {"RestartOtherBoundary",
     "every 10 grid 4 2 2 outlet xlo\nrun 10\nwrite_restart r.restart\nclear\ncfddem register\n"
     "read_restart r.restart\nfix cfd all cfd/coupling every 10 grid 4 2 2 outlet xlo wall yhi noslip "
     "forces drag gradp",
     "(file -> this fix): forces drag -> drag gradp; yhi wall/slip -> wall/noslip."},
};

INSTANTIATE_TEST_SUITE_P(Keywords, FixCfdCouplingErrors, ::testing::ValuesIn(kBadInputs),
                         [](const auto &info) { return std::string(info.param.name); });

// Conditions only the coupler can judge (combinations) come back as errors too.
TEST(FixCfdCouplingErrorsFromTheCoupler, ClosedBoxWithInflowAndDifeliceWithPowerLaw)
{
  const std::string closed = std::string(kPreamble) +
      "fix cfd all cfd/coupling every 10 grid 4 2 2 inlet xhi velocity 1e-3\nrun 10\n";
  auto result = run_lmp(closed, {}, 1, 60);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output().find("ERROR: fix cfd/coupling"), std::string::npos) << result.output();
  EXPECT_NE(result.output().find("outlet"), std::string::npos) << result.output();

  const std::string difelice = std::string(kPreamble) + kGood +
      "rheology powerlaw 11 0.41 drag difelice\nrun 10\n";
  result = run_lmp(difelice, {}, 1, 60);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output().find("ERROR: fix cfd/coupling"), std::string::npos) << result.output();
  EXPECT_NE(result.output().find("difelice"), std::string::npos) << result.output();

  const std::string metal = "units metal\natom_style sphere\nregion box block 0 1 0 1 0 1\n"
                            "create_box 1 box\n" + kGood + "\n";
  result = run_lmp(metal, {}, 1, 60);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output().find("fix cfd/coupling requires units si (got units metal)"),
            std::string::npos)
      << result.output();
}

// A good run: summary of the active effects at setup, the time per part at the end next to
// LAMMPS's breakdown, and .vti files with a .pvd index.
TEST(FixCfdCouplingOutput, SummaryTimingAndVtkSeries)
{
  const std::string input = std::string(kPreamble) +
      "fix cfd all cfd/coupling every 10 grid 4 2 2 rheology powerlaw 11 0.41 "
      "forces drag gradp inlet xhi velocity 1e-3 patch y 0.0 0.005 outlet xlo vtk 20 fluid\n"
      "thermo 10\nthermo_style custom step f_cfd[1] f_cfd[2] f_cfd[4]\nrun 40\n";
  const auto result = run_lmp(input, {}, 1, 60);
  ASSERT_EQ(result.exit_code, 0) << result.output();
  const std::string out = result.output();
  for (const char *line : {"fluid grid replicated on each of 1 rank(s), particles divided among them", "fluid every 10 steps, dt_CFD = 0.0001 s",
                           "grid: 4 x 2 x 2 cells", "powerlaw K = 11 Pa s^n, n = 0.41",
                           "forces on particles: drag gradp", "pressure solver: fft",
                           "xhi inlet/velocity 0.001 m/s on y in [0, 0.005] m",
                           // each built model's own description, from its registry's declaration
                           "\n    powerlaw: Christopher-Middleman power law", "\n    centre: the whole particle volume",
                           "\n    fft: PCG with an FFT fast-Poisson preconditioner",
                           "fix cfd/coupling cfd timing", "mapping", "pressure", "MPI task timing breakdown"})
    EXPECT_NE(out.find(line), std::string::npos) << "missing '" << line << "' in:\n" << out;
  EXPECT_LT(out.find("fix cfd/coupling cfd timing"), out.find("MPI task timing breakdown"));

  namespace fs = std::filesystem;
  const fs::path dir(result.workdir);
  for (const char *f : {"fluid_0.vti", "fluid_20.vti", "fluid_40.vti", "fluid.pvd"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream pvd(dir / "fluid.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  for (const char *f : {"\"fluid_0.vti\"", "\"fluid_20.vti\"", "\"fluid_40.vti\""})
    EXPECT_NE(text.str().find(f), std::string::npos) << text.str();
  std::ifstream vti(dir / "fluid_40.vti");
  std::stringstream vtext;
  vtext << vti.rdbuf();
  EXPECT_NE(vtext.str().find("ImageData"), std::string::npos);
}

// The rheology presets print the model they build: guar K = 11 Pa s^n, n = 0.41; xanthan
// K = 4.78 Pa s^n, n = 0.1547 (the paper's fluids), not the unset K = 0, n = 1 of the
// parameters.
TEST(FixCfdCouplingOutput, PresetRheologySummaryShowsTheModelBuilt)
{
  for (const auto &[preset, line] :
       {std::pair<std::string, std::string>{"guar", "fluid: density 1000 kg/m^3, guar K = 11 Pa s^n, n = 0.41,"},
        {"xanthan", "fluid: density 1000 kg/m^3, xanthan K = 4.78 Pa s^n, n = 0.1547,"},
        {"newtonian 3.0", "fluid: density 1000 kg/m^3, newtonian mu = 3 Pa s"}}) {
    const std::string input = std::string(kPreamble) + kGood + "rheology " + preset + "\nrun 10\n";
    const auto result = run_lmp(input, {}, 1, 60);
    ASSERT_EQ(result.exit_code, 0) << result.output();
    EXPECT_NE(result.output().find(line), std::string::npos)
        << "missing '" << line << "' in:\n" << result.output();
  }
}

// The example inputs run as they are and print what their headers promise.
TEST(FixCfdCouplingExamples, SettlingAndPermeabilityRun)
{
  const std::string dir = std::string(CFDDEM_INPUTS_DIR) + "/examples/";
  auto result = cfddem_test::run_lmp_file(dir + "in.coupling_permeability", {}, 1, 120);
  ASSERT_EQ(result.exit_code, 0) << result.output();
  const auto at = result.output().find("permeability k = ");
  ASSERT_NE(at, std::string::npos) << result.output();
  const double k = std::stod(result.output().substr(at + 17));
  EXPECT_NEAR(k, 5.0697e-7, 1e-10);

  result = cfddem_test::run_lmp_file(dir + "in.coupling_settling", {}, 1, 120);
  ASSERT_EQ(result.exit_code, 0) << result.output();
  EXPECT_NE(result.output().find("drag model: difelice; forces on particles: drag buoyancy (g = 0 0 -9.81"),
            std::string::npos)
      << result.output();
}
