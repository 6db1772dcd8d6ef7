// Power-law plane Poiseuille (slot) flow between no-slip walls, no particles: the steady
// profile against the analytic one, u(y) = n/(n+1) (G/K)^(1/n) (H^((n+1)/n) - |y - H|^((n+1)/n)).
#include "cfddem/coupler.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfddem;

namespace {

struct SlotResult {
  double error = 0;    // max |u - u_exact| / max u_exact over cells
  int steps = 0;
};

// Slot of width W = 0.01 m along y, length L = 0.02 m along x, driven by dp = G L.
SlotResult run_slot(double n_index, int ny, double G)
{
  const double W = 0.01, L = 0.02, K = 2.0;
  CouplerConfig cfg;
  cfg.grid = Grid({4, ny, 1}, {0, 0, 0}, {L, W, 0.002});
  cfg.density = 1000;
  cfg.rheology = n_index == 1 ? RheologyParams{"newtonian", K} : RheologyParams{"powerlaw", 0, K, n_index};
  cfg.bc[int(Face::XLo)].type = BoundaryCondition::InletPressure;
  cfg.bc[int(Face::XLo)].value = G * L;
  cfg.bc[int(Face::XHi)].type = BoundaryCondition::Outlet;
  cfg.bc[int(Face::YLo)].type = BoundaryCondition::WallNoSlip;
  cfg.bc[int(Face::YHi)].type = BoundaryCondition::WallNoSlip;
  Coupler fluid(cfg);
  const double H = W / 2, e = (n_index + 1) / n_index;
  const double umax = n_index / (n_index + 1) * std::pow(G / K, 1 / n_index) * std::pow(H, e);
  // The incremental projection relaxes the pressure of viscous flow at a rate set by
  // nu dt / h^2: about 10 with the wall viscosity reaches the steady state in few steps.
  const double hy = W / ny, mu_wall = K * std::pow(std::pow(G * H / K, 1 / n_index), n_index - 1);
  const double dt = 10 * cfg.density * hy * hy / mu_wall;
  SlotResult r;
  std::vector<double> prev;
  for (r.steps = 0; r.steps < 3000; ++r.steps) {
    fluid.advance(dt);
    const std::vector<double> &u = fluid.face_velocity(0);
    if (!prev.empty()) {
      double change = 0;
      for (size_t f = 0; f < u.size(); ++f) change = std::max(change, std::abs(u[f] - prev[f]));
      if (change < 1e-10 * umax) break;
    }
    prev = u;
  }
  const std::vector<double> uc = fluid.cell_velocity();
  for (int j = 0; j < ny; ++j) {
    const double y = cfg.grid.centre(1, j);
    const double exact = n_index / (n_index + 1) * std::pow(G / K, 1 / n_index) *
                         (std::pow(H, e) - std::pow(std::abs(y - H), e));
    r.error = std::max(r.error, std::abs(uc[3 * cfg.grid.index(2, j, 0)] - exact) / umax);
  }
  return r;
}

}    // namespace

TEST(FlowSlot, NewtonianProfile)
{
  const SlotResult r = run_slot(1.0, 16, 1e4);
  std::printf("newtonian ny=16: error %.3e after %d steps\n", r.error, r.steps);
  EXPECT_LT(r.error, 0.01);
}

TEST(FlowSlot, PowerLawHalfProfileConverges)
{
  const SlotResult c = run_slot(0.5, 16, 1e4);
  const SlotResult f = run_slot(0.5, 32, 1e4);
  std::printf("n=0.5: error %.3e (ny=16, %d steps), %.3e (ny=32, %d steps)\n", c.error, c.steps, f.error, f.steps);
  EXPECT_LT(f.error, 0.03);
  EXPECT_LT(f.error, 0.7 * c.error);
}
