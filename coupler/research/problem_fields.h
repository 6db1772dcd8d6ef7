// Pressure problems with made-up coefficient fields, for the benchmarks and the tests that
// compare solvers on them (not part of the shipped library).
#ifndef CFDDEM_RESEARCH_PROBLEM_FIELDS_H
#define CFDDEM_RESEARCH_PROBLEM_FIELDS_H

#include "cfddem/pressure_solver.h"

#include <array>

namespace cfddem {

// Face coefficients constant on blocks of 4 x 4 (x 4) faces, each block's value
// contrast^u with u uniform in [0, 1) from a generator seeded with seed: a log-uniform field
// of the given contrast, like the packed and open regions of a bed.
PressureProblem blocky_pressure_problem(const Grid &g, const std::array<PressureBC, 6> &bc, double contrast,
                                        unsigned seed);

}    // namespace cfddem

#endif
