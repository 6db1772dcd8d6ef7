// The divided-grid part of MacGrid (mac_grid.h): ownership of cells and faces, halo refills of
// cell and face fields, sums over the processes.
#include "flow/mac_grid.h"

#include "parallel/halo.h"

#include <mpi.h>

namespace cfddem {
namespace flow {

MacGrid::MacGrid(const Grid &grid, const parallel::Halo *part_halo) : MacGrid(grid)
{
  halo = part_halo;
  if (!halo) return;
  whole = halo->layout().grid();
  // The cell size of the whole grid (the part's corners give it to round-off only).
  for (int a = 0; a < 3; ++a) h[a] = whole.h(a);
  vol = whole.cell_volume();
  const Box &local = halo->local(), &owned = halo->owned();
  offset = local.lo;
  alone_ = halo->layout().processes() == 1;
  for (int a = 0; a < 3; ++a) {
    own_lo[a] = owned.lo[a] - offset[a];
    own_n[a] = owned.n[a];
  }
  auto inside = [&](int b, int gi) { return gi >= owned.lo[b] && gi < owned.lo[b] + owned.n[b]; };
  own_cell.assign(cells.size(), 0);
  for_each_index(cells, [&](int i, int j, int k, std::size_t c) {
    const int gi[3] = {i + offset[0], j + offset[1], k + offset[2]};
    own_cell[c] = inside(0, gi[0]) && inside(1, gi[1]) && inside(2, gi[2]);
  });
  for (int a = 0; a < dims; ++a) {
    face_of_cell_[a].resize(cells.size());
    face_above_cell_[a].resize(cells.size());
    for_each_index(cells, [&](int i, int j, int k, std::size_t c) {
      face_of_cell_[a][c] = layout[a].index(i, j, k);
      face_above_cell_[a][c] = face_of_cell_[a][c] + layout[a].stride(a);
    });
    own_face[a].assign(layout[a].size(), 0);
    for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
      const int gi[3] = {i + offset[0], j + offset[1], k + offset[2]};
      bool own = true;
      for (int b = 0; b < 3; ++b) {
        // Along a: the face below a cell of the block, or the box's high face after it.
        const bool top = b == a && gi[b] == whole.n[b] && owned.lo[b] + owned.n[b] == whole.n[b];
        own = own && (inside(b, gi[b]) || top);
      }
      own_face[a][f] = own;
    });
  }
}

void MacGrid::fill_cells(double *v, int ncomp) const
{
  if (halo) halo->fill(v, ncomp);
}

void MacGrid::fill_faces(int a, double *v) const
{
  if (!halo || alone_) return;    // no neighbour: no halo to fill
  // Face i along a is the low face of cell i: the faces of the cells of the local box are
  // refilled as a cell field (the owner of a face is the owner of that cell).
  halo->fill_mapped(v, face_of_cell_[a].data());
  // The last layer along a: the outermost face of a halo (never read), or the box's high face,
  // whose entries beside a tangential neighbour are that neighbour's: refilled as the high face
  // of the cells below it (their owners hold it, and the first pass made every other entry right).
  // (Every process takes the same branch: the fills are collective.)
  bool tangential = false;
  for (int b = 0; b < dims; ++b)
    if (b != a) tangential = tangential || halo->layout().procs()[b] > 1;
  if (!tangential) return;
  // (Every halo cell's high face gets its owner's value: below the last layer that is the value
  // the first pass gave it, the low face of the cell above.)
  halo->fill_mapped(v, face_above_cell_[a].data());
}

double MacGrid::sum(double v) const { return halo ? halo->sum(v) : v; }

void MacGrid::sum(double *v, int n) const
{
  if (halo) halo->sum(v, n);
}

double MacGrid::max(double v) const
{
  if (!halo) return v;
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, halo->comm());
  return r;
}

double MacGrid::min(double v) const
{
  if (!halo) return v;
  double r = v;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MIN, halo->comm());
  return r;
}

}    // namespace flow
}    // namespace cfddem
