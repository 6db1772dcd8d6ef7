#include "solver/distributed_fft_poisson.h"

#include "solver/pressure_kernels.h"
#include "solver/r2r_kinds.h"

#include "cfddem/errors.h"

#include <algorithm>

namespace cfddem {

namespace {

void init_fftw_mpi()
{
  static bool done = false;
  if (!done) fftw_mpi_init();
  done = true;
}

}    // namespace

DistributedFftPoisson::DistributedFftPoisson(const parallel::BlockLayout &layout, const std::array<PressureBC, 6> &bc,
                                             MPI_Comm comm, unsigned planner_flags)
    : comm_(comm)
{
  init_fftw_mpi();
  const Grid &g = layout.grid();
  dims_ = g.is2d() ? 2 : 3;
  slab_axis_ = dims_ - 1;
  n_ = g.n;
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  CFDDEM_CHECK(size == layout.processes(), ConfigError,
               "pressure solver fft (distributed): the communicator has " << size << " processes, the block layout "
                                                                          << layout.processes());
  block_ = layout.block(rank);

  // FFTW's arrays are row-major: its first (distributed) dimension is our slowest axis.
  // The forward transform leaves its output transposed (FFTW's first two dimensions swapped,
  // distributed along the second), where the eigenvalues are applied, and the inverse starts
  // from there: two of the four global transposes of the plain layout are not made.
  ptrdiff_t shape[3], local_rows = 0, local_start = 0, t_rows = 0, t_start = 0;
  for (int d = 0; d < dims_; ++d) shape[d] = n_[dims_ - 1 - d];
  const ptrdiff_t alloc = fftw_mpi_local_size_transposed(dims_, shape, comm, &local_rows, &local_start, &t_rows, &t_start);
  slab_start_ = local_start;
  slab_rows_ = local_rows;
  // alloc: the real numbers this process's share needs in either layout (at least one, so that
  // a process without rows still has a buffer to plan with).
  slab_ = fftw_alloc_real(std::max<ptrdiff_t>(alloc, 1));
  fftw_r2r_kind fk[3], ik[3];
  for (int d = 0; d < dims_; ++d) {
    const int a = dims_ - 1 - d;
    r2r_kinds(bc[2 * a], bc[2 * a + 1], fk[d], ik[d]);
  }
  forward_ = fftw_mpi_plan_r2r(dims_, shape, slab_, slab_, comm, fk, planner_flags | FFTW_MPI_TRANSPOSED_OUT);
  inverse_ = fftw_mpi_plan_r2r(dims_, shape, slab_, slab_, comm, ik, planner_flags | FFTW_MPI_TRANSPOSED_IN);
  CFDDEM_CHECK(forward_ && inverse_, SolverError, "pressure solver fft (distributed): FFTW could not plan the transforms");

  // 1 / (eigenvalue sum times the 2n per axis the transform pair multiplies by), per slab entry.
  double norm = 1;
  std::vector<double> eig[3];
  for (int a = 0; a < dims_; ++a) {
    norm *= 2.0 * n_[a];
    eig[a].resize(n_[a]);
    for (int k = 0; k < n_[a]; ++k)
      eig[a][k] = solver_kernels::laplacian_eigenvalue(bc[2 * a], bc[2 * a + 1], k, n_[a], g.h(a));
  }
  // Transposed layout, row-major: FFTW's second dimension (x in 2D, y in 3D; this process's
  // t_rows of it from t_start), then its first (y in 2D, z in 3D), then x in 3D.
  const int outer = dims_ - 2, inner = dims_ - 1;    // our axes of FFTW's dimensions 1 and 0
  const std::size_t rest = dims_ == 3 ? static_cast<std::size_t>(n_[0]) : 1;
  inverse_eigenvalue_.resize(static_cast<std::size_t>(t_rows) * n_[inner] * rest);
  std::size_t e = 0;
  for (ptrdiff_t t = 0; t < t_rows; ++t)
    for (int m = 0; m < n_[inner]; ++m)
      for (std::size_t x = 0; x < rest; ++x, ++e) {
        double lambda = eig[outer][t_start + t] + eig[inner][m];
        if (dims_ == 3) lambda += eig[0][x];
        inverse_eigenvalue_[e] = lambda > 0 ? 1.0 / (lambda * norm) : 0.0;
      }

  // Who holds which slab rows, and the pieces of the blocks they get.
  long mine[2] = {slab_start_, slab_rows_};
  std::vector<long> slabs(2 * size);
  MPI_Allgather(mine, 2, MPI_LONG, slabs.data(), 2, MPI_LONG, comm);
  auto piece = [&](const flow::Box &b, long start, long rows) {
    Piece p;
    p.lo = b.lo;
    p.n = b.n;
    const long lo = std::max<long>(b.lo[slab_axis_], start);
    const long hi = std::min<long>(b.lo[slab_axis_] + b.n[slab_axis_], start + rows);
    p.lo[slab_axis_] = static_cast<int>(lo);
    p.n[slab_axis_] = static_cast<int>(std::max<long>(hi - lo, 0));
    return p;
  };
  send_.resize(size);
  recv_.resize(size);
  send_count_.resize(size);
  send_offset_.resize(size);
  recv_count_.resize(size);
  recv_offset_.resize(size);
  int so = 0, ro = 0;
  for (int r = 0; r < size; ++r) {
    send_[r] = piece(block_, slabs[2 * r], slabs[2 * r + 1]);
    recv_[r] = piece(layout.block(r), slab_start_, slab_rows_);
    send_count_[r] = static_cast<int>(send_[r].size());
    recv_count_[r] = static_cast<int>(recv_[r].size());
    send_offset_[r] = so;
    recv_offset_[r] = ro;
    so += send_count_[r];
    ro += recv_count_[r];
  }
  send_buf_.resize(so);
  recv_buf_.resize(ro);
}

DistributedFftPoisson::~DistributedFftPoisson()
{
  if (forward_) fftw_destroy_plan(forward_);
  if (inverse_) fftw_destroy_plan(inverse_);
  if (slab_) fftw_free(slab_);
}

void DistributedFftPoisson::to_slabs(const double *r)
{
  // Pack each piece of the block (x fastest), exchange, and place the received pieces.
  for (std::size_t d = 0; d < send_.size(); ++d) {
    const Piece &p = send_[d];
    double *out = send_buf_.data() + send_offset_[d];
    for (int k = 0; k < p.n[2]; ++k)
      for (int j = 0; j < p.n[1]; ++j)
        for (int i = 0; i < p.n[0]; ++i)
          *out++ = r[block_.index(p.lo[0] - block_.lo[0] + i, p.lo[1] - block_.lo[1] + j, p.lo[2] - block_.lo[2] + k)];
  }
  MPI_Alltoallv(send_buf_.data(), send_count_.data(), send_offset_.data(), MPI_DOUBLE, recv_buf_.data(),
                recv_count_.data(), recv_offset_.data(), MPI_DOUBLE, comm_);
  for (std::size_t s = 0; s < recv_.size(); ++s) {
    const Piece &p = recv_[s];
    const double *in = recv_buf_.data() + recv_offset_[s];
    for (int k = 0; k < p.n[2]; ++k)
      for (int j = 0; j < p.n[1]; ++j)
        for (int i = 0; i < p.n[0]; ++i) {
          int q[3] = {p.lo[0] + i, p.lo[1] + j, p.lo[2] + k};
          q[slab_axis_] -= static_cast<int>(slab_start_);
          slab_[q[0] + static_cast<std::size_t>(n_[0]) * (q[1] + static_cast<std::size_t>(n_[1]) * q[2])] = *in++;
        }
  }
}

void DistributedFftPoisson::from_slabs(double *z)
{
  for (std::size_t s = 0; s < recv_.size(); ++s) {
    const Piece &p = recv_[s];
    double *out = recv_buf_.data() + recv_offset_[s];
    for (int k = 0; k < p.n[2]; ++k)
      for (int j = 0; j < p.n[1]; ++j)
        for (int i = 0; i < p.n[0]; ++i) {
          int q[3] = {p.lo[0] + i, p.lo[1] + j, p.lo[2] + k};
          q[slab_axis_] -= static_cast<int>(slab_start_);
          *out++ = slab_[q[0] + static_cast<std::size_t>(n_[0]) * (q[1] + static_cast<std::size_t>(n_[1]) * q[2])];
        }
  }
  MPI_Alltoallv(recv_buf_.data(), recv_count_.data(), recv_offset_.data(), MPI_DOUBLE, send_buf_.data(),
                send_count_.data(), send_offset_.data(), MPI_DOUBLE, comm_);
  for (std::size_t d = 0; d < send_.size(); ++d) {
    const Piece &p = send_[d];
    const double *in = send_buf_.data() + send_offset_[d];
    for (int k = 0; k < p.n[2]; ++k)
      for (int j = 0; j < p.n[1]; ++j)
        for (int i = 0; i < p.n[0]; ++i)
          z[block_.index(p.lo[0] - block_.lo[0] + i, p.lo[1] - block_.lo[1] + j, p.lo[2] - block_.lo[2] + k)] = *in++;
  }
}

double DistributedFftPoisson::apply(const double *r, double *z, double factor)
{
  to_slabs(r);
  fftw_execute(forward_);
  for (std::size_t e = 0; e < inverse_eigenvalue_.size(); ++e) slab_[e] *= inverse_eigenvalue_[e];
  fftw_execute(inverse_);
  from_slabs(z);
  double rz = 0;
  const std::size_t n = block_.size();
  for (std::size_t c = 0; c < n; ++c) {
    z[c] *= factor;
    rz += r[c] * z[c];
  }
  MPI_Allreduce(MPI_IN_PLACE, &rz, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return rz;
}

}    // namespace cfddem
