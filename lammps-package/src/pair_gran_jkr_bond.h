// pair_style gran/jkr/bond: JKR-cohesive granular contacts that are bonded on request
// (pair_modify bond/form yes) and break irreversibly at the JKR pull-off distance; all
// other contacts are Hertz-Mindlin without cohesion. pair_coeff follows LAMMPS pair
// granular for the sub-models supported. See lammps-package/doc/pair_gran_jkr_bond.md.
#ifndef CFDDEM_PAIR_GRAN_JKR_BOND_H
#define CFDDEM_PAIR_GRAN_JKR_BOND_H

#include "gran_jkr_bond_contact.h"
#include "pair.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cfddem {
namespace gran {
struct Batch;
struct ContactList;
}
}    // namespace cfddem

namespace LAMMPS_NS {

class PairGranJKRBond : public Pair {
 public:
  enum NormalModel { NORMAL_JKR = cfddem::gran::NORMAL_JKR,
                     NORMAL_HERTZ_MATERIAL = cfddem::gran::NORMAL_HERTZ_MATERIAL };
  enum DampingModel { DAMP_VELOCITY = cfddem::gran::DAMPING_VELOCITY,
                      DAMP_MASS_VELOCITY = cfddem::gran::DAMPING_MASS_VELOCITY,
                      DAMP_VISCOELASTIC = cfddem::gran::DAMPING_VISCOELASTIC,
                      DAMP_TSUJI = cfddem::gran::DAMPING_TSUJI };
  enum TangentialModel { TANGENTIAL_MINDLIN = cfddem::gran::TANGENTIAL_MINDLIN };
  enum RollingModel { ROLL_NONE = cfddem::gran::ROLL_NONE, ROLL_SDS = cfddem::gran::ROLL_SDS };
  enum TwistingModel { TWIST_NONE = cfddem::gran::TWIST_NONE,
                       TWIST_MARSHALL = cfddem::gran::TWIST_MARSHALL };

  PairGranJKRBond(class LAMMPS *);
  ~PairGranJKRBond() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void modify_params(int, char **) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void reset_dt() override;
  void transfer_history(double *, double *) override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;
  double memory_usage() override;

  // For compute gran/bonds: intact bonds held by this rank, each pair counted once
  // over all ranks (fractional weights never needed: ties are broken by atom IDs).
  double local_intact_bonds();
  // Broken pairs so far, identical on every rank: keys (min tag << 32 | max tag), sorted.
  const std::vector<uint64_t> &broken_pairs() const { return broken_keys; }
  static uint64_t pair_key(tagint a, tagint b);
  // Adds pairs broken outside the force kernel (sorted keys, the same on every rank).
  void add_broken_pairs(const std::vector<uint64_t> &sorted_keys);
  // The batched kernel keeps the pair history in its contact list between neighbor list
  // builds; this writes it back to the history fix's per-neighbor arrays. The history fix
  // calls it before it reads them (migration, restart files, the end of a run).
  void sync_contact_history();
  // Called by the history fix after each neighbor list build: the contact list is built again
  // at the next force call.
  void neighbor_lists_built() { contacts_current = false; }

 protected:
  // Per type pair, everything the force kernel needs (the laws of gran_laws/, SI units).
  using Contact = cfddem::gran::PairLaws;

  // As given on pair_coeff (for mixing and restart), one entry per law family.
  struct CoeffInput {
    cfddem::gran::NormalInput normal;
    int damping = DAMP_VISCOELASTIC;
    cfddem::gran::MindlinInput tangential;
    cfddem::gran::RollingInput rolling;
    int twisting = TWIST_NONE;
    double cutoff = -1.0;    // < 0: from radii
  };

  template <int DAMPING, bool ROLLING, bool TWISTING, bool NEWTON>
  void compute_kernel(int eflag, int vflag);
  // The paper's case (one set of contact coefficients, no rolling, no twisting): touching
  // pairs are gathered into batches whose contact loops vectorise (gran_jkr_bond_batch.h).
  template <int DAMPING, bool NEWTON>
  void compute_batched(int eflag, int vflag);
  template <int DAMPING, bool NEWTON>
  void compute_batched_avx2(int eflag, int vflag);
  template <int DAMPING, bool NEWTON>
  void batched_walk();
  // the AVX2 build: gather and scatter through per-atom rows
  // (gran_jkr_bond_batch_avx2.h)
  template <int DAMPING, bool NEWTON>
  void batched_walk_rows();
  bool prepare_contacts();
  template <int DAMPING>
  void batch_physics(int p0, int n);
  template <bool NEWTON>
  void scatter_batch(int p0, int n);
  template <bool NEWTON>
  void tally_batch(int p0, int n);
  void build_contacts();
  void set_pair_constants(std::size_t p0, std::size_t p1);
  void release_apart(int p0, int n);
  template <class NormalOf>
  bool interacts(int i, int j, double rsq, double radi, double radj, NormalOf normal_of,
                 int &touch, double *hist, int nh, int ib);
  void form_bonds();
  void sync_broken(std::vector<uint64_t> &fresh);
  void allocate();
  void setup_contacts();
  void check_skin();
  double pulloff(double ri, double rj, int itype, int jtype) const;
  void check_time_step();
  void parse_coeff_words(int narg, char **arg, CoeffInput &in);
  void validate_coeffs(const CoeffInput &in, const std::string &who);

  std::vector<CoeffInput> input;     // (n+1)^2, as given or mixed
  std::vector<Contact> contact;      // (n+1)^2
  std::vector<double> cut_type;      // (n+1)^2 cutoff per type pair
  std::vector<double> maxrad;        // per type, max radius present (m)
  int ntypes1 = 0;                   // atom->ntypes + 1

  double cutoff_global = -1.0;
  double dt = 0.0;
  int damping_model = DAMP_VISCOELASTIC;
  int rolling = 0, twisting = 0;
  int size_history = 0, roll_index = 0, twist_index = 0, bond_index = 0, guess_index = 0;
  int bond_form_pending = 0;
  int freeze_group_bit = 0;
  bool constants_per_step = false;    // R*, m* of the contact list formed at every step (fix adapt)
  int rayleigh_warned = 0;

  std::vector<uint64_t> broken_keys;    // sorted, replicated on all ranks
  std::vector<uint64_t> fresh_local;    // broken on this rank during this force call
  std::vector<double> transfer_factor;  // history sign under i <-> j exchange

  using Kernel = void (PairGranJKRBond::*)(int, int);
  Kernel kernel = nullptr;    // chosen once in init_style from the sub-models
  template <std::size_t... I>
  static std::array<Kernel, sizeof...(I)> kernel_table(std::index_sequence<I...>);
  template <std::size_t... I>
  static std::array<Kernel, sizeof...(I)> batched_table(std::index_sequence<I...>);
  int uniform_contact = -1;    // index into contact when all type pairs in use share one
  std::unique_ptr<cfddem::gran::Batch> batch;
  // The batched kernel's pairs and their history; built from the neighbor list and the history
  // fix after each list build (contacts_current: it still indexes the current lists; LAMMPS
  // resets neighbor->ncalls at each run's setup, so builds are counted by the history fix).
  // contacts_newer: it holds values the history fix's arrays do not have yet.
  std::unique_ptr<cfddem::gran::ContactList> contacts;
  bool contacts_current = false;
  bool batched_kernel = false;
  bool contacts_newer = false;
  int history_size_created = 0;
  bool cutoff_warned = false;    // the short-cutoff warning is printed once

  class FixNeighHistory *fix_history = nullptr;
};

}    // namespace LAMMPS_NS

#endif
