// The library's preconditioned conjugate-gradient loop, shared by the pressure solvers
// (pcg_solvers.cpp) and the momentum predictor (flow/momentum.cpp). The operator, the
// preconditioner and the vector passes come from a System, so each caller keeps its own fused
// or plain kernels while the iteration, its stopping rule and its checks exist once.
//
// A System provides (n = size(), the vectors of length n, none aliasing):
//   std::size_t size() const
//   double residual(const double *x, double *r)        r = b - A x, returns |r|
//   double precondition(const double *r, double *z)    z = M^-1 r, returns r.z
//   double first_direction(const double *z, double *p, double *q)
//                                                      p = z, q = A p, returns p.q
//   double next_direction(double alpha, double *x, const double *z, double beta, double *p, double *q)
//                                                      x += alpha p, then p = z + beta p,
//                                                      q = A p, returns p.q
//   double residual_step(double alpha, const double *q, double *r)
//                                                      r -= alpha q, returns r.r
//   void add_scaled(double alpha, const double *p, double *x)    x += alpha p
//   double dot(const double *a, const double *b) const
//   bool correct_start(const double *r, double *x)     may improve x from r = b - A x (true if
//                                                      it did; false for plain CG)
//   bool flexible() const                              M^-1 not a fixed linear operator: the
//                                                      directions are A-orthogonalised
//                                                      explicitly (beta = -z.Ap / p.Ap)
// The iterate's step along a direction is applied in next_direction, one iteration after the
// step length is known (so that a System may fuse it into its operator pass); the values are
// those of the textbook loop.
#ifndef CFDDEM_SOLVER_KRYLOV_H
#define CFDDEM_SOLVER_KRYLOV_H

#include "cfddem/errors.h"

#include <cmath>
#include <string>

namespace cfddem {
namespace krylov {

struct Result {
  int iterations = 0;
  double residual = 0;    // |b - A x| (absolute, the true residual at the end)
  bool converged = false;
};

// Work vectors of one solve (length n each).
struct Work {
  double *r, *z, *p, *q;
};

// Solves A x = b from the given x until |b - A x| <= target or maxiter iterations. CG runs on
// the recursively updated residual; when it reports convergence the true residual is checked
// and, if round-off made them drift apart, CG restarts from it. who names the solver in the
// messages of the SolverErrors (breakdown, non-finite residual, drift); tol and bnorm only
// enter those messages (target = tol * bnorm).
// The end of an inner loop: the recursion's residual must be finite; the true residual is
// formed in r, and a restart from it is allowed only if the recursion was honest to a factor
// (otherwise the solve stops with the numbers). Returns the true residual norm.
template <class System>
double true_residual_after(System &s, double *x, double *r, double recursive, int it, double target,
                           const std::string &who, double tol, double bnorm)
{
  CFDDEM_CHECK(std::isfinite(recursive), SolverError,
               who << ": residual became " << recursive << " after " << it << " iterations");
  const double rnorm = s.residual(x, r);
  CFDDEM_CHECK(rnorm <= target || recursive > target || rnorm < 1e3 * target, SolverError,
               who << ": residual drift after " << it << " iterations, residual " << rnorm / bnorm << " > tol "
                   << tol);
  return rnorm;
}

template <class System>
Result conjugate_gradient(System &s, double *x, Work w, double target, int maxiter, const std::string &who,
                          double tol, double bnorm)
{
  double rnorm = s.residual(x, w.r);
  int it = 0;
  while (rnorm > target && it < maxiter) {
    if (s.correct_start(w.r, x)) {
      rnorm = s.residual(x, w.r);
      if (!(rnorm > target)) break;
    }
    double rz = s.precondition(w.r, w.z);
    double pq = s.first_direction(w.z, w.p, w.q);
    while (true) {
      CFDDEM_CHECK(std::isfinite(pq) && pq > 0 && std::isfinite(rz) && rz > 0, SolverError,
                   who << ": breakdown after " << it << " iterations (p.Ap = " << pq << ", r.z = " << rz
                       << "), residual " << rnorm / bnorm << " > tol " << tol);
      const double alpha = rz / pq;
      rnorm = std::sqrt(s.residual_step(alpha, w.q, w.r));
      ++it;
      if (!(rnorm > target) || it >= maxiter) {
        s.add_scaled(alpha, w.p, x);
        break;
      }
      const double rz_new = s.precondition(w.r, w.z);
      const double beta = s.flexible() ? -s.dot(w.z, w.q) / pq : rz_new / rz;
      rz = rz_new;
      pq = s.next_direction(alpha, x, w.z, beta, w.p, w.q);
    }
    rnorm = true_residual_after(s, x, w.r, rnorm, it, target, who, tol, bnorm);
  }
  return Result{it, rnorm, rnorm <= target};
}

// Single-reduction CG (Chronopoulos and Gear 1989), for a System whose sums are over processes:
// the iterates of conjugate_gradient in exact arithmetic, with the sums of an iteration (r.u,
// (A u).u and r.r, u = M^-1 r) in one reduction instead of two or three. The direction p and its
// product q = A p follow from recurrences (p = u + beta p, q = A u + beta q), so an iteration
// still takes one product, and alpha = gamma / (delta - beta gamma / alpha_old) with gamma = r.u,
// delta = (A u).u. The same stopping rule, checks and restart from the true residual as
// conjugate_gradient. A System provides size(), residual(x, r) (as above) and
//   void precondition_apply(const double *r, double *u, double *w, double sums[3])
//                            u = M^-1 r, w = A u, sums = {r.u, w.u, r.r} (one reduction)
//   void update(double alpha, const double *p, const double *q, double *x, double *r)
//                            x += alpha p, r -= alpha q
//   void directions(double beta, const double *u, const double *w, double *p, double *q)
//                            p = u + beta p, q = w + beta q (beta = 0: p = u, q = w)
struct SingleSumWork {
  double *r, *u, *w, *p, *q;
};

template <class System>
Result conjugate_gradient_single_sum(System &s, double *x, SingleSumWork v, double target, int maxiter,
                                     const std::string &who, double tol, double bnorm)
{
  double rnorm = s.residual(x, v.r);
  int it = 0;
  while (rnorm > target && it < maxiter) {
    double sums[3];
    s.precondition_apply(v.r, v.u, v.w, sums);
    double gamma = sums[0], delta = sums[1];
    double alpha = gamma / delta;
    s.directions(0.0, v.u, v.w, v.p, v.q);
    while (true) {
      CFDDEM_CHECK(std::isfinite(alpha) && alpha > 0 && std::isfinite(gamma) && gamma > 0, SolverError,
                   who << ": breakdown after " << it << " iterations (r.z = " << gamma << ", step " << alpha
                       << "), residual " << rnorm / bnorm << " > tol " << tol);
      s.update(alpha, v.p, v.q, x, v.r);
      ++it;
      s.precondition_apply(v.r, v.u, v.w, sums);
      rnorm = std::sqrt(sums[2]);
      if (!(rnorm > target) || it >= maxiter) break;
      const double beta = sums[0] / gamma;
      gamma = sums[0];
      delta = sums[1];
      alpha = gamma / (delta - beta * gamma / alpha);
      s.directions(beta, v.u, v.w, v.p, v.q);
    }
    rnorm = true_residual_after(s, x, v.r, rnorm, it, target, who, tol, bnorm);
  }
  return Result{it, rnorm, rnorm <= target};
}

}    // namespace krylov
}    // namespace cfddem

#endif
