#include "solver/fft_poisson.h"

#include "solver/pressure_internal.h"
#include "solver/pressure_kernels.h"
#include "solver/r2r_kinds.h"

#include "cfddem/errors.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

// The DFT-row application (twiddles, sweeps, loads and stores) is compiled for AVX2 and for
// the baseline where the compiler supports it, the loader picking the one the CPU runs (as the
// drag kernels do): the complex twiddles vectorise poorly in two lanes. No FMA in either, so
// both do the same IEEE operations.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX2__) && \
    !defined(CFDDEM_NO_CLONES)
#define CFDDEM_FFT_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CFDDEM_FFT_ROW_CLONES
#endif

namespace cfddem {

namespace {

// FFTW planners by precision (the overload picks fftw_* or fftwf_*). Rows of n samples,
// howmany of them, contiguous; r2c/c2r spectra of n/2+1, complex DFTs of n points.
fftw_plan plan_r2c(int n, int howmany, double *in, std::complex<double> *out, unsigned flags)
{
  return fftw_plan_many_dft_r2c(1, &n, howmany, in, nullptr, 1, n, reinterpret_cast<fftw_complex *>(out), nullptr, 1,
                                n / 2 + 1, flags);
}
fftwf_plan plan_r2c(int n, int howmany, float *in, std::complex<float> *out, unsigned flags)
{
  return fftwf_plan_many_dft_r2c(1, &n, howmany, in, nullptr, 1, n, reinterpret_cast<fftwf_complex *>(out), nullptr,
                                 1, n / 2 + 1, flags);
}
fftw_plan plan_c2r(int n, int howmany, std::complex<double> *in, double *out, unsigned flags)
{
  return fftw_plan_many_dft_c2r(1, &n, howmany, reinterpret_cast<fftw_complex *>(in), nullptr, 1, n / 2 + 1, out,
                                nullptr, 1, n, flags);
}
fftwf_plan plan_c2r(int n, int howmany, std::complex<float> *in, float *out, unsigned flags)
{
  return fftwf_plan_many_dft_c2r(1, &n, howmany, reinterpret_cast<fftwf_complex *>(in), nullptr, 1, n / 2 + 1, out,
                                 nullptr, 1, n, flags);
}
fftw_plan plan_dft(int n, int howmany, std::complex<double> *data, unsigned flags)
{
  auto *d = reinterpret_cast<fftw_complex *>(data);
  return fftw_plan_many_dft(1, &n, howmany, d, nullptr, 1, n, d, nullptr, 1, n, FFTW_FORWARD, flags);
}
fftwf_plan plan_dft(int n, int howmany, std::complex<float> *data, unsigned flags)
{
  auto *d = reinterpret_cast<fftwf_complex *>(data);
  return fftwf_plan_many_dft(1, &n, howmany, d, nullptr, 1, n, d, nullptr, 1, n, FFTW_FORWARD, flags);
}
fftw_plan plan_r2r(int rank, const int *n, int howmany, double *data, int dist, const fftw_r2r_kind *kind,
                   unsigned flags)
{
  return fftw_plan_many_r2r(rank, n, howmany, data, nullptr, 1, dist, data, nullptr, 1, dist, kind, flags);
}
fftwf_plan plan_r2r(int rank, const int *n, int howmany, float *data, int dist, const fftw_r2r_kind *kind,
                    unsigned flags)
{
  return fftwf_plan_many_r2r(rank, n, howmany, data, nullptr, 1, dist, data, nullptr, 1, dist, kind, flags);
}

// FFTW's aligned allocation by precision; p is null if it failed.
void fftw_allocate(double *&p, std::size_t n) { p = fftw_alloc_real(n); }
void fftw_allocate(float *&p, std::size_t n) { p = fftwf_alloc_real(n); }
void fftw_allocate(std::complex<double> *&p, std::size_t n)
{
  p = reinterpret_cast<std::complex<double> *>(fftw_alloc_complex(n));
}
void fftw_allocate(std::complex<float> *&p, std::size_t n)
{
  p = reinterpret_cast<std::complex<float> *>(fftwf_alloc_complex(n));
}

// (a + ib)(c + id), written out: std::complex's operator* handles NaN/infinity cases
// through a library call that keeps the loops from vectorising.
template <class Real> inline void multiply(Real a, Real b, Real c, Real d, Real &re, Real &im)
{
  re = a * c - b * d;
  im = a * d + b * c;
}
}    // namespace

FftPoisson::FftPoisson(const PressureProblem &problem, unsigned planner_flags, Mode mode, Precision precision,
                       Transforms transforms, int row_block)
    : mode_(mode), precision_(precision)
{
  const Grid &g = problem.grid;
  const int dims = g.is2d() ? 2 : 3;
  cells_ = g.cells();
  singular_ = solver_detail::all_neumann(problem);
  transformed_ = mode == Mode::Transform ? dims : dims - 1;
  // Eigenvalues of the transformed axes; the last axis too in Transform mode.
  std::vector<double> eig[3];
  double normalisation = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (a >= transformed_) {
      eig[a].assign(g.n[a], 0.0);
      continue;
    }
    const PressureBC lo = problem.bc[2 * a], hi = problem.bc[2 * a + 1];
    r2r_kinds(lo, hi, forward_[a], inverse_[a]);
    eig[a].resize(g.n[a]);
    for (int k = 0; k < g.n[a]; ++k) eig[a][k] = solver_kernels::laplacian_eigenvalue(lo, hi, k, g.n[a], g.h(a));
    normalisation *= 2.0 * g.n[a];
  }
  if (transforms == Transforms::Dft && mode == Mode::Tridiagonal && transformed_ == 1) {
    const bool half_wave = forward_[0] == FFTW_REDFT10 || forward_[0] == FFTW_RODFT10;
    if (half_wave || g.n[0] % 2 == 0) rows_ = half_wave ? RowKind::HalfWave : RowKind::QuarterWave;
  }
  if (rows_ != RowKind::None) {
    const int n = row_length_ = g.n[0];
    const bool sine = forward_[0] == FFTW_RODFT10 || forward_[0] == FFTW_RODFT11;
    // A DST is the DCT of the alternating-sign row with the modes reversed: DCT index k is
    // mode n-1-k.
    if (sine) std::reverse(eig[0].begin(), eig[0].end());
    // Slots of a transformed row, in the order the twiddles write them (contiguous, so they
    // vectorise): half-wave, the real parts k = 0 .. n/2, then the imaginary parts k = 1 ..
    // (n-1)/2 standing for DCT index n-k; quarter-wave, the real parts (index 2q), then the
    // imaginary ones (index n-1-2q).
    std::vector<double> by_slot(n);
    if (rows_ == RowKind::HalfWave) {
      for (int k = 0; k <= n / 2; ++k) by_slot[k] = eig[0][k];
      for (int k = 1; k <= (n - 1) / 2; ++k) by_slot[n / 2 + k] = eig[0][n - k];
    } else {
      for (int q = 0; q < n / 2; ++q) {
        by_slot[q] = eig[0][2 * q];
        by_slot[n / 2 + q] = eig[0][n - 1 - 2 * q];
      }
    }
    eig[0] = by_slot;
    odd_sign_ = sine ? -1.0 : 1.0;
    std::vector<std::complex<double>> ta, tb;
    if (rows_ == RowKind::HalfWave) {
      for (int k = 0; k <= n / 2; ++k) ta.push_back(std::polar(1.0, -solver_kernels::kPi * k / (2.0 * n)));
    } else {
      for (int j = 0; j < n / 2; ++j) {
        ta.push_back(std::polar(1.0, -solver_kernels::kPi * (4 * j + 1) / (4.0 * n)));
        tb.push_back(std::polar(1.0, -solver_kernels::kPi * j / n));
      }
    }
    for (const auto &w : ta) {
      twiddle_a_re_.push_back(w.real());
      twiddle_a_im_.push_back(w.imag());
    }
    for (const auto &w : tb) {
      twiddle_b_re_.push_back(w.real());
      twiddle_b_im_.push_back(w.imag());
    }
    single_twiddle_a_re_.assign(twiddle_a_re_.begin(), twiddle_a_re_.end());
    single_twiddle_a_im_.assign(twiddle_a_im_.begin(), twiddle_a_im_.end());
    single_twiddle_b_re_.assign(twiddle_b_re_.begin(), twiddle_b_re_.end());
    single_twiddle_b_im_.assign(twiddle_b_im_.begin(), twiddle_b_im_.end());
  }

  factors_.resize(cells_);
  if (mode == Mode::Transform) {
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const double lambda = eig[0][i] + eig[1][j] + eig[2][k];
          // Only the all-Neumann constant mode has lambda == 0: it is the null space.
          factors_[g.index(i, j, k)] = lambda > 0 ? 1.0 / (lambda * normalisation) : 0.0;
        }
  } else {
    // Last axis L: T = (1/h^2) tridiag(-1, 2, -1) with the boundary rows 1 (Neumann) or
    // 3 (Dirichlet at the face), all times N so the transforms' normalisation is absorbed.
    const int last = dims - 1;
    lines_ = g.n[last];
    plane_ = cells_ / lines_;
    const double ih2 = 1.0 / (g.h(last) * g.h(last));
    const double flo = solver_kernels::boundary_face_factor(problem.bc[2 * last]);
    const double fhi = solver_kernels::boundary_face_factor(problem.bc[2 * last + 1]);
    offdiag_ = -normalisation * ih2;
    for (std::size_t q = 0; q < plane_; ++q) {
      const int i = static_cast<int>(q % g.nx()), j = static_cast<int>(q / g.nx());
      const double lambda = eig[0][i] + (dims == 3 ? eig[1][j] : 0.0);
      double w_prev = 0;
      for (int m = 0; m < lines_; ++m) {
        const double lo = m > 0 ? 1.0 : flo, hi = m < lines_ - 1 ? 1.0 : fhi;
        double w = normalisation * (lambda + (lo + hi) * ih2);
        if (m > 0) w -= offdiag_ * offdiag_ / w_prev;
        w_prev = w;
        factors_[q + plane_ * m] = 1.0 / w;
      }
      // The all-Neumann constant mode: the last pivot is zero; pin that value instead.
      if (singular_ && q == 0) factors_[plane_ * (lines_ - 1)] = 0.0;
    }
  }

  // FFTW is row-major: the slowest transformed axis first, x (the contiguous one) last.
  int n[3];
  fftw_r2r_kind fk[3], ik[3];
  for (int a = 0; a < transformed_; ++a) {
    n[a] = g.n[transformed_ - 1 - a];
    fk[a] = forward_[transformed_ - 1 - a];
    ik[a] = inverse_[transformed_ - 1 - a];
  }
  const int howmany = mode == Mode::Transform ? 1 : lines_;
  const int dist = static_cast<int>(mode == Mode::Transform ? cells_ : plane_);
  // DFT rows: blocks of rows small enough that a block's samples and spectra stay in the
  // L2 cache between the transform and the sweep that uses them (8192 values: 64 KB each).
  if (rows_ != RowKind::None) {
    const int fit = std::max(1, 8192 / row_length_);
    block_ = std::min(lines_, row_block > 0 ? row_block : fit);
  }
  const std::size_t spectrum_size =
      (rows_ == RowKind::HalfWave ? row_length_ / 2 + 1 : row_length_ / 2) * static_cast<std::size_t>(block_);
  const char *what = precision == Precision::Double ? "double" : "single";
  auto make_plans = [&](auto *buf, auto *scratch, auto *spectrum, auto &forward, auto &inverse) {
    if (rows_ == RowKind::HalfWave) {
      forward = plan_r2c(row_length_, block_, scratch, spectrum, planner_flags);
      inverse = plan_c2r(row_length_, block_, spectrum, scratch, planner_flags);
    } else if (rows_ == RowKind::QuarterWave) {
      // The DCT-IV is its own inverse (times 2n): the same DFT both ways, two plans so that
      // each is destroyed once.
      forward = plan_dft(row_length_ / 2, block_, spectrum, planner_flags);
      inverse = plan_dft(row_length_ / 2, block_, spectrum, planner_flags);
    } else {
      forward = plan_r2r(transformed_, n, howmany, buf, dist, fk, planner_flags);
      inverse = plan_r2r(transformed_, n, howmany, buf, dist, ik, planner_flags);
    }
    CFDDEM_CHECK(forward != nullptr && inverse != nullptr, SolverError,
                 "pressure solver fft: FFTW could not plan the " << what << "-precision transforms");
  };
  const std::size_t scratch_size = static_cast<std::size_t>(row_length_) * block_;
  // The buffer, and for DFT rows the block scratch, spectrum and back-substitution row, in the
  // precision's FFTW allocation (aligned for its SIMD), then the plans.
  auto set_up = [&](auto *&buf, auto *&scratch, auto *&spectrum, auto &line, auto &forward, auto &inverse) {
    fftw_allocate(buf, cells_);
    CFDDEM_CHECK(buf != nullptr, SolverError, "pressure solver fft: cannot allocate " << cells_ << " " << what << " values");
    if (rows_ != RowKind::None) {
      fftw_allocate(scratch, scratch_size);
      fftw_allocate(spectrum, spectrum_size);
      CFDDEM_CHECK(scratch != nullptr && spectrum != nullptr, SolverError,
                   "pressure solver fft: cannot allocate the row scratch");
      line.resize(plane_);
    }
    make_plans(buf, scratch, spectrum, forward, inverse);
  };
  if (precision == Precision::Double) {
    set_up(buffer_, row_scratch_, spectrum_, line_, forward_plan_, inverse_plan_);
  } else {
    single_factors_.assign(factors_.begin(), factors_.end());
    set_up(single_buffer_, single_row_scratch_, single_spectrum_, single_line_, single_forward_plan_,
           single_inverse_plan_);
  }
}

FftPoisson::~FftPoisson()
{
  for (fftw_plan plan : {forward_plan_, inverse_plan_})
    if (plan != nullptr) fftw_destroy_plan(plan);
  for (fftwf_plan plan : {single_forward_plan_, single_inverse_plan_})
    if (plan != nullptr) fftwf_destroy_plan(plan);
  if (buffer_ != nullptr) fftw_free(buffer_);
  if (single_buffer_ != nullptr) fftwf_free(single_buffer_);
  if (row_scratch_ != nullptr) fftw_free(row_scratch_);
  if (single_row_scratch_ != nullptr) fftwf_free(single_row_scratch_);
  if (spectrum_ != nullptr) fftw_free(spectrum_);
  if (single_spectrum_ != nullptr) fftwf_free(single_spectrum_);
}

template <class Real, class In, class Out>
CFDDEM_FFT_ROW_CLONES double FftPoisson::solve_rows(Real *buf, const Real *f, double factor, In &&input, Out &&output)
{
  std::complex<Real> *spectrum_c = nullptr;
  const Real *ar = nullptr, *ai = nullptr, *br = nullptr, *bi = nullptr;    // twiddles a, b: re, im
  if constexpr (std::is_same<Real, double>::value) {
    spectrum_c = spectrum_;
    ar = twiddle_a_re_.data(), ai = twiddle_a_im_.data(), br = twiddle_b_re_.data(), bi = twiddle_b_im_.data();
  } else {
    spectrum_c = single_spectrum_;
    ar = single_twiddle_a_re_.data(), ai = single_twiddle_a_im_.data();
    br = single_twiddle_b_re_.data(), bi = single_twiddle_b_im_.data();
  }
  // Complex values as (re, im) pairs of Real.
  Real *spectrum = reinterpret_cast<Real *>(spectrum_c);
  const int n = row_length_;
  const std::size_t len = n, P = plane_;
  const bool half_wave = rows_ == RowKind::HalfWave;
  // Complex values per row of the spectrum: n/2 + 1 (r2c) or n/2 (quarter-wave DFT).
  const std::size_t h = half_wave ? n / 2 + 1 : n / 2;
  const int top = (n - 1) / 2;
  const double odd_sign = odd_sign_;
  const Real scale = static_cast<Real>(factor), a = static_cast<Real>(offdiag_);

  Real *scratch = row_scratch(buf);
  const int B = block_;
  // Two passes over the grid, each a sequence of blocks of B rows kept in cache: rows into their
  // DFT form, transformed, made into transformed rows and swept forward (Thomas) into buf; then
  // from the top, back-substituted, made into spectra, transformed back and stored into z.

  // Rows m0 .. m0+rows-1 in their DFT form. First the even/odd order v_j = x_{2j}, v_{n-1-j} =
  // x_{2j+1} into the scratch (one loop over the pairs: contiguous loads that vectorise); that is
  // the r2c's input (half-wave), or, n even, the pairs (v_j, v_{n/2+j}) = (x_{2j}, x_{n-1-2j})
  // of the quarter-wave's t_j = (x_{2j} + i x_{n-1-2j}) a_j, formed into the spectrum.
  auto load_block = [&](int m0, int rows) CFDDEM_ALWAYS_INLINE_LAMBDA {
    for (int b = 0; b < rows; ++b) {
      const std::size_t row = len * (m0 + b);
      Real *v = scratch + len * b;
      for (std::size_t j = 0; j < len / 2; ++j) {
        v[j] = static_cast<Real>(input(row + 2 * j));
        v[len - 1 - j] = static_cast<Real>(odd_sign * input(row + 2 * j + 1));
      }
      if (len % 2 == 1) v[len / 2] = static_cast<Real>(input(row + len - 1));
      if (!half_wave) {
        Real *t = spectrum + 2 * h * b;
        for (std::size_t j = 0; j < h; ++j) multiply(v[j], v[h + j], ar[j], ai[j], t[2 * j], t[2 * j + 1]);
      }
    }
  };
  // Spectrum row -> transformed row y, by slot (constructor). Half-wave: DCT-II index k is
  // 2 Re(w_k V_k) and index n-k is -2 Im(w_k V_k), w_k = e^{-i pi k/(2n)}. Quarter-wave:
  // u_q = T_q b_q; index 2q is 2 Re u_q, index n-1-2q is -2 Im u_q.
  auto spectrum_to_row = [&](const Real *v, Real *y) CFDDEM_ALWAYS_INLINE_LAMBDA {
    if (half_wave) {
      y[0] = 2 * v[0];
      Real *y_im = y + n / 2;    // slot n/2 + k: the imaginary part of frequency k
      for (int k = 1; k <= top; ++k) {
        Real re, im;
        multiply(ar[k], ai[k], v[2 * k], v[2 * k + 1], re, im);
        y[k] = 2 * re;
        y_im[k] = -2 * im;
      }
      if (n % 2 == 0) {
        Real re, im;
        multiply(ar[n / 2], ai[n / 2], v[n], v[n + 1], re, im);
        y[n / 2] = 2 * re;
      }
    } else {
      for (std::size_t q = 0; q < h; ++q) {
        Real re, im;
        multiply(v[2 * q], v[2 * q + 1], br[q], bi[q], re, im);
        y[q] = 2 * re;
        y[h + q] = -2 * im;
      }
    }
  };
  // Transformed row y -> spectrum row for the inverse. Half-wave: V_k = conj(w_k)(Y_k - i Y_{n-k})
  // (Y: by DCT index; Y_n = 0), the c2r then gives 2n times the even/odd row. Quarter-wave: the
  // forward step again (the DCT-IV applied twice is 2n times the identity).
  auto row_to_spectrum = [&](const Real *y, Real *v) CFDDEM_ALWAYS_INLINE_LAMBDA {
    if (half_wave) {
      v[0] = y[0];
      v[1] = 0;
      const Real *y_im = y + n / 2;
      for (int k = 1; k <= top; ++k) multiply(ar[k], -ai[k], y[k], -y_im[k], v[2 * k], v[2 * k + 1]);
      if (n % 2 == 0) multiply(ar[n / 2], -ai[n / 2], y[n / 2], -y[n / 2], v[n], v[n + 1]);
    } else {
      for (std::size_t j = 0; j < h; ++j) multiply(y[j], y[h + j], ar[j], ai[j], v[2 * j], v[2 * j + 1]);
    }
  };
  // Rows m0 .. m0+rows-1 back to natural order, into z; returns their r.z. The quarter-wave's
  // last post-twiddle first writes the even/odd order into the scratch (2 Re(t_q b_q) at q,
  // -2 Im(t_q b_q) at n/2+q), where the half-wave's c2r left it; then z_{2j} = v_j, z_{2j+1} =
  // v_{n-1-j}.
  auto store_block = [&](int m0, int rows) CFDDEM_ALWAYS_INLINE_LAMBDA {
    double rz = 0;
    for (int b = 0; b < rows; ++b) {
      const std::size_t row = len * (m0 + b);
      Real *v = scratch + len * b;
      if (!half_wave) {
        const Real *t = spectrum + 2 * h * b;
        for (std::size_t q = 0; q < h; ++q) {
          Real re, im;
          multiply(t[2 * q], t[2 * q + 1], br[q], bi[q], re, im);
          v[q] = 2 * re;
          v[h + q] = -2 * im;
        }
      }
      rz += solver_detail::blocked_sum(len / 2, [&](std::size_t j) CFDDEM_ALWAYS_INLINE_LAMBDA {
        return output(row + 2 * j, v[j]) + output(row + 2 * j + 1, odd_sign * v[len - 1 - j]);
      });
      if (len % 2 == 1) rz += output(row + len - 1, v[len / 2]);
    }
    return rz;
  };

  // 1. Forward: transform a block, then make its transformed rows and sweep them (Thomas,
  //    g_m = (s y_m - a g_{m-1}) f_m) into buf.
  double dc_sum = 0;    // all-Neumann: sum of slot 0 (the constant mode) over the rows
  for (int m0 = 0; m0 < lines_; m0 += B) {
    const int rows = std::min(B, lines_ - m0);
    load_block(m0, rows);
    execute(forward_plan(buf));
    for (int b = 0; b < rows; ++b) {
      const int m = m0 + b;
      Real *y = buf + P * m;
      const Real *fm = f + P * m;
      spectrum_to_row(spectrum + 2 * h * b, y);
      if (singular_) dc_sum += y[0];
      if (m == 0) {
        for (std::size_t q = 0; q < P; ++q) y[q] *= scale * fm[q];
      } else {
        const Real *yp = y - P;
        for (std::size_t q = 0; q < P; ++q) y[q] = (scale * y[q] - a * yp[q]) * fm[q];
      }
    }
  }
  // All-Neumann (half-wave only): the constant mode's line (slot 0) is solved alone here so that
  // its means can be removed. Its right-hand side loses its mean d first: the sweep is linear, so
  // that is subtracting d times the sweep of ones (e_0 = s f_0, e_m = (s - a e_{m-1}) f_m).
  std::vector<Real> &line0 = constant_line<Real>();
  if (singular_) {
    const Real shift = static_cast<Real>(dc_sum / lines_);
    Real e = 0;
    for (int m = 0; m < lines_; ++m) {
      e = (m == 0 ? scale : scale - a * e) * f[P * m];
      buf[P * m] -= shift * e;
    }
    line0.resize(lines_);
    double mean = 0;
    for (int m = lines_ - 1; m >= 0; --m) {
      line0[m] = buf[P * m] - (m < lines_ - 1 ? a * f[P * m] * line0[m + 1] : Real(0));
      mean += line0[m];
    }
    const Real shift0 = static_cast<Real>(mean / lines_);
    for (Real &v : line0) v -= shift0;
  }
  // 2. Back-substitution from the top (u_m = g_m - a f_m u_{m+1}, u kept in one row), each row
  //    made into its spectrum; a block's spectra transformed back and stored into z.
  Real *u = back_line<Real>().data();
  double rz = 0;
  for (int m0 = (lines_ - 1) / B * B; m0 >= 0; m0 -= B) {
    const int rows = std::min(B, lines_ - m0);
    for (int b = rows - 1; b >= 0; --b) {
      const int m = m0 + b;
      const Real *g = buf + P * m, *fm = f + P * m;
      if (m == lines_ - 1) {
        for (std::size_t q = 0; q < P; ++q) u[q] = g[q];
      } else {
        for (std::size_t q = 0; q < P; ++q) u[q] = g[q] - a * fm[q] * u[q];
      }
      if (singular_) u[0] = line0[m];
      row_to_spectrum(u, spectrum + 2 * h * b);
    }
    execute(inverse_plan(buf));
    rz += store_block(m0, rows);
  }
  return rz;
}

template <class Real> void FftPoisson::solve_in_buffer(Real *buf, const Real *f, double factor)
{
  execute(forward_plan(buf));
  const Real scale = static_cast<Real>(factor);
  if (mode_ == Mode::Transform) {
    for (std::size_t c = 0; c < cells_; ++c) buf[c] *= scale * f[c];
  } else {
    const std::size_t P = plane_;
    const Real a = static_cast<Real>(offdiag_);
    // The constant mode of the q = 0 line (all-Neumann only): its mean, summed in double.
    auto remove_line_mean = [&]() {
      double mean = 0;
      for (int m = 0; m < lines_; ++m) mean += buf[P * m];
      const Real shift = static_cast<Real>(mean / lines_);
      for (int m = 0; m < lines_; ++m) buf[P * m] -= shift;
    };
    // Drop the constant mode of the right-hand side.
    if (singular_) remove_line_mean();
    // Thomas algorithm along the last axis for all modes at once (inner loop contiguous).
    for (std::size_t q = 0; q < P; ++q) buf[q] *= scale * f[q];
    for (int m = 1; m < lines_; ++m) {
      Real *g = buf + P * m;
      const Real *gp = g - P, *fm = f + P * m;
      for (std::size_t q = 0; q < P; ++q) g[q] = (scale * g[q] - a * gp[q]) * fm[q];
    }
    for (int m = lines_ - 2; m >= 0; --m) {
      Real *u = buf + P * m;
      const Real *un = u + P, *fm = f + P * m;
      for (std::size_t q = 0; q < P; ++q) u[q] -= a * fm[q] * un[q];
    }
    if (singular_) remove_line_mean();
  }
  execute(inverse_plan(buf));
}

template <class Real>
double FftPoisson::apply_impl(Real *buf, const Real *f, const double *scale, const double *r, double *z, double factor)
{
  using solver_detail::blocked_sum;
  const std::size_t n = cells_;
  // Double: the factor goes into the first sweep, as it always did. Single: the float stage
  // sees r scaled by a power of two to unit root-mean-square and the unit-coefficient L, so
  // neither a small residual late in CG nor an extreme coefficient unit under- or overflows
  // the float range; factor and that scaling are applied to the double output.
  double inner = factor, outer = 1.0, to_unit = 1.0;
  if (std::is_same<Real, float>::value) {
    const double rr = scale ? blocked_sum(n, [&](std::size_t c) { return (scale[c] * r[c]) * (scale[c] * r[c]); })
                            : blocked_sum(n, [&](std::size_t c) { return r[c] * r[c]; });
    const double rms = std::sqrt(rr / static_cast<double>(n));
    to_unit = rms > 0 && std::isfinite(rms) ? std::ldexp(1.0, -std::ilogb(rms)) : 1.0;
    inner = 1.0;
    outer = factor / to_unit;
  }
  // input(c): the value the float or double stage starts from; output(c, v): z_c from the
  // stage's value v, returning r_c z_c. Separate lambdas per case keep the loops branch-free.
  auto input = [&](std::size_t c) CFDDEM_ALWAYS_INLINE_LAMBDA { return to_unit * scale[c] * r[c]; };
  auto output = [&](std::size_t c, double v) CFDDEM_ALWAYS_INLINE_LAMBDA {
    z[c] = scale[c] * (outer * v);
    return r[c] * z[c];
  };
  auto input_unscaled = [&](std::size_t c) CFDDEM_ALWAYS_INLINE_LAMBDA { return to_unit * r[c]; };
  auto output_unscaled = [&](std::size_t c, double v) CFDDEM_ALWAYS_INLINE_LAMBDA {
    z[c] = outer * v;
    return r[c] * z[c];
  };
  if (dft_rows())
    return scale ? solve_rows(buf, f, inner, input, output) : solve_rows(buf, f, inner, input_unscaled, output_unscaled);
  if (scale)
    for (std::size_t c = 0; c < n; ++c) buf[c] = static_cast<Real>(input(c));
  else if (to_unit != 1.0)
    for (std::size_t c = 0; c < n; ++c) buf[c] = static_cast<Real>(input_unscaled(c));
  else
    for (std::size_t c = 0; c < n; ++c) buf[c] = static_cast<Real>(r[c]);
  solve_in_buffer(buf, f, inner);
  if (scale) return blocked_sum(n, [&](std::size_t c) { return output(c, buf[c]); });
  if (outer != 1.0) return blocked_sum(n, [&](std::size_t c) { return output_unscaled(c, buf[c]); });
  return blocked_sum(n, [&](std::size_t c) {
    z[c] = buf[c];
    return r[c] * z[c];
  });
}

double FftPoisson::apply(const double *r, double *z, double factor)
{
  return precision_ == Precision::Double ? apply_impl(buffer_, factors_.data(), nullptr, r, z, factor)
                                         : apply_impl(single_buffer_, single_factors_.data(), nullptr, r, z, factor);
}

double FftPoisson::apply_scaled(const double *scale, const double *r, double *z)
{
  return precision_ == Precision::Double ? apply_impl(buffer_, factors_.data(), scale, r, z, 1.0)
                                         : apply_impl(single_buffer_, single_factors_.data(), scale, r, z, 1.0);
}

}    // namespace cfddem
