// The viscosity of the step (coupler/README.md "Numerics", step 2): the shear rate
// gammadot = sqrt(2 D:D) of the current velocity and mu = mu(gammadot) of the rheology, per cell
// (non-Newtonian only). D_aa at the cell centre from its two faces; D_ab on the cell edges from
// the face velocities and the wall ghosts of the viscous stencil, squared and averaged over the
// four edges of a cell; with hele_shaw the shear across the gap, c(n) |u|/b, is added.
#ifndef CFDDEM_FLOW_VISCOSITY_H
#define CFDDEM_FLOW_VISCOSITY_H

#include "cfddem/coupler.h"
#include "cfddem/rheology.h"
#include "flow/fields.h"
#include "flow/viscous_stress.h"

namespace cfddem {
namespace flow {

// fl.gamma and fl.mu from fl.u (and fl.ucell for the gap shear) on the cells this process owns
// (grid.own_lo, own_n: every cell when replicated); the halo cells keep their values until the
// caller refills them (MacGrid::fill_cells). Nothing for a Newtonian fluid.
void shear_rate_and_viscosity(const MacGrid &grid, const ViscousStencil &viscous, const Rheology &rheology,
                              const CouplerConfig &cfg, FlowFields &fl, CouplerCounters &counters);

}    // namespace flow
}    // namespace cfddem

#endif
