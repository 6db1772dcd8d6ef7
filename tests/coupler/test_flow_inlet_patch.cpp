// An inlet patch in the middle of a face, in a box symmetric about the patch's centre line:
// the flow must be symmetric too. A clear fluid (no particles, Stokes flow: Re = 0.1) enters
// through the patch at U and leaves through the two side faces, ylo and yhi (or, turned by 90
// degrees, xlo and xhi), so it turns sideways right after the inlet and slides along the slip
// part of the inlet face beside the patch. The fluid entering through the patch has no
// tangential velocity there, and the patch's two edges are alike: the pressure is the mirror
// image of itself, and each side face takes half the inflow. Also with the outlet opposite the
// inlet (the flow then goes straight through) and with a no-slip opposite wall. And on the
// patch the tangential velocity vanishes at the face (no-slip), beside it not (slip).
#include "cfddem/coupler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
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

const int kN = 32;
const double kL = 0.1, kU = 1e-3;

// The case run to its steady state (viscous time L^2 rho/mu = 10 s).
std::unique_ptr<Coupler> run_case(const PatchCase &pc)
{
  const Grid g({kN, kN, 1}, {0, 0, 0}, {kL, kL, 0.002});
  const int along = pc.turned ? 1 : 0;    // the inflow direction
  const int across = 1 - along;           // the patch axis, the mirror direction
  CouplerConfig cfg;
  cfg.grid = g;
  cfg.rheology = RheologyParams{"newtonian", 1.0};
  cfg.density = 1000;
  auto &in = cfg.bc[2 * along];    // the low face along the inflow
  in.type = BoundaryCondition::InletVelocity;
  in.value = kU;
  in.patch_axis = across;
  in.patch_lo = 0.375 * kL;    // on cell faces (h = L/32): cells 12 to 19, centre line at L/2
  in.patch_hi = 0.625 * kL;
  if (pc.straight) {
    cfg.bc[2 * along + 1].type = BoundaryCondition::Outlet;
  } else {
    cfg.bc[2 * across].type = BoundaryCondition::Outlet;
    cfg.bc[2 * across + 1].type = BoundaryCondition::Outlet;
    cfg.bc[2 * along + 1].type = pc.noslip_back ? BoundaryCondition::WallNoSlip : BoundaryCondition::WallSlip;
  }
  auto fluid = std::make_unique<Coupler>(cfg);
  fluid->set_particles(0, nullptr, nullptr, nullptr, nullptr);
  for (int s = 0; s < 100; ++s) fluid->advance(1.0);
  return fluid;
}

TEST_P(InletPatch, SymmetricBoxGivesASymmetricFlow)
{
  const PatchCase &pc = GetParam();
  const int n = kN;
  const double U = kU;
  const int across = pc.turned ? 0 : 1;
  const std::unique_ptr<Coupler> run = run_case(pc);
  const Coupler &fluid = *run;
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

// The tangential velocity v at the inlet face x = 0, extrapolated from the first two cell
// columns (second order): on the patch (away from its edges, whose corners are singular) the
// no-slip makes it vanish to that order, well below the velocity of the first cells; on the
// slip part beside the patch the zero shear makes it about the first cells' velocity.
TEST(InletPatch, InflowHasNoTangentialVelocityOnThePatch)
{
  const std::unique_ptr<Coupler> run = run_case(PatchCase{"sides", false, false, false});
  const std::vector<double> &v = run->face_velocity(1);    // y faces: kN x (kN + 1)
  auto first = [&](int j) { return v[kN * j]; };
  auto at_face = [&](int j) { return 1.5 * v[kN * j] - 0.5 * v[1 + kN * j]; };
  double patch_face = 0, patch_first = 0, side_face = 0, side_first = 0;
  for (int j = 14; j <= 18; ++j) {    // y faces two cells or more inside the patch (12..20)
    patch_face += std::abs(at_face(j));
    patch_first += std::abs(first(j));
  }
  for (int j = 2; j <= 10; ++j) {    // beside it, away from the patch edge and the outlet
    side_face += std::abs(at_face(j));
    side_first += std::abs(first(j));
  }
  std::printf("|v| at the face / in the first cells: %.3f on the patch, %.3f beside it\n", patch_face / patch_first,
              side_face / side_first);
  ASSERT_GT(patch_first, 1e-3 * kU);    // the flow turns there: a real tangential velocity
  EXPECT_LT(patch_face, 0.3 * patch_first);
  EXPECT_GT(side_face, 0.7 * side_first);
}

INSTANTIATE_TEST_SUITE_P(Cases, InletPatch,
                         ::testing::Values(PatchCase{"sides", false, false, false},
                                           PatchCase{"sides_turned", true, false, false},
                                           PatchCase{"sides_noslip_back", false, false, true},
                                           PatchCase{"straight", false, true, false},
                                           PatchCase{"straight_turned", true, true, false}),
                         [](const ::testing::TestParamInfo<PatchCase> &info) { return std::string(info.param.name); });

}    // namespace
