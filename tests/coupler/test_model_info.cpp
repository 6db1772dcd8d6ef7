// The model declarations of the registries (cfddem/model_info.h) say what the factories do:
// the declared ranges are the ones the factories accept, the traits are what the models and
// the coupler do, and the texts read as documented.
#include "cfddem/coupler.h"
#include "cfddem/drag.h"
#include "cfddem/errors.h"
#include "cfddem/model_info.h"
#include "cfddem/pressure_solver.h"
#include "cfddem/rheology.h"
#include "cfddem/void_fraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace cfddem;

namespace {

// Parameters every rheology accepts, then p set to v.
RheologyParams rheology_with(const std::string &model, const std::string &p, double v)
{
  RheologyParams params;
  params.name = model;
  params.mu = 1;
  params.K = 1;
  params.n = 1;
  set_rheology_parameter(params, p, v);
  return params;
}

bool builds(const RheologyParams &p)
{
  try {
    make_rheology(p);
    return true;
  } catch (const ConfigError &) {
    return false;
  }
}

}    // namespace

TEST(ModelInfo, NamesAreTheRegistries)
{
  auto names = [](const std::vector<ModelInfo> &models) {
    std::vector<std::string> out;
    for (const auto &m : models) out.push_back(m.name);
    return out;
  };
  EXPECT_EQ(names(rheology_models()), rheology_names());
  EXPECT_EQ(names(drag_models()), drag_names());
  EXPECT_EQ(names(void_fraction_models()), void_fraction_names());
  EXPECT_EQ(names(pressure_solver_models()), pressure_solver_names());
  for (const auto *family : {&rheology_models(), &drag_models(), &void_fraction_models(), &pressure_solver_models()})
    for (const auto &m : *family) EXPECT_FALSE(m.help.empty()) << m.name;
}

// At each finite bound of a declared range: a closed bound is accepted by make_rheology, an
// open one refused, and a value just beyond refused.
TEST(ModelInfo, RheologyRangesAreTheFactorysChecks)
{
  int bounds = 0;
  for (const auto &m : rheology_models())
    for (const auto &p : m.parameters) {
      const ValueRange &r = p.range;
      if (std::isfinite(r.lo)) {
        ++bounds;
        EXPECT_EQ(builds(rheology_with(m.name, p.name, r.lo)), !r.lo_open) << m.name << " " << p.name;
        EXPECT_FALSE(builds(rheology_with(m.name, p.name, r.lo - 1e-9))) << m.name << " " << p.name;
        EXPECT_TRUE(builds(rheology_with(m.name, p.name, p.optional ? p.default_value : r.lo + 1e-3)))
            << m.name << " " << p.name;
      }
      if (std::isfinite(r.hi)) {
        ++bounds;
        EXPECT_EQ(builds(rheology_with(m.name, p.name, r.hi)), !r.hi_open) << m.name << " " << p.name;
        EXPECT_FALSE(builds(rheology_with(m.name, p.name, r.hi + 1e-9))) << m.name << " " << p.name;
      }
    }
  EXPECT_GE(bounds, 5);    // MU, K, n (two), gmin, gmax of each power law
  RheologyParams any;
  EXPECT_THROW(set_rheology_parameter(any, "tau", 1), ConfigError);
}

TEST(ModelInfo, RheologyDefaultsAndTraits)
{
  const RheologyParams defaults;
  const ModelInfo *guar = find_model(rheology_models(), "guar");
  ASSERT_NE(guar, nullptr);
  EXPECT_EQ(guar->parameter("gmin")->default_value, defaults.gamma_min);
  EXPECT_EQ(guar->parameter("gmax")->default_value, defaults.gamma_max);
  EXPECT_EQ(guar->synopsis(), "guar [gmin G1] [gmax G2]");
  EXPECT_EQ(find_model(rheology_models(), "powerlaw")->synopsis(true), "powerlaw K n");
  // kNeedsShearRates is exactly the models whose viscosity depends on the shear rate.
  for (const auto &m : rheology_models())
    EXPECT_EQ(m.has(kNeedsShearRates), !make_rheology(rheology_with(m.name, "K", 1))->newtonian()) << m.name;
}

TEST(ModelInfo, DragTraitsAreWhatTheLawsDo)
{
  const RheologyParams power{"powerlaw", 0, 2.0, 0.5};
  const auto shear_thinning = make_rheology(power);
  for (const auto &m : drag_models()) {
    const auto law = make_drag(m.name);
    bool refused = false;
    try {
      law->check(*shear_thinning);
    } catch (const ConfigError &) {
      refused = true;
    }
    EXPECT_EQ(refused, m.has(kNewtonianOnly)) << m.name;
    EXPECT_EQ(law->description(), m.name + ": " + m.help);
  }

  // kNonlinearInSlip decides the Picard passes of a Newtonian fluid; a power law is nonlinear
  // whatever the drag.
  for (const auto &m : drag_models()) {
    CouplerConfig cfg;
    cfg.grid = Grid({4, 2, 1}, {0, 0, 0}, {0.02, 0.01, 0.002});
    cfg.bc[static_cast<int>(Face::XLo)].type = BoundaryCondition::Outlet;
    cfg.drag = m.name;
    EXPECT_EQ(Coupler(cfg).nonlinear(), m.has(kNonlinearInSlip)) << m.name;
    if (m.has(kNewtonianOnly)) continue;
    cfg.rheology = power;
    EXPECT_TRUE(Coupler(cfg).nonlinear()) << m.name;
  }
}

TEST(ModelInfo, SolverParametersAreTheOptions)
{
  for (const auto &m : pressure_solver_models()) {
    const ParameterInfo *tol = m.parameter("tol"), *maxiter = m.parameter("maxiter");
    ASSERT_TRUE(tol && maxiter) << m.name;
    SolverOptions o;
    set_solver_option(o, "tol", 0.5);
    set_solver_option(o, "maxiter", 7);
    EXPECT_EQ(o.tol, 0.5);
    EXPECT_EQ(o.maxiter, 7);
    for (double t : {tol->range.lo, tol->range.hi}) {
      SolverOptions bad;
      bad.tol = t;
      EXPECT_THROW(make_pressure_solver(m.name, bad), ConfigError) << m.name << " tol " << t;
    }
    SolverOptions bad;
    bad.maxiter = static_cast<int>(maxiter->range.lo) - 1;
    EXPECT_THROW(make_pressure_solver(m.name, bad), ConfigError) << m.name;
    EXPECT_EQ(tol->default_value, SolverOptions().tol);
  }
  SolverOptions any;
  EXPECT_THROW(set_solver_option(any, "omega", 1), ConfigError);
}

TEST(ModelInfo, Texts)
{
  EXPECT_EQ(ValueRange::positive().text(), "> 0");
  EXPECT_EQ(ValueRange::at_least(0).text(), ">= 0");
  EXPECT_EQ(ValueRange::between(0, 2, true, false).text(), "in (0, 2]");
  EXPECT_EQ(ValueRange::between(1, 2147483647, false, false).text(true), "in [1, 2147483647]");
  EXPECT_EQ(ValueRange::any().text(), "");
  ValueRange sym;
  sym.symmetric = true;
  sym.hi = 1e10;
  EXPECT_EQ(sym.text(), "within +-1e+10");
  EXPECT_TRUE(sym.contains(-1e10));
  EXPECT_FALSE(sym.contains(-1.1e10));
  EXPECT_FALSE(ValueRange::any().contains(std::nan("")));

  EXPECT_EQ(number_text(0.001), "0.001");
  EXPECT_EQ(number_text(100000), "100000");
  EXPECT_EQ(number_text(4.78), "4.78");
  EXPECT_EQ(number_text(0.1547), "0.1547");
  EXPECT_EQ(number_text(3), "3");
  EXPECT_EQ(number_text(1e-8), "1e-08");
  EXPECT_EQ(number_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(trait_text(kNonlinearInSlip | kNewtonianOnly), "nonlinear in the slip, Newtonian fluids only");

  EXPECT_EQ(make_rheology({"guar"})->description(), "guar K = 11 Pa s^n, n = 0.41, shear rate clamped to [0.001, 100000] 1/s");
  EXPECT_EQ(make_rheology({"newtonian", 3})->description(), "newtonian mu = 3 Pa s (no shear rates computed)");
}
