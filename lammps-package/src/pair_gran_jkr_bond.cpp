// pair_style gran/jkr/bond. Contact laws (one part each in gran_laws/, and the doc page):
//   bonded pairs: JKR normal force, Mindlin tangential, optional SDS rolling and Marshall
//     twisting, all as LAMMPS pair granular "jkr ... tangential mindlin" computes them;
//   other pairs: the same with gamma = 0 (Hertz-Mindlin, no cohesion).
// History per pair (fix GRAN_JKR_BOND_HISTORY, a neighbor-history fix), each law's values in
// turn: tangential displacement (3), rolling (3, optional), twisting (1, optional), then the
// normal law's bond state (1: 1 = bonded, 0 = not) and the square root of the JKR contact
// radius of the last step (a warm start for the next, not a physical state). The list of
// broken pairs is kept replicated on every rank (it changes rarely) so that no later bond/form
// can re-bond them, whatever happened to their neighbor history since.
#include "pair_gran_jkr_bond.h"

#include "fix_gran_jkr_bond_history.h"
#include "gran_contact_laws.h"
#include "gran_jkr_bond_batch.h"
#include "gran_jkr_bond_batch_avx2.h"
#include "gran_jkr_bond_kernels.h"
#include "style_registry.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

using namespace LAMMPS_NS;
using cfddem::gran::kPi;

CFDDEM_PAIR_STYLE("gran/jkr/bond", PairGranJKRBond,
                  "JKR-bonded granular contacts, irreversible breakage, Hertz-Mindlin otherwise");

namespace {

constexpr double kFrameEpsilon = 1e-10;    // as pair granular: skip negligible re-projections
const char *const kHistoryFixId = "NEIGH_HISTORY_GRAN_JKR_BOND";
const char *const kDummyFixId = "NEIGH_HISTORY_GRAN_JKR_BOND_DUMMY";
const char *const kSupportedWords =
    "jkr E eta_n0 nu gamma | hertz/material E eta_n0 nu | damping "
    "velocity|mass_velocity|viscoelastic|tsuji | tangential mindlin kt|NULL xgammat mu | "
    "rolling none|sds kR gammaR muR | twisting none|marshall | cutoff VALUE";

Fix *create_history_fix(LAMMPS *lmp, int narg, char **arg)
{
  return new FixGranJKRBondHistory(lmp, narg, arg);
}

}    // namespace

/* ---------------------------------------------------------------------- */

PairGranJKRBond::PairGranJKRBond(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  beyond_contact = 1;    // bonded pairs interact beyond r = Ri + Rj: keep their history
  nondefault_history_transfer = 1;    // the bond state must not change sign i <-> j
  dt = update->dt;
  // placeholder so the history fix keeps this position in the fix list (as pair granular)
  modify->add_fix(std::string(kDummyFixId) + " all DUMMY");
}

PairGranJKRBond::~PairGranJKRBond()
{
  if (fix_history)
    modify->delete_fix(kHistoryFixId);
  else if (modify->find_fix(kDummyFixId) >= 0)
    modify->delete_fix(kDummyFixId);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

/* ---------------------------------------------------------------------- */

uint64_t PairGranJKRBond::pair_key(tagint a, tagint b)
{
  const uint64_t lo = static_cast<uint64_t>(std::min(a, b));
  const uint64_t hi = static_cast<uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

void PairGranJKRBond::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  ntypes1 = n + 1;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) setflag[i][j] = 0;
  input.assign(ntypes1 * ntypes1, CoeffInput{});
  contact.assign(ntypes1 * ntypes1, Contact{});
  cut_type.assign(ntypes1 * ntypes1, -1.0);
  maxrad.assign(ntypes1, 0.0);
}

/* ---------------------------------------------------------------------- */

void PairGranJKRBond::settings(int narg, char **arg)
{
  if (narg > 1)
    error->all(FLERR, "pair_style gran/jkr/bond: expected at most one argument (a global "
                      "cutoff in m), got {}", narg);
  cutoff_global = -1.0;
  if (narg == 1) {
    cutoff_global = utils::numeric(FLERR, arg[0], false, lmp);
    if (cutoff_global <= 0.0)
      error->all(FLERR, "pair_style gran/jkr/bond: cutoff must be > 0 m, got {}", arg[0]);
  }
}

/* ---------------------------------------------------------------------- */

void PairGranJKRBond::parse_coeff_words(int narg, char **arg, CoeffInput &in)
{
  namespace law = cfddem::gran;
  in = CoeffInput{};

  auto need = [&](int iarg, int count, const char *what) {
    if (iarg + count >= narg)
      error->all(FLERR, "pair_coeff gran/jkr/bond: '{}' needs {} values ({})", arg[iarg],
                 count, what);
  };
  // the values of sub-model `model`, named by `names`, from arg[first] on (the first `skip`
  // of them taken already)
  auto numbers = [&](const char *model, const char *names, int first, double *out, int skip) {
    const std::vector<std::string> name = utils::split_words(names);
    const int count = static_cast<int>(name.size());
    for (int k = skip; k < count; k++) {
      const char *word = arg[first + k];
      char *end = nullptr;
      out[k] = std::strtod(word, &end);
      if (end == word || *end != '\0' || !std::isfinite(out[k]))
        error->all(FLERR, "pair_coeff gran/jkr/bond: '{}' expects {} value{} ({}): {} is '{}', "
                          "not a number{}", model, count, count == 1 ? "" : "s", names, name[k],
                   word, std::isalpha(static_cast<unsigned char>(word[0])) ? " (a value missing?)" : "");
    }
  };

  int iarg = 2;
  while (iarg < narg) {
    const std::string word = arg[iarg];
    const int normal = law::normal_model(arg[iarg]);
    if (normal >= 0) {
      const law::NormalLawSpec &spec = law::normal_spec(normal);
      const int count = law::normal_value_count(normal);
      need(iarg, count, spec.values);
      double v[4];
      numbers(arg[iarg], spec.values, iarg + 1, v, 0);
      in.normal = law::normal_input(normal, v);
      iarg += 1 + count;
    } else if (word == "hooke" || word == "hertz" || word == "dmt") {
      error->all(FLERR, "pair_coeff gran/jkr/bond: normal model '{}' is not supported (use jkr "
                        "E eta_n0 nu gamma, or hertz/material E eta_n0 nu for types that never "
                        "bond)", word);
    } else if (word == "damping") {
      need(iarg, 1, law::kDampingNames);
      in.damping = law::damping_law(arg[iarg + 1]);
      if (in.damping < 0)
        error->all(FLERR, "pair_coeff gran/jkr/bond: unknown damping model '{}' (use {})",
                   arg[iarg + 1], law::kDampingNames);
      iarg += 2;
    } else if (word == "tangential") {
      const std::string what = std::string(law::Mindlin::kName) + " " + law::Mindlin::kValues;
      need(iarg, 1, what.c_str());
      const std::string model = arg[iarg + 1];
      if (model != law::Mindlin::kName)
        error->all(FLERR, "pair_coeff gran/jkr/bond: tangential model '{}' is not supported "
                          "(use tangential {})", model, what);
      need(iarg, 4, what.c_str());
      in.tangential.model = TANGENTIAL_MINDLIN;
      double v[3];
      const bool null_kt = strcmp(arg[iarg + 2], "NULL") == 0;
      numbers("tangential mindlin", law::Mindlin::kValues, iarg + 2, v, null_kt ? 1 : 0);
      in.tangential.kt = null_kt ? -1.0 : v[0];
      if (!null_kt && !(in.tangential.kt > 0.0))
        error->all(FLERR, "pair_coeff gran/jkr/bond: tangential stiffness kt (Pa) must be > 0 "
                          "(or NULL for 8 G*), got {}", in.tangential.kt);
      in.tangential.xgammat = v[1];
      in.tangential.mu = v[2];
      iarg += 5;
    } else if (word == "rolling") {
      const std::string what = std::string(law::RollingSds::kName) + " " + law::RollingSds::kValues;
      need(iarg, 1, ("none or " + what).c_str());
      const std::string model = arg[iarg + 1];
      if (model == "none") {
        in.rolling = law::RollingInput{};
        iarg += 2;
      } else if (model == law::RollingSds::kName) {
        need(iarg, 4, what.c_str());
        double v[3];
        numbers("rolling sds", law::RollingSds::kValues, iarg + 2, v, 0);
        in.rolling = {ROLL_SDS, v[0], v[1], v[2]};
        iarg += 5;
      } else
        error->all(FLERR, "pair_coeff gran/jkr/bond: unknown rolling model '{}' (use none or "
                          "{})", model, what);
    } else if (word == "twisting") {
      need(iarg, 1, "none or marshall");
      const std::string model = arg[iarg + 1];
      if (model == "none") in.twisting = TWIST_NONE;
      else if (model == law::TwistingMarshall::kName) in.twisting = TWIST_MARSHALL;
      else
        error->all(FLERR, "pair_coeff gran/jkr/bond: twisting model '{}' is not supported (use "
                          "none or marshall)", model);
      iarg += 2;
    } else if (word == "cutoff") {
      need(iarg, 1, "a cutoff in m");
      numbers("cutoff", "VALUE", iarg + 1, &in.cutoff, 0);
      if (!(in.cutoff > 0.0))
        error->all(FLERR, "pair_coeff gran/jkr/bond: cutoff (m) must be > 0, got {}", in.cutoff);
      iarg += 2;
    } else if (word == "limit_damping") {
      error->all(FLERR, "pair_coeff gran/jkr/bond: limit_damping is not supported (as in pair "
                        "granular it cannot be combined with a cohesive jkr model)");
    } else {
      error->all(FLERR, "pair_coeff gran/jkr/bond: unknown keyword '{}' (accepted: {})", word,
                 kSupportedWords);
    }
  }
  if (in.normal.model < 0)
    error->all(FLERR, "pair_coeff gran/jkr/bond: a normal model is required (jkr E eta_n0 nu "
                      "gamma, or hertz/material E eta_n0 nu)");
  if (in.tangential.model < 0)
    error->all(FLERR, "pair_coeff gran/jkr/bond: a tangential model is required (tangential "
                      "mindlin kt|NULL xgammat mu)");
  validate_coeffs(in, "pair_coeff gran/jkr/bond");
}

// The ranges of the coefficients, each law checking its own, for pair_coeff and for restart
// files (who: the prefix of the messages).
void PairGranJKRBond::validate_coeffs(const CoeffInput &in, const std::string &who)
{
  namespace law = cfddem::gran;
  const std::string message = law::first_error(
      {law::check_normal(in.normal), law::check_damping(in.damping, in.normal.eta),
       law::Mindlin::check(in.tangential), law::RollingSds::check(in.rolling),
       in.cutoff == -1.0 ? std::string() : law::check_positive(in.cutoff, "cutoff (m)")});
  if (!message.empty()) error->all(FLERR, "{}: {}", who, message);
}

void PairGranJKRBond::coeff(int narg, char **arg)
{
  if (narg < 2)
    error->all(FLERR, "pair_coeff gran/jkr/bond: expected 'I J' followed by sub-models ({})",
               kSupportedWords);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  CoeffInput in;
  parse_coeff_words(narg, arg, in);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      input[i * ntypes1 + j] = input[j * ntypes1 + i] = in;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "pair_coeff gran/jkr/bond: no type pairs in '{} {}'", arg[0], arg[1]);
}

/* ----------------------------------------------------------------------
   Kernel coefficients of every type pair. Unset pairs mix, each law by its own rule
   (gran_laws/): E* and G* from both materials (E* = [(1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j]^-1,
   G* likewise, Mindlin 1949), the other coefficients by geometric mean (see the doc page on
   how pair granular differs).
------------------------------------------------------------------------- */

void PairGranJKRBond::setup_contacts()
{
  namespace law = cfddem::gran;
  const int n = atom->ntypes;
  // type pairs with coefficients, given or mixed (as a pair_style hybrid sub-style this style
  // may have none for some types; those pairs are never asked of it)
  std::vector<char> have(ntypes1 * ntypes1, 0);
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      const CoeffInput &ii = input[i * ntypes1 + i];
      const CoeffInput &jj = input[j * ntypes1 + j];
      if (!setflag[i][j] && !(setflag[i][i] && setflag[j][j])) continue;
      have[i * ntypes1 + j] = 1;
      Contact c;
      CoeffInput ij;
      if (setflag[i][j]) {
        ij = input[i * ntypes1 + j];
        const law::NormalInput &m = ij.normal;
        c.normal = law::NormalLaw::of(m);
        c.eta = law::damping_prefactor(ij.damping, m.eta);
        c.tangential = law::Mindlin::of(ij.tangential, m.e, m.nu);
        c.rolling = law::RollingSds::of(ij.rolling);
      } else {
        if (ii.normal.model != jj.normal.model || ii.damping != jj.damping ||
            ii.tangential.model != jj.tangential.model || ii.rolling.model != jj.rolling.model ||
            ii.twisting != jj.twisting)
          error->all(FLERR, "pair gran/jkr/bond: types {} and {} use different sub-models and "
                            "cannot be mixed: set pair_coeff {} {} explicitly", i, j, i, j);
        const law::NormalInput &mi = ii.normal, &mj = jj.normal;
        // the mixed input keeps the first type's material (E* and G* come from both)
        ij = ii;
        ij.normal.eta = law::geometric_mean(mi.eta, mj.eta);
        ij.normal.gamma = law::geometric_mean(mi.gamma, mj.gamma);
        ij.rolling = law::RollingSds::mix(ii.rolling, jj.rolling);
        ij.cutoff = -1.0;
        c.normal = law::NormalLaw::mix(mi, mj);
        c.eta = law::mix_damping_prefactor(ij.damping, mi.eta, mj.eta);
        c.tangential = law::Mindlin::mix(ii.tangential, mi.e, mi.nu, jj.tangential, mj.e, mj.nu,
                                         &ij.tangential.kt);
        ij.tangential.xgammat = c.tangential.xgammat;
        ij.tangential.mu = c.tangential.mu;
        c.rolling = law::RollingSds::of(ij.rolling);
        input[i * ntypes1 + j] = input[j * ntypes1 + i] = ij;
      }
      contact[i * ntypes1 + j] = contact[j * ntypes1 + i] = c;
      cut_type[i * ntypes1 + j] = cut_type[j * ntypes1 + i] = ij.cutoff;
    }

  // the kernel is specialised on these, so they must agree over all type pairs
  int fi = 0, fj = 0;
  for (int i = 1; i <= n && !fi; i++)
    for (int j = i; j <= n && !fi; j++)
      if (have[i * ntypes1 + j]) fi = i, fj = j;
  if (!fi)
    error->all(FLERR, "pair gran/jkr/bond: no pair coefficients (pair_coeff I J followed by "
                      "sub-models: {})", kSupportedWords);
  const CoeffInput &first = input[fi * ntypes1 + fj];
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      if (!have[i * ntypes1 + j]) continue;
      const CoeffInput &ij = input[i * ntypes1 + j];
      if (ij.damping != first.damping)
        error->all(FLERR, "pair gran/jkr/bond: all type pairs must use the same damping model "
                          "(types {} {} use {}, types {} {} use {})", fi, fj,
                   cfddem::gran::damping_name(first.damping), i, j,
                   cfddem::gran::damping_name(ij.damping));
      if (ij.rolling.model != first.rolling.model || ij.twisting != first.twisting)
        error->all(FLERR, "pair gran/jkr/bond: all type pairs must use the same rolling and "
                          "twisting models (types {} {} differ from types {} {})", i, j, fi, fj);
    }
  damping_model = first.damping;
  rolling = first.rolling.model == ROLL_SDS;
  twisting = first.twisting == TWIST_MARSHALL;

  // one set of coefficients for every type pair in use: the kernel needs no per-pair lookup
  uniform_contact = fi * ntypes1 + fj;
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++)
      if (!have[std::min(i, j) * ntypes1 + std::max(i, j)] ||
          !(contact[i * ntypes1 + j] == contact[uniform_contact]))
        uniform_contact = -1;
}

/* ---------------------------------------------------------------------- */

void PairGranJKRBond::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "pair gran/jkr/bond requires atom attributes radius and rmass (atom_style "
                      "sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair gran/jkr/bond requires ghost atoms to store velocity (comm_modify "
                      "vel yes)");
  if (!atom->tag_enable)
    error->all(FLERR, "pair gran/jkr/bond requires atom IDs");

  setup_contacts();

  // The history of a pair, each law's values in turn: tangential, rolling and twisting when
  // on, then the normal law's bond state and root guess.
  namespace law = cfddem::gran;
  roll_index = law::Mindlin::kHistory;
  twist_index = roll_index + rolling * law::RollingSds::kHistory;
  bond_index = twist_index + twisting * law::TwistingMarshall::kHistory;
  guess_index = bond_index + 1;
  size_history = bond_index + law::kNormalHistory;
  // History seen from the partner: each law says whether its values change sign under i <-> j
  // (the tangential displacement does; the rolling displacement R* (w_i - w_j) x n and the twist
  // angle (w_i - w_j).n do not, both factors changing sign; nor do the bond state and guess).
  transfer_factor.assign(size_history, 1.0);
  for (int k = 0; k < law::Mindlin::kHistory; ++k) transfer_factor[k] = law::Mindlin::kSwapSign;
  for (int k = 0; k < rolling * law::RollingSds::kHistory; ++k)
    transfer_factor[roll_index + k] = law::RollingSds::kSwapSign;
  if (twisting) transfer_factor[twist_index] = law::TwistingMarshall::kSwapSign;

  static const auto table = kernel_table(std::make_index_sequence<32>{});
  static const auto batched = batched_table(std::make_index_sequence<16>{});
  const int newton = force->newton_pair ? 1 : 0;
  if (uniform_contact >= 0 && !rolling && !twisting) {
    if (!batch) batch = std::make_unique<cfddem::gran::Batch>();
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    const int avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 1 : 0;
#else
    const int avx2 = 0;
#endif
    kernel = batched[avx2 * 8 + damping_model * 2 + newton];
    batched_kernel = true;
  } else {
    kernel = table[damping_model * 8 + rolling * 4 + twisting * 2 + newton];
    batched_kernel = false;
  }

  int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;

  dt = update->dt;

  if (fix_history == nullptr) {
    // our own history fix (exact restart files), known to LAMMPS only through this pair style
    (*modify->fix_map)[FixGranJKRBondHistory::style_name] = &create_history_fix;
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(
        kDummyFixId, std::string(kHistoryFixId) + " all " + FixGranJKRBondHistory::style_name +
            " " + std::to_string(size_history), 0));
    fix_history->pair = this;
    history_size_created = size_history;
  } else if (history_size_created != size_history) {
    error->all(FLERR, "pair gran/jkr/bond: rolling/twisting models cannot change after the "
                      "first run (the pair history has a fixed layout)");
  }
  static_cast<FixGranJKRBondHistory *>(fix_history)->set_bond_slot(bond_index);

  const int ifreeze = modify->find_fix_by_style("^freeze");
  freeze_group_bit = ifreeze < 0 ? 0 : modify->fix[ifreeze]->groupbit;
  // a fix adapt may change radii and masses between two list builds: the batched kernel then
  // forms R* and m* of its pairs again at every step
  constants_per_step = modify->find_fix_by_style("^adapt") >= 0;

  // largest radius present per type: sets the cutoffs (as in pair granular) and, through
  // init_one, the ghost cutoff, also right after read_restart
  const int n = atom->ntypes;
  std::vector<double> mine(n + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    mine[atom->type[i]] = std::max(mine[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(mine.data(), maxrad.data(), n + 1, MPI_DOUBLE, MPI_MAX, world);

  check_skin();
  if (!rayleigh_warned) check_time_step();
}

// A bonded pair in tension stays in the size-based neighbor list only within Ri + Rj + skin.
void PairGranJKRBond::check_skin()
{
  double worst = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (maxrad[i] > 0.0 && maxrad[j] > 0.0) worst = std::max(worst, pulloff(maxrad[i], maxrad[j], i, j));
  if (worst > 0.0 && neighbor->skin <= worst)
    error->all(FLERR, "pair gran/jkr/bond: neighbor skin {} m must exceed the JKR pull-off "
                      "distance {} m, or bonded pairs in tension drop out of the neighbor list",
               neighbor->skin, worst);
}

void PairGranJKRBond::check_time_step()
{
  double dt_min = 1e300;
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = atom->type[i];
    const double r = atom->radius[i];
    if (!setflag[t][t] || r <= 0.0) continue;
    const CoeffInput &c = input[t * ntypes1 + t];
    const double rho = atom->rmass[i] / (4.0 / 3.0 * kPi * r * r * r);
    const double g = c.normal.e / (2.0 * (1.0 + c.normal.nu));
    dt_min = std::min(dt_min, cfddem::gran::rayleigh_time_step(r, rho, g, c.normal.nu));
  }
  double dt_rayleigh;
  MPI_Allreduce(&dt_min, &dt_rayleigh, 1, MPI_DOUBLE, MPI_MIN, world);
  // Two limits, one warning: above 0.3 of the Rayleigh step the contacts may be unstable;
  // above 0.2 a bonded bed's accuracy is not established (the injection scene's peak pressure
  // was within 0.35 % of the paper's step at 0.177 of it and 16 % off at 0.355, with the
  // servo walls following the sample; docs/accuracy.md).
  if (dt_rayleigh < 1e300 && update->dt > 0.3 * dt_rayleigh) {
    if (comm->me == 0)
      error->warning(FLERR, "pair gran/jkr/bond: timestep {} s exceeds 0.3 of the Rayleigh "
                            "time step {} s (smallest particle); contacts may be unstable",
                     update->dt, dt_rayleigh);
    rayleigh_warned = 1;
  } else if (dt_rayleigh < 1e300 && update->dt > 0.2 * dt_rayleigh) {
    if (comm->me == 0)
      error->warning(FLERR, "pair gran/jkr/bond: timestep {} s exceeds 0.2 of the Rayleigh "
                            "time step {} s (smallest particle); bonded beds lose accuracy above "
                            "it (a bonded bed's injection peak pressure was within 0.35 % of a "
                            "fine step at 0.18 of it, 16 % off at 0.36); {} s or less keeps it",
                     update->dt, dt_rayleigh, 0.2 * dt_rayleigh);
    rayleigh_warned = 1;
  }
}

double PairGranJKRBond::pulloff(double ri, double rj, int itype, int jtype) const
{
  const Contact &c = contact[itype * ntypes1 + jtype];
  if (!c.normal.bondable || ri <= 0.0 || rj <= 0.0) return 0.0;
  return c.normal.pulloff(ri * rj / (ri + rj));
}

double PairGranJKRBond::init_one(int i, int j)
{
  double rmax = 0.0;
  for (int k = 1; k <= atom->ntypes; k++) rmax = std::max(rmax, maxrad[k]);
  // a type without particles yet gets the largest radius present
  const double ri = maxrad[i] > 0.0 ? maxrad[i] : rmax;
  const double rj = maxrad[j] > 0.0 ? maxrad[j] : rmax;
  const double contact = rmax > 0.0 ? ri + rj + pulloff(ri, rj, i, j) : 0.0;
  const double given = cut_type[i * ntypes1 + j] > 0.0 ? cut_type[i * ntypes1 + j] : cutoff_global;
  if (given > 0.0) {
    // A cutoff below the contact (and bond) distance leaves contacts without ghost atoms.
    if (given < contact && !cutoff_warned && comm->me == 0)
      error->warning(FLERR, "pair gran/jkr/bond: cutoff {} m for types {} {} is below their contact "
                            "distance {} m (largest radii plus the pull-off distance): contacts "
                            "across sub-domains and periodic faces beyond it are missed",
                     given, i, j, contact);
    if (given < contact) cutoff_warned = true;
    return given;
  }
  if (rmax <= 0.0)
    error->all(FLERR, "pair gran/jkr/bond: no particle with a positive radius; create the "
                      "particles before the run or give a cutoff (pair_style gran/jkr/bond CUT)");
  return contact;
}

double PairGranJKRBond::atom2cut(int i)
{
  const double r = atom->radius[i];
  return 2.0 * r + pulloff(r, r, atom->type[i], atom->type[i]);
}

double PairGranJKRBond::radii2cut(double r1, double r2)
{
  double extra = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) extra = std::max(extra, pulloff(r1, r2, i, j));
  return r1 + r2 + extra;
}

/* ---------------------------------------------------------------------- */

void PairGranJKRBond::modify_params(int narg, char **arg)
{
  if (narg == 0)
    error->all(FLERR, "pair_modify: expected keywords (bond/form yes|no, or the generic "
                      "pair_modify keywords)");
  std::vector<char *> rest;
  for (int iarg = 0; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "bond/form") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "pair_modify bond/form: expected yes or no");
      const std::string value = arg[iarg + 1];
      if (value == "yes") bond_form_pending = 1;
      else if (value == "no") bond_form_pending = 0;
      else error->all(FLERR, "pair_modify bond/form: expected yes or no, got '{}'", value);
      ++iarg;
    } else
      rest.push_back(arg[iarg]);
  }
  if (!rest.empty()) Pair::modify_params(static_cast<int>(rest.size()), rest.data());
}

/* ----------------------------------------------------------------------
   bond every bondable pair in contact now, except pairs broken before
------------------------------------------------------------------------- */

void PairGranJKRBond::form_bonds()
{
  // the contact list is built again from the history fix's arrays at the next kernel call
  sync_contact_history();
  contacts_current = false;
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    int *touch = firsttouch[i];
    double *hist_all = firsthistory[i];
    const Contact *crow = &contact[type[i] * ntypes1];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!crow[type[j]].normal.bondable) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz >= radsum * radsum) continue;
      if (!broken_keys.empty() &&
          std::binary_search(broken_keys.begin(), broken_keys.end(), pair_key(tag[i], tag[j])))
        continue;
      hist_all[size_history * jj + bond_index] = 1.0;
      touch[jj] = 1;
    }
  }
}

// Merge the pairs broken on any rank during this force call into the replicated list.
void PairGranJKRBond::sync_broken(std::vector<uint64_t> &fresh)
{
  int mine = static_cast<int>(fresh.size()), total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT, MPI_SUM, world);
  if (total == 0) return;
  const int nprocs = comm->nprocs;
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<uint64_t> all(total);
  MPI_Allgatherv(fresh.data(), mine, MPI_UINT64_T, all.data(), counts.data(), displs.data(),
                 MPI_UINT64_T, world);
  std::sort(all.begin(), all.end());
  add_broken_pairs(all);
  fresh.clear();
}

void PairGranJKRBond::add_broken_pairs(const std::vector<uint64_t> &sorted_keys)
{
  std::vector<uint64_t> merged;
  merged.reserve(broken_keys.size() + sorted_keys.size());
  std::merge(broken_keys.begin(), broken_keys.end(), sorted_keys.begin(), sorted_keys.end(),
             std::back_inserter(merged));
  merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
  broken_keys.swap(merged);
}

double PairGranJKRBond::local_intact_bonds()
{
  if (!fix_history || !list) return 0.0;
  sync_contact_history();
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  double count = 0.0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int *touch = fix_history->firstflag[i];
    const double *hist_all = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (!touch[jj] || hist_all[size_history * jj + bond_index] == 0.0) continue;
      const int j = jlist[jj] & NEIGHMASK;
      // newton off stores a pair with a ghost partner on both sides: count it once
      if (newton || j < nlocal || tag[i] < tag[j]) count += 1.0;
    }
  }
  return count;
}

/* ---------------------------------------------------------------------- */

void PairGranJKRBond::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!batched_kernel && contacts_newer) {
    // the per-pair kernel reads the history fix's arrays
    sync_contact_history();
    contacts_current = false;
  }
  if (bond_form_pending) {
    form_bonds();
    bond_form_pending = 0;
  }
  (this->*kernel)(eflag, vflag);
  sync_broken(fresh_local);
}

// The first step of both kernels for the neighbor pair (i, j) at squared distance rsq: whether
// it interacts this step, touching or bonded within the JKR pull-off separation (normal_of():
// the pair's normal law, asked only then). A pair that stops interacting is released: its
// history is cleared and a bond it had is recorded as broken (nh: history values per pair, ib:
// the bond state's).
template <class NormalOf>
__attribute__((always_inline)) inline bool PairGranJKRBond::interacts(
    int i, int j, double rsq, double radi, double radj, NormalOf normal_of, int &touch,
    double *hist, int nh, int ib)
{
  const double radsum = radi + radj;
  if (rsq >= radsum * radsum) {
    if (!touch) return false;
    bool holds = false;
    if (hist[ib] != 0.0) {
      const double dist_po = radsum + normal_of().pulloff(radi * radj / radsum);
      holds = rsq < dist_po * dist_po;
      if (!holds) fresh_local.push_back(pair_key(atom->tag[i], atom->tag[j]));
    }
    if (!holds) {
      touch = 0;
      for (int k = 0; k < nh; k++) hist[k] = 0.0;
      return false;
    }
  }
  touch = 1;
  return true;
}

template <int DAMPING, bool ROLLING, bool TWISTING, bool NEWTON>
__attribute__((optimize("no-tree-slp-vectorize"))) void PairGranJKRBond::compute_kernel(int, int)
{
  if (list->inum == 0) return;    // the per-atom arrays may not exist yet
  // Per-atom arrays are contiguous (atom->x[0] is the start of the block): flat restrict
  // pointers save a pointer load per access and let the compiler keep values in registers
  // across the force stores.
  const double *__restrict x = atom->x[0];
  const double *__restrict v = atom->v[0];
  const double *__restrict omega = atom->omega[0];
  double *__restrict f = atom->f[0];
  double *__restrict torque = atom->torque[0];
  const double *__restrict radius = atom->radius;
  const double *__restrict rmass = atom->rmass;
  const int *__restrict type = atom->type;
  const int *__restrict mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int nh = size_history;
  const int ib = bond_index;
  const int ig = guess_index;
  const int ir = roll_index;
  const int it = twist_index;
  const bool history_update = !update->setupflag;
  const bool tally = evflag != 0;
  const double step = dt;
  const int freeze_bit = freeze_group_bit;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;
  const Contact *ctab = contact.data();
  const int ntab = ntypes1;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    const double vi1 = v[3 * i], vi2 = v[3 * i + 1], vi3 = v[3 * i + 2];
    const double wi1 = omega[3 * i], wi2 = omega[3 * i + 1], wi3 = omega[3 * i + 2];
    const double radi = radius[i];
    const double mi = rmass[i];
    const bool frozen_i = (mask[i] & freeze_bit) != 0;
    const Contact *crow = ctab + type[i] * ntab;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *touch = firsttouch[i];
    double *hist_all = firsthistory[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double *xj = x + 3 * static_cast<std::ptrdiff_t>(j);
      const double delx = xi - xj[0], dely = yi - xj[1], delz = zi - xj[2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radj = radius[j];
      double *__restrict hist = hist_all + nh * jj;
      auto normal_of = [&]() -> const cfddem::gran::NormalLaw & { return crow[type[j]].normal; };
      if (!interacts(i, j, rsq, radi, radj, normal_of, touch[jj], hist, nh, ib)) continue;
      const Contact &c = crow[type[j]];
      // Two centres at one point have no contact normal (the forces would be NaN).
      if (__builtin_expect(rsq == 0.0, 0))
        error->one(FLERR, "pair gran/jkr/bond: atoms {} and {} are at the same position ({} {} {}): no "
                          "contact normal; check the input for duplicate atoms",
                   tag[i], tag[j], xi, yi, zi);
      const cfddem::gran::Overlap o = cfddem::gran::overlap_of(rsq, radi, radj);
      const double rinv = 1.0 / o.r;
      const double nrm[3] = {delx * rinv, dely * rinv, delz * rinv};
      const double reff = o.r_eff;
      const double delta = o.delta;
      const bool bonded = hist[ib] != 0.0;
      if (bonded) hist[ig] = c.normal.bonded_root(reff, delta, hist[ig]);

      // relative velocity, m*, normal force
      const std::ptrdiff_t j3 = 3 * static_cast<std::ptrdiff_t>(j);
      const double vr[3] = {vi1 - v[j3], vi2 - v[j3 + 1], vi3 - v[j3 + 2]};
      const double vn = vr[0] * nrm[0] + vr[1] * nrm[1] + vr[2] * nrm[2];
      double meff = 0.0;
      if (DAMPING != DAMP_VELOCITY) {
        const double mj = rmass[j];
        meff = mi * mj / (mi + mj);
        if (freeze_bit) {
          if (frozen_i) meff = mj;
          if (mask[j] & freeze_bit) meff = mi;
        }
      }
      const cfddem::gran::NormalForce nf =
          cfddem::gran::normal_force<DAMPING, false>(c, reff, delta, bonded, hist[ig], vn, meff);

      // tangential
      const double wj1 = omega[j3], wj2 = omega[j3 + 1], wj3 = omega[j3 + 2];
      const double wr[3] = {radi * wi1 + radj * wj1, radi * wi2 + radj * wj2,
                            radi * wi3 + radj * wj3};
      double fs[3];
      double ht[3] = {hist[0], hist[1], hist[2]};    // in registers until the end
      if (history_update)
        c.tangential.force<true, false>(nrm, vr, vn, wr, nf.a, nf.damp, nf.fncrit, step,
                                        kFrameEpsilon, ht, fs);
      else
        c.tangential.force<false, false>(nrm, vr, vn, wr, nf.a, nf.damp, nf.fncrit, step,
                                         kFrameEpsilon, ht, fs);
      hist[0] = ht[0];
      hist[1] = ht[1];
      hist[2] = ht[2];

      // rolling and twisting torques (on i; on j the opposite)
      double troll[3] = {0.0, 0.0, 0.0}, ttwist[3] = {0.0, 0.0, 0.0};
      if (ROLLING || TWISTING) {
        const double dw[3] = {wi1 - wj1, wi2 - wj2, wi3 - wj3};
        if (ROLLING) {
          if (history_update)
            c.rolling.torque<true, false>(nrm, dw, reff, nf.fncrit, step, kFrameEpsilon, hist + ir, troll);
          else
            c.rolling.torque<false, false>(nrm, dw, reff, nf.fncrit, step, kFrameEpsilon, hist + ir, troll);
        }
        if (TWISTING) {
          const double kt = c.tangential.stiffness(nf.a);
          const double damp_t = c.tangential.damping(nf.damp);
          if (history_update)
            cfddem::gran::TwistingMarshall::torque<true, false>(nrm, dw, nf.a, kt, damp_t, c.tangential.mu,
                                                         nf.fncrit, step, hist + it, ttwist);
          else
            cfddem::gran::TwistingMarshall::torque<false, false>(nrm, dw, nf.a, kt, damp_t, c.tangential.mu,
                                                          nf.fncrit, step, hist + it, ttwist);
        }
      }

      const double fx = nrm[0] * nf.fntot + fs[0];
      const double fy = nrm[1] * nf.fntot + fs[1];
      const double fz = nrm[2] * nf.fntot + fs[2];
      f[3 * i] += fx;
      f[3 * i + 1] += fy;
      f[3 * i + 2] += fz;

      double tor[3];
      cfddem::gran::tangential_torque(nrm, fs, tor);
      const double arm_i = radi - 0.5 * delta;
      torque[3 * i] += -arm_i * tor[0] + ttwist[0] + troll[0];
      torque[3 * i + 1] += -arm_i * tor[1] + ttwist[1] + troll[1];
      torque[3 * i + 2] += -arm_i * tor[2] + ttwist[2] + troll[2];

      if (NEWTON || j < nlocal) {
        f[j3] -= fx;
        f[j3 + 1] -= fy;
        f[j3 + 2] -= fz;
        const double arm_j = radj - 0.5 * delta;
        torque[j3] += -arm_j * tor[0] - ttwist[0] - troll[0];
        torque[j3 + 1] += -arm_j * tor[1] - ttwist[1] - troll[1];
        torque[j3 + 2] += -arm_j * tor[2] - ttwist[2] - troll[2];
      }
      if (tally) ev_tally_xyz(i, j, nlocal, NEWTON, 0.0, 0.0, fx, fy, fz, delx, dely, delz);
    }
  }
}

/* ----------------------------------------------------------------------
   The paper's case. The walk over the contact list takes batches of consecutive pairs,
   handles pairs apart (and bonds breaking) as compute_kernel does, computes the batch and
   adds its forces in the order of the contact list: on each atom, the pairs that had history
   at the last list build in the order of compute_kernel, then those that had none (which add
   a force only once they touch). Batches of the second part where no pair touches or has
   history are tested with the positions alone and skipped.
------------------------------------------------------------------------- */

namespace {

using cfddem::gran::Batch;
using cfddem::gran::BatchCoeffs;

}    // namespace

// The kernel for CPUs with AVX2 and FMA (the batch loops take 4 pairs per instruction) and
// for any x86-64 (SSE2, 2 pairs); init_style picks one. The same source, inlined into both.
// Other architectures build the second one only.
#if defined(__x86_64__) || defined(__i386__)
#define CFDDEM_TARGET_AVX2 __attribute__((target("avx2,fma")))
#else
#define CFDDEM_TARGET_AVX2
#endif
template <int DAMPING, bool NEWTON>
CFDDEM_TARGET_AVX2 void PairGranJKRBond::compute_batched_avx2(int, int)
{
#if defined(__x86_64__) || defined(__i386__)
  batched_walk_rows<DAMPING, NEWTON>();
#else
  batched_walk<DAMPING, NEWTON>();
#endif
}

template <int DAMPING, bool NEWTON> void PairGranJKRBond::compute_batched(int, int)
{
  batched_walk<DAMPING, NEWTON>();
}

// The pairs of the neighbor list with the history the history fix holds for them (every
// neighbor pair: one not in contact now may come into contact before the next build); those
// with history first, then the others, each in list order (ContactList).
void PairGranJKRBond::build_contacts()
{
  if (!contacts) contacts = std::make_unique<cfddem::gran::ContactList>();
  cfddem::gran::ContactList &cl = *contacts;
  const int inum = list->inum;
  std::size_t np = 0, with_history = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    const int *touch = fix_history->firstflag[i];
    np += list->numneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) with_history += touch[jj] ? 1 : 0;
  }
  cl.resize(np);
  cl.with_history = with_history;
  const int nh = size_history;
  std::size_t q = 0, next_with = 0, next_without = with_history;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int *touch = fix_history->firstflag[i];
    const double *hist = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++, q++) {
      const std::size_t p = touch[jj] ? next_with++ : next_without++;
      cl.slot[q] = static_cast<int>(p);
      cl.i[p] = i;
      cl.j[p] = jlist[jj] & NEIGHMASK;
      cl.touch[p] = touch[jj] ? 1.0 : 0.0;
      cl.h1[p] = hist[nh * jj];
      cl.h2[p] = hist[nh * jj + 1];
      cl.h3[p] = hist[nh * jj + 2];
      cl.bonded[p] = hist[nh * jj + bond_index];
      cl.guess[p] = hist[nh * jj + guess_index];
    }
  }
  set_pair_constants(0, np);
  contacts_current = true;
  contacts_newer = false;
}

// R* and m* of the contact list's pairs p0 <= p < p1 from the atoms' radii and masses (m*: the
// other mass when one atom is in the fix freeze group), as batch_pairs formed them at every
// step: r_i r_j/(r_i + r_j) and m_i m_j/(m_i + m_j).
void PairGranJKRBond::set_pair_constants(std::size_t p0, std::size_t p1)
{
  cfddem::gran::ContactList &cl = *contacts;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (std::size_t p = p0; p < p1; p++) {
    const int i = cl.i[p], j = cl.j[p];
    const double radi = radius[i], radj = radius[j];
    cl.reff[p] = radi * radj / (radi + radj);
    const double mi = rmass[i], mj = rmass[j];
    double num = mi * mj, den = mi + mj;
    if (freeze_group_bit) {
      const bool frozen_i = (mask[i] & freeze_group_bit) != 0;
      const bool frozen_j = (mask[j] & freeze_group_bit) != 0;
      num = frozen_i ? mj : num;
      den = frozen_i ? 1.0 : den;
      num = frozen_j ? mi : num;
      den = frozen_j ? 1.0 : den;
    }
    cl.meff[p] = num / den;
  }
}


void PairGranJKRBond::sync_contact_history()
{
  if (!contacts_newer) return;
  contacts_newer = false;
  // The list was built again without the history fix asking first: nothing to write to (the
  // history fix has already filled the new list from its per-atom copy).
  if (!contacts_current) return;
  const cfddem::gran::ContactList &cl = *contacts;
  const int nh = size_history;
  std::size_t q = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    int *touch = fix_history->firstflag[i];
    double *hist = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++, q++) {
      const std::size_t p = cl.slot[q];
      touch[jj] = cl.touch[p] != 0.0 ? 1 : 0;
      hist[nh * jj] = cl.h1[p];
      hist[nh * jj + 1] = cl.h2[p];
      hist[nh * jj + 2] = cl.h3[p];
      hist[nh * jj + bond_index] = cl.bonded[p];
      hist[nh * jj + guess_index] = cl.guess[p];
    }
  }
}

// Pairs of the batch at p0 that have history but no longer touch: as interacts(), a bonded
// pair within the pull-off distance still interacts; the others are released, their history
// cleared and a bond they had recorded as broken.
void PairGranJKRBond::release_apart(int p0, int n)
{
  Batch &b = *batch;
  cfddem::gran::ContactList &cl = *contacts;
  const cfddem::gran::NormalLaw &normal_law = contact[uniform_contact].normal;
  for (int k = 0; k < n; k++) {
    const int p = p0 + k;
    if (b.active[k] != 0.0 || cl.touch[p] == 0.0) continue;
    bool holds = false;
    if (cl.bonded[p] != 0.0) {
      const double radsum = b.radi[k] + b.radj[k];
      const double dist_po = radsum + normal_law.pulloff(b.radi[k] * b.radj[k] / radsum);
      holds = b.rsq[k] < dist_po * dist_po;
      if (!holds) fresh_local.push_back(pair_key(atom->tag[cl.i[p]], atom->tag[cl.j[p]]));
    }
    if (holds) {
      b.active[k] = 1.0;
      continue;
    }
    cl.touch[p] = 0.0;
    cl.h1[p] = cl.h2[p] = cl.h3[p] = cl.bonded[p] = cl.guess[p] = 0.0;
  }
}

// The contact list up to date with the neighbor list; false when there are no pairs to
// compute (the per-atom arrays may not exist yet).
bool PairGranJKRBond::prepare_contacts()
{
  if (list->inum == 0) return false;
  if (!contacts || !contacts_current) build_contacts();
  contacts_newer = true;
  return true;
}

template <int DAMPING, bool NEWTON>
__attribute__((always_inline)) inline void PairGranJKRBond::batched_walk()
{
  if (!prepare_contacts()) return;
  const cfddem::gran::BatchAtoms atoms{atom->x[0], atom->v[0], atom->omega[0], atom->radius};
  cfddem::gran::ContactList &cl = *contacts;
  const int np = static_cast<int>(cl.size());
  const int nw = static_cast<int>(cl.with_history);
  for (int p0 = 0, n = 0; p0 < np; p0 += n) {
    n = std::min(cfddem::gran::kBatchSize, (p0 < nw ? nw : np) - p0);
    if (p0 >= nw && !cfddem::gran::batch_any_contact(atoms, cl.i.data() + p0, cl.j.data() + p0,
                                                     cl.touch.data() + p0, n))
      continue;
    if (constants_per_step) set_pair_constants(p0, p0 + n);
    const int apart = cfddem::gran::batch_pairs(
        *batch, atoms, cl.i.data() + p0, cl.j.data() + p0, cl.touch.data() + p0, n);
    if (apart) release_apart(p0, n);
    batch_physics<DAMPING>(p0, n);
    scatter_batch<NEWTON>(p0, n);
    if (evflag) tally_batch<NEWTON>(p0, n);
  }
}

#if defined(__x86_64__) || defined(__i386__)
// The same with the gather and scatter of gran_jkr_bond_batch_avx2.h.
template <int DAMPING, bool NEWTON>
CFDDEM_TARGET_AVX2 __attribute__((always_inline)) inline void PairGranJKRBond::batched_walk_rows()
{
  if (!prepare_contacts()) return;
  namespace gran = cfddem::gran;
  const gran::BatchAtoms atoms{atom->x[0], atom->v[0], atom->omega[0], atom->radius};
  gran::ContactList &cl = *contacts;
  const int np = static_cast<int>(cl.size());
  const int nw = static_cast<int>(cl.with_history);
  for (int p0 = 0, n = 0; p0 < np; p0 += n) {
    n = std::min(gran::kBatchSize, (p0 < nw ? nw : np) - p0);
    if (p0 >= nw && !gran::batch_any_contact_avx2(atoms, cl.i.data() + p0, cl.j.data() + p0,
                                                  cl.touch.data() + p0, n))
      continue;
    if (constants_per_step) set_pair_constants(p0, p0 + n);
    const int apart = gran::batch_pairs_avx2(
        *batch, atoms, cl.i.data() + p0, cl.j.data() + p0, cl.touch.data() + p0, n);
    if (apart) release_apart(p0, n);
    batch_physics<DAMPING>(p0, n);
    gran::scatter_avx2<NEWTON>(atom->f[0], atom->torque[0], atom->nlocal, *batch,
                               cl.i.data() + p0, cl.j.data() + p0, n);
    if (evflag) tally_batch<NEWTON>(p0, n);
  }
}
#endif

// Contact radius, forces, torques and history of the batch at p0.
template <int DAMPING>
__attribute__((always_inline)) inline void PairGranJKRBond::batch_physics(int p0, int n)
{
  Batch &b = *batch;
  cfddem::gran::ContactList &cl = *contacts;
  const Contact &c = contact[uniform_contact];
  const BatchCoeffs coeffs{c, dt, kFrameEpsilon};
  double *guess = cl.guess.data() + p0;
  // pairs whose warm start did not settle, or that have none: as compute_kernel
  const bool unsettled =
      cfddem::gran::batch_contact_radius(b, cl.bonded.data() + p0, guess, cl.reff.data() + p0, n, coeffs) > 0;
  for (int k = 0; unsettled && k < n; k++) {
    if (b.unsettled[k] == 0.0) continue;
    // Two centres at one point have no contact normal (the forces would be NaN).
    if (b.rsq[k] == 0.0) {
      const int i = cl.i[p0 + k], j = cl.j[p0 + k];
      error->one(FLERR, "pair gran/jkr/bond: atoms {} and {} are at the same position ({} {} {}): no "
                        "contact normal; check the input for duplicate atoms",
                 atom->tag[i], atom->tag[j], atom->x[i][0], atom->x[i][1], atom->x[i][2]);
    }
    b.xs[k] = c.normal.bonded_root(b.reff[k], b.delta[k], guess[k]);
  }
  double *h1 = cl.h1.data() + p0, *h2 = cl.h2.data() + p0, *h3 = cl.h3.data() + p0;
  const double *bonded = cl.bonded.data() + p0;
  double *touch = cl.touch.data() + p0;
  if (!update->setupflag)
    cfddem::gran::batch_forces<DAMPING, true>(b, h1, h2, h3, bonded, guess, touch, cl.meff.data() + p0, n, coeffs);
  else
    cfddem::gran::batch_forces<DAMPING, false>(b, h1, h2, h3, bonded, guess, touch, cl.meff.data() + p0, n, coeffs);
}

// Adds the forces and torques of the active pairs of the batch at p0 to the atoms, in order.
template <bool NEWTON>
__attribute__((always_inline)) inline void PairGranJKRBond::scatter_batch(int p0, int n)
{
  const Batch &b = *batch;
  const int *__restrict ci = contacts->i.data() + p0;
  const int *__restrict cj = contacts->j.data() + p0;
  double *__restrict f = atom->f[0];
  double *__restrict torque = atom->torque[0];
  const int nlocal = atom->nlocal;
  for (int k = 0; k < n; k++) {
    if (b.active[k] == 0.0) continue;
    double *fi = f + 3 * static_cast<std::ptrdiff_t>(ci[k]);
    double *ti = torque + 3 * static_cast<std::ptrdiff_t>(ci[k]);
    fi[0] += b.fx[k];
    fi[1] += b.fy[k];
    fi[2] += b.fz[k];
    ti[0] += b.ti1[k];
    ti[1] += b.ti2[k];
    ti[2] += b.ti3[k];
    if (NEWTON || cj[k] < nlocal) {
      double *fj = f + 3 * static_cast<std::ptrdiff_t>(cj[k]);
      double *tj = torque + 3 * static_cast<std::ptrdiff_t>(cj[k]);
      fj[0] -= b.fx[k];
      fj[1] -= b.fy[k];
      fj[2] -= b.fz[k];
      tj[0] += b.tj1[k];
      tj[1] += b.tj2[k];
      tj[2] += b.tj3[k];
    }
  }
}

template <bool NEWTON> void PairGranJKRBond::tally_batch(int p0, int n)
{
  const Batch &b = *batch;
  const int *ci = contacts->i.data() + p0;
  const int *cj = contacts->j.data() + p0;
  for (int k = 0; k < n; k++)
    if (b.active[k] != 0.0)
      ev_tally_xyz(ci[k], cj[k], atom->nlocal, NEWTON, 0.0, 0.0, b.fx[k], b.fy[k], b.fz[k],
                   b.dx[k], b.dy[k], b.dz[k]);
}

template <std::size_t... I>
std::array<PairGranJKRBond::Kernel, sizeof...(I)>
PairGranJKRBond::batched_table(std::index_sequence<I...>)
{
  return {{(I < 8 ? &PairGranJKRBond::compute_batched<int(I % 8 / 2), bool(I % 2)>
                  : &PairGranJKRBond::compute_batched_avx2<int(I % 8 / 2), bool(I % 2)>)...}};
}

/* ---------------------------------------------------------------------- */

template <std::size_t... I>
std::array<PairGranJKRBond::Kernel, sizeof...(I)>
PairGranJKRBond::kernel_table(std::index_sequence<I...>)
{
  return {{&PairGranJKRBond::compute_kernel<int(I / 8), bool((I / 4) % 2), bool((I / 2) % 2),
                                            bool(I % 2)>...}};
}

void PairGranJKRBond::transfer_history(double *source, double *target)
{
  for (int k = 0; k < size_history; k++) target[k] = transfer_factor[k] * source[k];
}

void PairGranJKRBond::reset_dt() { dt = update->dt; }

double PairGranJKRBond::memory_usage()
{
  return Pair::memory_usage() + broken_keys.capacity() * sizeof(uint64_t) +
      (contacts ? contacts->bytes() : 0) +
      (input.capacity() * sizeof(CoeffInput) + contact.capacity() * sizeof(Contact));
}

/* ----------------------------------------------------------------------
   Restart. The pair section of a restart file holds, in this order:
     the tag kRestartTag (8 bytes) and the format version (int),
     the global cutoff (double, < 0: from the radii), a pending bond/form (int), the number of
     broken pairs (bigint) and their keys (uint64 each);
   then (write_restart only; pair_style hybrid keeps just the part above)
     the number of atom types (int) and for each type pair i <= j its setflag (int) and, when
     set, the six laws of its pair_coeff line: normal, damping, tangential, rolling, twisting
     and cutoff, each as its slot word, its law name (strings: int length, then the
     characters) and its coefficient count (int) followed by the coefficients (doubles).
   The law names are the words of pair_coeff; the coefficients are those pair_coeff takes,
   in its order (a NULL Mindlin kt is stored as 0, a cutoff from the radii has none). A file
   of another format version, or naming a law or a coefficient count this build does not
   know, is refused with the difference named. The per-pair history is saved per atom by the
   history fix (fix_gran_jkr_bond_history.h).
------------------------------------------------------------------------- */

namespace {

constexpr char kRestartTag[8] = {'G', 'J', 'K', 'R', 'B', 'O', 'N', 'D'};
constexpr int kRestartVersion = 2;    // 1: coefficients as raw struct bytes, no tag
constexpr int kMaxRestartWord = 64;   // longest slot or law name accepted on read

// One law of the restart file: its slot, its name, its code in the pair style and the names
// of its coefficients.
struct RestartLaw {
  const char *slot;
  const char *name;
  int code;
  const char *coeffs;
};

using P = PairGranJKRBond;
const RestartLaw kRestartLaws[] = {
    {"normal", "jkr", P::NORMAL_JKR, "E eta_n0 nu gamma"},
    {"normal", "hertz/material", P::NORMAL_HERTZ_MATERIAL, "E eta_n0 nu"},
    {"damping", "velocity", P::DAMP_VELOCITY, ""},
    {"damping", "mass_velocity", P::DAMP_MASS_VELOCITY, ""},
    {"damping", "viscoelastic", P::DAMP_VISCOELASTIC, ""},
    {"damping", "tsuji", P::DAMP_TSUJI, ""},
    {"tangential", "mindlin", P::TANGENTIAL_MINDLIN, "kt xgammat mu"},
    {"rolling", "none", P::ROLL_NONE, ""},
    {"rolling", "sds", P::ROLL_SDS, "kR gammaR muR"},
    {"twisting", "none", P::TWIST_NONE, ""},
    {"twisting", "marshall", P::TWIST_MARSHALL, ""},
    {"cutoff", "radii", 0, ""},
    {"cutoff", "cutoff", 1, "VALUE"},
};
const char *const kRestartSlots[] = {"normal", "damping", "tangential", "rolling", "twisting",
                                     "cutoff"};

int coeff_count(const RestartLaw &law)
{
  return static_cast<int>(utils::split_words(law.coeffs).size());
}

const RestartLaw &restart_law(const char *slot, int code)
{
  for (const RestartLaw &law : kRestartLaws)
    if (strcmp(law.slot, slot) == 0 && law.code == code) return law;
  return kRestartLaws[0];    // not reached: every code of the style has its entry
}

std::string law_names(const char *slot)
{
  std::string names;
  for (const RestartLaw &law : kRestartLaws)
    if (strcmp(law.slot, slot) == 0) names += (names.empty() ? "" : ", ") + std::string(law.name);
  return names;
}

void write_word(FILE *fp, const char *word)
{
  const int n = static_cast<int>(strlen(word));
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(word, 1, n, fp);
}

void write_law(FILE *fp, const RestartLaw &law, const std::vector<double> &values)
{
  write_word(fp, law.slot);
  write_word(fp, law.name);
  const int n = static_cast<int>(values.size());
  fwrite(&n, sizeof(int), 1, fp);
  if (n) fwrite(values.data(), sizeof(double), n, fp);
}

// Reads on rank 0 and broadcasts, so that every rank checks the same values.
class RestartReader {
 public:
  RestartReader(LAMMPS *lmp, FILE *fp) : lmp(lmp), fp(fp) {}
  template <typename T> void read(T *data, int n)
  {
    if (n <= 0) return;
    if (lmp->comm->me == 0) utils::sfread(FLERR, data, sizeof(T), n, fp, nullptr, lmp->error);
    MPI_Bcast(data, static_cast<int>(n * sizeof(T)), MPI_BYTE, 0, lmp->world);
  }
  int integer()
  {
    int v = 0;
    read(&v, 1);
    return v;
  }
  // a slot or law name; what: what it should be, for the message
  std::string word(const std::string &what)
  {
    const int n = integer();
    if (n < 0 || n > kMaxRestartWord)
      lmp->error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file is damaged or "
                             "of another format: {} has length {}", what, n);
    std::string w(n, '\0');
    read(&w[0], n);
    return w;
  }

 private:
  LAMMPS *lmp;
  FILE *fp;
};

}    // namespace

void PairGranJKRBond::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  const int n = atom->ntypes;
  fwrite(&n, sizeof(int), 1, fp);
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      const CoeffInput &in = input[i * ntypes1 + j];
      const cfddem::gran::NormalInput &m = in.normal;
      const RestartLaw &normal = restart_law("normal", m.model);
      if (m.model == NORMAL_JKR) write_law(fp, normal, {m.e, m.eta, m.nu, m.gamma});
      else write_law(fp, normal, {m.e, m.eta, m.nu});
      write_law(fp, restart_law("damping", in.damping), {});
      const cfddem::gran::MindlinInput &t = in.tangential;
      write_law(fp, restart_law("tangential", t.model), {t.kt > 0.0 ? t.kt : 0.0, t.xgammat, t.mu});
      const cfddem::gran::RollingInput &r = in.rolling;
      if (r.model == ROLL_SDS)
        write_law(fp, restart_law("rolling", r.model), {r.kroll, r.gammaroll, r.muroll});
      else write_law(fp, restart_law("rolling", r.model), {});
      write_law(fp, restart_law("twisting", in.twisting), {});
      if (in.cutoff > 0.0) write_law(fp, restart_law("cutoff", 1), {in.cutoff});
      else write_law(fp, restart_law("cutoff", 0), {});
    }
}

void PairGranJKRBond::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  RestartReader file(lmp, fp);
  const int n = file.integer();
  if (n != atom->ntypes)
    error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file has coefficients for "
                      "{} atom types, the box has {} (damaged file?)", n, atom->ntypes);
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      setflag[i][j] = file.integer();
      if (setflag[i][j] != 0 && setflag[i][j] != 1)
        error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file is damaged: the "
                          "coefficient flag of types {} {} is {} (0 or 1)", i, j, setflag[i][j]);
      if (!setflag[i][j]) continue;
      const std::string where = fmt::format("read_restart: pair gran/jkr/bond types {} {}", i, j);
      CoeffInput in{};
      for (const char *slot : kRestartSlots) {
        const std::string found = file.word(fmt::format("the {} law of types {} {}", slot, i, j));
        if (found != slot)
          error->all(FLERR, "{}: the restart file has '{}' where this build expects the {} law "
                            "(written by a build with other laws or damaged)", where, found, slot);
        const std::string name = file.word(fmt::format("the {} law name of types {} {}", slot, i, j));
        const RestartLaw *law = nullptr;
        for (const RestartLaw &l : kRestartLaws)
          if (strcmp(l.slot, slot) == 0 && name == l.name) law = &l;
        if (!law)
          error->all(FLERR, "{}: unknown {} law '{}' in the restart file (this build knows {})",
                     where, slot, name, law_names(slot));
        const int count = file.integer();
        if (count != coeff_count(*law))
          error->all(FLERR, "{}: the {} law '{}' has {} coefficients in the restart file, this "
                            "build expects {}{}{}{}", where, slot, name, count, coeff_count(*law),
                     coeff_count(*law) ? " (" : "", law->coeffs, coeff_count(*law) ? ")" : "");
        std::vector<double> v(count);
        file.read(v.data(), count);
        const std::string s = slot;
        if (s == "normal") {
          in.normal = cfddem::gran::normal_input(law->code, v.data());
        } else if (s == "damping") {
          in.damping = law->code;
        } else if (s == "tangential") {
          in.tangential.model = law->code;
          in.tangential.kt = v[0] == 0.0 ? -1.0 : v[0];
          in.tangential.xgammat = v[1];
          in.tangential.mu = v[2];
        } else if (s == "rolling") {
          in.rolling = cfddem::gran::RollingInput{};
          if (law->code == ROLL_SDS) in.rolling = {ROLL_SDS, v[0], v[1], v[2]};
        } else if (s == "twisting") {
          in.twisting = law->code;
        } else {
          in.cutoff = law->code == 1 ? v[0] : -1.0;
        }
      }
      validate_coeffs(in, where);
      input[i * ntypes1 + j] = input[j * ntypes1 + i] = in;
    }
}

void PairGranJKRBond::write_restart_settings(FILE *fp)
{
  fwrite(kRestartTag, 1, sizeof(kRestartTag), fp);
  fwrite(&kRestartVersion, sizeof(int), 1, fp);
  fwrite(&cutoff_global, sizeof(double), 1, fp);
  fwrite(&bond_form_pending, sizeof(int), 1, fp);
  const bigint nbroken = static_cast<bigint>(broken_keys.size());
  fwrite(&nbroken, sizeof(bigint), 1, fp);
  if (nbroken > 0) fwrite(broken_keys.data(), sizeof(uint64_t), broken_keys.size(), fp);
}

void PairGranJKRBond::read_restart_settings(FILE *fp)
{
  RestartReader file(lmp, fp);
  char tag[sizeof(kRestartTag)];
  file.read(tag, sizeof(tag));
  if (memcmp(tag, kRestartTag, sizeof(tag)) != 0)
    error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file has no format tag: it "
                      "was written by a build of this style from before versioned restart files "
                      "(format 1, coefficients as raw bytes) or is damaged; this build reads "
                      "format {} only: write the restart file again with this build", kRestartVersion);
  const int version = file.integer();
  if (version != kRestartVersion)
    error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file has format version {}, "
                      "this build reads version {} only: write the restart file again with the "
                      "build that reads it", version, kRestartVersion);
  file.read(&cutoff_global, 1);
  file.read(&bond_form_pending, 1);
  bigint nbroken = 0;
  file.read(&nbroken, 1);
  if (nbroken < 0 || nbroken > (static_cast<bigint>(1) << 40))
    error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file is damaged: {} broken "
                      "pairs", nbroken);
  if (!(cutoff_global == -1.0 || cutoff_global > 0.0) || (bond_form_pending & ~1) != 0)
    error->all(FLERR, "read_restart: pair gran/jkr/bond: the restart file is damaged: global "
                      "cutoff {}, bond/form flag {}", cutoff_global, bond_form_pending);
  broken_keys.resize(nbroken);
  // in chunks, as MPI counts are ints
  constexpr bigint kChunk = 1 << 24;
  for (bigint k = 0; k < nbroken; k += kChunk)
    file.read(broken_keys.data() + k, static_cast<int>(std::min(kChunk, nbroken - k)));
}
