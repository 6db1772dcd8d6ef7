// The branch-free exp/expm1/log/pow kernels of the per-particle loops (cfddem/fast_math.h)
// against the C library: relative error bounds over the ranges the coupler uses and beyond.
#include "cfddem/fast_math.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>

namespace fm = cfddem::fastmath;

namespace {

double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}    // namespace

TEST(FastMath, ExpWithinTwoUlpFromMinus708To709)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-708.0, 709.0), small(-1.0, 1.0);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 ? u(rng) : small(rng);
    worst = std::max(worst, rel(fm::exp(x), std::exp(x)));
  }
  for (double x : {0.0, 1.0, -1.0, 0.5 * M_LN2, -0.5 * M_LN2, 708.0, -708.0, 709.0, 1e-300, -1e-300})
    worst = std::max(worst, rel(fm::exp(x), std::exp(x)));
  std::printf("exp: worst relative error %.3g (DBL_EPSILON %.3g)\n", worst, DBL_EPSILON);
  EXPECT_LE(worst, 2 * DBL_EPSILON);
  EXPECT_EQ(fm::exp(0.0), 1.0);
}

TEST(FastMath, Expm1KeepsItsRelativeAccuracyAtSmallArguments)
{
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> expo(-30.0, 2.5);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = (k % 2 ? 1.0 : -1.0) * std::pow(10.0, expo(rng));    // 1e-30 .. 316
    if (x > 709) continue;
    worst = std::max(worst, rel(fm::expm1(x), std::expm1(x)));
  }
  for (double x : {0.5, -0.5, 0.4999999999, -0.4999999999, 1e-20, -1e-20, -700.0})
    worst = std::max(worst, rel(fm::expm1(x), std::expm1(x)));
  std::printf("expm1: worst relative error %.3g\n", worst);
  EXPECT_LE(worst, 4e-16);
  EXPECT_EQ(fm::expm1(0.0), 0.0);
}

TEST(FastMath, LogWithinTwoUlpOverTheNormalRange)
{
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> expo(-300.0, 300.0), near1(-1e-3, 1e-3);
  double worst = 0, worst_abs = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 ? std::pow(10.0, expo(rng)) : 1.0 + near1(rng);
    const double ref = std::log(x);
    worst = std::max(worst, rel(fm::log(x), ref));
    worst_abs = std::max(worst_abs, std::fabs(fm::log(x) - ref));
  }
  for (double x : {1.0, 2.0, 0.5, M_SQRT2, M_SQRT1_2, 1.0 + DBL_EPSILON, 1.0 - DBL_EPSILON / 2, 1e-307, 1e308})
    if (x != 1.0) worst = std::max(worst, rel(fm::log(x), std::log(x)));
  std::printf("log: worst relative error %.3g, absolute %.3g\n", worst, worst_abs);
  EXPECT_LE(worst, 2 * DBL_EPSILON);
  EXPECT_EQ(fm::log(1.0), 0.0);
}

// The power law's use: mu = K gamma^(n-1) for shear rates 1e-3..1e5 and n in (0, 2].
TEST(FastMath, PowMatchesTheLibraryForPowerLawViscosities)
{
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> lg(-3.0, 5.0), index(0.05, 2.0);
  double worst_scaled = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = std::pow(10.0, lg(rng)), y = index(rng) - 1.0;
    const double err = rel(fm::pow(x, y), std::pow(x, y));
    worst_scaled = std::max(worst_scaled, err / (1.0 + std::fabs(y * std::log(x))));
  }
  std::printf("pow: worst relative error / (1 + |y log x|) %.3g\n", worst_scaled);
  EXPECT_LE(worst_scaled, 2.3e-16);
  EXPECT_EQ(fm::pow(7.0, 0.0), 1.0);
  EXPECT_NEAR(fm::pow(2.0, 10.0), 1024.0, 1024.0 * 4 * DBL_EPSILON);
}
