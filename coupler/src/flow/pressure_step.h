// The pressure step (coupler/README.md "Numerics", steps 5-6): the pressure increment dp of
// the incremental projection and the correction of the face velocities,
//
//   -div(c_f grad dp) = -(continuity defect of u*, p),      u_f = u*_f - ((alpha_f + phi_h)/A_f) grad dp,
//   p += dp,
//
// with the continuity of the configuration: "lagged", d(alpha)/dt + div(alpha u) = 0 and
// c_f = alpha_f (alpha_f + phi_h)/A_f, or "implicit", div(alpha u + phi v_s) = 0 with the
// predicted solid flux phi v_s = g u + q - mob grad p (solid_flux.h) and
// c_f = (alpha_f + g_f)(alpha_f + phi_h)/A_f + mob_f. Dirichlet (dp = 0) where the pressure is
// given on a box face, Neumann elsewhere. After the correction the discrete continuity residual
// is the solver's: below tol times the norm of the right-hand side.
#ifndef CFDDEM_FLOW_PRESSURE_STEP_H
#define CFDDEM_FLOW_PRESSURE_STEP_H

#include "cfddem/coupler.h"
#include "cfddem/pressure_solver.h"
#include "flow/boundary_conditions.h"
#include "flow/fields.h"
#include "flow/solid_flux.h"

#include <array>
#include <memory>
#include <vector>

namespace cfddem {
namespace flow {

class PressureStep {
 public:
  PressureStep() = default;
  // grid and bcs are kept by pointer (they must outlive this); the solver is made from
  // cfg.solver and cfg.solver_options (ConfigError for an unknown name). On a divided grid
  // (grid.divided()) the solver is the distributed one (make_distributed_pressure_solver) on
  // the whole box with its pressure conditions box_bc, given the conductances of the owned
  // block's faces; dp is refilled in the halo, and the norms are sums over the processes.
  PressureStep(const MacGrid &grid, const BoundaryConditions &bcs, const CouplerConfig &cfg,
               const std::array<PressureBC, kNumFaces> &box_bc);

  // Solves for dp from f (u*, A, phi_h, the void fractions) and the solid flux of the pass
  // (implicit continuity only), corrects f.u and f.p; adds the solver's iterations.
  void project(double dt, FlowFields &f, const SolidFlux &solid, long &iterations);

  bool implicit() const { return implicit_; }
  const PressureSolver &solver() const { return *solver_; }
  const PressureProblem &problem() const { return problem_; }
  const SolveStats &stats() const { return stats_; }
  double rhs_norm() const { return rhs_norm_; }                // 2-norm of the right-hand side (1/s)
  double continuity_residual() const { return residual_; }     // 2-norm of the defect after the step (1/s)

 private:
  double conductance(const FlowFields &f, const SolidFlux &s, int a, std::size_t fc) const;
  // The continuity equation's defect in cell (i, j, k) at the current u and p (1/s).
  double continuity_defect(const FlowFields &f, const SolidFlux &s, int i, int j, int k, double dt) const;
  double divergence(const FlowFields &f, int i, int j, int k) const;    // div(alpha u) (1/s)

  const MacGrid *grid_ = nullptr;
  const BoundaryConditions *bcs_ = nullptr;
  bool implicit_ = true;
  std::unique_ptr<PressureSolver> solver_;
  PressureProblem problem_;
  SolveStats stats_;
  double rhs_norm_ = 0, residual_ = 0;
  std::vector<double> b_, dp_, dp_owned_;
  std::vector<std::size_t> owned_cells_;    // divided: the local index of each owned cell, owned() order
  std::vector<std::size_t> block_faces_[3];    // divided: the local index of each face of the owned block
};

}    // namespace flow
}    // namespace cfddem

#endif
