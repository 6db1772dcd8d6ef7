// The restart file format of pair gran/jkr/bond: a tag and a format version, then per type pair
// the law names of its pair_coeff line (normal, damping, tangential, rolling, twisting, cutoff)
// with their coefficient counts and values.
// (a) Round trip: forces and torques right after read_restart equal those of the uninterrupted
//     run to round-off, and again after a continuation, for three law combinations (two
//     materials mixed; tsuji damping with a given kt, rolling, twisting, a hertz/material type
//     and an explicit 1 2 line with its own cutoff; mass_velocity damping with a global cutoff),
//     in periodic and non-periodic boxes, with bonds intact and broken.
// (b) Damaged or foreign files: another format version, no tag (a file of the raw format from
//     before), an unknown law name, a wrong coefficient count, a bad coefficient value; each
//     stops read_restart with a message naming what differs.
#include "helpers/gran_pair_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using cfddem_test::LammpsInstance;
using gran_test::max_rel_diff;
using gran_test::PerAtom;

struct Combination {
  const char *name;
  const char *boundary;
  bool newton;
  int ntypes;
  const char *style_lines;
  bool bonds_break;    // the kicked atoms break some bonds before the restart
};

std::ostream &operator<<(std::ostream &out, const Combination &c) { return out << c.name; }

const Combination kCombinations[] = {
    {"two_materials_mixed_periodic", "p p p", true, 2,
     "pair_style gran/jkr/bond\n"
     "pair_coeff 1 1 jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5\n"
     "pair_coeff 2 2 jkr 4e6 2e7 0.2 0.5 damping viscoelastic tangential mindlin NULL 0.8 0.4\n",
     true},
    {"tsuji_rolling_twisting_explicit_pair_nonperiodic", "f f p", false, 2,
     "pair_style gran/jkr/bond\n"
     "pair_coeff 1 1 jkr 1e6 0.6 0.3 1.0 damping tsuji tangential mindlin 3e6 0.9 0.5 "
     "rolling sds 50 1e-3 0.1 twisting marshall\n"
     "pair_coeff 2 2 hertz/material 2e6 0.7 0.25 damping tsuji tangential mindlin NULL 0.7 0.3 "
     "rolling sds 40 2e-3 0.2 twisting marshall\n"
     "pair_coeff 1 2 jkr 1.5e6 0.8 0.28 0.7 damping tsuji tangential mindlin NULL 1.0 0.4 "
     "rolling sds 45 1e-3 0.15 twisting marshall cutoff 2.5e-3\n",
     true},
    {"mass_velocity_global_cutoff_nonperiodic", "f f f", true, 1,
     "pair_style gran/jkr/bond 2.2e-3\n"
     "pair_coeff * * jkr 1e6 300 0.3 1.0 damping mass_velocity tangential mindlin NULL 1.0 0.5\n",
     true},
};

constexpr int kBefore = 200;      // steps before the restart
constexpr int kContinue = 50;     // steps after it
constexpr double kTolerance = 1e-11;
constexpr double kToleranceContinued = 1e-9;

struct Forces {
  PerAtom f, t;
};

Forces forces(LammpsInstance &lmp) { return {lmp.per_atom("f"), lmp.per_atom("torque")}; }

std::string before_restart(const Combination &c)
{
  std::string s = gran_test::packing_setup(5, 5, 4, c.newton, 1e-3, c.boundary, c.ntypes) +
      c.style_lines + "pair_modify bond/form yes\ncompute bonds all gran/bonds\n"
      "thermo_style custom step c_bonds[1] c_bonds[2]\nrun 0 post no\n";
  if (c.bonds_break) s += "group kick id 37 62\nvelocity kick set 0 1.5 0 sum yes units box\n";
  return s + "run " + std::to_string(kBefore) + " post no\n";
}

class PairGranJkrBondRestartFormat : public ::testing::TestWithParam<Combination> {};

TEST_P(PairGranJkrBondRestartFormat, ForcesAfterReadRestartEqualTheUninterruptedRun)
{
  const Combination &c = GetParam();
  const std::string dir = cfddem_test::make_temp_dir("restart_format");
  const std::string file = dir + "/pair.restart";
  LammpsInstance lmp;
  lmp.commands(before_restart(c));
  const double intact = lmp.equal("c_bonds[1]"), broken = lmp.equal("c_bonds[2]");
  EXPECT_GT(intact, 0.0);
  if (c.bonds_break) EXPECT_GT(broken, 0.0) << "the kick should break bonds before the restart";
  lmp.command("write_restart " + file);
  lmp.command("run 0 post no");
  const Forces clean = forces(lmp);
  lmp.command("run " + std::to_string(kContinue) + " post no");
  const Forces clean_end = forces(lmp);

  lmp.commands("clear\ncfddem register\nread_restart " + file +
               "\ncomm_modify vel yes\nneighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\n"
               "fix integrate all nve/sphere\ncompute bonds all gran/bonds\n"
               "thermo_style custom step c_bonds[1] c_bonds[2]\nrun 0 post no\n");
  EXPECT_EQ(lmp.equal("c_bonds[1]"), intact);
  EXPECT_EQ(lmp.equal("c_bonds[2]"), broken);
  const Forces restarted = forces(lmp);
  lmp.command("run " + std::to_string(kContinue) + " post no");
  const Forces restarted_end = forces(lmp);

  const double df = max_rel_diff(restarted.f, clean.f), dt = max_rel_diff(restarted.t, clean.t);
  const double df_end = max_rel_diff(restarted_end.f, clean_end.f);
  const double dt_end = max_rel_diff(restarted_end.t, clean_end.t);
  std::cout << c.name << ": bonds intact " << intact << " broken " << broken
            << "; after read_restart force " << df << " torque " << dt << "; after " << kContinue
            << " steps force " << df_end << " torque " << dt_end << "\n";
  EXPECT_LT(df, kTolerance);
  EXPECT_LT(dt, kTolerance);
  EXPECT_LT(df_end, kToleranceContinued);
  EXPECT_LT(dt_end, kToleranceContinued);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Laws, PairGranJkrBondRestartFormat, ::testing::ValuesIn(kCombinations),
                         [](const auto &info) { return std::string(info.param.name); });

// ---- (b) damaged and foreign files ----

using Bytes = std::vector<char>;

Bytes read_bytes(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string &path, const Bytes &b)
{
  std::ofstream out(path, std::ios::binary);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

// Offset of the only occurrence of what in b (the test fails when there is not exactly one).
size_t find_once(const Bytes &b, const std::string &what)
{
  std::vector<size_t> at;
  for (auto it = b.begin(); (it = std::search(it, b.end(), what.begin(), what.end())) != b.end(); ++it)
    at.push_back(static_cast<size_t>(it - b.begin()));
  EXPECT_EQ(at.size(), 1u) << "occurrences of a marker in the restart file";
  return at.empty() ? 0 : at.front();
}

// Offset of the first occurrence of what in b.
size_t find_first(const Bytes &b, const std::string &what)
{
  const auto it = std::search(b.begin(), b.end(), what.begin(), what.end());
  EXPECT_NE(it, b.end()) << "a marker is missing from the restart file";
  return it == b.end() ? 0 : static_cast<size_t>(it - b.begin());
}

// A name as the file stores it: int length, then the characters.
std::string stored_word(const std::string &w)
{
  const int32_t n = static_cast<int32_t>(w.size());
  return std::string(reinterpret_cast<const char *>(&n), sizeof(n)) + w;
}

class PairGranJkrBondRestartFormatErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite()
  {
    dir = new std::string(cfddem_test::make_temp_dir("restart_format_errors"));
    LammpsInstance lmp;
    lmp.commands(gran_test::packing_setup(3, 3, 1, true, 1e-3, "p p p", 2) +
                 "pair_style gran/jkr/bond\n"
                 "pair_coeff 1 1 jkr 1e6 1e7 0.3 1.0 tangential mindlin NULL 1.0 0.5\n"
                 "pair_coeff 2 2 hertz/material 2e6 1e7 0.3 tangential mindlin 4e6 1.0 0.5\n"
                 "pair_coeff 1 2 hertz/material 1.5e6 1e7 0.3 tangential mindlin NULL 1.0 0.5\n"
                 "pair_modify bond/form yes\nrun 0 post no\nwrite_restart " + *dir + "/good.restart\n");
  }
  static void TearDownTestSuite()
  {
    std::filesystem::remove_all(*dir);
    delete dir;
  }

  // read_restart of the good file after patch(), in lmp_cfddem; returns its output.
  template <typename Patch> std::string read_patched(Patch patch, bool expect_error = true)
  {
    Bytes b = read_bytes(*dir + "/good.restart");
    EXPECT_FALSE(b.empty());
    patch(b);
    const std::string path = *dir + "/patched.restart";
    write_bytes(path, b);
    const auto p = cfddem_test::run_lmp("cfddem register\nread_restart " + path + "\ncomm_modify vel yes\nneighbor 2e-4 bin\n"
        "run 0 post no\nprint \"READ OK\"\n", {}, 1, 120, cfddem_test::Workdir::remove);
    if (expect_error) EXPECT_NE(p.exit_code, 0) << p.output();
    else EXPECT_EQ(p.exit_code, 0) << p.output();
    return p.output();
  }

  static std::string *dir;
};

std::string *PairGranJkrBondRestartFormatErrors::dir = nullptr;

TEST_F(PairGranJkrBondRestartFormatErrors, UnchangedFileIsRead)
{
  const std::string out = read_patched([](Bytes &) {}, false);
  EXPECT_NE(out.find("READ OK"), std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, OtherFormatVersionIsRefusedWithBothVersions)
{
  const std::string out = read_patched([](Bytes &b) {
    const size_t at = find_once(b, "GJKRBOND") + 8;
    const int32_t version = 3;
    std::memcpy(&b[at], &version, sizeof(version));
  });
  EXPECT_NE(out.find("the restart file has format version 3, this build reads version 2 only"),
            std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, FileWithoutTagIsRefusedAsOldOrDamaged)
{
  const std::string out = read_patched([](Bytes &b) {
    // the raw format began with the global cutoff (-1: from the radii)
    const size_t at = find_once(b, "GJKRBOND");
    const double cutoff = -1.0;
    std::memcpy(&b[at], &cutoff, sizeof(cutoff));
  });
  EXPECT_NE(out.find("the restart file has no format tag"), std::string::npos) << out;
  EXPECT_NE(out.find("reads format 2 only"), std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, UnknownLawNameIsRefusedByName)
{
  const std::string out = read_patched([](Bytes &b) {
    b[find_once(b, stored_word("jkr")) + 6] = 'x';    // jkr -> jkx
  });
  EXPECT_NE(out.find("read_restart: pair gran/jkr/bond types 1 1: unknown normal law 'jkx' in "
                     "the restart file (this build knows jkr, hertz/material)"),
            std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, UnknownDampingNameIsRefusedByName)
{
  const std::string out = read_patched([](Bytes &b) {
    b[find_first(b, stored_word("viscoelastic")) + 4] = 'V';    // that of types 1 1
  });
  EXPECT_NE(out.find("types 1 1: unknown damping law 'Viscoelastic' in the restart file (this "
                     "build knows velocity, mass_velocity, viscoelastic, tsuji)"),
            std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, CorruptedSlotWordIsRefused)
{
  const std::string out = read_patched([](Bytes &b) {
    b[find_first(b, stored_word("twisting")) + 4] = 'T';    // the twisting slot of types 1 1
  });
  EXPECT_NE(out.find("types 1 1: the restart file has 'Twisting' where this build expects the "
                     "twisting law"),
            std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, WrongCoefficientCountIsRefusedWithTheExpectedOnes)
{
  const std::string out = read_patched([](Bytes &b) {
    const size_t at = find_once(b, stored_word("jkr")) + 7;
    const int32_t count = 5;
    std::memcpy(&b[at], &count, sizeof(count));
  });
  EXPECT_NE(out.find("types 1 1: the normal law 'jkr' has 5 coefficients in the restart file, "
                     "this build expects 4 (E eta_n0 nu gamma)"),
            std::string::npos) << out;
}

TEST_F(PairGranJkrBondRestartFormatErrors, BadCoefficientValueIsRefusedByName)
{
  const std::string out = read_patched([](Bytes &b) {
    // E of types 1 1 (the first value after the jkr count) made negative
    const size_t at = find_once(b, stored_word("jkr")) + 11;
    const double e = -1e6;
    std::memcpy(&b[at], &e, sizeof(e));
  });
  EXPECT_NE(out.find("read_restart: pair gran/jkr/bond types 1 1: Young's modulus E (Pa) must be "
                     "> 0, got -1000000"),
            std::string::npos) << out;
}

}    // namespace
