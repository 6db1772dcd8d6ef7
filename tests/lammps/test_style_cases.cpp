// Style tests as data: one driver, one case file per style configuration
// (tests/lammps/style_cases/*.case; the format and the checks are described in
// tests/README.md, "Style cases"). Every (case, check) pair is one test, named CASE_CHECK.
// Runs are in-process LAMMPS instances (cfddem_test::LammpsInstance) except the ranks check,
// which runs lmp_cfddem under mpirun (cfddem_test::run_lmp). Comparisons are between runs made
// in the same test: the case against itself in another form (newton off, through a restart
// file or a data file, on two ranks) and against LAMMPS's own style where the case
// names one.
#include "helpers/gran_pair_helpers.h"
#include "style_case_format.h"

#include "atom.h"
#include "domain.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using gran_test::PerAtom;
using style_case::Case;

// ---- what a run leaves behind ---------------------------------------------------------------

struct Snapshot {
  PerAtom x;    // unwrapped positions
  PerAtom v, f, omega, torque;
  std::vector<double> values;    // the case's values, in order
  std::vector<std::string> names;    // their expressions
};

std::string num(double v)
{
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// How a run differs from the case as written.
struct Variant {
  bool newton = true;
  bool reference = false;        // LAMMPS's own style from reference_* instead of ours
  std::string boundary;          // empty: the case's
  bool periodic_drift = false;   // shift the packing next to the faces and drift it across
};

std::vector<std::string> lines_of(const std::string &text)
{
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string first_word(const std::string &line)
{
  std::istringstream s(line);
  std::string w;
  s >> w;
  return w;
}

// The lines of text whose command is one of names.
std::string select(const std::string &text, const std::vector<std::string> &names)
{
  std::string out;
  for (const auto &l : lines_of(text))
    if (std::find(names.begin(), names.end(), first_word(l)) != names.end()) out += l + "\n";
  return out;
}

// Settings that restart files do not keep, repeated after read_restart: neighbor and
// communication settings and the fixes and computes of pre_commands.
const std::vector<std::string> kAfterRestart = {"neighbor", "neigh_modify", "comm_modify", "fix",
                                                "compute"};
// Repeated before read_data (what the box and the atoms need), and after it.
const std::vector<std::string> kBeforeData = {"units",       "atom_style", "atom_modify",
                                              "dimension",   "boundary",   "newton",
                                              "processors",  "comm_modify", "neighbor",
                                              "neigh_modify", "timestep"};
const std::vector<std::string> kAfterData = {"fix", "compute"};

// "NX NY NZ [types N] [speed V]" of the packing key.
std::string packing_commands(const Case &c, const Variant &var)
{
  std::istringstream s(c.packing);
  int nx = 0, ny = 0, nz = 0, types = 1;
  double speed = 1e-3;
  s >> nx >> ny >> nz;
  for (std::string key; s >> key;) {
    if (key == "types") s >> types;
    else if (key == "speed") s >> speed;
    else ADD_FAILURE() << c.path << ": packing: unknown word '" << key << "' (use types, speed)";
  }
  return gran_test::packing_setup(nx, ny, nz, var.newton, speed,
                                  var.boundary.empty() ? c.boundary : var.boundary, types);
}

// LAMMPS variables the case's commands may use.
std::string variables(const Case &c, const Variant &var)
{
  return std::string("variable newton string ") + (var.newton ? "on" : "off") +
      "\nvariable boundary string \"" + (var.boundary.empty() ? c.boundary : var.boundary) +
      "\"\n";
}

// Thermo output of the values at the last step of every run, so that computes in them are
// current when they are read afterwards.
std::string thermo(const Case &c, const Variant &var)
{
  std::string s = "thermo_style custom step";
  if (!var.reference) {
    for (const auto &v : c.values) s += " " + v;
    for (const auto &e : c.expectations) s += " " + e.expression;
  }
  return s + "\nthermo 1000000\n";
}

// Up to the start commands.
std::string before_start(const Case &c, const Variant &var)
{
  std::string s = variables(c, var);
  if (!c.packing.empty()) s += packing_commands(c, var);
  s += c.pre_commands;
  if (var.periodic_drift && !c.packing.empty()) {
    // the outermost atoms 30 um inside the high faces (half the packing's 1.98 mm spacing
    // from them), drifting across them at 0.5 m/s (50 um per 100 steps of 1 us) before a
    // neighbor list rebuild wraps them; relative motion unchanged
    const double shift = 0.5 * 1.98e-3 - 3e-5;
    s += "displace_atoms all move " + num(shift) + " " + num(shift) + " " + num(shift) +
        " units box\nvelocity all set 0.5 0.35 0.2 sum yes units box\n";
  }
  s += var.reference ? c.reference_pair_commands : c.pair_commands;
  s += var.reference ? c.reference_commands : c.commands;
  return s + thermo(c, var);
}

std::string start(const Case &c, const Variant &var)
{
  return var.reference ? c.reference_start_commands : c.start_commands;
}

// Up to and including the start commands: the state the first `run 0` sees.
std::string setup_script(const Case &c, const Variant &var)
{
  return before_start(c, var) + start(c, var);
}

PerAtom unwrapped(LAMMPS_NS::LAMMPS *lmp)
{
  PerAtom out;
  auto *atom = lmp->atom;
  for (int i = 0; i < atom->nlocal; i++) {
    double u[3];
    lmp->domain->unmap(atom->x[i], atom->image[i], u);
    out[atom->tag[i]] = {u[0], u[1], u[2]};
  }
  return out;
}

Snapshot take(cfddem_test::LammpsInstance &lmp, const Case &c, bool reference = false)
{
  Snapshot s{unwrapped(lmp.lmp()), lmp.per_atom("v"), lmp.per_atom("f"), lmp.per_atom("omega"),
             lmp.per_atom("torque"), {}};
  if (!reference)
    for (const auto &v : c.values) s.values.push_back(lmp.equal(v)), s.names.push_back(v);
  return s;
}

// The case run in one instance: `run 0`, then one run per segment; the snapshot after each.
std::vector<Snapshot> trajectory(const Case &c, const Variant &var, const std::vector<int> &segments)
{
  cfddem_test::LammpsInstance lmp;
  lmp.commands(setup_script(c, var));
  std::vector<Snapshot> out;
  lmp.command("run 0");
  out.push_back(take(lmp, c, var.reference));
  for (int n : segments) {
    lmp.command("run " + std::to_string(n));
    out.push_back(take(lmp, c, var.reference));
  }
  return out;
}

// ---- comparisons ----------------------------------------------------------------------------

PerAtom minus(const PerAtom &a, const PerAtom &origin)
{
  PerAtom d;
  for (const auto &[id, v] : a) {
    const auto it = origin.find(id);
    if (it == origin.end()) return {};
    d[id] = {v[0] - it->second[0], v[1] - it->second[1], v[2] - it->second[2]};
  }
  return d;
}

bool all_finite(const PerAtom &a)
{
  for (const auto &[id, v] : a)
    for (double x : v)
      if (!std::isfinite(x)) return false;
  return true;
}

double max_abs(const PerAtom &a)
{
  double m = 0.0;
  for (const auto &[id, v] : a)
    for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// `now` equals `expected`: forces, torques, velocities, spins and the displacement since
// `origin` (positions at setup) within tol relative to the largest value of each; the values
// within tol relative to their own size.
void expect_same(const Snapshot &now, const Snapshot &expected, const Snapshot &origin,
                 double tol, const std::string &what)
{
  const auto rel = gran_test::max_rel_diff;
  const std::vector<std::pair<std::string, double>> diffs = {
      {"force", rel(now.f, expected.f)},
      {"torque", rel(now.torque, expected.torque)},
      {"velocity", rel(now.v, expected.v)},
      {"spin", rel(now.omega, expected.omega)},
      {"displacement", rel(minus(now.x, origin.x), minus(expected.x, origin.x))}};
  std::cout << what << ":";
  for (const auto &[name, d] : diffs) std::cout << " " << name << " " << d;
  std::cout << std::endl;
  for (const auto &[name, d] : diffs) EXPECT_LT(d, tol) << what << ": " << name;
  ASSERT_EQ(now.values.size(), expected.values.size()) << what;
  for (size_t k = 0; k < now.values.size(); k++)
    EXPECT_NEAR(now.values[k], expected.values[k], tol * std::fabs(expected.values[k]))
        << what << ": " << (k < expected.names.size() ? expected.names[k] : "value");
}

// ---- the checks -----------------------------------------------------------------------------

int first_half(const Case &c) { return c.steps / 2; }
int second_half(const Case &c) { return c.steps - c.steps / 2; }

void expect_sane(const Case &c, const Snapshot &s, const std::string &when)
{
  ASSERT_FALSE(s.f.empty()) << "no atoms";
  EXPECT_TRUE(all_finite(s.f) && all_finite(s.torque) && all_finite(s.x) && all_finite(s.v))
      << when << ": non-finite per-atom values";
  EXPECT_GT(max_abs(s.f), 0.0) << when << ": every force is zero, the case tests nothing";
  if (c.third_law) {
    double sum[3] = {0, 0, 0}, total = 0.0;
    for (const auto &[id, f] : s.f)
      for (int k = 0; k < 3; k++) sum[k] += f[k], total += std::fabs(f[k]);
    for (int k = 0; k < 3; k++)
      EXPECT_LT(std::fabs(sum[k]), c.tolerance * total)
          << when << ": the forces do not sum to zero (component " << k << ")";
  }
}

// The expectations of a stage, evaluated in a fresh run of the case.
void expect_expectations(const Case &c, const std::string &when, cfddem_test::LammpsInstance &lmp)
{
  for (const auto &e : c.expectations)
    if (e.when == when) {
      const double v = lmp.equal(e.expression);
      EXPECT_TRUE(e.holds(v)) << when << ": " << e.expression << " = " << v << ", expected "
                              << e.op << " " << e.bound;
    }
}

// Forces after setup: finite, not all zero, summing to zero (third_law), expectations.
void check_setup(const Case &c)
{
  cfddem_test::LammpsInstance lmp;
  lmp.commands(setup_script(c, {}));
  lmp.command("run 0");
  expect_sane(c, take(lmp, c), "setup");
  expect_expectations(c, "setup", lmp);
}

// N steps: sane, moved away from the setup state, and a second setup right after the first
// gives the same forces (a run's setup must not advance the contact history). A run split in
// two is not compared with one run: the second run's setup evaluates velocity-dependent forces
// (damping) at full-step velocities where the step had half-step ones.
void check_run(const Case &c)
{
  cfddem_test::LammpsInstance lmp;
  lmp.commands(setup_script(c, {}));
  lmp.command("run 0");
  const Snapshot setup = take(lmp, c);
  lmp.command("run " + std::to_string(c.steps));
  const Snapshot end = take(lmp, c);
  expect_sane(c, end, "end");
  expect_expectations(c, "end", lmp);
  const double change = gran_test::max_rel_diff(end.f, setup.f);
  EXPECT_GT(change, c.min_change) << "the forces hardly changed during the run: the run tests "
                                     "little (raise steps or the speeds, or lower min_change)";
  if (!c.repeatable_setup) return;
  lmp.command("run 0");
  const Snapshot once = take(lmp, c);
  lmp.command("run 0");
  expect_same(take(lmp, c), once, once, c.tolerance, "second setup after the run");
}

// newton off gives the forces and the trajectory of newton on.
void check_newton(const Case &c)
{
  Variant off;
  off.newton = false;
  const auto on_run = trajectory(c, {}, {c.steps});
  const auto off_run = trajectory(c, off, {c.steps});
  expect_same(off_run[0], on_run[0], on_run[0], c.tolerance, "newton off, setup");
  expect_same(off_run[1], on_run[1], on_run[0], c.tolerance, "newton off, end");
}

// write_restart after the first half, read_restart in a new instance: the forces at the
// setup right after it and at the end equal those of the uninterrupted run, which passes
// through a `run 0` there too (a setup evaluates damping at full-step velocities, the step
// before it at half-step ones). The run that wrote the file must not be disturbed either.
void check_restart(const Case &c, const Variant &var)
{
  const std::string dir = cfddem_test::make_temp_dir("cfddem_style_restart_");
  const std::string file = dir + "/case.restart";
  const auto clean = trajectory(c, var, {first_half(c), 0, second_half(c)});
  {
    cfddem_test::LammpsInstance lmp;
    lmp.commands(setup_script(c, var));
    lmp.command("run 0");
    lmp.command("run " + std::to_string(first_half(c)));
    lmp.command("write_restart " + file);
    lmp.command("run 0");
    expect_same(take(lmp, c), clean[2], clean[0], c.tolerance, "run that wrote the restart");
    lmp.command("run " + std::to_string(second_half(c)));
    expect_same(take(lmp, c), clean[3], clean[0], c.tolerance, "run that wrote the restart, end");
  }
  cfddem_test::LammpsInstance lmp;
  std::string pre = c.pre_commands;
  if (!c.packing.empty()) pre = packing_commands(c, var) + pre;
  lmp.commands(variables(c, var) + "read_restart " + file + "\n" + select(pre, kAfterRestart) +
           (var.reference ? c.reference_commands : c.commands) + thermo(c, var));
  lmp.command("run 0");
  expect_same(take(lmp, c), clean[2], clean[0], c.tolerance, "right after read_restart");
  lmp.command("run " + std::to_string(second_half(c)));
  expect_same(take(lmp, c), clean[3], clean[0], c.tolerance, "restarted, end");
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

// write_data before the start commands, read_data in a new instance with the style lines
// and the start commands again.
void check_data(const Case &c)
{
  const std::string dir = cfddem_test::make_temp_dir("cfddem_style_data_");
  const std::string file = dir + "/case.data";
  std::vector<Snapshot> original;
  {
    cfddem_test::LammpsInstance lmp;
    lmp.commands(before_start(c, {}));
    lmp.command("write_data " + file);
    lmp.commands(start(c, {}));
    lmp.command("run 0");
    original.push_back(take(lmp, c));
    lmp.command("run " + std::to_string(c.steps));
    original.push_back(take(lmp, c));
  }
  std::string pre = c.pre_commands;
  if (!c.packing.empty()) pre = packing_commands(c, {}) + pre;
  cfddem_test::LammpsInstance lmp;
  lmp.commands(variables(c, {}) + select(pre, kBeforeData) + "read_data " + file + "\n" +
           select(pre, kAfterData) + c.pair_commands + c.commands + thermo(c, {}) +
           c.start_commands);
  lmp.command("run 0");
  expect_same(take(lmp, c), original[0], original[0], c.tolerance, "after read_data, setup");
  lmp.command("run " + std::to_string(c.steps));
  expect_same(take(lmp, c), original[1], original[0], c.tolerance, "after read_data, end");
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

// The same case in lmp_cfddem on 1 rank and on 2 ranks (newton on and off).
std::vector<Snapshot> subprocess_run(const Case &c, const Variant &var, int nprocs)
{
  std::string s = setup_script(c, var);
  std::string print = "print \"VALUES";
  for (const auto &v : c.values) print += " $(" + v + ":%.17g)";
  print += "\"\n";
  const std::string dump =
      " id xu yu zu vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz modify format float "
      "%.17g sort id\n";
  s += "run 0\nwrite_dump all custom setup.dump" + dump + print;
  s += "run " + std::to_string(c.steps) + "\nwrite_dump all custom end.dump" + dump + print;
  const auto r = cfddem_test::run_lmp(s, {}, nprocs, 120);
  EXPECT_EQ(r.exit_code, 0) << r.output();
  std::vector<Snapshot> out;
  if (r.exit_code != 0) return out;
  std::vector<std::vector<double>> values;
  const std::regex line("VALUES([^\\n]*)");
  for (auto it = std::sregex_iterator(r.stdout_text.begin(), r.stdout_text.end(), line);
       it != std::sregex_iterator(); ++it) {
    std::istringstream numbers((*it)[1].str());
    values.emplace_back();
    for (double v; numbers >> v;) values.back().push_back(v);
  }
  const char *files[] = {"setup.dump", "end.dump"};
  for (int k = 0; k < 2; k++) {
    auto blocks = gran_test::read_dump((fs::path(r.workdir) / files[k]).string());
    Snapshot snap{blocks["xu"], blocks["vx"], blocks["fx"], blocks["omegax"], blocks["tqx"],
                  values.size() == 2 ? values[k] : std::vector<double>{}, c.values};
    out.push_back(snap);
  }
  fs::remove_all(r.workdir);
  return out;
}

void check_ranks(const Case &c)
{
  const auto one = subprocess_run(c, {}, 1);
  ASSERT_EQ(one.size(), 2u);
  Variant off;
  off.newton = false;
  for (const auto &[var, name] : {std::pair{Variant{}, "2 ranks, newton on"},
                                  std::pair{off, "2 ranks, newton off"}}) {
    const auto two = subprocess_run(c, var, 2);
    ASSERT_EQ(two.size(), 2u) << name;
    expect_same(two[0], one[0], one[0], c.tolerance, std::string(name) + ", setup");
    expect_same(two[1], one[1], one[0], c.tolerance, std::string(name) + ", end");
  }
}

// LAMMPS's own style (reference_* lines) gives the same forces and trajectory.
void check_reference(const Case &c)
{
  Variant ref;
  ref.reference = true;
  const auto ours = trajectory(c, {}, {c.steps});
  const auto theirs = trajectory(c, ref, {c.steps});
  // the values are those of our style (bond counts, fix outputs): not compared here
  Snapshot a = ours[0], b = ours[1];
  a.values.clear(), b.values.clear(), a.names.clear(), b.names.clear();
  expect_same(a, theirs[0], theirs[0], c.reference_tolerance, "against the reference style, setup");
  expect_same(b, theirs[1], theirs[0], c.reference_tolerance, "against the reference style, end");
}

// ---- the cases ------------------------------------------------------------------------------

struct CaseCheck {
  Case c;
  std::string check;
  std::string error;    // the case file could not be parsed
  std::string name;
};

std::ostream &operator<<(std::ostream &out, const CaseCheck &cc) { return out << cc.name; }

std::string test_name(std::string s)
{
  for (char &ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

std::vector<CaseCheck> all_case_checks()
{
  std::vector<CaseCheck> out;
  const fs::path dir = fs::path(CFDDEM_TEST_DATA_DIR) / "lammps" / "style_cases";
  std::vector<fs::path> files;
  for (const auto &entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".case") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto &f : files) {
    try {
      const Case c = style_case::parse_file(f.string());
      for (const auto &check : style_case::known_checks())
        if (std::find(c.checks.begin(), c.checks.end(), check) != c.checks.end())
          out.push_back({c, check, "", test_name(c.name + "_" + check)});
    } catch (const std::exception &e) {
      out.push_back({{}, "", e.what(), test_name(f.stem().string() + "_parse")});
    }
  }
  return out;
}

class StyleCase : public ::testing::TestWithParam<CaseCheck> {};

TEST_P(StyleCase, Check)
{
  const CaseCheck &cc = GetParam();
  ASSERT_TRUE(cc.error.empty()) << cc.error;
  const Case &c = cc.c;
  std::cout << c.path << ": " << c.description << "\n";
  if (cc.check == "setup") check_setup(c);
  if (cc.check == "run") check_run(c);
  if (cc.check == "newton") check_newton(c);
  if (cc.check == "restart") check_restart(c, {});
  if (cc.check == "restart_periodic") {
    Variant periodic;
    periodic.boundary = "p p p";
    periodic.periodic_drift = true;
    check_restart(c, periodic);
  }
  if (cc.check == "data") check_data(c);
  if (cc.check == "ranks") check_ranks(c);
  if (cc.check == "reference") check_reference(c);
}

INSTANTIATE_TEST_SUITE_P(Cases, StyleCase, ::testing::ValuesIn(all_case_checks()),
                         [](const ::testing::TestParamInfo<CaseCheck> &info) {
                           return info.param.name;
                         });

// ---- the format's own failure paths ---------------------------------------------------------

std::string parse_error(const std::string &text)
{
  try {
    style_case::parse_text(text, "bad", "bad.case");
  } catch (const std::runtime_error &e) {
    return e.what();
  }
  return "";
}

TEST(StyleCaseFormat, ParsesKeysBlocksAndLists)
{
  const Case c = style_case::parse_text("# a comment\n"
                                        "description: two lines\n"
                                        "pair_commands: |\n"
                                        "  pair_style gran/jkr/bond\n"
                                        "\n"
                                        "    pair_coeff * * x\n"
                                        "steps: 20\n"
                                        "values: c_a[1] f_b\n"
                                        "expect: |\n"
                                        "  setup c_a[1] > 15\n"
                                        "checks: setup run\n",
                                        "ok", "ok.case");
  EXPECT_EQ(c.description, "two lines");
  EXPECT_EQ(c.pair_commands, "pair_style gran/jkr/bond\npair_coeff * * x\n");
  EXPECT_EQ(c.steps, 20);
  EXPECT_EQ(c.values, (std::vector<std::string>{"c_a[1]", "f_b"}));
  ASSERT_EQ(c.expectations.size(), 1u);
  EXPECT_TRUE(c.expectations[0].holds(16.0));
  EXPECT_FALSE(c.expectations[0].holds(15.0));
  EXPECT_EQ(c.checks, (std::vector<std::string>{"setup", "run"}));
}

TEST(StyleCaseFormat, MistakesAreRefusedWithWhatIsAccepted)
{
  const std::string ok = "pair_commands: |\n  pair_style x\n";
  EXPECT_NE(parse_error(ok + "chekcs: setup\n").find("unknown key 'chekcs' (did you mean 'checks'?)"),
            std::string::npos);
  EXPECT_NE(parse_error(ok + "checks: setup restrat\n").find("did you mean 'restart'"),
            std::string::npos);
  EXPECT_NE(parse_error(ok + "checks: reference\n").find("needs reference_pair_commands"),
            std::string::npos);
  EXPECT_NE(parse_error(ok + "steps: many\nchecks: run\n").find("bad.case:3: steps expects a number"),
            std::string::npos);
  EXPECT_NE(parse_error(ok + "checks: run\nexpect: |\n  later c_a > 1\n").find("setup|end"),
            std::string::npos);
  EXPECT_NE(parse_error(ok + "checks: run\nsteps: 3\nsteps: 4\n").find("given twice"),
            std::string::npos);
  EXPECT_NE(parse_error(ok).find("no checks"), std::string::npos);
  EXPECT_NE(parse_error("checks: run\n").find("nothing to test"), std::string::npos);
  EXPECT_NE(parse_error(ok + "checks: restart_periodic\n").find("${boundary}"), std::string::npos);
}

}    // namespace
