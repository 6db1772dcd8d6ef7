// The gather and scatter steps of pair gran/jkr/bond's batched kernel for CPUs with AVX2 and
// FMA (used only from the kernel's AVX2 build, gran_jkr_bond_batch.h has the portable ones).
// The atoms' data are first copied into rows of 12 doubles per atom (x y z R | v m | omega 0):
// the data of four pairs then come in with 24 row loads and 4x4 transposes instead of 88
// element loads, and the forces and torques go out to rows of 8 doubles per atom
// (f 0 | torque 0), one vector add per atom and quantity, which are copied back to the atoms
// at the end. Each atom's sums are formed in the order of the contact list, starting from the
// atom's force and torque before the call, as in the portable kernel.
#ifndef CFDDEM_GRAN_JKR_BOND_BATCH_AVX2_H
#define CFDDEM_GRAN_JKR_BOND_BATCH_AVX2_H

#include "gran_jkr_bond_batch.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#define CFDDEM_AVX2_INLINE __attribute__((target("avx2,fma"), always_inline)) inline

namespace cfddem {
namespace gran {

constexpr int kAtomRow = 12;     // doubles per atom in the gather rows
constexpr int kForceRow = 8;     // doubles per atom in the force rows

// rows[kAtomRow * a ...] for atoms a < nall.
CFDDEM_AVX2_INLINE void pack_atom_rows(double *__restrict rows, const BatchAtoms &a, int nall)
{
  const double *__restrict x = a.x;
  const double *__restrict v = a.v;
  const double *__restrict omega = a.omega;
  for (int i = 0; i < nall; i++) {
    double *r = rows + kAtomRow * static_cast<std::ptrdiff_t>(i);
    const std::ptrdiff_t i3 = 3 * static_cast<std::ptrdiff_t>(i);
    r[0] = x[i3];
    r[1] = x[i3 + 1];
    r[2] = x[i3 + 2];
    r[3] = a.radius[i];
    r[4] = v[i3];
    r[5] = v[i3 + 1];
    r[6] = v[i3 + 2];
    r[7] = a.rmass[i];
    r[8] = omega[i3];
    r[9] = omega[i3 + 1];
    r[10] = omega[i3 + 2];
    r[11] = 0.0;
  }
}

// Force rows of atoms a < nall from (copy_in) or to the atoms' force and torque arrays.
CFDDEM_AVX2_INLINE void force_rows_in(double *__restrict rows, const double *__restrict f,
                                      const double *__restrict torque, int nall)
{
  for (int i = 0; i < nall; i++) {
    double *r = rows + kForceRow * static_cast<std::ptrdiff_t>(i);
    const std::ptrdiff_t i3 = 3 * static_cast<std::ptrdiff_t>(i);
    r[0] = f[i3];
    r[1] = f[i3 + 1];
    r[2] = f[i3 + 2];
    r[3] = 0.0;
    r[4] = torque[i3];
    r[5] = torque[i3 + 1];
    r[6] = torque[i3 + 2];
    r[7] = 0.0;
  }
}

CFDDEM_AVX2_INLINE void force_rows_out(const double *__restrict rows, double *__restrict f,
                                       double *__restrict torque, int n)
{
  for (int i = 0; i < n; i++) {
    const double *r = rows + kForceRow * static_cast<std::ptrdiff_t>(i);
    const std::ptrdiff_t i3 = 3 * static_cast<std::ptrdiff_t>(i);
    f[i3] = r[0];
    f[i3 + 1] = r[1];
    f[i3 + 2] = r[2];
    torque[i3] = r[4];
    torque[i3 + 1] = r[5];
    torque[i3 + 2] = r[6];
  }
}

// r0..r3 (rows) to columns: r_c[l] becomes the old r_l[c].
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

// Quarter g (4 doubles) of the rows of atoms idx[0..3], as columns.
CFDDEM_AVX2_INLINE void gather_columns(const double *rows, const int *idx, int g, __m256d &c0,
                                       __m256d &c1, __m256d &c2, __m256d &c3)
{
  c0 = _mm256_loadu_pd(rows + kAtomRow * static_cast<std::ptrdiff_t>(idx[0]) + 4 * g);
  c1 = _mm256_loadu_pd(rows + kAtomRow * static_cast<std::ptrdiff_t>(idx[1]) + 4 * g);
  c2 = _mm256_loadu_pd(rows + kAtomRow * static_cast<std::ptrdiff_t>(idx[2]) + 4 * g);
  c3 = _mm256_loadu_pd(rows + kAtomRow * static_cast<std::ptrdiff_t>(idx[3]) + 4 * g);
  transpose4(c0, c1, c2, c3);
}

// batch_pairs (gran_jkr_bond_batch.h) from the atom rows, four pairs at a time; without frozen
// atoms (the caller takes batch_pairs for those).
template <bool MASS>
CFDDEM_AVX2_INLINE int batch_pairs_rows(Batch &b, const double *rows, const int *__restrict ci,
                                        const int *__restrict cj, const double *__restrict touch,
                                        int n)
{
  int apart = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    __m256d xi, yi, zi, ri, xj, yj, zj, rj;
    gather_columns(rows, ci + k, 0, xi, yi, zi, ri);
    gather_columns(rows, cj + k, 0, xj, yj, zj, rj);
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
    __m256d vi1, vi2, vi3, mi, vj1, vj2, vj3, mj;
    gather_columns(rows, ci + k, 1, vi1, vi2, vi3, mi);
    gather_columns(rows, cj + k, 1, vj1, vj2, vj3, mj);
    _mm256_store_pd(b.vr1 + k, _mm256_sub_pd(vi1, vj1));
    _mm256_store_pd(b.vr2 + k, _mm256_sub_pd(vi2, vj2));
    _mm256_store_pd(b.vr3 + k, _mm256_sub_pd(vi3, vj3));
    if (MASS) {
      _mm256_store_pd(b.mnum + k, _mm256_mul_pd(mi, mj));
      _mm256_store_pd(b.mden + k, _mm256_add_pd(mi, mj));
    }
    __m256d wi1, wi2, wi3, wi4, wj1, wj2, wj3, wj4;
    gather_columns(rows, ci + k, 2, wi1, wi2, wi3, wi4);
    gather_columns(rows, cj + k, 2, wj1, wj2, wj3, wj4);
    _mm256_store_pd(b.wr1 + k, _mm256_fmadd_pd(ri, wi1, _mm256_mul_pd(rj, wj1)));
    _mm256_store_pd(b.wr2 + k, _mm256_fmadd_pd(ri, wi2, _mm256_mul_pd(rj, wj2)));
    _mm256_store_pd(b.wr3 + k, _mm256_fmadd_pd(ri, wi3, _mm256_mul_pd(rj, wj3)));
    const __m256d radsum = _mm256_add_pd(ri, rj);
    const __m256d touching = _mm256_cmp_pd(rsq, _mm256_mul_pd(radsum, radsum), _CMP_LT_OQ);
    _mm256_store_pd(b.active + k, _mm256_and_pd(touching, _mm256_set1_pd(1.0)));
    const __m256d had = _mm256_cmp_pd(_mm256_loadu_pd(touch + k), _mm256_setzero_pd(), _CMP_NEQ_UQ);
    apart += __builtin_popcount(_mm256_movemask_pd(_mm256_andnot_pd(touching, had)));
  }
  for (; k < n; k++) {
    const double *ri = rows + kAtomRow * static_cast<std::ptrdiff_t>(ci[k]);
    const double *rj = rows + kAtomRow * static_cast<std::ptrdiff_t>(cj[k]);
    const double dx = ri[0] - rj[0], dy = ri[1] - rj[1], dz = ri[2] - rj[2];
    const double rsq = std::fma(dz, dz, std::fma(dx, dx, dy * dy));
    b.dx[k] = dx;
    b.dy[k] = dy;
    b.dz[k] = dz;
    b.rsq[k] = rsq;
    b.radi[k] = ri[3];
    b.radj[k] = rj[3];
    b.vr1[k] = ri[4] - rj[4];
    b.vr2[k] = ri[5] - rj[5];
    b.vr3[k] = ri[6] - rj[6];
    if (MASS) {
      b.mnum[k] = ri[7] * rj[7];
      b.mden[k] = ri[7] + rj[7];
    }
    b.wr1[k] = std::fma(ri[3], ri[8], rj[3] * rj[8]);
    b.wr2[k] = std::fma(ri[3], ri[9], rj[3] * rj[9]);
    b.wr3[k] = std::fma(ri[3], ri[10], rj[3] * rj[10]);
    const double radsum = ri[3] + rj[3];
    const bool touching = rsq < radsum * radsum;
    b.active[k] = touching ? 1.0 : 0.0;
    apart += (!touching && touch[k] != 0.0) ? 1 : 0;
  }
  return apart;
}

// Force f on atom ci[k] (-f on cj[k]) and torques ti, tj, when pair k is active.
CFDDEM_AVX2_INLINE void add_to_rows(double *rows, const Batch &b, const int *ci, const int *cj,
                                    int k, const __m256d &f, const __m256d &ti, const __m256d &tj)
{
  if (b.active[k] == 0.0) return;
  double *ri = rows + kForceRow * static_cast<std::ptrdiff_t>(ci[k]);
  double *rj = rows + kForceRow * static_cast<std::ptrdiff_t>(cj[k]);
  _mm256_storeu_pd(ri, _mm256_add_pd(_mm256_loadu_pd(ri), f));
  _mm256_storeu_pd(ri + 4, _mm256_add_pd(_mm256_loadu_pd(ri + 4), ti));
  _mm256_storeu_pd(rj, _mm256_sub_pd(_mm256_loadu_pd(rj), f));
  _mm256_storeu_pd(rj + 4, _mm256_add_pd(_mm256_loadu_pd(rj + 4), tj));
}

// Adds the forces and torques of the batch's active pairs to the force rows, in batch order.
CFDDEM_AVX2_INLINE void scatter_force_rows(double *rows, const Batch &b, const int *__restrict ci,
                                           const int *__restrict cj, int n)
{
  const __m256d zero = _mm256_setzero_pd();
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    __m256d f0 = _mm256_load_pd(b.fx + k), f1 = _mm256_load_pd(b.fy + k);
    __m256d f2 = _mm256_load_pd(b.fz + k), f3 = zero;
    transpose4(f0, f1, f2, f3);
    __m256d i0 = _mm256_load_pd(b.ti1 + k), i1 = _mm256_load_pd(b.ti2 + k);
    __m256d i2 = _mm256_load_pd(b.ti3 + k), i3 = zero;
    transpose4(i0, i1, i2, i3);
    __m256d j0 = _mm256_load_pd(b.tj1 + k), j1 = _mm256_load_pd(b.tj2 + k);
    __m256d j2 = _mm256_load_pd(b.tj3 + k), j3 = zero;
    transpose4(j0, j1, j2, j3);
    add_to_rows(rows, b, ci, cj, k, f0, i0, j0);
    add_to_rows(rows, b, ci, cj, k + 1, f1, i1, j1);
    add_to_rows(rows, b, ci, cj, k + 2, f2, i2, j2);
    add_to_rows(rows, b, ci, cj, k + 3, f3, i3, j3);
  }
  for (; k < n; k++)
    add_to_rows(rows, b, ci, cj, k, _mm256_setr_pd(b.fx[k], b.fy[k], b.fz[k], 0.0),
        _mm256_setr_pd(b.ti1[k], b.ti2[k], b.ti3[k], 0.0),
        _mm256_setr_pd(b.tj1[k], b.tj2[k], b.tj3[k], 0.0));
}

}    // namespace gran
}    // namespace cfddem

#endif
#endif
