// The time term of the fluid momentum is d(rho alpha u)/dt: the momentum per unit volume of
// the mixture, alpha u the superficial velocity. Fluid flows at superficial speed U through a
// bed whose void fraction alpha changes uniformly in time (the particles, held and exerting no
// drag, shrink or grow step by step). The superficial velocity alpha u = U is then the same
// everywhere and at every step, so the fluid's momentum does not change and the pressure stays
// zero (creeping flow: no advection; u is uniform along the channel, so there is no viscous
// stress), while the interstitial speed U/alpha changes with alpha. A time term written as
// rho alpha du/dt instead would take a pressure gradient rho U (d alpha/dt)/alpha^2 to
// accelerate the fluid: that is the scale the pressure is compared with.
#include "cfddem/coupler.h"

#include "flow_test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace cfddem;

TEST(ChangingVoidFraction, UniformChangeOfAlphaLeavesTheSuperficialFlowWithoutPressure)
{
  const double L = 0.08, W = 0.02, b = 0.01, U = 0.01, rho = 1000, dt = 1e-3;
  const Grid g({8, 2, 1}, {0, 0, 0}, {L, W, b});
  for (const double rate : {0.5, -0.5}) {    // d alpha/dt (1/s): shrinking, then growing particles
    CouplerConfig cfg = flowtest::channel(g, U);
    cfg.density = rho;
    cfg.rheology = RheologyParams{"newtonian", 1e-3};
    cfg.force_drag = false;
    cfg.bc[int(Face::YLo)].type = BoundaryCondition::WallSlip;
    cfg.bc[int(Face::YHi)].type = BoundaryCondition::WallSlip;
    Coupler fluid(cfg);
    flowtest::Lattice bed = flowtest::lattice(g, 1, 2e-3);
    const double cell = g.cell_volume();
    auto radius_for = [&](double alpha) { return std::cbrt(3.0 * (1.0 - alpha) * cell / (4.0 * M_PI)); };
    double alpha = 0.6;
    std::fill(bed.r.begin(), bed.r.end(), radius_for(alpha));
    fluid.set_particles(bed.n(), bed.x.data(), bed.v.data(), bed.r.data(), nullptr);
    fluid.advance(dt);    // the flow through the bed as it is
    double worst = 0;
    for (int s = 0; s < 40; ++s) {
      alpha += rate * dt;
      std::fill(bed.r.begin(), bed.r.end(), radius_for(alpha));
      fluid.set_particles(bed.n(), bed.x.data(), bed.v.data(), bed.r.data(), nullptr);
      fluid.advance(dt);
      if (s < 2) continue;    // the change of alpha starts: the solid history starts with it
      for (double p : fluid.pressure()) worst = std::max(worst, std::abs(p));
      worst = std::max(worst, std::abs(fluid.inlet_pressure()));
    }
    ASSERT_NEAR(fluid.void_fraction()[0], alpha, 1e-12);    // the bed did change
    const double scale = rho * U * std::abs(rate) * L / (alpha * alpha);
    std::printf("d alpha/dt %+.2f 1/s: largest |p| %.3e Pa, inertial scale rho U L |d alpha/dt|/alpha^2 %.3e Pa\n",
                rate, worst, scale);
    EXPECT_LT(worst, 1e-5 * scale);
  }
}
