// Drag laws and their name registry (see cfddem/drag.h for the equations and references).
#include "cfddem/drag.h"

#include "cfddem/errors.h"
#include "cfddem/fast_math.h"

#include <cfloat>
#include <cmath>
#include <functional>

namespace cfddem {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_input(const char *model, const DragInput &in)
{
  CFDDEM_CHECK(in.alpha > 0 && in.alpha <= 1, SolverError,
               "drag " << model << ": void fraction must be in (0, 1], got " << in.alpha);
  CFDDEM_CHECK(in.diameter > 0 && std::isfinite(in.diameter), SolverError,
               "drag " << model << ": particle diameter must be > 0 (m), got " << in.diameter);
  CFDDEM_CHECK(in.rho_f > 0 && std::isfinite(in.rho_f), SolverError,
               "drag " << model << ": fluid density must be > 0 (kg/m^3), got " << in.rho_f);
  CFDDEM_CHECK(in.slip >= 0 && std::isfinite(in.slip), SolverError,
               "drag " << model << ": slip speed must be finite and >= 0 (m/s), got " << in.slip);
}

// All inputs of beta_many inside check_input's ranges (comparisons only: NaN fails them).
bool inputs_valid(std::size_t n, const double *slip, const double *alpha, const double *diameter, double rho_f)
{
  bool ok = rho_f > 0 && rho_f <= DBL_MAX;
  for (std::size_t i = 0; i < n; ++i)
    ok &= (alpha[i] > 0) & (alpha[i] <= 1) & (diameter[i] > 0) & (diameter[i] <= DBL_MAX) & (slip[i] >= 0) &
          (slip[i] <= DBL_MAX);
  return ok;
}

struct ManyArgs {
  const double *slip, *alpha, *diameter;
  double *out;
  double K, exponent, factor, gmin, gmax;
};

// One loop without branches (selects only), so that the compiler can vectorise it.
template <bool kBK, bool kPowerLaw>
inline __attribute__((always_inline)) void many_kernel(std::size_t np, const ManyArgs &m, long &low_hits,
                                                       long &high_hits)
{
  long low = 0, high = 0;    // local sums: the references would be stored every iteration
  for (std::size_t i = 0; i < np; ++i) {
    const double d = m.diameter[i], a = m.alpha[i], solid = 1.0 - a;
    double mu_eff = m.K;
    if (kPowerLaw) {
      const double s = kBK ? solid / a : solid / (a * a);
      const double gamma = m.factor * s * m.slip[i] / d;
      const bool present = a < 1, below = gamma < m.gmin, above = gamma > m.gmax;
      low += present & below;
      high += present & !below & above;
      const double clamped = below ? m.gmin : (above ? m.gmax : gamma);
      mu_eff = m.K * fastmath::pow(clamped, m.exponent);
    }
    const double volume = kPi * d * d * d / 6.0;
    const double b = 150.0 * mu_eff * (kBK ? solid : solid * solid) * volume / (d * d * a);
    m.out[i] = a >= 1 ? 0.0 : b;
  }
  low_hits += low;
  high_hits += high;
}

// The four variants of the kernel, each compiled for AVX2 and the baseline (fast_math.h).
CFDDEM_VECTOR_CLONES void many_bk_powerlaw(std::size_t np, const ManyArgs &m, long &low, long &high)
{
  many_kernel<true, true>(np, m, low, high);
}
CFDDEM_VECTOR_CLONES void many_powerlaw(std::size_t np, const ManyArgs &m, long &low, long &high)
{
  many_kernel<false, true>(np, m, low, high);
}
CFDDEM_VECTOR_CLONES void many_bk_newtonian(std::size_t np, const ManyArgs &m, long &low, long &high)
{
  many_kernel<true, false>(np, m, low, high);
}
CFDDEM_VECTOR_CLONES void many_newtonian(std::size_t np, const ManyArgs &m, long &low, long &high)
{
  many_kernel<false, false>(np, m, low, high);
}

// Christopher-Middleman in the effective-viscosity form of drag.h:
// beta = 150 mu_eff (1-alpha)^m V_p / (d^2 alpha), m = 2 ("powerlaw") or 1 ("powerlaw/bk"),
// mu_eff = K gamma_eff^(n-1), gamma_eff = c(n) s(alpha) |w| / d clamped to the rheology bounds.
class ChristopherMiddleman : public DragModel {
 public:
  explicit ChristopherMiddleman(bool blake_kozeny) : bk_(blake_kozeny) {}
  std::string name() const override { return bk_ ? "powerlaw/bk" : "powerlaw"; }
  double beta(const DragInput &in, const Rheology &rh) const override
  {
    check_input(bk_ ? "powerlaw/bk" : "powerlaw", in);
    double out = 0;
    evaluate(1, &in.slip, &in.alpha, &in.diameter, rh, &out);
    return out;
  }

  void beta_many(std::size_t np, const double *slip, const double *alpha, const double *diameter, double rho_f,
                 const Rheology &rh, double *out) const override
  {
    if (!inputs_valid(np, slip, alpha, diameter, rho_f)) {
      DragModel::beta_many(np, slip, alpha, diameter, rho_f, rh, out);    // throws, naming the value
      return;
    }
    evaluate(np, slip, alpha, diameter, rh, out);
  }

 private:
  // beta of np checked inputs through the one kernel (many_kernel: 0 where alpha >= 1, the
  // clamped shear rate counted at the bounds), for one particle or many alike.
  void evaluate(std::size_t np, const double *slip, const double *alpha, const double *diameter, const Rheology &rh,
                double *out) const
  {
    const double n = rh.index();
    const ManyArgs args{slip, alpha, diameter, out, rh.consistency(), n - 1.0, n != 1.0 ? shear_factor(n) : 0.0,
                        rh.gamma_min(), rh.gamma_max()};
    long low = 0, high = 0;
    if (n == 1.0)
      bk_ ? many_bk_newtonian(np, args, low, high) : many_newtonian(np, args, low, high);
    else
      bk_ ? many_bk_powerlaw(np, args, low, high) : many_powerlaw(np, args, low, high);
    floor_hits += low;
    cap_hits += high;
  }
  double shear_factor(double n) const
  {
    if (n != factor_n_) {    // exp and two logs: once per index, not per particle
      factor_ = christopher_middleman_shear_factor(n);
      factor_n_ = n;
    }
    return factor_;
  }
  bool bk_;
  mutable double factor_n_ = 1.0, factor_ = 0.0;    // shear factor cached for index factor_n_ (!= 1)
};

class DiFelice : public DragModel {
 public:
  std::string name() const override { return "difelice"; }
  void check(const Rheology &rh) const override
  {
    CFDDEM_CHECK(rh.index() == 1.0, ConfigError,
                 "drag difelice needs a Newtonian fluid (rheology newtonian, or powerlaw with n = 1), got n = "
                     << rh.index());
  }
  double beta(const DragInput &in, const Rheology &rh) const override
  {
    check(rh);
    check_input("difelice", in);
    const double d = in.diameter, alpha = in.alpha, rho = in.rho_f, mu = rh.consistency();
    const double re = rho * d * alpha * in.slip / mu;
    const double visc_speed = mu / (rho * d * alpha);    // |w| / Re (m/s)
    if (re < kStokesRe) return (4.8 * 4.8 / 8.0) * kPi * mu * d * std::pow(alpha, 1.0 - 3.7);
    const double lg = 1.5 - std::log10(re);
    const double chi = 3.7 - 0.65 * std::exp(-0.5 * lg * lg);
    // C_d |w| = (0.63 + 4.8/sqrt(Re))^2 |w|, expanded so that no 1/Re appears.
    const double cd_w = 0.63 * 0.63 * in.slip + 2.0 * 0.63 * 4.8 * std::sqrt(in.slip * visc_speed) +
                        4.8 * 4.8 * visc_speed;
    return 0.5 * cd_w * rho * 0.25 * kPi * d * d * std::pow(alpha, 2.0 - chi);
  }

 private:
  static constexpr double kStokesRe = 1e-6;
};

struct Entry {
  ModelInfo info;
  std::function<std::unique_ptr<DragModel>()> make;
};

// The registry: name, declaration (cfddem/model_info.h) and factory of each law. The power
// laws are nonlinear only through the rheology (n != 1); they take no parameters of their own.
const std::vector<Entry> &registry()
{
  static const std::vector<Entry> entries = {
      {{"powerlaw",
        "Christopher-Middleman power law as the paper writes it (eqs 9-10); at n = 1 (1 - alpha) times "
        "Blake-Kozeny",
        {},
        0},
       [] { return std::make_unique<ChristopherMiddleman>(false); }},
      {{"powerlaw/bk",
        "the power law normalised so that a uniform bed gives the Christopher-Middleman pressure drop "
        "(Blake-Kozeny at n = 1)",
        {},
        0},
       [] { return std::make_unique<ChristopherMiddleman>(true); }},
      {{"difelice", "Di Felice (1994) for water (permeability runs)", {}, kNonlinearInSlip | kNewtonianOnly},
       [] { return std::make_unique<DiFelice>(); }},
  };
  return entries;
}

}    // namespace

double christopher_middleman_shear_factor(double n)
{
  // (n ln(9 + 3/n) - ln 12)/(n - 1) -> ln 12 - 1/4 as n -> 1 (0/0 there).
  if (std::abs(n - 1.0) < 1e-6) return 12.0 * std::exp(-0.25);
  return std::exp((n * std::log(9.0 + 3.0 / n) - std::log(12.0)) / (n - 1.0));
}

std::vector<std::string> drag_names() { return model_names(drag_models()); }

const std::vector<ModelInfo> &drag_models()
{
  static const std::vector<ModelInfo> models = infos_of(registry());
  return models;
}

std::string DragModel::description() const { return model_description(drag_models(), name()); }

void DragModel::beta_many(std::size_t n, const double *slip, const double *alpha, const double *diameter,
                          double rho_f, const Rheology &rh, double *out) const
{
  DragInput in;
  in.rho_f = rho_f;
  for (std::size_t i = 0; i < n; ++i) {
    in.slip = slip[i];
    in.alpha = alpha[i];
    in.diameter = diameter[i];
    out[i] = beta(in, rh);
  }
}

std::unique_ptr<DragModel> make_drag(const std::string &name)
{
  for (const auto &e : registry())
    if (name == e.info.name) return e.make();
  throw ConfigError("unknown drag model '" + name + "' (use " + join_names(drag_names()) + ")");
}

}    // namespace cfddem
