#include "parallel/block_layout.h"

#include "cfddem/errors.h"

#include <algorithm>

namespace cfddem {
namespace parallel {

namespace {

const char *kAxis[3] = {"x", "y", "z"};

}    // namespace

BlockLayout::BlockLayout(const Grid &grid, const std::array<int, 3> &procs,
                         const std::array<std::vector<double>, 3> &cuts,
                         const std::vector<std::array<int, 3>> &location, int halo)
    : grid_(grid), procs_(procs), location_(location)
{
  CFDDEM_CHECK(halo >= 0, ConfigError, "distributed grid: halo width must be >= 0, got " << halo);
  for (int a = 0; a < 3; ++a)
    CFDDEM_CHECK(procs[a] >= 1, ConfigError,
                 "distributed grid: processes along " << kAxis[a] << " must be >= 1, got " << procs[a]);
  CFDDEM_CHECK(!grid.is2d() || procs[2] == 1, ConfigError,
               "distributed grid: a quasi-2D grid (nz = 1) cannot be divided along z (" << procs[2]
                                                                                       << " processes along z)");
  const long total = static_cast<long>(procs[0]) * procs[1] * procs[2];
  CFDDEM_CHECK(static_cast<long>(location.size()) == total, ConfigError,
               "distributed grid: " << location.size() << " processes for a process grid of " << procs[0] << " x "
                                    << procs[1] << " x " << procs[2]);
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> &c = cuts[a];
    CFDDEM_CHECK(static_cast<int>(c.size()) == procs[a] + 1, ConfigError,
                 "distributed grid: " << c.size() << " cut coordinates along " << kAxis[a] << " for " << procs[a]
                                      << " processes (need " << procs[a] + 1 << ")");
    std::vector<int> &first = cells_[a];
    first.assign(procs[a] + 1, 0);
    first[procs[a]] = grid.n[a];
    for (int m = 1; m < procs[a]; ++m) {
      CFDDEM_CHECK(c[m] >= c[m - 1] && c[m] <= c[m + 1], ConfigError,
                   "distributed grid: cut coordinates along " << kAxis[a] << " must increase");
      int below = 0;    // cells whose centre lies below the cut
      for (int i = 0; i < grid.n[a]; ++i)
        if (grid.centre(a, i) < c[m]) ++below;
      first[m] = below;
    }
    if (procs[a] == 1) continue;
    for (int m = 0; m < procs[a]; ++m) {
      const int cells = first[m + 1] - first[m];
      CFDDEM_CHECK(cells >= std::max(halo, 1), ConfigError,
                   "distributed grid: block " << m << " of " << procs[a] << " along " << kAxis[a] << " has " << cells
                                              << " cells, fewer than " << std::max(halo, 1)
                                              << " (the halo width): use fewer processes along " << kAxis[a]
                                              << " or more cells");
    }
  }
  rank_at_.assign(total, -1);
  for (std::size_t r = 0; r < location.size(); ++r) {
    const std::array<int, 3> &l = location[r];
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && l[a] >= 0 && l[a] < procs[a];
    CFDDEM_CHECK(inside, ConfigError,
                 "distributed grid: process " << r << " at (" << l[0] << ", " << l[1] << ", " << l[2]
                                              << ") lies outside the process grid");
    int &slot = rank_at_[l[0] + procs[0] * (l[1] + static_cast<long>(procs[1]) * l[2])];
    CFDDEM_CHECK(slot < 0, ConfigError,
                 "distributed grid: processes " << slot << " and " << r << " share the position (" << l[0] << ", "
                                                << l[1] << ", " << l[2] << ")");
    slot = static_cast<int>(r);
  }
}

BlockLayout BlockLayout::uniform(const Grid &grid, const std::array<int, 3> &procs, int halo)
{
  std::array<std::vector<double>, 3> cuts;
  for (int a = 0; a < 3; ++a) {
    cuts[a].resize(procs[a] + 1);
    for (int m = 0; m <= procs[a]; ++m)
      cuts[a][m] = grid.lo[a] + (grid.hi[a] - grid.lo[a]) * m / procs[a];
  }
  std::vector<std::array<int, 3>> location;
  for (int k = 0; k < procs[2]; ++k)
    for (int j = 0; j < procs[1]; ++j)
      for (int i = 0; i < procs[0]; ++i) location.push_back({i, j, k});
  return BlockLayout(grid, procs, cuts, location, halo);
}

int BlockLayout::rank_at(int ix, int iy, int iz) const
{
  if (ix < 0 || iy < 0 || iz < 0 || ix >= procs_[0] || iy >= procs_[1] || iz >= procs_[2]) return -1;
  return rank_at_[ix + procs_[0] * (iy + static_cast<long>(procs_[1]) * iz)];
}

flow::Box BlockLayout::block(int rank) const
{
  flow::Box b;
  for (int a = 0; a < 3; ++a) {
    const int m = location_[rank][a];
    b.lo[a] = cells_[a][m];
    b.n[a] = cells_[a][m + 1] - cells_[a][m];
  }
  return b;
}

int BlockLayout::owner(int i, int j, int k) const
{
  const int idx[3] = {i, j, k};
  int loc[3];
  for (int a = 0; a < 3; ++a) {
    int m = 0;
    while (m + 1 < procs_[a] && idx[a] >= cells_[a][m + 1]) ++m;
    loc[a] = m;
  }
  return rank_at(loc[0], loc[1], loc[2]);
}

}    // namespace parallel
}    // namespace cfddem
