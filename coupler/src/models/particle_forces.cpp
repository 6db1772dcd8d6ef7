// Many-particle loops of the particle-force kernels (cfddem/particle_forces.h).
#include "cfddem/particle_forces.h"

namespace cfddem {

CFDDEM_VECTOR_CLONES void effective_drag_coefficients(std::size_t n, const double *beta, const double *mass, double dt,
                                                      double *out)
{
  // effective_drag_coefficient without its branches (dt > 0; beta <= 0 gives 0).
  for (std::size_t i = 0; i < n; ++i) {
    const double b = beta[i];
    const double eff = -(mass[i] / dt) * fastmath::expm1(-(b * dt / mass[i]));
    out[i] = b > 0 ? eff : 0.0;
  }
}

}    // namespace cfddem
