// The pressure step (pressure_step.h).
#include "flow/pressure_step.h"

#include "parallel/halo.h"
#include "solver/distributed_pressure.h"

#include <cmath>

namespace cfddem {
namespace flow {

namespace {

std::unique_ptr<PressureSolver> make_solver(const MacGrid &grid, const CouplerConfig &cfg)
{
  if (!grid.divided()) return make_pressure_solver(cfg.solver, cfg.solver_options);
  return make_distributed_pressure_solver(cfg.solver, cfg.solver_options, grid.halo->layout(), grid.halo->comm());
}

}    // namespace

PressureStep::PressureStep(const MacGrid &grid, const BoundaryConditions &bcs, const CouplerConfig &cfg,
                           const std::array<PressureBC, kNumFaces> &box_bc)
    : grid_(&grid), bcs_(&bcs), implicit_(cfg.continuity == "implicit"), solver_(make_solver(grid, cfg))
{
  problem_.grid = grid.g;
  for (int fi = 0; fi < kNumFaces; ++fi) problem_.bc[fi] = bcs.pressure_bc(static_cast<Face>(fi));
  if (!grid.divided()) return;
  problem_.grid = grid.whole;
  problem_.bc = box_bc;
  // Owned cells in the owned() order of the distributed solver, and the owned block's faces
  // (the block-coordinate layout of distributed_pressure.h) in the local face layouts.
  const Box &owned = grid.halo->owned();
  for_each_index(owned, [&](int i, int j, int k, std::size_t) {
    owned_cells_.push_back(grid.g.index(i + owned.lo[0] - grid.offset[0], j + owned.lo[1] - grid.offset[1],
                                        k + owned.lo[2] - grid.offset[2]));
  });
  for (int a = 0; a < grid.dims; ++a) {
    Box faces = owned;
    ++faces.n[a];
    for_each_index(faces, [&](int i, int j, int k, std::size_t) {
      block_faces_[a].push_back(grid.layout[a].index(i + owned.lo[0] - grid.offset[0], j + owned.lo[1] - grid.offset[1],
                                                     k + owned.lo[2] - grid.offset[2]));
    });
  }
}

double PressureStep::divergence(const FlowFields &f, int i, int j, int k) const
{
  const MacGrid &m = *grid_;
  double div = 0;
  for (int a = 0; a < m.dims; ++a) {
    const std::size_t f0 = m.layout[a].index(i, j, k);
    const std::size_t f1 = f0 + m.layout[a].stride(a);
    div += (f.af[a][f1] * f.u[a][f1] - f.af[a][f0] * f.u[a][f0]) / m.h[a];
  }
  return div;
}

double PressureStep::conductance(const FlowFields &f, const SolidFlux &s, int a, std::size_t fc) const
{
  if (!implicit_) return f.af[a][fc] * f.pressure_coefficient(a, fc) / f.A[a][fc];
  return (f.af[a][fc] + s.g[a][fc]) * f.pressure_coefficient(a, fc) / f.A[a][fc] + s.mob[a][fc];
}

double PressureStep::continuity_defect(const FlowFields &f, const SolidFlux &s, int i, int j, int k,
                                       double dt) const
{
  const MacGrid &m = *grid_;
  if (!implicit_) {
    const std::size_t c = m.g.index(i, j, k);
    return divergence(f, i, j, k) + (f.alpha[c] - f.alpha_prev[c]) / dt;
  }
  // div(alpha u + phi v_s) with phi v_s = g u + q - mob grad p at the current u and p.
  const int c[3] = {i, j, k};
  double div = 0;
  for (int a = 0; a < m.dims; ++a) {
    const std::size_t f0 = m.layout[a].index(c[0], c[1], c[2]);
    const std::size_t f1 = f0 + m.layout[a].stride(a);
    auto flux = [&](std::size_t fc, int ia) {
      double F = (f.af[a][fc] + s.g[a][fc]) * f.u[a][fc] + s.q[a][fc];
      if (s.mob[a][fc] != 0) F -= s.mob[a][fc] * bcs_->face_pressure_gradient(a, fc, ia, f.p, true);
      return F;
    };
    div += (flux(f1, c[a] + 1) - flux(f0, c[a])) / m.h[a];
  }
  return div;
}

void PressureStep::project(double dt, FlowFields &f, const SolidFlux &solid, long &iterations)
{
  const MacGrid &m = *grid_;
  const Grid &g = m.g;
  const std::size_t nc = g.cells();
  const bool divided = m.divided();
  std::vector<double> *cs[3] = {&problem_.cx, &problem_.cy, &problem_.cz};
  for (int a = 0; a < 3; ++a) {
    if (a >= m.dims) {
      cs[a]->clear();
      continue;
    }
    if (divided) {
      const std::vector<std::size_t> &faces = block_faces_[a];
      cs[a]->resize(faces.size());
      for (std::size_t q = 0; q < faces.size(); ++q) (*cs[a])[q] = conductance(f, solid, a, faces[q]);
      continue;
    }
    cs[a]->resize(m.layout[a].size());
    for (std::size_t fc = 0; fc < m.layout[a].size(); ++fc) (*cs[a])[fc] = conductance(f, solid, a, fc);
  }
  solver_->set_operator(problem_);
  b_.resize(nc);
  dp_.assign(nc, 0.0);
  double bn = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        if (!m.owns_cell(c)) {
          b_[c] = 0;
          continue;
        }
        b_[c] = -continuity_defect(f, solid, i, j, k, dt);
        bn += b_[c] * b_[c];
      }
  rhs_norm_ = std::sqrt(m.sum(bn));
  if (rhs_norm_ > 0) {
    if (divided) {
      // The owned cells to the solver's block and back; the halo from the neighbours.
      std::vector<double> b_owned(owned_cells_.size());
      for (std::size_t q = 0; q < owned_cells_.size(); ++q) b_owned[q] = b_[owned_cells_[q]];
      dp_owned_.assign(owned_cells_.size(), 0.0);
      stats_ = solver_->solve(b_owned, dp_owned_);
      for (std::size_t q = 0; q < owned_cells_.size(); ++q) dp_[owned_cells_[q]] = dp_owned_[q];
      m.fill_cells(dp_);
    } else {
      stats_ = solver_->solve(b_, dp_);
    }
  } else {
    stats_ = SolveStats();
    stats_.converged = true;
  }
  iterations += stats_.iterations;
  const std::vector<char>(&fixed)[3] = bcs_->fixed();
  for (int a = 0; a < m.dims; ++a)
    for_each_face(m.layout[a], [&](int i, int j, int k, std::size_t fc) {
      if (fixed[a][fc]) return;
      const int idx[3] = {i, j, k};
      f.u[a][fc] -= f.pressure_coefficient(a, fc) / f.A[a][fc] * bcs_->face_pressure_gradient(a, fc, idx[a], dp_, false);
    });
  for (std::size_t c = 0; c < nc; ++c) f.p[c] += dp_[c];
  m.fill_faces(f.u);
  double rn = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        if (!m.owns_cell(g.index(i, j, k))) continue;
        const double r = continuity_defect(f, solid, i, j, k, dt);
        rn += r * r;
      }
  residual_ = std::sqrt(m.sum(rn));
}

}    // namespace flow
}    // namespace cfddem
