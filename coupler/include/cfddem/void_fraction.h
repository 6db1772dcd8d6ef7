// Void fraction: particles -> cells (run-time selectable mapping), exact solid-volume
// conservation, clipping and smoothing.
//
// A mapping produces, per particle, the cells it touches and weights that sum to 1
// (ParticleCellWeights). The same weights are used in both directions (particle_forces.h):
// depositing solid volume and spreading particle forces to cells, and interpolating fluid
// fields back to particles, so the fluid receives exactly minus the particle force sum.
//
// "centre":  the whole particle volume goes into the cell holding its centre.
// "divided": the sphere is cut into 28 pieces of equal volume (an inner ball of 8/28 of the
//   volume cut into 8 equal sectors around the cube-vertex directions, an outer shell cut
//   into 20 equal sectors around the dodecahedron-vertex directions; both sets rotated by a
//   fixed angle so that no sample lies on an axis plane through the centre). Each piece
//   carries 1/28 of the volume to the cell holding its sample point (at the median radius
//   of its shell), as CFDEM's "divided" model does with 29 pieces. Both sets are centrally
//   symmetric, so a particle centred on a cell face gives exactly half to each side.
// Points outside the box are clamped into the boundary cell, so no volume is lost.
//
// alpha = 1 - (solid volume)/(cell volume), clipped to [alpha_min, 1]; each clipped cell is
// counted. On a quasi-2D grid (nz == 1) a cell spans the gap and alpha is the 3D fraction.
// Clipping changes alpha only; the deposited solid volume (VoidFractionResult) is unclipped.
//
// References: CFDEMcoupling voidFractionModel "divided" (C. Goniva, C. Kloss et al., Particuology
// 10 (2012) 582-591); diffusion smoothing as in SediFoam: R. Sun, H. Xiao, Diffusion-based
// coarse graining in hybrid continuum-discrete solvers, Int. J. Multiphase Flow 77 (2015) 142-157.
#ifndef CFDDEM_VOID_FRACTION_H
#define CFDDEM_VOID_FRACTION_H

#include "cfddem/grid.h"
#include "cfddem/model_info.h"

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace cfddem {

// CSR-like: particle p maps to cell[k], weight[k] for k in [offset[p], offset[p+1]).
struct ParticleCellWeights {
  std::vector<std::size_t> offset{0};    // particles() + 1 entries
  std::vector<std::size_t> cell;
  std::vector<double> weight;            // sums to 1 per particle (to round-off)
  int particles() const { return static_cast<int>(offset.size()) - 1; }
  void clear()
  {
    offset.assign(1, 0);
    cell.clear();
    weight.clear();
  }
};

struct VoidFractionResult {
  long clipped = 0;            // cells where 1 - solid fraction < alpha_min
  double solid_volume = 0;     // total solid volume deposited (m^3)
};

class VoidFractionModel {
 public:
  virtual ~VoidFractionModel() = default;
  virtual std::string name() const = 0;
  // "name: the mapping" from the registry's declaration (void_fraction_models()).
  std::string description() const;
  // x: 3n positions (m), radius: n radii (m). Replaces the content of w.
  virtual void map(const Grid &, int n, const double *x, const double *radius, ParticleCellWeights &w) const = 0;
};

std::vector<std::string> void_fraction_names();    // {"centre", "divided"}
// The sample points of the divided model's 28 pieces on the unit sphere (scaled by the radius
// and added to the centre; the mapping puts 1/28 of the volume in each one's cell).
const std::array<std::array<double, 3>, 28> &divided_sample_points();
const std::vector<ModelInfo> &void_fraction_models();    // their declarations (no parameters)
// Unknown name -> ConfigError("unknown void fraction model 'x' (use centre or divided)").
std::unique_ptr<VoidFractionModel> make_void_fraction(const std::string &name);

inline double sphere_volume(double radius) { return 4.18879020478639098 * radius * radius * radius; }

// Per-cell solid volume fraction (1 - alpha before clipping): solid[c] = sum_p w_pc V_p / V_cell.
// Resizes solid to grid.cells().
void solid_fraction(const Grid &, const ParticleCellWeights &, const double *radius, std::vector<double> &solid);

// alpha = 1 - solid, clipped to [alpha_min, 1] (0 < alpha_min < 1, else ConfigError).
// Result: clipped count and the total solid volume in solid (before clipping).
VoidFractionResult void_fraction_from_solid(const Grid &, const std::vector<double> &solid, double alpha_min,
                                            std::vector<double> &alpha);

// Diffusion smoothing over length L (m): the field evolves by d(phi)/dt = lap(phi) for a time
// L^2/4 (SediFoam's choice; a point source becomes a Gaussian of standard deviation L/sqrt(2)
// per axis), in explicit flux-form sweeps within the stable and positivity-preserving step,
// zero flux through the box faces, no z fluxes when nz == 1. The sum over cells is conserved
// to round-off and the field stays within its initial min/max. L = 0: no-op; L < 0: ConfigError.
void smooth_field(const Grid &, double length, std::vector<double> &field);
// Number of explicit sweeps smooth_field uses for this grid and L (cost estimate).
int smooth_field_sweeps(const Grid &, double length);

// Convenience: map -> solid fraction -> optional smoothing -> alpha.
VoidFractionResult compute_void_fraction(const Grid &, const VoidFractionModel &, int n, const double *x,
                                         const double *radius, double smooth_length, double alpha_min,
                                         ParticleCellWeights &w, std::vector<double> &alpha);

}    // namespace cfddem

#endif
