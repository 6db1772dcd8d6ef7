// The FFTW real-to-real transform pair that diagonalises the 3-point pressure stencil along one
// axis, from that axis's two face conditions (fft_poisson.h): Neumann at both ends the cosine
// pair, Dirichlet at both the sine pair, mixed ends the quarter-wave transforms, which are
// their own inverses. Shared by the whole-grid and the distributed fast-Poisson solvers.
#ifndef CFDDEM_SOLVER_R2R_KINDS_H
#define CFDDEM_SOLVER_R2R_KINDS_H

#include "cfddem/pressure_solver.h"

#include <fftw3.h>

namespace cfddem {

inline void r2r_kinds(PressureBC lo, PressureBC hi, fftw_r2r_kind &forward, fftw_r2r_kind &inverse)
{
  const bool dlo = lo == PressureBC::Dirichlet, dhi = hi == PressureBC::Dirichlet;
  if (!dlo && !dhi) {
    forward = FFTW_REDFT10;
    inverse = FFTW_REDFT01;
  } else if (dlo && dhi) {
    forward = FFTW_RODFT10;
    inverse = FFTW_RODFT01;
  } else if (dlo) {
    forward = inverse = FFTW_RODFT11;
  } else {
    forward = inverse = FFTW_REDFT11;
  }
}

}    // namespace cfddem

#endif
