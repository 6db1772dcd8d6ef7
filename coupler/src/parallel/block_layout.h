// The fluid grid divided into blocks, one per process, on a process grid (px, py, pz) that
// follows the DEM code's domain decomposition: along each axis the processes' sub-domains are
// given by their cut coordinates (m), and a cell belongs to the block whose sub-domain holds
// its centre, so that most particles map into cells their own process owns. Every process
// holds the whole layout (a few integers per process), never the whole grid.
#ifndef CFDDEM_PARALLEL_BLOCK_LAYOUT_H
#define CFDDEM_PARALLEL_BLOCK_LAYOUT_H

#include "cfddem/grid.h"
#include "flow/box.h"

#include <array>
#include <vector>

namespace cfddem {
namespace parallel {

class BlockLayout {
 public:
  BlockLayout() = default;
  // grid: the whole fluid grid. procs: processes per axis (product = number of processes).
  // cuts[a]: procs[a] + 1 increasing coordinates (m) of the sub-domain boundaries along a; the
  // first and last may lie anywhere (cells beyond them go to the first and last block).
  // location[r]: the process-grid position of process r (every process passes the same
  // table; each position once). halo: the halo width the blocks must carry (cells).
  // Throws ConfigError naming the axis when a block would have fewer cells than the halo
  // width along an axis with more than one block, when procs[2] > 1 on a quasi-2D grid
  // (nz = 1), or when the table is not a one-to-one map onto the process grid.
  BlockLayout(const Grid &grid, const std::array<int, 3> &procs, const std::array<std::vector<double>, 3> &cuts,
              const std::vector<std::array<int, 3>> &location, int halo);
  // Cuts at equal fractions of the box (the DEM code's default uniform division), processes in
  // the order x fastest.
  static BlockLayout uniform(const Grid &grid, const std::array<int, 3> &procs, int halo);

  const Grid &grid() const { return grid_; }
  int processes() const { return static_cast<int>(location_.size()); }
  const std::array<int, 3> &procs() const { return procs_; }
  const std::array<int, 3> &location(int rank) const { return location_[rank]; }
  // The process at a process-grid position, -1 outside the process grid.
  int rank_at(int ix, int iy, int iz) const;
  // First cell index of block m along axis a (m = 0 .. procs[a]; the last is grid.n[a]).
  int cut(int a, int m) const { return cells_[a][m]; }
  // The owned cells of process rank (global indices in lo).
  flow::Box block(int rank) const;
  // The process that owns cell (i, j, k).
  int owner(int i, int j, int k) const;

 private:
  Grid grid_;
  std::array<int, 3> procs_{1, 1, 1};
  std::array<std::vector<int>, 3> cells_;
  std::vector<std::array<int, 3>> location_;
  std::vector<int> rank_at_;
};

}    // namespace parallel
}    // namespace cfddem

#endif
