// Geometry of the staggered (MAC) grid: the cell box, one face box per velocity component and
// the index maps between them. Every part of the fluid step reads it; none changes it.
//
// On a grid divided among processes (CouplerConfig::grid_division "distributed") g is the
// process's part, parallel::Halo::local_grid(): its owned block grown by the halo layers, on
// which the whole-grid kernels run unchanged (a side towards a neighbouring block is treated
// by them as a wall, which spoils at most the outermost halo layer of what they compute). The
// parts then refill the halo of every field they compute (fill_cells, fill_faces: the owners'
// values), use only the rows of the owned cells and faces, and sum over the processes (sum,
// max, min). A face belongs to the block of the cell above it along its axis (the box's high
// face to the block below it).
#ifndef CFDDEM_FLOW_MAC_GRID_H
#define CFDDEM_FLOW_MAC_GRID_H

#include "cfddem/grid.h"
#include "flow/flow_kernels.h"

#include <array>
#include <cstddef>
#include <vector>

namespace cfddem {
namespace parallel {
class Halo;
}
namespace flow {

struct MacGrid {
  MacGrid() = default;
  explicit MacGrid(const Grid &grid);
  // The part of a divided grid: grid is halo->local_grid() (halo kept by pointer).
  MacGrid(const Grid &grid, const parallel::Halo *halo);

  Grid g;
  int dims = 3;                 // 2 when nz == 1: no z velocity, no z derivatives
  std::array<double, 3> h{};    // cell size per axis (m)
  double vol = 0;               // cell volume (m^3)
  Box cells;                    // the cell box
  FaceLayout layout[3];         // the face box of each velocity component
  std::vector<std::size_t> face_column[3];    // per face of layout[a]: its cell with coordinate a = 0

  // ---- the grid divided among processes (nullptr / empty when replicated) ----
  const parallel::Halo *halo = nullptr;
  Grid whole;                    // the whole grid (g when replicated)
  std::array<int, 3> offset{};   // global index of cell 0 of g
  std::vector<char> own_cell, own_face[3];    // 1 on the cells and faces this process owns
  // The owned cells as an index range of g: from own_lo, own_n per axis (all of g when
  // replicated), for the kernels that compute only the owned cells and refill the halo.
  std::array<int, 3> own_lo{}, own_n{};
  bool divided() const { return halo != nullptr; }
  // Whether box face f of g is a face of the whole box (always when replicated).
  bool box_face(Face f) const;
  bool owns_cell(std::size_t c) const { return !halo || own_cell[c]; }
  bool owns_face(int a, std::size_t f) const { return !halo || own_face[a][f]; }
  // The halo entries of a cell field (ncomp per cell) or a face field of axis a get the
  // owners' values (no-ops when replicated). Collective.
  void fill_cells(double *v, int ncomp = 1) const;
  void fill_cells(std::vector<double> &v, int ncomp = 1) const { fill_cells(v.data(), ncomp); }
  void fill_faces(int a, double *v) const;
  void fill_faces(int a, std::vector<double> &v) const
  {
    if (!v.empty()) fill_faces(a, v.data());
  }
  void fill_faces(std::vector<double> (&v)[3]) const
  {
    for (int a = 0; a < dims; ++a) fill_faces(a, v[a]);
  }
  // Over the processes (the value itself when replicated). Collective.
  double sum(double v) const;
  void sum(double *v, int n) const;
  double max(double v) const;
  double min(double v) const;

 private:
  bool alone_ = false;    // a divided grid of one process
  // Per axis: the face below and the face above each cell (fill_faces).
  std::vector<std::size_t> face_of_cell_[3], face_above_cell_[3];

 public:

  // Index into the per-face-cell arrays of box face f (face_cell_index) of cell (i, j, k).
  int face_cells_index(Face f, int i, int j, int k) const
  {
    const int idx[3] = {i, j, k};
    return face_cell_index(g, f, idx);
  }
  double face_area(int axis) const { return vol / h[axis]; }
  // The cell of face f of layout[a] with the coordinate along a replaced by ia_cell.
  std::size_t face_to_cell(int a, std::size_t f, int ia_cell) const
  {
    return face_column[a][f] + static_cast<std::size_t>(ia_cell) * cell_stride(g, a);
  }
  // Face values along axis a of a cell field (component comp of ncomp per cell): the mean of
  // the two adjacent cells, the adjacent cell's value on boundary faces.
  void cells_to_faces(int a, const double *cell_values, int ncomp, int comp, std::vector<double> &faces) const;
  // u_a at the cell centres, the mean of each cell's two faces (3 per cell, 0 beyond dims).
  void cell_velocity(const std::vector<double> (&u)[3], std::vector<double> &uc) const;
};

inline MacGrid::MacGrid(const Grid &grid) : g(grid), whole(grid)
{
  dims = g.is2d() ? 2 : 3;
  for (int a = 0; a < 3; ++a) h[a] = g.h(a);
  vol = g.cell_volume();
  cells.n = g.n;
  own_n = g.n;
  for (int a = 0; a < 3; ++a) {
    layout[a] = face_layout(g, a);
    const std::size_t nf = a < dims ? layout[a].size() : 0;
    // Cell index of each face with its coordinate along a set to 0 (face_to_cell).
    face_column[a].resize(nf);
    const FaceLayout &L = layout[a];
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          if (L.index(i, j, k) >= nf) continue;
          int c[3] = {i, j, k};
          c[a] = 0;
          face_column[a][L.index(i, j, k)] = g.index(c[0], c[1], c[2]);
        }
  }
}

inline bool MacGrid::box_face(Face f) const
{
  if (!halo) return true;
  const int a = face_axis(f);
  return face_is_high(f) ? offset[a] + g.n[a] == whole.n[a] : offset[a] == 0;
}

inline void MacGrid::cells_to_faces(int a, const double *cell_values, int ncomp, int comp,
                                    std::vector<double> &faces) const
{
  const std::size_t cs = cell_stride(g, a);
  for_each_face(layout[a], [&](int i, int j, int k, std::size_t f) {
    const int idx[3] = {i, j, k};
    const int ia = idx[a];
    int c[3] = {i, j, k};
    c[a] = ia == g.n[a] ? ia - 1 : ia;
    const std::size_t cr = g.index(c[0], c[1], c[2]);
    if (ia == 0 || ia == g.n[a])
      faces[f] = cell_values[ncomp * cr + comp];
    else
      faces[f] = 0.5 * (cell_values[ncomp * (cr - cs) + comp] + cell_values[ncomp * cr + comp]);
  });
}

inline void MacGrid::cell_velocity(const std::vector<double> (&u)[3], std::vector<double> &uc) const
{
  uc.assign(3 * g.cells(), 0.0);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        for (int a = 0; a < dims; ++a) {
          const std::size_t f0 = layout[a].index(i, j, k);
          uc[3 * c + a] = 0.5 * (u[a][f0] + u[a][f0 + layout[a].stride(a)]);
        }
      }
}

}    // namespace flow
}    // namespace cfddem

#endif
