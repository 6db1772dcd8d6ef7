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
#include "parallel/halo.h"

#include <mpi.h>

#include <memory>
#include <vector>

namespace cfddem {

struct Coupler::Impl {
  // comm: the processes of a divided grid (nullptr: replicated).
  Impl(const CouplerConfig &c, const CouplerComm *comm);
  ~Impl();

  // A divided grid: the duplicated communicator (first: whole's initialisation sets it) and
  // this process's block with its halo.
  MPI_Comm comm = MPI_COMM_NULL;
  CouplerConfig whole;                     // as given, checked; the inlet values change (set_inlet_value)
  std::unique_ptr<parallel::Halo> halo;
  // What the parts run on: whole, or on a divided grid the same with grid the local part
  // (Halo::local_grid()) and the faces of the local box inside the whole box slip walls (the
  // halo refills make them harmless; mac_grid.h).
  CouplerConfig cfg;
  GridPart part;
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
  // The rheology's shear-rate bound hits (low, high) over the whole grid: each process counts
  // the cells it owns, and advance() sums a step's hits over the processes.
  long clamped[2] = {0, 0};

  // Picard stop test after a pass: the velocity moved by at most picard_tol of the largest
  // speed from u_eval, the velocity the pass's beta and mu were evaluated at.
  bool picard_converged(const std::vector<double> (&u_eval)[3]) const;
};

namespace flow {
// A divided grid's whole field on every process (restart.cpp): the owned entries of each
// process's values (its part's cells, axis < 0, or faces along axis; ncomp per entry) gathered
// on rank 0 (parallel/gather.h) and broadcast. Collective.
std::vector<double> whole_field(const Coupler::Impl &m, const std::vector<double> &values, int axis, int ncomp = 1);
}    // namespace flow

}    // namespace cfddem

#endif
