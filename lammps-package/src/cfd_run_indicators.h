// Indicators of a coupled run's numerical health, gathered at every fluid step of a run and
// printed by fix cfd/coupling at its end: how far the solves fell short of their tolerances,
// how often a model hit a bound, and the Courant-like numbers of the coupling interval.
// Plain data and arithmetic (no LAMMPS), so the rules are unit-testable.
#ifndef CFDDEM_CFD_RUN_INDICATORS_H
#define CFDDEM_CFD_RUN_INDICATORS_H

#include <string>

namespace cfddem {
class Coupler;
struct Grid;

// Per-particle figures of one fluid step. A parallel DEM code computes them per process
// (local) and combines them over the processes (maxima of the first two, sums of the others)
// before RunIndicators::reset and record.
struct ParticleFigures {
  double speed_max = 0;          // max |v_p| over the grid's axes (m/s)
  double beta_over_m_max = 0;    // max beta/m over mobile particles (1/s)
  double drag_floor = 0, drag_cap = 0;    // DragModel bound hits since the coupler was built
  // This process's: n particles, 3n velocities `v`, beta/m of mobile particles (nullptr: none).
  static ParticleFigures local(const Coupler &c, int n, const double *v, const double *beta_over_m);
};

struct RunIndicators {
  long steps = 0;                    // fluid steps recorded
  double pressure_residual_max = 0;  // largest final relative residual of a pressure solve
  long pressure_unconverged = 0;     // solves reported not converged (maxiter stops the run)
  int pressure_iterations_max = 0;
  double continuity_max = 0;         // largest continuity residual / its right-hand side norm
  int momentum_iterations_max = 0;
  int momentum_maxiter = 0;          // its limit per solve (a solve that reaches it stops the run)
  int picard_max = 0;                // most Picard passes in a step
  long picard_at_limit = 0;          // steps of a nonlinear model that used every pass allowed
  long clipped_cells_max = 0;        // cells at alpha_min in one mapping, at most
  long outside_max = 0;              // particles outside the grid at one step, at most
  long shear_clamps = 0, drag_floor = 0, drag_cap = 0;    // bound hits during the run
  double fluid_courant = 0;          // max |u_face| T / h over faces and steps
  double particle_courant = 0;       // max |v_p| T / h over particles and steps
  double drag_number = 0;            // max beta T / m over mobile particles and steps

  // Start a run: counters that are totals since the coupler was built count from here (p: the
  // particle figures now, of all processes).
  void reset(const Coupler &c, const ParticleFigures &p);
  // One fluid step of length T (s) with the particle figures p of all processes;
  // picard_limit the passes allowed.
  void record(const Coupler &c, double T, const ParticleFigures &p, int picard_limit);
  // The momentum solve's iterations of the step just recorded, against its maxiter.
  void note_momentum(int iterations, int maxiter);
  // One paragraph for the log: what the run's numbers were, and a warning list (empty
  // when nothing is out of its safe range).
  std::string summary(const std::string &fix_id, double tol) const;
  std::string warnings(double tol) const;

 private:
  long start_shear_ = 0, start_floor_ = 0, start_cap_ = 0;
};

// A warning when the fluid cells are finer than the largest particle (diameter d_max, m)
// and the smoothing length does not make up for it: a cell's void fraction then swings as
// single particles cross it. Empty when the grid is fine for these particles.
std::string cell_size_warning(const Grid &g, double d_max, double smooth_length);

}    // namespace cfddem

#endif
