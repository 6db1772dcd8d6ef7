// Rheology models: closed forms, bounds and their counters, validation messages, shear-rate kernel.
#include "cfddem/errors.h"
#include "cfddem/rheology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace cfddem;

namespace {

RheologyParams power_law(double K, double n)
{
  RheologyParams p;
  p.name = "powerlaw";
  p.K = K;
  p.n = n;
  return p;
}

// Expect ConfigError whose message contains every fragment.
template <class F>
void expect_config_error(F f, std::initializer_list<const char *> fragments)
{
  try {
    f();
    ADD_FAILURE() << "no ConfigError thrown";
  } catch (const ConfigError &e) {
    for (const char *frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

}    // namespace

TEST(Rheology, NewtonianIsConstant)
{
  RheologyParams p;
  p.name = "newtonian";
  p.mu = 3.0;
  auto r = make_rheology(p);
  EXPECT_EQ(r->name(), "newtonian");
  EXPECT_TRUE(r->newtonian());
  EXPECT_EQ(r->consistency(), 3.0);
  EXPECT_EQ(r->index(), 1.0);
  for (double g : {0.0, 1e-6, 1.0, 1e8}) EXPECT_EQ(r->viscosity(g), 3.0);
  EXPECT_EQ(r->clamped_low + r->clamped_high, 0);
}

TEST(Rheology, PowerLawClosedForm)
{
  auto r = make_rheology(power_law(11.0, 0.41));
  EXPECT_FALSE(r->newtonian());
  for (double g : {1e-2, 0.37, 1.0, 25.0, 4e3}) {
    const double expected = 11.0 * std::pow(g, -0.59);
    EXPECT_NEAR(r->viscosity(g), expected, 1e-13 * expected);
  }
  EXPECT_EQ(r->evaluations, 5);
  EXPECT_EQ(r->clamped_low + r->clamped_high, 0);
  // Shear thickening is accepted up to n = 2: mu grows linearly with the shear rate there.
  auto t = make_rheology(power_law(2.0, 2.0));
  EXPECT_NEAR(t->viscosity(5.0), 10.0, 1e-12);
}

TEST(Rheology, BoundsClampAndCount)
{
  RheologyParams p = power_law(4.78, 0.1547);
  p.gamma_min = 0.01;
  p.gamma_max = 100.0;
  auto r = make_rheology(p);
  const double mu_lo = 4.78 * std::pow(0.01, 0.1547 - 1), mu_hi = 4.78 * std::pow(100.0, 0.1547 - 1);
  EXPECT_DOUBLE_EQ(r->viscosity(0.0), mu_lo);
  EXPECT_DOUBLE_EQ(r->viscosity(1e-9), mu_lo);
  EXPECT_DOUBLE_EQ(r->viscosity(std::nan("")), mu_lo);    // a NaN shear rate never reaches mu
  EXPECT_DOUBLE_EQ(r->viscosity(1e9), mu_hi);
  EXPECT_DOUBLE_EQ(r->viscosity(1.0), 4.78);
  EXPECT_EQ(r->clamped_low, 3);
  EXPECT_EQ(r->clamped_high, 1);
  EXPECT_EQ(r->evaluations, 5);
  r->reset_counters();
  EXPECT_EQ(r->clamped_low + r->clamped_high + r->evaluations, 0);
  EXPECT_TRUE(std::isfinite(r->viscosity(0.0)));
}

TEST(Rheology, DefaultBoundsKeepMuFinite)
{
  auto r = make_rheology(power_law(11.0, 0.41));
  EXPECT_EQ(r->gamma_min(), 1e-3);
  EXPECT_EQ(r->gamma_max(), 1e5);
  EXPECT_NEAR(r->viscosity(0.0), 11.0 * std::pow(1e-3, -0.59), 1e-10);    // 648 Pa s
  EXPECT_NEAR(r->viscosity(0.0), 647.7, 0.1);
}

TEST(Rheology, Presets)
{
  RheologyParams p;
  p.name = "guar";
  auto g = make_rheology(p);
  EXPECT_EQ(g->consistency(), 11.0);
  EXPECT_EQ(g->index(), 0.41);
  p.name = "xanthan";
  auto x = make_rheology(p);
  EXPECT_EQ(x->consistency(), 4.78);
  EXPECT_EQ(x->index(), 0.1547);
  EXPECT_NEAR(x->viscosity(10.0), 4.78 * std::pow(10.0, 0.1547 - 1), 1e-12);
}

TEST(Rheology, Validation)
{
  expect_config_error([] { make_rheology(power_law(0.0, 0.5)); }, {"K", "> 0"});
  expect_config_error([] { make_rheology(power_law(-1.0, 0.5)); }, {"K"});
  expect_config_error([] { make_rheology(power_law(1.0, 0.0)); }, {"n", "(0, 2]"});
  expect_config_error([] { make_rheology(power_law(1.0, 2.5)); }, {"n", "(0, 2]"});
  expect_config_error([] { make_rheology(power_law(1.0, std::nan(""))); }, {"n", "(0, 2]"});
  expect_config_error(
      [] {
        RheologyParams p;
        p.name = "newtonian";
        make_rheology(p);
      },
      {"mu", "> 0"});
  expect_config_error(
      [] {
        RheologyParams p = power_law(1.0, 0.5);
        p.gamma_min = 0;
        make_rheology(p);
      },
      {"gamma_min", "> 0"});
  expect_config_error(
      [] {
        RheologyParams p = power_law(1.0, 0.5);
        p.gamma_max = p.gamma_min;
        make_rheology(p);
      },
      {"gamma_max", "gamma_min"});
  expect_config_error(
      [] {
        RheologyParams p;
        p.name = "carreau";
        make_rheology(p);
      },
      {"unknown rheology 'carreau'", "newtonian, powerlaw, guar or xanthan"});
}

TEST(Rheology, ShearRateKernel)
{
  // Simple shear u_x = G y: gammadot = G.
  const double G = 3.5;
  double g[3][3] = {{0, G, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_NEAR(shear_rate(g), G, 1e-14);
  // Rigid rotation (antisymmetric gradient) has no shear.
  double w[3][3] = {{0, 2.0, -1.0}, {-2.0, 0, 4.0}, {1.0, -4.0, 0}};
  EXPECT_NEAR(shear_rate(w), 0.0, 1e-14);
  // Planar extension u = (E x, -E y, 0): D = diag(E, -E, 0), 2 D:D = 4 E^2.
  const double E = 1.25;
  double e[3][3] = {{E, 0, 0}, {0, -E, 0}, {0, 0, 0}};
  EXPECT_NEAR(shear_rate(e), 2.0 * E, 1e-14);
  // Sum of a shear and a rotation: only the symmetric part counts.
  double s[3][3] = {{0, G + 2.0, 0}, {-2.0, 0, 0}, {0, 0, 0}};
  EXPECT_NEAR(shear_rate(s), G, 1e-14);
}
