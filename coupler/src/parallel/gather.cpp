#include "parallel/gather.h"

#include "cfddem/errors.h"

namespace cfddem {
namespace parallel {

namespace {

// The boxes of all processes (lo, n per axis), on every process.
std::vector<flow::Box> all_boxes(MPI_Comm comm, const flow::Box &mine)
{
  int size = 0;
  MPI_Comm_size(comm, &size);
  int mine6[6] = {mine.lo[0], mine.lo[1], mine.lo[2], mine.n[0], mine.n[1], mine.n[2]};
  std::vector<int> all(6 * size);
  MPI_Allgather(mine6, 6, MPI_INT, all.data(), 6, MPI_INT, comm);
  std::vector<flow::Box> boxes(size);
  for (int r = 0; r < size; ++r)
    for (int a = 0; a < 3; ++a) {
      boxes[r].lo[a] = all[6 * r + a];
      boxes[r].n[a] = all[6 * r + 3 + a];
    }
  return boxes;
}

// Calls fn(index in box b, index in whole) for every entry of b.
template <class Fn> void each_entry(const flow::Box &b, const flow::Box &whole, Fn fn)
{
  for (int a = 0; a < 3; ++a)
    CFDDEM_CHECK(b.lo[a] >= whole.lo[a] && b.lo[a] + b.n[a] <= whole.lo[a] + whole.n[a], ConfigError,
                 "distributed grid: a process's box lies outside the whole field along axis " << a);
  flow::for_each_index(b, [&](int i, int j, int k, std::size_t e) {
    fn(e, whole.index(b.lo[0] + i - whole.lo[0], b.lo[1] + j - whole.lo[1], b.lo[2] + k - whole.lo[2]));
  });
}

void counts(const std::vector<flow::Box> &boxes, int ncomp, std::vector<int> &count, std::vector<int> &offset)
{
  count.resize(boxes.size());
  offset.resize(boxes.size());
  long at = 0;
  for (std::size_t r = 0; r < boxes.size(); ++r) {
    const long n = static_cast<long>(boxes[r].size()) * ncomp;
    CFDDEM_CHECK(at + n < 2147483647L, ConfigError, "distributed grid: field too large to gather on one process");
    count[r] = static_cast<int>(n);
    offset[r] = static_cast<int>(at);
    at += n;
  }
}

}    // namespace

void gather_to_root(MPI_Comm comm, const flow::Box &mine, const double *values, int ncomp, const flow::Box &whole,
                    std::vector<double> &out, int root)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::vector<flow::Box> boxes = all_boxes(comm, mine);
  std::vector<int> count, offset;
  counts(boxes, ncomp, count, offset);
  std::vector<double> buf(rank == root ? static_cast<std::size_t>(offset.back() + count.back()) : 0);
  MPI_Gatherv(values, static_cast<int>(mine.size() * ncomp), MPI_DOUBLE, buf.data(), count.data(), offset.data(),
              MPI_DOUBLE, root, comm);
  out.clear();
  if (rank != root) return;
  out.assign(whole.size() * ncomp, 0.0);
  for (std::size_t r = 0; r < boxes.size(); ++r) {
    const double *in = buf.data() + offset[r];
    each_entry(boxes[r], whole, [&](std::size_t e, std::size_t w) {
      for (int q = 0; q < ncomp; ++q) out[ncomp * w + q] = in[ncomp * e + q];
    });
  }
}

void scatter_from_root(MPI_Comm comm, const flow::Box &mine, double *values, int ncomp, const flow::Box &whole,
                       const std::vector<double> &field, int root)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::vector<flow::Box> boxes = all_boxes(comm, mine);
  std::vector<int> count, offset;
  counts(boxes, ncomp, count, offset);
  std::vector<double> buf;
  if (rank == root) {
    CFDDEM_CHECK(field.size() == whole.size() * ncomp, ConfigError,
                 "distributed grid: the whole field has " << field.size() << " values, expected "
                                                          << whole.size() * ncomp);
    buf.resize(static_cast<std::size_t>(offset.back() + count.back()));
    for (std::size_t r = 0; r < boxes.size(); ++r) {
      double *o = buf.data() + offset[r];
      each_entry(boxes[r], whole, [&](std::size_t e, std::size_t w) {
        for (int q = 0; q < ncomp; ++q) o[ncomp * e + q] = field[ncomp * w + q];
      });
    }
  }
  MPI_Scatterv(buf.data(), count.data(), offset.data(), MPI_DOUBLE, values, static_cast<int>(mine.size() * ncomp),
               MPI_DOUBLE, root, comm);
}

}    // namespace parallel
}    // namespace cfddem
