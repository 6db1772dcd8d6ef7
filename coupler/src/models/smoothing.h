// smooth_field (cfddem/void_fraction.h) with a call after every sweep: on the part of a divided
// grid the sweep spoils the outermost halo layer (it takes the part's edge for the box's), and
// refilling the halo from the owners after each sweep keeps every cell the whole grid's.
#ifndef CFDDEM_MODELS_SMOOTHING_H
#define CFDDEM_MODELS_SMOOTHING_H

#include "cfddem/grid.h"

#include <functional>
#include <vector>

namespace cfddem {

void smooth_field(const Grid &g, double length, std::vector<double> &field,
                  const std::function<void(std::vector<double> &)> &after_sweep);

}    // namespace cfddem

#endif
