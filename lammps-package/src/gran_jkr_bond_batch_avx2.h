// The gather and scatter steps of pair gran/jkr/bond's batched kernel for CPUs with AVX2 and
// FMA (used only from the kernel's AVX2 build; gran_jkr_bond_batch.h has the portable ones).
// Four pairs at a time: each atom's 3-vectors (x, v, omega) come in as one 16-byte and one
// 8-byte load and a 4x4 transpose gives the four pairs' components, where the vectorised
// portable loop loads every element on its own after extracting its index; the forces and
// torques go out the same way in reverse (16 + 8 bytes per 3-vector, never touching the
// neighbouring atom's values). Each atom's sums are formed in the order of the contact list,
// as in the portable kernel.
#ifndef CFDDEM_GRAN_JKR_BOND_BATCH_AVX2_H
#define CFDDEM_GRAN_JKR_BOND_BATCH_AVX2_H

#include "gran_jkr_bond_batch.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#define CFDDEM_AVX2_INLINE __attribute__((target("avx2,fma"), always_inline)) inline

namespace cfddem {
namespace gran {

// r0..r3 to columns: r_c[l] becomes the old r_l[c].
CFDDEM_AVX2_INLINE void transpose4(__m256d &r0, __m256d &r1, __m256d &r2, __m256d &r3)
{
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);
  r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// The 3-vectors (x y z, 0) of atoms idx[0..3] in an array of 3 doubles per atom, as columns
// (c3 zero).
CFDDEM_AVX2_INLINE __m256d load3(const double *a, int i)
{
  const double *p = a + 3 * static_cast<std::ptrdiff_t>(i);
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)), _mm_load_sd(p + 2), 1);
}
CFDDEM_AVX2_INLINE void gather3(const double *a, const int *idx, __m256d &c0, __m256d &c1,
                                __m256d &c2)
{
  __m256d r0 = load3(a, idx[0]), r1 = load3(a, idx[1]), r2 = load3(a, idx[2]),
          r3 = load3(a, idx[3]);
  transpose4(r0, r1, r2, r3);
  c0 = r0;
  c1 = r1;
  c2 = r2;
}
CFDDEM_AVX2_INLINE __m256d gather1(const double *a, const int *idx)
{
  return _mm256_setr_pd(a[idx[0]], a[idx[1]], a[idx[2]], a[idx[3]]);
}

// Adds 3-vector v (lanes 0-2) to a[3 i ...].
CFDDEM_AVX2_INLINE void add3(double *a, int i, const __m256d &v)
{
  double *p = a + 3 * static_cast<std::ptrdiff_t>(i);
  _mm_storeu_pd(p, _mm_add_pd(_mm_loadu_pd(p), _mm256_castpd256_pd128(v)));
  _mm_store_sd(p + 2, _mm_add_sd(_mm_load_sd(p + 2), _mm256_extractf128_pd(v, 1)));
}
CFDDEM_AVX2_INLINE void sub3(double *a, int i, const __m256d &v)
{
  double *p = a + 3 * static_cast<std::ptrdiff_t>(i);
  _mm_storeu_pd(p, _mm_sub_pd(_mm_loadu_pd(p), _mm256_castpd256_pd128(v)));
  _mm_store_sd(p + 2, _mm_sub_sd(_mm_load_sd(p + 2), _mm256_extractf128_pd(v, 1)));
}

// batch_pairs (gran_jkr_bond_batch.h) four pairs at a time.
CFDDEM_AVX2_INLINE int batch_pairs_avx2(Batch &b, const BatchAtoms &a, const int *__restrict ci,
                                        const int *__restrict cj, const double *__restrict touch,
                                        int n)
{
  int apart = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const int *i = ci + k, *j = cj + k;
    __m256d xi, yi, zi, xj, yj, zj;
    gather3(a.x, i, xi, yi, zi);
    gather3(a.x, j, xj, yj, zj);
    const __m256d ri = gather1(a.radius, i), rj = gather1(a.radius, j);
    const __m256d dx = _mm256_sub_pd(xi, xj), dy = _mm256_sub_pd(yi, yj);
    const __m256d dz = _mm256_sub_pd(zi, zj);
    // the fused multiply-adds as GCC contracts the portable loop's expressions
    const __m256d rsq = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy)));
    _mm256_store_pd(b.dx + k, dx);
    _mm256_store_pd(b.dy + k, dy);
    _mm256_store_pd(b.dz + k, dz);
    _mm256_store_pd(b.rsq + k, rsq);
    _mm256_store_pd(b.radi + k, ri);
    _mm256_store_pd(b.radj + k, rj);
    __m256d vi1, vi2, vi3, vj1, vj2, vj3;
    gather3(a.v, i, vi1, vi2, vi3);
    gather3(a.v, j, vj1, vj2, vj3);
    _mm256_store_pd(b.vr1 + k, _mm256_sub_pd(vi1, vj1));
    _mm256_store_pd(b.vr2 + k, _mm256_sub_pd(vi2, vj2));
    _mm256_store_pd(b.vr3 + k, _mm256_sub_pd(vi3, vj3));
    __m256d wi1, wi2, wi3, wj1, wj2, wj3;
    gather3(a.omega, i, wi1, wi2, wi3);
    gather3(a.omega, j, wj1, wj2, wj3);
    _mm256_store_pd(b.wr1 + k, _mm256_fmadd_pd(ri, wi1, _mm256_mul_pd(rj, wj1)));
    _mm256_store_pd(b.wr2 + k, _mm256_fmadd_pd(ri, wi2, _mm256_mul_pd(rj, wj2)));
    _mm256_store_pd(b.wr3 + k, _mm256_fmadd_pd(ri, wi3, _mm256_mul_pd(rj, wj3)));
    const __m256d radsum = _mm256_add_pd(ri, rj);
    const __m256d touching = _mm256_cmp_pd(rsq, _mm256_mul_pd(radsum, radsum), _CMP_LT_OQ);
    _mm256_store_pd(b.active + k, _mm256_and_pd(touching, _mm256_set1_pd(1.0)));
    const __m256d had = _mm256_cmp_pd(_mm256_loadu_pd(touch + k), _mm256_setzero_pd(), _CMP_NEQ_UQ);
    apart += __builtin_popcount(_mm256_movemask_pd(_mm256_andnot_pd(touching, had)));
  }
  if (k < n) apart += batch_pairs(b, a, ci, cj, touch, n, k);
  return apart;
}

// batch_any_contact (gran_jkr_bond_batch.h) four pairs at a time, with the distance formed as
// batch_pairs_avx2 forms it (the same pairs touch).
CFDDEM_AVX2_INLINE bool batch_any_contact_avx2(const BatchAtoms &a, const int *__restrict ci,
                                               const int *__restrict cj,
                                               const double *__restrict touch, int n)
{
  __m256d any = _mm256_setzero_pd();
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const int *i = ci + k, *j = cj + k;
    __m256d xi, yi, zi, xj, yj, zj;
    gather3(a.x, i, xi, yi, zi);
    gather3(a.x, j, xj, yj, zj);
    const __m256d radsum = _mm256_add_pd(gather1(a.radius, i), gather1(a.radius, j));
    const __m256d dx = _mm256_sub_pd(xi, xj), dy = _mm256_sub_pd(yi, yj);
    const __m256d dz = _mm256_sub_pd(zi, zj);
    const __m256d rsq = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy)));
    const __m256d touching = _mm256_cmp_pd(rsq, _mm256_mul_pd(radsum, radsum), _CMP_LT_OQ);
    const __m256d had = _mm256_cmp_pd(_mm256_loadu_pd(touch + k), _mm256_setzero_pd(), _CMP_NEQ_UQ);
    any = _mm256_or_pd(any, _mm256_or_pd(touching, had));
  }
  if (_mm256_movemask_pd(any) != 0) return true;
  return k < n && batch_any_contact(a, ci, cj, touch, n, k);
}

// Adds the forces and torques of the batch's active pairs to the atoms, in batch order.
template <bool NEWTON>
CFDDEM_AVX2_INLINE void scatter_avx2(double *f, double *torque, int nlocal, const Batch &b,
                                     const int *__restrict ci, const int *__restrict cj, int n)
{
  const __m256d zero = _mm256_setzero_pd();
  for (int k = 0; k < n; k += 4) {
    __m256d fr[4] = {_mm256_load_pd(b.fx + k), _mm256_load_pd(b.fy + k), _mm256_load_pd(b.fz + k), zero};
    transpose4(fr[0], fr[1], fr[2], fr[3]);
    __m256d ti[4] = {_mm256_load_pd(b.ti1 + k), _mm256_load_pd(b.ti2 + k), _mm256_load_pd(b.ti3 + k), zero};
    transpose4(ti[0], ti[1], ti[2], ti[3]);
    __m256d tj[4] = {_mm256_load_pd(b.tj1 + k), _mm256_load_pd(b.tj2 + k), _mm256_load_pd(b.tj3 + k), zero};
    transpose4(tj[0], tj[1], tj[2], tj[3]);
    const int m = n - k < 4 ? n - k : 4;
    for (int l = 0; l < m; l++) {
      if (b.active[k + l] == 0.0) continue;
      add3(f, ci[k + l], fr[l]);
      add3(torque, ci[k + l], ti[l]);
      if (NEWTON || cj[k + l] < nlocal) {
        sub3(f, cj[k + l], fr[l]);
        add3(torque, cj[k + l], tj[l]);
      }
    }
  }
}

}    // namespace gran
}    // namespace cfddem

#endif
#endif
