#include "parallel/halo.h"

#include "cfddem/errors.h"

namespace cfddem {
namespace parallel {

Halo::Halo(const BlockLayout &layout, MPI_Comm comm, int width) : layout_(layout), comm_(comm)
{
  int size = 0;
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size);
  CFDDEM_CHECK(size == layout.processes(), ConfigError,
               "distributed grid: the communicator has " << size << " processes, the block layout "
                                                         << layout.processes());
  owned_ = layout.block(rank_);
  local_ = owned_;
  const int dims = layout.grid().is2d() ? 2 : 3;
  const std::array<int, 3> &me = layout.location(rank_);
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      std::array<int, 3> at = me;
      at[a] += side == 0 ? -1 : 1;
      const int r = a < dims ? layout.rank_at(at[0], at[1], at[2]) : -1;
      neighbour_[a][side] = r < 0 ? MPI_PROC_NULL : r;
      width_[a][side] = r < 0 ? 0 : width;
    }
  for (int a = 0; a < 3; ++a) {
    local_.lo[a] -= width_[a][0];
    local_.n[a] += width_[a][0] + width_[a][1];
  }
}

Grid Halo::local_grid() const
{
  const Grid &g = layout_.grid();
  Grid l = g;
  for (int a = 0; a < 3; ++a) {
    const int end = local_.lo[a] + local_.n[a];
    l.n[a] = local_.n[a];
    l.lo[a] = local_.lo[a] == 0 ? g.lo[a] : g.lo[a] + local_.lo[a] * g.h(a);
    l.hi[a] = end == g.n[a] ? g.hi[a] : g.lo[a] + end * g.h(a);
  }
  return l;
}

Halo::Region Halo::region(int a, int side, bool owned_layers) const
{
  Region r;
  for (int b = 0; b < 3; ++b) {
    if (b < a) {
      r.lo[b] = 0;
      r.hi[b] = local_.n[b];
    } else {
      r.lo[b] = width_[b][0];
      r.hi[b] = width_[b][0] + owned_.n[b];
    }
  }
  // The layers exchanged are as wide as the halo on that side (the neighbour's is the same).
  const int lo = width_[a][0], n = owned_.n[a], w = width_[a][side];
  if (owned_layers) {
    r.lo[a] = side == 0 ? lo : lo + n - w;
    r.hi[a] = side == 0 ? lo + w : lo + n;
  } else {
    r.lo[a] = side == 0 ? 0 : lo + n;
    r.hi[a] = side == 0 ? lo : lo + n + w;
  }
  return r;
}

void Halo::pack(const Region &r, const double *v, int ncomp, std::vector<double> &buf, const std::size_t *map) const
{
  buf.clear();
  for (int k = r.lo[2]; k < r.hi[2]; ++k)
    for (int j = r.lo[1]; j < r.hi[1]; ++j)
      for (int i = r.lo[0]; i < r.hi[0]; ++i) {
        if (map) {
          buf.push_back(v[map[local_.index(i, j, k)]]);
          continue;
        }
        const double *c = v + ncomp * local_.index(i, j, k);
        buf.insert(buf.end(), c, c + ncomp);
      }
}

void Halo::unpack(const Region &r, double *v, int ncomp, const std::vector<double> &buf, bool add,
                  const std::size_t *map) const
{
  std::size_t at = 0;
  for (int k = r.lo[2]; k < r.hi[2]; ++k)
    for (int j = r.lo[1]; j < r.hi[1]; ++j)
      for (int i = r.lo[0]; i < r.hi[0]; ++i) {
        if (map) {
          double &c = v[map[local_.index(i, j, k)]];
          c = add ? c + buf[at++] : buf[at++];
          continue;
        }
        double *c = v + ncomp * local_.index(i, j, k);
        for (int q = 0; q < ncomp; ++q, ++at) c[q] = add ? c[q] + buf[at] : buf[at];
      }
}

void Halo::zero(const Region &r, double *v, int ncomp) const
{
  for (int k = r.lo[2]; k < r.hi[2]; ++k)
    for (int j = r.lo[1]; j < r.hi[1]; ++j)
      for (int i = r.lo[0]; i < r.hi[0]; ++i) {
        double *c = v + ncomp * local_.index(i, j, k);
        for (int q = 0; q < ncomp; ++q) c[q] = 0;
      }
}

namespace {

std::size_t region_size(const std::array<int, 3> &lo, const std::array<int, 3> &hi)
{
  return static_cast<std::size_t>(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
}

}    // namespace

void Halo::fill(double *v, int ncomp) const { fill_impl(v, ncomp, nullptr); }

void Halo::fill_mapped(double *v, const std::size_t *map) const { fill_impl(v, 1, map); }

void Halo::fill_impl(double *v, int ncomp, const std::size_t *map) const
{
  for (int a = 0; a < 3; ++a) {
    if (width_[a][0] + width_[a][1] == 0) continue;
    for (int side = 0; side < 2; ++side) {
      // Own layers of this side to the neighbour there; the opposite neighbour's into the halo
      // of the other side.
      const int to = neighbour_[a][side], from = neighbour_[a][1 - side];
      const Region out = region(a, side, true), in = region(a, 1 - side, false);
      pack(out, v, ncomp, send_[side], map);
      recv_[side].resize(ncomp * region_size(in.lo, in.hi));
      MPI_Sendrecv(send_[side].data(), static_cast<int>(send_[side].size()), MPI_DOUBLE, to, 10 + side,
                   recv_[side].data(), static_cast<int>(recv_[side].size()), MPI_DOUBLE, from, 10 + side, comm_,
                   MPI_STATUS_IGNORE);
      if (from != MPI_PROC_NULL) unpack(in, v, ncomp, recv_[side], false, map);
    }
  }
}

void Halo::sum_to_owners(double *v, int ncomp) const
{
  for (int a = 2; a >= 0; --a) {
    if (width_[a][0] + width_[a][1] == 0) continue;
    for (int side = 0; side < 2; ++side) {
      // The halo layers of this side belong to the neighbour there, whose own layers of the
      // other side they mirror.
      const int to = neighbour_[a][side], from = neighbour_[a][1 - side];
      const Region out = region(a, side, false), in = region(a, 1 - side, true);
      pack(out, v, ncomp, send_[side]);
      recv_[side].resize(ncomp * region_size(in.lo, in.hi));
      MPI_Sendrecv(send_[side].data(), static_cast<int>(send_[side].size()), MPI_DOUBLE, to, 20 + side,
                   recv_[side].data(), static_cast<int>(recv_[side].size()), MPI_DOUBLE, from, 20 + side, comm_,
                   MPI_STATUS_IGNORE);
      if (to != MPI_PROC_NULL) zero(out, v, ncomp);
      if (from != MPI_PROC_NULL) unpack(in, v, ncomp, recv_[side], true);
    }
  }
}

void Halo::to_local(const double *owned, double *local, int ncomp) const
{
  flow::for_each_index(owned_, [&](int i, int j, int k, std::size_t c) {
    double *d = local + ncomp * local_.index(i + width_[0][0], j + width_[1][0], k + width_[2][0]);
    for (int q = 0; q < ncomp; ++q) d[q] = owned[ncomp * c + q];
  });
}

void Halo::to_owned(const double *local, double *owned, int ncomp) const
{
  flow::for_each_index(owned_, [&](int i, int j, int k, std::size_t c) {
    const double *s = local + ncomp * local_.index(i + width_[0][0], j + width_[1][0], k + width_[2][0]);
    for (int q = 0; q < ncomp; ++q) owned[ncomp * c + q] = s[q];
  });
}

double Halo::sum(double v) const
{
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return v;
}

void Halo::sum(double *v, int n) const { MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, comm_); }

}    // namespace parallel
}    // namespace cfddem
