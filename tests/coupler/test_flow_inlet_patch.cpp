// An inlet patch in the middle of a face, in a box symmetric about the patch's centre line:
// the flow must be symmetric too. A clear fluid (no particles, Stokes flow: Re = 0.1) enters
// through the patch at U and leaves through the two side faces, ylo and yhi (or, turned by 90
// degrees, xlo and xhi), so it turns sideways right after the inlet and slides along the slip
// part of the inlet face beside the patch. The fluid entering through the patch has no
// tangential velocity there, and the patch's two edges are alike: the pressure is the mirror
// image of itself, and each side face takes half the inflow. Also with the outlet opposite the
// inlet (the flow then goes straight through) and with a no-slip opposite wall.
#include "cfddem/coupler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace cfddem;

namespace {

struct PatchCase {
  const char *name;
  bool turned;        // inlet on ylo with the patch along x, instead of xlo along y
  bool straight;      // outlet on the face opposite the inlet instead of the two side faces
  bool noslip_back;   // the face opposite the inlet a no-slip wall (else slip)
};

class InletPatch : public ::testing::TestWithParam<PatchCase> {};

TEST_P(InletPatch, SymmetricBoxGivesASymmetricFlow)
{
  const PatchCase &pc = GetParam();
  const int n = 32;
  const double L = 0.1, b = 0.002, U = 1e-3;
  const Grid g({n, n, 1}, {0, 0, 0}, {L, L, b});
  const int along = pc.turned ? 1 : 0;    // the inflow direction
  const int across = 1 - along;           // the patch axis, the mirror direction
  CouplerConfig cfg;
  cfg.grid = g;
  cfg.rheology = RheologyParams{"newtonian", 1.0};
  cfg.density = 1000;
  auto &in = cfg.bc[2 * along];    // the low face along the inflow
  in.type = BoundaryCondition::InletVelocity;
  in.value = U;
  in.patch_axis = across;
  in.patch_lo = 0.375 * L;    // on cell faces (h = L/32), the centre line at L/2
  in.patch_hi = 0.625 * L;
  if (pc.straight) {
    cfg.bc[2 * along + 1].type = BoundaryCondition::Outlet;
  } else {
    cfg.bc[2 * across].type = BoundaryCondition::Outlet;
    cfg.bc[2 * across + 1].type = BoundaryCondition::Outlet;
    cfg.bc[2 * along + 1].type = pc.noslip_back ? BoundaryCondition::WallNoSlip : BoundaryCondition::WallSlip;
  }
  Coupler fluid(cfg);
  fluid.set_particles(0, nullptr, nullptr, nullptr, nullptr);
  for (int s = 0; s < 100; ++s) fluid.advance(1.0);    // viscous time L^2 rho/mu = 10 s

  const std::vector<double> &p = fluid.pressure();
  auto cell = [&](int i_along, int i_across) {
    return pc.turned ? static_cast<std::size_t>(i_across + n * i_along)
                     : static_cast<std::size_t>(i_along + n * i_across);
  };
  double pmax = 0, asym = 0;
  for (int ia = 0; ia < n; ++ia)
    for (int ic = 0; ic < n; ++ic) {
      pmax = std::max(pmax, std::abs(p[cell(ia, ic)]));
      asym = std::max(asym, std::abs(p[cell(ia, ic)] - p[cell(ia, n - 1 - ic)]));
    }
  // the flow through the two side faces (outflow counted positive), in units of m/s times cells
  const std::vector<double> &w = fluid.face_velocity(across);    // layout: n x (n + 1) faces
  double out_lo = 0, out_hi = 0;
  for (int ia = 0; ia < n; ++ia) {
    const auto face = [&](int jc) {
      return pc.turned ? static_cast<std::size_t>(jc + (n + 1) * ia) : static_cast<std::size_t>(ia + n * jc);
    };
    out_lo -= w[face(0)];
    out_hi += w[face(n)];
  }
  std::printf("%s: pressure asymmetry %.3e of max %.3e Pa; side outflows %.6e, %.6e\n", pc.name, asym, pmax,
              out_lo, out_hi);
  ASSERT_GT(pmax, 0.0);
  EXPECT_LT(asym, 1e-9 * pmax);
  if (!pc.straight) {
    const double inflow = U * 8;    // U over the patch's 8 cells
    EXPECT_NEAR(out_lo + out_hi, inflow, 1e-9 * inflow);
    EXPECT_NEAR(out_lo, out_hi, 1e-9 * inflow);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, InletPatch,
                         ::testing::Values(PatchCase{"sides", false, false, false},
                                           PatchCase{"sides_turned", true, false, false},
                                           PatchCase{"sides_noslip_back", false, false, true},
                                           PatchCase{"straight", false, true, false},
                                           PatchCase{"straight_turned", true, true, false}),
                         [](const ::testing::TestParamInfo<PatchCase> &info) { return std::string(info.param.name); });

}    // namespace
