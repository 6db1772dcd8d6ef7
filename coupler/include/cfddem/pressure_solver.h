// Pressure equation of the coupler: the variable-coefficient, cell-centred Poisson problem
//   -div(c grad p) = b
// on a structured grid, with homogeneous Neumann or Dirichlet (p = 0 at the face) conditions
// per box face, solved by preconditioned conjugate gradients.
//
// Discrete operator (SPD; semi-definite with the constant null space if no face is Dirichlet):
//   (A p)_c = sum over the faces f of cell c of  c_f / h_f^2 * (p_c - p_nb)
//   Dirichlet boundary face (p = 0 at the face, half a cell away): c_f * 2 / h_f^2 * p_c
//   Neumann boundary face: no term.
// h_f is the spacing along the face's normal axis (m). With c in units C (e.g. m^2/(Pa s)
// for a mobility), A p has units C Pa/m^2 and b must be given in the same units.
// Cell index c = i + nx (j + ny k). nz == 1: a 2D problem, no z terms at all.
#ifndef CFDDEM_PRESSURE_SOLVER_H
#define CFDDEM_PRESSURE_SOLVER_H

#include "cfddem/grid.h"
#include "cfddem/model_info.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace cfddem {

// Homogeneous boundary condition of the pressure at a box face.
// Dirichlet means p = 0 AT the face (not at the first cell centre).
enum class PressureBC { Neumann, Dirichlet };

struct PressureProblem {
  Grid grid;                                   // nz == 1: 2D, no z terms, 2D transforms only
  std::array<PressureBC, 6> bc{};              // indexed by Face; default all Neumann
  // Positive face conductances c_f (any consistent unit, see above).
  // cx: (nx+1)*ny*nz, face i between cells i-1 and i, index i + (nx+1)*(j + ny*k);
  // cy: nx*(ny+1)*nz, index i + nx*(j + (ny+1)*k); cz: nx*ny*(nz+1) (empty allowed if nz==1).
  // Boundary-face entries (i = 0, nx ...) are used for Dirichlet faces only.
  std::vector<double> cx, cy, cz;
};

// y = A x with the operator documented at the top of this file. x and y hold grid.cells()
// values and must not alias.
void apply_pressure_operator(const PressureProblem &problem, const double *x, double *y);

// Floating-point precision of the "fft" solver's fast-Poisson preconditioner (its transforms
// and tridiagonal sweeps); the CG iteration itself is always in double.
enum class FftPrecision { Double, Single };

struct SolverOptions {
  double tol = 1e-8;      // relative residual ||b - A x||_2 / ||b||_2 to reach
  int maxiter = 2000;     // iterations before SolverError
  // "fft" only: 0 off (default); B >= 1 deflates with piecewise-constant vectors on blocks of
  // B cells per axis (two-level balancing PCG, with the diagonal scaling of the FFT
  // preconditioner; coupler/src/solver/README.md: helps on high-contrast piecewise-constant
  // fields, costs on per-cell random ones). Ignored by the other solvers.
  int deflation_block = 0;
  // "fft" only: Single applies the preconditioner with fftwf_* transforms and float sweeps
  // (input and output in double); it is then not exactly symmetric and the CG uses the
  // flexible (Polak-Ribiere) beta. Measured speed and iterations: coupler/src/solver/README.md.
  FftPrecision fft_precision = FftPrecision::Double;
  // "fft" on a divided grid (grid_division "distributed") only: up to this many cells of the
  // whole grid, the preconditioner is applied to the whole residual on every process (the
  // blocks gathered by one MPI_Allgatherv per iteration, then the whole-grid fast Poisson
  // solve, the same on every process); above it, FFTW's MPI transforms on slabs (two
  // all-to-all redistributions and FFTW's transposes per iteration, the transform work
  // divided). 0: always the slabs. The iterates are the same to round-off either way.
  long fft_gather_cells = 32768;
};

struct SolveStats {
  int iterations = 0;         // PCG iterations of the last solve
  double residual = 0;        // final relative residual ||b - A x|| / ||b||
  bool converged = false;
  double seconds = 0;         // wall time of the solve
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual std::string name() const = 0;
  // Grid and boundary conditions are fixed by the first call; later calls may change the
  // coefficients only (checked, ConfigError otherwise). Plans and workspaces are made here.
  virtual void set_operator(const PressureProblem &problem) = 0;
  // x: initial guess in, solution out. Throws SolverError("... no convergence after N
  // iterations, residual R > tol T ...") when not converged, and SolverError for non-finite
  // b, x or coefficients; returns the stats otherwise. With no Dirichlet face, b is projected
  // onto zero mean and the zero-mean solution is returned.
  virtual SolveStats solve(const std::vector<double> &b, std::vector<double> &x) = 0;
};

// {"fft", "jacobi", "eigen-ic", "mg"}:
//   fft      PCG with an FFTW fast-Poisson preconditioner: the constant-coefficient Laplacian
//            with the same boundary conditions, kappa <= c_max/c_min on every grid
//            (coupler/src/solver/README.md)
//   jacobi   PCG with the diagonal as preconditioner
//   eigen-ic Eigen::ConjugateGradient with Eigen::IncompleteCholesky (baseline)
//   mg       flexible PCG preconditioned by an aggregation multigrid K-cycle whose coarse
//            levels are Galerkin operators built from the coefficients (2D and 3D, every
//            boundary condition): iterations nearly independent of grid and contrast
//            (14-15); faster than fft from contrast 100 up on most fields, about even at
//            contrast 10 and on random or disc-shaped fields (README)
std::vector<std::string> pressure_solver_names();
// Their declarations: each takes the optional parameters tol T and maxiter M (SolverOptions).
const std::vector<ModelInfo> &pressure_solver_models();
// Sets the SolverOptions field of a declared parameter ("tol", "maxiter"); ConfigError otherwise.
void set_solver_option(SolverOptions &options, const std::string &parameter, double value);

// unknown name -> ConfigError("unknown pressure solver 'x' (use fft, jacobi, eigen-ic or mg)")
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string &name, const SolverOptions &options);

}    // namespace cfddem

#endif
