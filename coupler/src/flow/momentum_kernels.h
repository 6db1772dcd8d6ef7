// Pointwise kernels of the momentum predictor's CG (momentum.cpp): the face stencil of one
// velocity component in one pass, and the vector passes with their sums. The systems are a
// few thousand faces (they stay in cache), so a pass costs what its arithmetic costs; a sum
// taken in index order is one chain of dependent additions (one add latency per face, several
// times the rest of the loop), so every sum here runs four partial sums, each over every
// fourth face, added at the end: (s0 + s1) + (s2 + s3). That order is fixed, so a solve gives
// the same bits on every process and every run.
#ifndef CFDDEM_FLOW_MOMENTUM_KERNELS_H
#define CFDDEM_FLOW_MOMENTUM_KERNELS_H

#include <cstddef>

namespace cfddem {
namespace flow {

// sum_f term(f) over f in [0, n) as four interleaved partial sums (see above). term may also
// write element f (it is called once per f, in increasing f within each group of four).
template <class Term> inline double split_sum(std::size_t n, Term term)
{
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::size_t f = 0;
  for (; f + 4 <= n; f += 4) {
    s0 += term(f);
    s1 += term(f + 1);
    s2 += term(f + 2);
    s3 += term(f + 3);
  }
  if (f < n) s0 += term(f);
  if (f + 1 < n) s1 += term(f + 1);
  if (f + 2 < n) s2 += term(f + 2);
  return (s0 + s1) + (s2 + s3);
}

// The assembled system of one velocity component on its face layout: y = diag x minus, per
// axis b with a coupling (stride[b] < n), coef[b][f] x[f + stride] and coef[b][f - stride]
// x[f - stride]; rows with fixed[f] are zero (ViscousStencil::apply, the same operations in the
// same order per face, so the same bits).
struct FaceStencil {
  std::size_t n = 0;
  const double *diag = nullptr;
  const double *coef[3] = {nullptr, nullptr, nullptr};
  std::size_t stride[3] = {0, 0, 0};    // 0: no coupling along that axis
  const char *fixed = nullptr;
};

// y = M x in one pass over the faces (x and y must not alias).
inline void apply_face_stencil(const FaceStencil &m, const double *__restrict x, double *__restrict y)
{
  const std::size_t n = m.n;
  std::size_t reach = 0;    // the largest stride: faces closer than it to an end miss neighbours
  for (std::size_t st : m.stride) reach = st > reach ? st : reach;
  // Ends: every neighbour checked.
  auto row_checked = [&](std::size_t f) {
    double acc = m.diag[f] * x[f];
    for (int b = 0; b < 3; ++b) {
      const std::size_t st = m.stride[b];
      if (st == 0) continue;
      if (f + st < n) acc -= m.coef[b][f] * x[f + st];
      if (f >= st) acc -= m.coef[b][f - st] * x[f - st];
    }
    y[f] = m.fixed[f] ? 0.0 : acc;
  };
  const std::size_t lo = reach < n ? reach : n;
  const std::size_t hi = n > reach ? n - reach : lo;
  for (std::size_t f = 0; f < lo; ++f) row_checked(f);
  // Interior: every coupling present (the axes are tested once per pass, not per face), a
  // loop the compiler vectorises.
  const std::size_t s0 = m.stride[0], s1 = m.stride[1], s2 = m.stride[2];
  const double *__restrict d = m.diag;
  const double *__restrict c0 = m.coef[0];
  const double *__restrict c1 = m.coef[1];
  const double *__restrict c2 = m.coef[2];
  const char *__restrict fx = m.fixed;
  if (s0 && s1 && s2) {
    for (std::size_t f = lo; f < hi; ++f) {
      double acc = d[f] * x[f];
      acc -= c0[f] * x[f + s0];
      acc -= c0[f - s0] * x[f - s0];
      acc -= c1[f] * x[f + s1];
      acc -= c1[f - s1] * x[f - s1];
      acc -= c2[f] * x[f + s2];
      acc -= c2[f - s2] * x[f - s2];
      y[f] = fx[f] ? 0.0 : acc;
    }
  } else if (s0 && s1) {
    for (std::size_t f = lo; f < hi; ++f) {
      double acc = d[f] * x[f];
      acc -= c0[f] * x[f + s0];
      acc -= c0[f - s0] * x[f - s0];
      acc -= c1[f] * x[f + s1];
      acc -= c1[f - s1] * x[f - s1];
      y[f] = fx[f] ? 0.0 : acc;
    }
  } else {
    for (std::size_t f = lo; f < hi; ++f) row_checked(f);
  }
  for (std::size_t f = hi; f < n; ++f) row_checked(f);
}

}    // namespace flow
}    // namespace cfddem

#endif
