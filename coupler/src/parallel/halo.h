// A process's block of the fluid grid with its halo layers, and the two exchanges between
// neighbouring blocks:
//   fill           every halo entry gets the value of the cell it mirrors, from the process
//                  that owns it (edges and corners included: the axes are exchanged in turn,
//                  x, y, z, each pass carrying the halo layers the earlier ones filled);
//   sum_to_owners  what was accumulated in halo entries (particle contributions mapped into
//                  cells of a neighbouring block) is added into the owner's cells, in the
//                  reverse order of fill, so a contribution in a corner halo reaches the
//                  diagonal neighbour; the sent halo entries are then zero.
// Fields are stored on local(): the owned box grown by the halo width on each side that has a
// neighbour, along the solved axes (x and y; z too unless the grid is quasi-2D), x fastest,
// ncomp values per cell. local() thus lies within the grid, and local_grid() is the part of the
// grid it covers: whole-grid kernels (a void-fraction mapping, which clamps points outside
// into the edge cells) run on it unchanged, the box faces of the grid being its own there.
#ifndef CFDDEM_PARALLEL_HALO_H
#define CFDDEM_PARALLEL_HALO_H

#include "parallel/block_layout.h"

#include <mpi.h>

#include <array>
#include <cstddef>
#include <vector>

namespace cfddem {
namespace parallel {

class Halo {
 public:
  // The process of rank r in comm owns layout.block(r) (the layout is copied); width <= the
  // halo the layout checked.
  Halo(const BlockLayout &layout, MPI_Comm comm, int width);

  const BlockLayout &layout() const { return layout_; }
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  // Halo layers on the low (side 0) or high (side 1) side along axis a (0 where no neighbour).
  int width(int axis, int side) const { return width_[axis][side]; }
  const flow::Box &owned() const { return owned_; }    // global cell indices
  const flow::Box &local() const { return local_; }    // global cell indices
  // The cells of local() as a grid of their own (the same cell size; the box corners of the
  // whole grid where local() reaches them).
  Grid local_grid() const;
  // Index in local() of the global cell (i, j, k) (within local()).
  std::size_t local_index(int i, int j, int k) const
  {
    return local_.index(i - local_.lo[0], j - local_.lo[1], k - local_.lo[2]);
  }
  // Neighbouring process along axis a on the low (side 0) or high (side 1) side, MPI_PROC_NULL
  // at the box.
  int neighbour(int a, int side) const { return neighbour_[a][side]; }

  void fill(double *v, int ncomp = 1) const;
  // fill of a field whose entry for the local cell c is v[map[c]] (one value per cell; a
  // face field seen as the field of the cells above its faces): only the exchanged entries
  // are read and written.
  void fill_mapped(double *v, const std::size_t *map) const;
  void sum_to_owners(double *v, int ncomp = 1) const;
  // Owned cells between a compact array (owned() order) and a local() array.
  void to_local(const double *owned, double *local, int ncomp = 1) const;
  void to_owned(const double *local, double *owned, int ncomp = 1) const;

  // Sums over the processes of comm.
  double sum(double v) const;
  void sum(double *v, int n) const;

 private:
  // The region one pass along axis a exchanges on side s: per axis [lo, hi) in local()
  // coordinates, the owned layers next to that side or the halo layers beyond it.
  struct Region {
    std::array<int, 3> lo, hi;
  };
  Region region(int a, int side, bool owned_layers) const;
  // map: the entry of local cell c is v[map[c]] (ncomp 1), or nullptr: v[ncomp c + q].
  void pack(const Region &r, const double *v, int ncomp, std::vector<double> &buf,
            const std::size_t *map = nullptr) const;
  void unpack(const Region &r, double *v, int ncomp, const std::vector<double> &buf, bool add,
              const std::size_t *map = nullptr) const;
  void fill_impl(double *v, int ncomp, const std::size_t *map) const;
  void zero(const Region &r, double *v, int ncomp) const;

  BlockLayout layout_;
  MPI_Comm comm_;
  int rank_ = 0;
  std::array<std::array<int, 2>, 3> width_{};
  flow::Box owned_, local_;
  std::array<std::array<int, 2>, 3> neighbour_;
  mutable std::vector<double> send_[2], recv_[2];
};

}    // namespace parallel
}    // namespace cfddem

#endif
