// LAMMPS-style reference test of pair gran/jkr/bond: a bonded periodic packing with rolling
// and twisting resistance, stretched until bonds break; forces and torques after setup and
// after N steps, positions and bond counts against the stored reference
// (tests/lammps/reference/pair_gran_jkr_bond.ref), and continued exactly across
// write_restart/read_restart with the ghost cutoff of the uninterrupted run. (Newton on and
// off for a stretched packing with rolling and twisting: the style case jkr_bonds_breaking.)
//
// Provenance of the reference: it is not written by pair gran/jkr/bond. CFDDEM_REGENERATE=1
// runs the generator below: the same packing and stretch with LAMMPS `pair granular` and the
// same pair_coeff line (jkr + mindlin + rolling sds + twisting marshall: while bonds hold
// the same contact law), and counts bonds at every step (a fix external callback) by the
// closed-form criterion: a bond is every pair in contact at setup, broken for good once its
// separation exceeds Ri + Rj + delta_po, delta_po = (3 pi^2 gamma^2 R*/(16 E*^2))^(1/3).
// The two styles differ only when a broken pair touches again (pair granular re-forms
// cohesion) or a twist slips the way the doc page describes; the generator checks that no
// broken pair touches again and writes the file only then. A second test reruns the
// generator and checks the stored file still is what pair granular gives (so a LAMMPS
// update that changes pair granular shows up as such).
#include "helpers/gran_pair_helpers.h"
#include "helpers/jkr_closed_forms.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix_external.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

namespace {

using cfddem_test::LammpsInstance;
using gran_test::max_rel_diff;
using gran_test::PerAtom;

const std::string kReference =
    std::string(CFDDEM_TEST_DATA_DIR) + "/lammps/reference/pair_gran_jkr_bond.ref";
constexpr int kSteps = 1500;

constexpr double kE = 1e6, kNu = 0.3, kGamma = 1.0;
const std::string kCoeff = "jkr 1e6 1e7 0.3 1.0 damping viscoelastic tangential mindlin NULL 1.0 0.5 "
                           "rolling sds 50.0 1e-3 0.1 twisting marshall";

// Bonded packing, then the periodic box stretched along x (strain rate 20 1/s) so that bonds
// break on the way. pair granular needs no bond/form: its jkr contacts are cohesive.
void setup(LammpsInstance &lmp, bool newton, const std::string &style = "gran/jkr/bond")
{
  lmp.commands(gran_test::packing_setup(4, 4, 3, newton, 1e-3));
  lmp.commands(gran_test::pair_lines(style, kCoeff));
  if (style == "gran/jkr/bond")
    lmp.commands("pair_modify bond/form yes\ncompute bonds all gran/bonds\n"
                 "thermo_style custom step c_bonds[1] c_bonds[2]\n");
  lmp.commands("thermo 100\nrun 0\nfix stretch all deform 1 x erate 20 remap x\n");
}

PerAtom bond_counts(LammpsInstance &lmp)
{
  return {{0, {lmp.equal("c_bonds[1]"), lmp.equal("c_bonds[2]"), 0.0}}};
}

std::map<std::string, PerAtom> record(bool newton)
{
  LammpsInstance lmp;
  setup(lmp, newton);
  std::map<std::string, PerAtom> out;
  lmp.command("run 0");
  out["f_setup"] = lmp.per_atom("f");
  out["t_setup"] = lmp.per_atom("torque");
  out["bonds_setup"] = bond_counts(lmp);
  lmp.command("run " + std::to_string(kSteps));
  out["f_run"] = lmp.per_atom("f");
  out["t_run"] = lmp.per_atom("torque");
  out["x_run"] = lmp.per_atom("x");
  out["bonds_run"] = bond_counts(lmp);
  return out;
}

// The generator: pair granular, bonds counted by the closed-form pull-off criterion.
struct BondTracker {
  std::set<std::pair<int, int>> intact, broken;
  int recontacts = 0;
  // separation and contact distance of atoms with IDs a, b (minimum image)
  static std::pair<double, double> distance(LammpsInstance &lmp, int a, int b)
  {
    LAMMPS_NS::Atom *atom = lmp.lmp()->atom;
    const int i = atom->map(a), j = atom->map(b);
    double d[3] = {atom->x[i][0] - atom->x[j][0], atom->x[i][1] - atom->x[j][1],
                   atom->x[i][2] - atom->x[j][2]};
    lmp.lmp()->domain->minimum_image(d[0], d[1], d[2]);
    return {std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), atom->radius[i] + atom->radius[j]};
  }
  static double pulloff(LammpsInstance &lmp, int a, int b)
  {
    LAMMPS_NS::Atom *atom = lmp.lmp()->atom;
    const double ri = atom->radius[atom->map(a)], rj = atom->radius[atom->map(b)];
    return jkr_test::pulloff_distance(jkr_test::effective_radius(ri, rj),
                                      jkr_test::effective_modulus(kE, kNu, kE, kNu), kGamma);
  }
  void bond_touching(LammpsInstance &lmp)
  {
    const int n = static_cast<int>(lmp.lmp()->atom->natoms);
    for (int a = 1; a <= n; a++)
      for (int b = a + 1; b <= n; b++) {
        const auto [r, contact] = distance(lmp, a, b);
        if (r < contact) intact.insert({a, b});
      }
  }
  void step(LammpsInstance &lmp)
  {
    for (auto it = intact.begin(); it != intact.end();) {
      const auto [r, contact] = distance(lmp, it->first, it->second);
      if (r >= contact + pulloff(lmp, it->first, it->second)) {
        broken.insert(*it);
        it = intact.erase(it);
      } else
        ++it;
    }
    for (const auto &p : broken)
      if (distance(lmp, p.first, p.second).first < distance(lmp, p.first, p.second).second) recontacts++;
  }
  PerAtom counts() const
  {
    return {{0, {double(intact.size()), double(broken.size()), 0.0}}};
  }
};

std::map<std::string, PerAtom> generate()
{
  LammpsInstance lmp;
  setup(lmp, true, "granular");
  std::map<std::string, PerAtom> out;
  lmp.command("run 0");
  out["f_setup"] = lmp.per_atom("f");
  out["t_setup"] = lmp.per_atom("torque");
  BondTracker bonds;
  bonds.bond_touching(lmp);
  out["bonds_setup"] = bonds.counts();
  // count at every step, from the positions the step's forces were computed at
  lmp.command("fix track all external pf/callback 1 1");
  auto *track = dynamic_cast<LAMMPS_NS::FixExternal *>(
      lmp.lmp()->modify->fix[lmp.lmp()->modify->find_fix("track")]);
  struct Context {
    LammpsInstance *lmp;
    BondTracker *bonds;
  } context{&lmp, &bonds};
  track->set_callback(
      [](void *ptr, LAMMPS_NS::bigint, int, LAMMPS_NS::tagint *, double **, double **) {
        auto *c = static_cast<Context *>(ptr);
        if (!c->lmp->lmp()->update->setupflag) c->bonds->step(*c->lmp);
      },
      &context);
  lmp.command("run " + std::to_string(kSteps));
  EXPECT_EQ(bonds.recontacts, 0) << "a broken pair touched again: pair granular is no reference then";

  out["f_run"] = lmp.per_atom("f");
  out["t_run"] = lmp.per_atom("torque");
  out["x_run"] = lmp.per_atom("x");
  out["bonds_run"] = bonds.counts();
  return out;
}

void expect_blocks_equal(const std::map<std::string, PerAtom> &a,
                         const std::map<std::string, PerAtom> &b, double tol)
{
  ASSERT_EQ(a.size(), b.size());
  for (const auto &[name, block] : b) {
    ASSERT_TRUE(a.count(name)) << name;
    if (name.rfind("bonds", 0) == 0)
      EXPECT_EQ(a.at(name).at(0), block.at(0)) << name;
    else
      EXPECT_LT(max_rel_diff(a.at(name), block), tol) << name;
  }
}

const char *kProvenance =
    "pair gran/jkr/bond reference, NOT written by pair gran/jkr/bond: forces, torques and\n"
    "positions from LAMMPS pair granular (same pair_coeff line), bond counts from the\n"
    "closed-form pull-off criterion; regenerate with CFDDEM_REGENERATE=1 (generate() in\n"
    "tests/lammps/test_pair_gran_jkr_bond_reference.cpp)";

TEST(PairGranJkrBondReference, ForcesMatchStoredReference)
{
  if (std::getenv("CFDDEM_REGENERATE")) {
    const auto ref = generate();
    if (!::testing::Test::HasFailure()) gran_test::write_reference(kReference, ref, kProvenance);
    GTEST_SKIP() << "reference regenerated from pair granular: " << kReference;
  }
  ASSERT_TRUE(std::filesystem::exists(kReference)) << "missing " << kReference
                                                   << " (run with CFDDEM_REGENERATE=1)";
  const auto stored = gran_test::read_reference(kReference);
  // the scenario exercises both regimes: bonds at setup, some broken by the end
  const auto &setup_bonds = stored.at("bonds_setup").at(0);
  const auto &run_bonds = stored.at("bonds_run").at(0);
  EXPECT_GT(setup_bonds[0], 80.0);
  EXPECT_EQ(setup_bonds[1], 0.0);
  EXPECT_GT(run_bonds[1], 5.0);
  EXPECT_GT(run_bonds[0], 0.0);
  EXPECT_EQ(run_bonds[0] + run_bonds[1], setup_bonds[0]);
  expect_blocks_equal(record(true), stored, 1e-9);
}

TEST(PairGranJkrBondReference, StoredReferenceIsWhatPairGranularGives)
{
  if (std::getenv("CFDDEM_REGENERATE")) GTEST_SKIP();
  expect_blocks_equal(generate(), gran_test::read_reference(kReference), 1e-12);
}

TEST(PairGranJkrBondReference, RestartContinuesExactly)
{
  const std::string dir = std::filesystem::temp_directory_path() / "gran_jkr_bond_restart";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/packing.restart";
  const int first = kSteps / 2, second = kSteps - first;

  PerAtom f_restart, t_restart, f_end, x_end;
  double cut_uninterrupted = 0.0;
  PerAtom bonds_restart, bonds_end;
  {
    LammpsInstance lmp;
    setup(lmp, true);
    lmp.command("run " + std::to_string(first));
    lmp.command("write_restart " + file);
    lmp.command("run 0");
    f_restart = lmp.per_atom("f");
    t_restart = lmp.per_atom("torque");
    bonds_restart = bond_counts(lmp);
    cut_uninterrupted = lmp.lmp()->comm->get_comm_cutoff();
    lmp.command("run " + std::to_string(second));
    f_end = lmp.per_atom("f");
    x_end = lmp.per_atom("x");
    bonds_end = bond_counts(lmp);
  }
  ASSERT_GT(bonds_restart.at(0)[1], 0.0) << "some bonds should have broken before the restart";
  {
    LammpsInstance lmp;
    lmp.commands("read_restart " + file + "\n"
                 "comm_modify vel yes\nneighbor 2e-4 bin\nneigh_modify delay 0 every 1 check yes\n"
                 "fix integrate all nve/sphere\nfix stretch all deform 1 x erate 20 remap x\n"
                 "compute bonds all gran/bonds\nthermo_style custom step c_bonds[1] c_bonds[2]\nrun 0\n");
    EXPECT_DOUBLE_EQ(lmp.lmp()->comm->get_comm_cutoff(), cut_uninterrupted);
    EXPECT_GT(lmp.lmp()->atom->nghost, 0) << "no ghost atoms after read_restart";
    EXPECT_LT(max_rel_diff(lmp.per_atom("f"), f_restart), 1e-13);
    EXPECT_LT(max_rel_diff(lmp.per_atom("torque"), t_restart), 1e-13);
    EXPECT_EQ(bond_counts(lmp).at(0), bonds_restart.at(0));
    lmp.command("run " + std::to_string(second));
    EXPECT_LT(max_rel_diff(lmp.per_atom("f"), f_end), 1e-11);
    EXPECT_LT(max_rel_diff(lmp.per_atom("x"), x_end), 1e-14);
    EXPECT_EQ(bond_counts(lmp).at(0), bonds_end.at(0));
  }
  std::filesystem::remove_all(dir);
}

}    // namespace
