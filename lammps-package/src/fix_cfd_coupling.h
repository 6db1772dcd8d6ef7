// fix cfd/coupling: couples the particles of a group to the cfddem porous-media fluid
// (cfddem::Coupler). Every N DEM steps each rank hands its own particles of the group to its
// copy of the fluid, the ranks sum the particles' cell contributions (MPI_Allreduce), the
// replicated fluid advances by N dt, and each rank stores the fluid force on its own
// particles; that force is added to the particles at every DEM step.
// Doc page: lammps-package/doc/fix_cfd_coupling.md.
#ifndef CFDDEM_FIX_CFD_COUPLING_H
#define CFDDEM_FIX_CFD_COUPLING_H

#include "fix.h"

#include "cfd_run_indicators.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace cfddem {
class Coupler;
struct CouplerConfig;
struct GridBlocks;
class PvdWriter;
class Reduction;
}    // namespace cfddem

namespace LAMMPS_NS {

class FixCfdCoupling : public Fix {
 public:
  // Global vector entries (1-based in the input: f_ID[k] is entry k-1 here).
  enum Entry {
    InletPressure = 0,
    InletFlow,
    OutletFlow,
    PressureIterations,
    PressureResidual,
    MaxViscosity,
    MinVoidFraction,
    ClippedCells,
    ShearRateBoundHits,
    FluidForceX,
    FluidForceY,
    FluidForceZ,
    ImpulseToParticlesX,
    ImpulseToParticlesY,
    ImpulseToParticlesZ,
    ImpulseFromFluidX,
    ImpulseFromFluidY,
    ImpulseFromFluidZ,
    FluidSteps,
    FluidTime,
    ContinuityResidual,
    MomentumIterations,
    DragSlipFloorHits,
    DragCapHits,
    PicardPasses,
    ParticlesOutside,
    NumEntries
  };

  FixCfdCoupling(class LAMMPS *, int, char **);
  ~FixCfdCoupling() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void post_run() override;
  double compute_vector(int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // For tests and tools linked to the package.
  const cfddem::Coupler &coupler() const { return *coupler_; }
  int coupling_interval() const { return every_; }
  long fluid_steps() const { return nfluid_steps_; }
  long remaps_requested() const { return nremap_requests_; }

 private:
  void parse(int narg, char **arg);
  void print_summary();
  void fluid_step();
  // This rank's members into the coupler's arrays, in one pass: also whether a member moved
  // (or joined) since the last fluid step, whether this rank's list changed and whether every
  // member has a history (the ranks' sums decide a remap and the use of the history).
  void collect_particles(bool &moved_here, bool &list_changed, bool &history_complete);
  void wrap_periodic(double x[3]) const;    // by periodic image into the box
  bool history_in_place() const;  // the per-atom history array is the coupler's (group all)
  void store_history();           // the coupler's particle history into the per-atom array
  void scatter_forces();
  void make_coupler();            // coupler_ from config_, with the ranks' reduction or communicator
  cfddem::GridBlocks blocks_of_ranks();    // the sub-domains as blocks (grid division distributed)
  void write_vtk_snapshot();
  void check_box() const;                    // the box is still the one the grid was built on
  void warn_outside();
  // The physics settings compared at a restart: kinds (an error if changed) and values (a
  // warning), as "name value" lines.
  std::string settings_text(bool kinds) const;
  void compare_settings(const std::string &kinds, const std::string &values);
  [[noreturn]] void config_error(const std::string &keyword, const std::string &message);

  int every_ = 1;                                // coupling interval N (DEM steps)
  std::unique_ptr<cfddem::CouplerConfig> config_;
  std::unique_ptr<cfddem::Coupler> coupler_;
  bool gravity_given_ = false;                   // 'gravity' keyword, else fix gravity
  bool frozen_ = false;                          // 'frozen yes': the DEM holds the group fixed
  // The interval-mean drag on mobile particles needs the non-fluid force of each interval,
  // measured from the particles' velocity change (non_fluid_force).
  bool measure_other_force() const;
  double interval_inverse_span() const;    // 1/T of the interval ending now (0: none)
  void non_fluid_force(int i, double inv_span, double out[3]) const;
  void restart_interval(int i);    // member i: its velocity now, the applied sum back to 0
  void interval_start();           // the same for atoms outside the group (no interval)
  bool interval_from_setup_ = false;             // that fluid step ran in setup (full-step v)
  bool in_setup_ = false;
  bool frozen_warned_ = false;
  std::array<std::string, 6> inlet_variable_;    // per face: name of an equal-style variable
  std::array<int, 6> inlet_ivar_{{-1, -1, -1, -1, -1, -1}};

  int vtk_every_ = 0;                            // DEM steps between .vti files, 0: off
  // Fluid steps since the first of the current schedule (-1: none yet); a file is written
  // when it is a multiple of vtk_every_ / every_.
  long vtk_phase_ = -1;
  bool outside_warned_ = false;
  std::string vtk_prefix_;
  std::unique_ptr<cfddem::PvdWriter> pvd_;

  // Per atom (the arrays move with the atoms; pack_atom/unpack_atom give the record of
  // exchange and restart): what the loop of drag_response reads at every DEM step, each
  // quantity an array of its own in the layout of LAMMPS's x, v and f (3 contiguous values per
  // atom, one per scalar), so that the loop runs over blocks of atoms in vector registers and
  // writes back only what it changes; the rest, used at fluid steps only, in interval_.
  // Read and written at every DEM step: step_force_ (3) the fluid force applied at the last
  //   DEM step (N; the per-atom output array); last_v_ (3) the velocity at this fix's last
  //   post_force (m/s); applied_sum_ (3) the fluid force applied over this interval (N,
  //   weighted as the kicks).
  // Read at every DEM step, written at fluid steps: step_gain_ beta_dt (kg/s) and step_hold_
  //   1 - beta_dt/beta of one DEM step; target_ (3) the velocity
  //   w = u + (non-drag fluid force)/beta the drag pulls the particle to (m/s).
  // interval_, used at fluid steps only: StartV (3) the velocity at the last fluid step (m/s);
  //   InGroup 1 if the atom was in the group then (0: created since, no interval to measure);
  //   Base (3) the coupler's interval-mean fluid force (N); HaveHistory 1 if history_ holds
  //   the atom's particle history of that step; PrevX (3) and PrevRadius the wrapped position
  //   (m) and radius (m) given to the coupler then (NaN: unknown); Slot the atom's place then,
  //   rank * 2^32 + position in the rank's list (-1: none), so a rank sees whether its list is
  //   still the one it mapped.
  // history_atom_ (kHistoryColumns): the coupler's particle history of the last fluid step
  //   (cfddem::Coupler::particle_history), rows in the coupler's layout so that with group all
  //   the coupler reads and writes the array itself.
  static constexpr int kStepColumns = 9;        // step_force_, last_v_, applied_sum_
  static constexpr int kResponseColumns = 5;    // step_gain_, step_hold_, target_
  enum IntervalColumn {
    StartV = 0,
    InGroup = 3,
    Base = 4,
    HaveHistory = 7,
    PrevX = 8,
    PrevRadius = 11,
    Slot = 12,
    kIntervalColumns = 13
  };
  static constexpr int kHistoryColumns = 6;    // cfddem::Coupler::kParticleHistoryValues
  static constexpr int kAtomValues = kStepColumns + kResponseColumns + kIntervalColumns + kHistoryColumns;
  // The per-atom record of restart files of versions 5 and 6 (its first part).
  static constexpr int kAtomValuesV6 = kStepColumns + kResponseColumns + HaveHistory;
  void pack_atom(int i, double *buf) const;
  void unpack_atom(int i, const double *buf, int count);
  double **step_force_ = nullptr;
  double **last_v_ = nullptr;
  double **applied_sum_ = nullptr;
  double **target_ = nullptr;
  double *step_gain_ = nullptr;
  double *step_hold_ = nullptr;
  double **interval_ = nullptr;
  double **history_atom_ = nullptr;
  bool last_call_in_setup_ = false;    // last_v_ is a full-step velocity: half a kick since
  void drag_response(bool kick);    // adds the fluid force of this step to f (see the .cpp)
  // drag_response's step drag of local atoms [begin, end), every one a member that responds:
  // 4 atoms at a time in AVX2 registers (3 vectors of 4 per quantity), the same operations per
  // value as the scalar form; returns the first atom it left (the scalar form does the rest).
  int step_drag_avx2(int begin, int end, double share_per_dt, double weight);
  bigint last_fluid_step_ = -1;                  // time step of the last fluid advance
  long nfluid_steps_ = 0;
  long nremap_requests_ = 0;                     // fluid steps on which particles had moved
  long momentum_iterations_before_ = 0;          // coupler counter before the last fluid step

  // This rank's particles of the group at the last fluid step, in local_index_ order (kept
  // between steps: no page faults per step).
  std::vector<double> x_, v_, radius_, mass_, force_, other_, beta_, history_;
  std::vector<int> local_index_;
  // The run's numerical health, printed at its end (cfd_run_indicators.h).
  cfddem::RunIndicators indicators_;
  std::vector<double> beta_over_m_;
  std::vector<double> scatter_scratch_;    // beta, mass and beta_eff of this rank's particles
  bigint previous_count_ = -1;             // members over all ranks at the last fluid step
  // Sums over the ranks for the coupler (MPI_Allreduce on world); none on one rank.
  std::unique_ptr<cfddem::Reduction> reduction_;
  bool uses_history() const;               // the coupler's particle history matters

  std::array<double, NumEntries> vector_{};
  double time_gather_ = 0, time_fluid_ = 0, time_scatter_ = 0, time_apply_ = 0;
  double run_start_ = 0;
  std::array<double, 4> coupler_time_at_setup_{};
};

}    // namespace LAMMPS_NS

#endif
