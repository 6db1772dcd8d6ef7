// State of cfddem::Coupler (private to the library): the parts of the fluid step, each in its
// own file pair, and the Coupler's counters. See coupler/README.md for the numerics and
// src/flow/README.md for the parts.
#ifndef CFDDEM_COUPLER_IMPL_H
#define CFDDEM_COUPLER_IMPL_H

#include "cfddem/coupler.h"
#include "cfddem/drag.h"
#include "cfddem/rheology.h"
#include "cfddem/void_fraction.h"
#include "flow/boundary_conditions.h"
#include "flow/fields.h"
#include "flow/mac_grid.h"
#include "flow/momentum.h"
#include "flow/particle_exchange.h"
#include "flow/pressure_step.h"
#include "flow/viscous_stress.h"

#include <memory>
#include <vector>

namespace cfddem {

struct Coupler::Impl {
  explicit Impl(const CouplerConfig &c);

  CouplerConfig cfg;                       // checked; the inlet values change (set_inlet_value)
  flow::MacGrid grid;                      // geometry: cell and face boxes
  flow::BoundaryConditions bcs;            // every question about a box face
  std::unique_ptr<Rheology> rheology;
  std::unique_ptr<DragModel> drag;
  std::unique_ptr<VoidFractionModel> vfmodel;
  flow::PressureStep pressure;             // pressure increment and correction (owns the solver)
  flow::FlowFields fields;                 // u, p, alpha, mu, ... and the exchange coefficients
  flow::ViscousStencil viscous;            // the div(tau) stencils (reads the no-slip flags of bcs)
  flow::MomentumPredictor momentum;        // u* per component
  mutable CouplerTimers timers;
  mutable CouplerCounters counters;
  flow::ParticleExchange particles;        // particles, mapping, drag, forces, solid flux
  double t = 0;                            // fluid time (s)

  // Picard stop test after a pass: the velocity moved by at most picard_tol of the largest
  // speed from u_eval, the velocity the pass's beta and mu were evaluated at.
  bool picard_converged(const std::vector<double> (&u_eval)[3]) const;
};

}    // namespace cfddem

#endif
