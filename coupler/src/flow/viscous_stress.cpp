// Viscous stress stencils of the MAC grid (viscous_stress.h).
#include "flow/viscous_stress.h"

namespace cfddem {
namespace flow {

namespace {

Face lo_face(int axis) { return static_cast<Face>(2 * axis); }
Face hi_face(int axis) { return static_cast<Face>(2 * axis + 1); }

}    // namespace

ViscousStencil::ViscousStencil(const Grid &g, const std::vector<char> (*tangential_noslip)[kNumFaces])
    : g_(g), dims_(g.is2d() ? 2 : 3), noslip_(tangential_noslip)
{
  for (int a = 0; a < 3; ++a) {
    h_[a] = g.h(a);
    layout_[a] = face_layout(g, a);
  }
}

void ViscousStencil::add_laplacian(int a, const double *mu, const std::vector<double> &muf_a,
                                   const std::vector<char> &fixed_a, std::vector<double> &diag,
                                   std::vector<double> (&coef)[3]) const
{
  const FaceLayout &L = layout_[a];
  const int na = g_.n[a];
  for_each_face(L, [&](int i, int j, int k, std::size_t f) {
    const int idx[3] = {i, j, k};
    const double s = face_volume_fraction(idx[a], na);
    for (int b = 0; b < 3; ++b) {
      const double hb2 = h_[b] * h_[b];
      if (b == a) {
        // Normal direction: viscosity of the cell between the two faces; an open boundary
        // face has no outer neighbour (zero normal gradient).
        if (idx[a] < na) {
          const double cc = mu[g_.index(i, j, k)] / hb2;
          coef[b][f] += cc;
          diag[f] += cc;
          diag[f + L.stride(b)] += cc;
        }
        continue;
      }
      // Tangential direction: the edge viscosity, the mean of the two faces' (of the cells
      // touching the edge).
      if (idx[b] + 1 < g_.n[b]) {
        const std::size_t fn = f + L.stride(b);
        const double cc = s * 0.5 * (muf_a[f] + muf_a[fn]) / hb2;
        coef[b][f] += cc;
        diag[f] += cc;
        diag[fn] += cc;
      }
      // Box faces normal to b: no-slip holds u_a = 0 at the wall (ghost -u), slip none.
      if (fixed_a[f]) continue;
      if (idx[b] == 0 && tangential_sign(lo_face(b), a, idx) < 0) diag[f] += s * 2 * muf_a[f] / hb2;
      if (idx[b] == g_.n[b] - 1 && tangential_sign(hi_face(b), a, idx) < 0) diag[f] += s * 2 * muf_a[f] / hb2;
    }
  });
}

void ViscousStencil::add_transposed(int a, const double *mu, const std::vector<double> &muf_a,
                                    const std::vector<double> (&u)[3], const std::vector<char> &fixed_a,
                                    std::vector<double> &src) const
{
  const FaceLayout &L = layout_[a];
  const int na = g_.n[a];
  const std::size_t st = L.stride(a);
  const std::vector<double> &ua = u[a];
  // Strides of the cells and of each layout, for the interior faces: faces whose stencil
  // touches no box face take the same sums in the same order without the boundary cases.
  const std::size_t cst = g_.index(a == 0, a == 1, a == 2);
  for_each_face(L, [&](int i, int j, int k, std::size_t f) {
    if (fixed_a[f]) return;
    const int idx[3] = {i, j, k};
    bool interior = idx[a] > 0 && idx[a] < na;
    for (int b = 0; b < dims_ && interior; ++b)
      if (b != a) interior = idx[b] > 0 && idx[b] + 2 <= g_.n[b];
    if (interior) {
      const std::size_t c = g_.index(i, j, k);
      const double upper = mu[c] * (ua[f + st] - ua[f]) / h_[a];
      const double lower = mu[c - cst] * (ua[f] - ua[f - st]) / h_[a];
      double sum = (upper - lower) / (1.0 * h_[a]);
      for (int b = 0; b < dims_; ++b) {
        if (b == a) continue;
        const std::size_t sb = L.stride(b);
        const FaceLayout &Lb = layout_[b];
        const std::vector<double> &ub = u[b];
        // u_b faces at the edges e = idx[b] + 1 (hi) and idx[b] (lo), either side along a.
        const std::size_t bhi = Lb.index(i + (b == 0), j + (b == 1), k + (b == 2)), blo = Lb.index(i, j, k);
        const std::size_t sba = Lb.stride(a);
        const double mu_hi = 0.5 * (muf_a[f] + muf_a[f + sb]);
        const double mu_lo = 0.5 * (muf_a[f - sb] + muf_a[f]);
        const double hi = mu_hi * ((ub[bhi] - ub[bhi - sba]) / h_[a]);
        const double lo = mu_lo * ((ub[blo] - ub[blo - sba]) / h_[a]);
        sum += (hi - lo) / h_[b];
      }
      src[f] += sum;
      return;
    }
    // Normal direction: d/dx_a (mu du_a/dx_a), the fluxes at the cell centres on either side
    // (none beyond an open box face), over the face's control volume s h_a.
    int c[3] = {i, j, k};
    auto normal_stress = [&](int ic) {
      c[a] = ic;
      const std::size_t f0 = L.index(c[0], c[1], c[2]);
      return mu[g_.index(c[0], c[1], c[2])] * (ua[f0 + st] - ua[f0]) / h_[a];
    };
    const double upper = idx[a] < na ? normal_stress(idx[a]) : 0.0;
    const double lower = idx[a] > 0 ? normal_stress(idx[a] - 1) : 0.0;
    double sum = (upper - lower) / (face_volume_fraction(idx[a], na) * h_[a]);
    for (int b = 0; b < dims_; ++b) {
      if (b == a) continue;
      const int nb = g_.n[b];
      // mu du_b/dx_a on the edge at coordinate e along b (between the u_a faces e-1 and e; on
      // a box face, the edge viscosity of add_laplacian's wall term, the adjacent face's).
      auto shear_stress = [&](int e) {
        int ec[3] = {i, j, k};
        auto face_mu = [&](int eb) {
          ec[b] = eb;
          return muf_a[L.index(ec[0], ec[1], ec[2])];
        };
        const double mu_e = e == 0 ? face_mu(0) : e == nb ? face_mu(nb - 1) : 0.5 * (face_mu(e - 1) + face_mu(e));
        ec[b] = e;
        return mu_e * edge_derivative(u[b], b, a, ec);
      };
      sum += (shear_stress(idx[b] + 1) - shear_stress(idx[b])) / h_[b];
    }
    src[f] += sum;
  });
}

void ViscousStencil::apply(int a, const std::vector<double> &diag, const std::vector<double> (&coef)[3],
                           const std::vector<char> &fixed_a, const std::vector<double> &x, std::vector<double> &y) const
{
  y.resize(layout_[a].size());
  apply(a, diag, coef, fixed_a, x.data(), y.data());
}

void ViscousStencil::apply(int a, const std::vector<double> &diag, const std::vector<double> (&coef)[3],
                           const std::vector<char> &fixed_a, const double *xx, double *yy) const
{
  const FaceLayout &L = layout_[a];
  const std::size_t nf = L.size();
  const double *d = diag.data();
  for (std::size_t f = 0; f < nf; ++f) yy[f] = d[f] * xx[f];
  // The symmetric couplings c_b[f] between faces f and f + stride_b, as two gathers per axis
  // (the upper and the lower neighbour), so that each loop vectorises.
  for (int b = 0; b < 3; ++b) {
    const std::size_t st = L.stride(b);
    if (st >= nf) continue;    // one layer along b: no couplings
    const double *cb = coef[b].data();
    for (std::size_t f = 0; f < nf - st; ++f) yy[f] -= cb[f] * xx[f + st];
    for (std::size_t f = st; f < nf; ++f) yy[f] -= cb[f - st] * xx[f - st];
  }
  const char *fx = fixed_a.data();
  for (std::size_t f = 0; f < nf; ++f) yy[f] = fx[f] ? 0.0 : yy[f];
}

void ViscousStencil::stress_divergence(const double *mu, const std::vector<double> (&muf)[3],
                                       const std::vector<char> (&fixed)[3], const std::vector<double> (&u)[3],
                                       std::vector<double> (&out)[3]) const
{
  std::vector<double> diag, coef[3], lu;
  for (int a = 0; a < dims_; ++a) {
    const FaceLayout &L = layout_[a];
    const std::size_t nf = L.size();
    diag.assign(nf, 0.0);
    for (auto &c : coef) c.assign(nf, 0.0);
    add_laplacian(a, mu, muf[a], fixed[a], diag, coef);
    apply(a, diag, coef, fixed[a], u[a], lu);
    out[a].assign(nf, 0.0);
    for_each_face(L, [&](int i, int j, int k, std::size_t f) {
      const int idx[3] = {i, j, k};
      out[a][f] = -lu[f] / face_volume_fraction(idx[a], g_.n[a]);
    });
    add_transposed(a, mu, muf[a], u, fixed[a], out[a]);
  }
  for (int a = dims_; a < 3; ++a) out[a].clear();
}

}    // namespace flow
}    // namespace cfddem
