// Void-fraction mappings, clipping and smoothing (see cfddem/void_fraction.h).
#include "cfddem/void_fraction.h"
#include "models/smoothing.h"

#include "cfddem/errors.h"

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <functional>

namespace cfddem {

namespace {

std::size_t cell_of_point(const Grid &g, double x, double y, double z)
{
  return g.index(g.cell_of(0, x), g.cell_of(1, y), g.cell_of(2, z));
}

class CentreMapping : public VoidFractionModel {
 public:
  std::string name() const override { return "centre"; }
  void map(const Grid &g, int n, const double *x, const double *, ParticleCellWeights &w) const override
  {
    w.offset.resize(static_cast<std::size_t>(n) + 1);
    w.cell.resize(n);
    w.weight.assign(n, 1.0);
    w.offset[0] = 0;
    for (int p = 0; p < n; ++p) {
      w.cell[p] = cell_of_point(g, x[3 * p], x[3 * p + 1], x[3 * p + 2]);
      w.offset[p + 1] = p + 1;
    }
  }
};

constexpr int kPieces = 28;

// Sample points of the 28 equal-volume pieces of a unit sphere (see the header).
std::array<std::array<double, 3>, kPieces> make_divided_samples()
{
  const double phi = 0.5 * (1.0 + std::sqrt(5.0)), iphi = 1.0 / phi;
  std::vector<std::array<double, 3>> dirs;
  for (int a : {-1, 1})
    for (int b : {-1, 1})
      for (int c : {-1, 1}) dirs.push_back({double(a), double(b), double(c)});
  for (int a : {-1, 1})
    for (int b : {-1, 1}) {
      dirs.push_back({0.0, a * iphi, b * phi});
      dirs.push_back({a * iphi, b * phi, 0.0});
      dirs.push_back({b * phi, 0.0, a * iphi});
    }
  dirs.insert(dirs.begin(), dirs.begin(), dirs.begin() + 8);    // inner ball: cube directions
  // Fixed rotation (axis (1,1,2), 0.585 rad): every sample then has |coordinate| >= 0.088 r.
  const double axis_norm = std::sqrt(6.0), ang = 0.585;
  const double k[3] = {1.0 / axis_norm, 1.0 / axis_norm, 2.0 / axis_norm};
  const double c = std::cos(ang), s = std::sin(ang);
  std::array<std::array<double, 3>, kPieces> out{};
  for (int i = 0; i < kPieces; ++i) {
    const auto &d = dirs[i];
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // median-volume radius of the piece's shell: inner ball [0, 8/28], outer shell [8/28, 1]
    const double r = std::cbrt(i < 8 ? 4.0 / kPieces : 18.0 / kPieces) / len;
    const double v[3] = {d[0] * r, d[1] * r, d[2] * r};
    const double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    const double kxv[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]};
    for (int a = 0; a < 3; ++a) out[i][a] = v[a] * c + kxv[a] * s + k[a] * kv * (1.0 - c);    // Rodrigues
  }
  return out;
}

class DividedMapping : public VoidFractionModel {
 public:
  DividedMapping() : samples_(divided_sample_points()) {}
  std::string name() const override { return "divided"; }
  void map(const Grid &g, int n, const double *x, const double *radius, ParticleCellWeights &w) const override
  {
    w.clear();
    w.offset.reserve(static_cast<std::size_t>(n) + 1);
    // Grid::cell_of with the spacing and its reciprocal computed once (cell_along_fast: the
    // same cells, a division only next to a cell face).
    const double h[3] = {g.h(0), g.h(1), g.h(2)};
    const double inv_h[3] = {1.0 / h[0], 1.0 / h[1], 1.0 / h[2]};
    auto cell_of = [&](int a, double v) { return Grid::cell_along_fast(v, g.lo[a], h[a], inv_h[a], g.n[a]); };
    std::array<std::size_t, kPieces> cells;
    std::array<int, kPieces> count;
    for (int p = 0; p < n; ++p) {
      const double r = radius[p], *xp = x + 3 * p;
      // The samples lie inside the sphere, so along an axis whose [x - r, x + r] falls in one
      // cell every sample has that cell index (cell_of is monotone, and so is rounding): a
      // sphere inside one cell is one entry of weight 28/28 = 1 without sampling, and only the
      // axes it crosses are sampled. Same entries and weights as sampling everything.
      int lo[3], hi[3];
      bool inside = true, two_wide = true;
      for (int a = 0; a < 3; ++a) {
        lo[a] = cell_of(a, xp[a] - r);
        hi[a] = cell_of(a, xp[a] + r);
        inside = inside && lo[a] == hi[a];
        two_wide = two_wide && hi[a] - lo[a] <= 1;
      }
      if (inside) {
        w.cell.push_back(g.index(lo[0], lo[1], lo[2]));
        w.weight.push_back(1.0);
        w.offset.push_back(w.cell.size());
        continue;
      }
      // At most two cells along each axis (the sphere is no wider than a cell): a sample's
      // cell is lo or hi per axis, hi exactly when its quotient t = (x - lo)/h is >= hi. The
      // test is taken on the product form for all samples without branches, as one bit per
      // sample (bit i of upper[a]); unless one of them lies within 1e-13 (hi + 1) of the face
      // (see Grid::cell_along_fast) those are cell_of's cells. The pieces in each of the 2 x 2
      // x 2 cells are counted from the bits; read in ascending (k, j, i) they give the entries
      // in ascending cell order. Next to a face: the general path below.
      static_assert(kPieces <= 32, "one bit per piece");
      constexpr std::uint32_t all = kPieces == 32 ? ~0u : (1u << kPieces) - 1;
      std::uint32_t upper[3] = {0, 0, 0};
      bool near_face = !two_wide;
      for (int a = 0; a < 3 && !near_face; ++a) {
        if (lo[a] == hi[a]) continue;
        const double face = hi[a], margin = 1e-13 * (face + 1);
        std::uint32_t bits = 0, near = 0;
        for (int i = 0; i < kPieces; ++i) {
          const double t = (xp[a] + r * samples_[i][a] - g.lo[a]) * inv_h[a];
          bits |= static_cast<std::uint32_t>(t >= face) << i;
          near |= static_cast<std::uint32_t>(std::abs(t - face) <= margin);
        }
        upper[a] = bits;
        near_face = near != 0;
      }
      if (!near_face) {
        for (int corner = 0; corner < 8; ++corner) {
          std::uint32_t in = all;
          for (int a = 0; a < 3; ++a) {
            const bool up = (corner >> a) & 1;
            if (lo[a] == hi[a])
              in = up ? 0 : in;
            else
              in &= up ? upper[a] : ~upper[a];
          }
          const int pieces = std::bitset<32>(in).count();
          if (pieces == 0) continue;
          w.cell.push_back(g.index(lo[0] + (corner & 1), lo[1] + ((corner >> 1) & 1), lo[2] + ((corner >> 2) & 1)));
          w.weight.push_back(double(pieces) / kPieces);
        }
        w.offset.push_back(w.cell.size());
        continue;
      }
      // Distinct cells with their piece counts (a few when the particle is smaller than a cell).
      int distinct = 0;
      for (int i = 0; i < kPieces; ++i) {
        int c[3];
        for (int a = 0; a < 3; ++a) c[a] = lo[a] == hi[a] ? lo[a] : cell_of(a, xp[a] + r * samples_[i][a]);
        const std::size_t cell = g.index(c[0], c[1], c[2]);
        int k = 0;
        while (k < distinct && cells[k] != cell) ++k;
        if (k == distinct) {
          cells[distinct] = cell;
          count[distinct++] = 0;
        }
        ++count[k];
      }
      // One entry per distinct cell in ascending order, weight = (pieces in it)/28.
      for (int k = 1; k < distinct; ++k)
        for (int j = k; j > 0 && cells[j - 1] > cells[j]; --j) {
          std::swap(cells[j - 1], cells[j]);
          std::swap(count[j - 1], count[j]);
        }
      for (int k = 0; k < distinct; ++k) {
        w.cell.push_back(cells[k]);
        w.weight.push_back(double(count[k]) / kPieces);
      }
      w.offset.push_back(w.cell.size());
    }
  }

 private:
  std::array<std::array<double, 3>, kPieces> samples_;
};

struct Entry {
  ModelInfo info;
  std::function<std::unique_ptr<VoidFractionModel>()> make;
};

// The registry: name, declaration (cfddem/model_info.h) and factory of each mapping.
const std::vector<Entry> &registry()
{
  static const std::vector<Entry> entries = {
      {{"centre", "the whole particle volume goes to the cell holding its centre", {}, 0},
       [] { return std::make_unique<CentreMapping>(); }},
      {{"divided",
        "each sphere cut into 28 pieces of equal volume, each to the cell holding its sample point "
        "(CFDEM's divided)",
        {},
        0},
       [] { return std::make_unique<DividedMapping>(); }},
  };
  return entries;
}

// Explicit step: tau_step * sum_a 2/h_a^2 = 1/2 (half the stability limit: each new value is a
// convex combination of old ones with centre weight >= 1/2, so the field stays within its
// bounds and non-negative).
double stable_step(const Grid &g)
{
  double s = 0;
  for (int a = 0; a < (g.is2d() ? 2 : 3); ++a) s += 2.0 / (g.h(a) * g.h(a));
  return 0.5 / s;
}

}    // namespace

const std::array<std::array<double, 3>, 28> &divided_sample_points()
{
  static const std::array<std::array<double, 3>, 28> points = make_divided_samples();
  return points;
}

std::vector<std::string> void_fraction_names() { return model_names(void_fraction_models()); }

const std::vector<ModelInfo> &void_fraction_models()
{
  static const std::vector<ModelInfo> models = infos_of(registry());
  return models;
}

std::string VoidFractionModel::description() const { return model_description(void_fraction_models(), name()); }

std::unique_ptr<VoidFractionModel> make_void_fraction(const std::string &name)
{
  for (const auto &e : registry())
    if (name == e.info.name) return e.make();
  throw ConfigError("unknown void fraction model '" + name + "' (use " + join_names(void_fraction_names()) + ")");
}

void solid_fraction(const Grid &g, const ParticleCellWeights &w, const double *radius, std::vector<double> &solid)
{
  solid.assign(g.cells(), 0.0);
  const double inv_cell = 1.0 / g.cell_volume();
  const int n = w.particles();
  for (int p = 0; p < n; ++p) {
    const double v = sphere_volume(radius[p]) * inv_cell;
    for (std::size_t e = w.offset[p]; e < w.offset[p + 1]; ++e) solid[w.cell[e]] += w.weight[e] * v;
  }
}

VoidFractionResult void_fraction_from_solid(const Grid &g, const std::vector<double> &solid, double alpha_min,
                                            std::vector<double> &alpha)
{
  CFDDEM_CHECK(alpha_min > 0 && alpha_min < 1, ConfigError,
               "void fraction: alpha_min must be in (0, 1), got " << alpha_min);
  CFDDEM_CHECK(solid.size() == g.cells(), SolverError,
               "void fraction: solid field has " << solid.size() << " cells, grid has " << g.cells());
  VoidFractionResult res;
  alpha.resize(solid.size());
  double total = 0;
  for (std::size_t c = 0; c < solid.size(); ++c) {
    total += solid[c];
    const double a = 1.0 - solid[c];
    if (a < alpha_min) {
      alpha[c] = alpha_min;
      ++res.clipped;
    } else {
      alpha[c] = std::min(a, 1.0);
    }
  }
  res.solid_volume = total * g.cell_volume();
  return res;
}

int smooth_field_sweeps(const Grid &g, double length)
{
  CFDDEM_CHECK(length >= 0 && std::isfinite(length), ConfigError,
               "smooth: length must be >= 0 (m), got " << length);
  if (length == 0) return 0;
  return static_cast<int>(std::ceil(0.25 * length * length / stable_step(g)));
}

void smooth_field(const Grid &g, double length, std::vector<double> &field)
{
  smooth_field(g, length, field, std::function<void(std::vector<double> &)>());
}

void smooth_field(const Grid &g, double length, std::vector<double> &field,
                  const std::function<void(std::vector<double> &)> &after_sweep)
{
  const int sweeps = smooth_field_sweeps(g, length);
  if (sweeps == 0) return;
  CFDDEM_CHECK(field.size() == g.cells(), SolverError,
               "smooth: field has " << field.size() << " cells, grid has " << g.cells());
  const double dtau = 0.25 * length * length / sweeps;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int axes = g.is2d() ? 2 : 3;
  std::vector<double> old;
  for (int s = 0; s < sweeps; ++s) {
    old = field;
    // Flux form: each interior face moves the same amount out of one cell and into the other.
    for (int a = 0; a < axes; ++a) {
      const double coef = dtau / (g.h(a) * g.h(a));
      const std::size_t stride = a == 0 ? 1 : (a == 1 ? std::size_t(nx) : std::size_t(nx) * ny);
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) {
            const int idx[3] = {i, j, k};
            if (idx[a] + 1 >= g.n[a]) continue;    // no flux through the box face
            const std::size_t c = g.index(i, j, k);
            const double flux = coef * (old[c + stride] - old[c]);
            field[c] += flux;
            field[c + stride] -= flux;
          }
    }
    if (after_sweep) after_sweep(field);
  }
}

VoidFractionResult compute_void_fraction(const Grid &g, const VoidFractionModel &model, int n, const double *x,
                                         const double *radius, double smooth_length, double alpha_min,
                                         ParticleCellWeights &w, std::vector<double> &alpha)
{
  model.map(g, n, x, radius, w);
  std::vector<double> solid;
  solid_fraction(g, w, radius, solid);
  smooth_field(g, smooth_length, solid);
  return void_fraction_from_solid(g, solid, alpha_min, alpha);
}

}    // namespace cfddem
