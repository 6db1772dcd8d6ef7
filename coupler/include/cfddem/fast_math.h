// Branch-free exp, expm1, log and pow kernels for the per-particle loops of the coupler
// (power-law drag coefficients, exact-exponential beta_eff of particle_forces.h): written so that the compiler can
// vectorise a loop that calls them (no library calls, no branches, integer work only on the
// 64-bit patterns), and deterministic: the same bits on every machine and C library.
//
// Method (standard range reduction + polynomial):
//   exp(x) = 2^k e^r, k = round(x / ln 2), r = x - k ln 2 (ln 2 split in two parts so r is
//   exact to ~1e-25), e^r by its Taylor polynomial to degree 13 (|r| <= 0.347: truncation
//   < 1e-17 relative); 2^k is built in the exponent bits.
//   log(x) = e ln 2 + log(m), x = 2^e m with m in [sqrt(1/2), sqrt(2)); log(m) = 2 atanh(s),
//   s = (m - 1)/(m + 1), |s| <= 0.172, odd series to s^23 (truncation < 1e-18).
//   expm1(x) = the Taylor polynomial of e^x - 1 for |x| < 0.5 (degree 17), exp(x) - 1
//   otherwise (the cancellation there amplifies exp's error by at most 1/(1 - e^-0.5) = 2.5).
// Accuracy (tests/coupler/test_fast_math.cpp, against the C library over the ranges below):
// exp and log within 2 ulp, expm1 within 4e-16 relative, pow(x, y) = exp(y log x) within
// (1 + |y log x|) 2.3e-16 relative.
// Domains: exp/expm1 take x in [-708, 709] (outside, x is clamped: exp(-745) is returned as
// exp(-708) = 3e-308, not 0; callers pass arguments inside); log and pow take normal
// positive x (1e-307 < x < 1e308). NaN and infinity are not handled: callers check inputs.
#ifndef CFDDEM_FAST_MATH_H
#define CFDDEM_FAST_MATH_H

#include <cstdint>
#include <cstring>

// Loops over many particles that call these kernels are compiled twice where the compiler
// supports it (x86-64 GCC/Clang, not with -march=native): for AVX2 (4 lanes) and for the
// baseline (2 lanes), the loader picking the one the CPU runs. AVX2 without FMA does the same
// IEEE operations, so both give the same bits.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX2__) && \
    !defined(CFDDEM_NO_CLONES)
#define CFDDEM_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CFDDEM_VECTOR_CLONES
#endif

namespace cfddem::fastmath {

inline std::uint64_t bits(double x)
{
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

inline double from_bits(std::uint64_t u)
{
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

constexpr double kLn2Hi = 6.93147180369123816490e-01;    // ln 2, upper 32 bits
constexpr double kLn2Lo = 1.90821492927058770002e-10;    // ln 2 - kLn2Hi
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kRoundShift = 6755399441055744.0;        // 1.5 2^52: x + shift rounds x to an integer

// 1/k! for k = 0..17 (each factorial is exact in double, so each entry is correctly rounded).
struct InverseFactorials {
  double v[18];
  constexpr InverseFactorials() : v()
  {
    double f = 1;
    for (int k = 0; k < 18; ++k) {
      if (k > 0) f *= k;
      v[k] = 1.0 / f;
    }
  }
};
constexpr InverseFactorials kInvFactorial{};

// x^2/2! + x^3/3! + ... + x^N/N!, Horner from the highest term: the Taylor tail of e^x
// after 1 + x (exp_reduced, expm1).
template <int N> inline double exp_tail(double x)
{
  static_assert(N >= 2 && N < 18, "exp_tail: degree 2 to 17");
  double p = kInvFactorial.v[N];
  for (int k = N - 1; k >= 2; --k) p = p * x + kInvFactorial.v[k];
  return (p * x) * x;
}

// e^r for |r| <= 0.35: the Taylor polynomial to degree 13.
inline double exp_reduced(double r) { return 1.0 + (r + exp_tail<13>(r)); }

inline double exp(double x)
{
  x = x < -708.0 ? -708.0 : x;
  x = x > 709.0 ? 709.0 : x;
  const double shifted = x * kInvLn2 + kRoundShift;    // the low mantissa bits hold k
  const double k = shifted - kRoundShift;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // 2^k: (k + 1023) << 52; the low bits of `shifted` are 2^51 + k, whose 2^51 shifts out.
  const std::uint64_t scale = (bits(shifted) << 52) + (std::uint64_t(1023) << 52);
  return exp_reduced(r) * from_bits(scale);
}

inline double expm1(double x)
{
  // Taylor polynomial of e^x - 1 to degree 17 for |x| < 0.5 (truncation < 1e-21 relative).
  const double small = x + exp_tail<17>(x);
  const double large = fastmath::exp(x) - 1.0;
  return (x > -0.5 && x < 0.5) ? small : large;
}

inline double log(double x)
{
  const std::uint64_t u = bits(x);
  // Mantissa m in [1, 2) and the biased exponent as a double (2^52 + field - (2^52 + 1023)).
  double m = from_bits((u & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  double e = from_bits((u >> 52) | 0x4330000000000000ULL) - (4503599627370496.0 + 1023.0);
  const bool high = m > 1.4142135623730951;
  m = high ? 0.5 * m : m;
  e = high ? e + 1.0 : e;
  const double f = m - 1.0;    // exact
  const double s = f / (2.0 + f);
  const double s2 = s * s;
  double q = 2.0 / 23.0;
  q = q * s2 + 2.0 / 21.0;
  q = q * s2 + 2.0 / 19.0;
  q = q * s2 + 2.0 / 17.0;
  q = q * s2 + 2.0 / 15.0;
  q = q * s2 + 2.0 / 13.0;
  q = q * s2 + 2.0 / 11.0;
  q = q * s2 + 2.0 / 9.0;
  q = q * s2 + 2.0 / 7.0;
  q = q * s2 + 2.0 / 5.0;
  q = q * s2 + 2.0 / 3.0;
  // log(m) = 2s + s^3 q = f - s (f - s^2 q): the form keeps the leading term f exact.
  const double log_m = f - s * (f - s2 * q);
  return e * kLn2Hi + (log_m + e * kLn2Lo);
}

// x^y for normal positive x.
inline double pow(double x, double y) { return fastmath::exp(y * fastmath::log(x)); }

}    // namespace cfddem::fastmath

#endif
