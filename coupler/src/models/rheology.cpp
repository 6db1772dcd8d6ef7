// Rheology models and their name registry (see cfddem/rheology.h for the equations).
#include "cfddem/rheology.h"

#include "cfddem/errors.h"

#include <cmath>
#include <functional>

namespace cfddem {

namespace {

class Newtonian : public Rheology {
 public:
  Newtonian(double mu, double gmin, double gmax) : Rheology(gmin, gmax), mu_(mu) {}
  std::string name() const override { return "newtonian"; }
  bool newtonian() const override { return true; }
  double viscosity(double) const override
  {
    ++evaluations;
    return mu_;
  }
  double consistency() const override { return mu_; }
  double index() const override { return 1.0; }

 private:
  double mu_;
};

class PowerLaw : public Rheology {
 public:
  PowerLaw(std::string name, double K, double n, double gmin, double gmax)
      : Rheology(gmin, gmax), name_(std::move(name)), K_(K), n_(n)
  {
  }
  std::string name() const override { return name_; }
  bool newtonian() const override { return false; }
  double viscosity(double gamma_dot) const override { return K_ * std::pow(clamp_shear_rate(gamma_dot), n_ - 1.0); }
  double consistency() const override { return K_; }
  double index() const override { return n_; }

 private:
  std::string name_;
  double K_, n_;
};

void check_bounds(const RheologyParams &p)
{
  CFDDEM_CHECK(std::isfinite(p.gamma_min) && p.gamma_min > 0, ConfigError,
               "rheology " << p.name << ": gamma_min must be > 0 (1/s), got " << p.gamma_min);
  CFDDEM_CHECK(std::isfinite(p.gamma_max) && p.gamma_max > p.gamma_min, ConfigError,
               "rheology " << p.name << ": gamma_max must be > gamma_min = " << p.gamma_min << " (1/s), got "
                           << p.gamma_max);
}

std::unique_ptr<Rheology> make_power_law(const std::string &name, double K, double n, const RheologyParams &p)
{
  CFDDEM_CHECK(std::isfinite(K) && K > 0, ConfigError, "rheology " << name << ": K must be > 0 (Pa s^n), got " << K);
  CFDDEM_CHECK(n > 0 && n <= 2, ConfigError, "rheology " << name << ": n must be in (0, 2], got " << n);
  check_bounds(p);
  return std::make_unique<PowerLaw>(name, K, n, p.gamma_min, p.gamma_max);
}

struct Entry {
  ModelInfo info;
  std::function<std::unique_ptr<Rheology>(const RheologyParams &)> make;
};

// The shear-rate bounds every power law takes, "gmin G1" and "gmax G2" (defaults from
// RheologyParams).
std::vector<ParameterInfo> shear_rate_bounds()
{
  const RheologyParams defaults;
  return {{"gmin", "G1", "1/s", ValueRange::positive(), false, true, defaults.gamma_min, "lower shear-rate bound"},
          {"gmax", "G2", "1/s", ValueRange::positive(), false, true, defaults.gamma_max, "upper shear-rate bound"}};
}

std::vector<ParameterInfo> power_law_parameters()
{
  std::vector<ParameterInfo> out = {
      {"K", "", "Pa s^n", ValueRange::positive(), false, false, 0, "consistency"},
      {"n", "", "", ValueRange::between(0, 2, true, false), false, false, 0, "flow index"}};
  for (auto &p : shear_rate_bounds()) out.push_back(p);
  return out;
}

// Where each declared parameter goes in RheologyParams.
const std::vector<std::pair<const char *, double RheologyParams::*>> &parameter_fields()
{
  static const std::vector<std::pair<const char *, double RheologyParams::*>> fields = {
      {"MU", &RheologyParams::mu}, {"K", &RheologyParams::K},
      {"n", &RheologyParams::n},   {"gmin", &RheologyParams::gamma_min},
      {"gmax", &RheologyParams::gamma_max}};
  return fields;
}

// The registry: name, declaration (cfddem/model_info.h) and factory. Presets carry the
// paper's K, n (section 3).
const std::vector<Entry> &registry()
{
  static const std::vector<Entry> entries = {
      {{"newtonian",
        "constant viscosity",
        {{"MU", "", "Pa s", ValueRange::positive(), false, false, 0, "viscosity"}},
        0},
       [](const RheologyParams &p) -> std::unique_ptr<Rheology> {
         CFDDEM_CHECK(std::isfinite(p.mu) && p.mu > 0, ConfigError,
                      "rheology newtonian: mu must be > 0 (Pa s), got " << p.mu);
         check_bounds(p);
         return std::make_unique<Newtonian>(p.mu, p.gamma_min, p.gamma_max);
       }},
      {{"powerlaw", "power law mu = K gammadot^(n-1) (Ostwald-de Waele, the paper's eq. 8)", power_law_parameters(),
        kNeedsShearRates},
       [](const RheologyParams &p) { return make_power_law("powerlaw", p.K, p.n, p); }},
      {{"guar", "the paper's guar: power law with K = 11 Pa s^n, n = 0.41", shear_rate_bounds(), kNeedsShearRates},
       [](const RheologyParams &p) { return make_power_law("guar", 11.0, 0.41, p); }},
      {{"xanthan", "the paper's xanthan (XG): power law with K = 4.78 Pa s^n, n = 0.1547", shear_rate_bounds(),
        kNeedsShearRates},
       [](const RheologyParams &p) { return make_power_law("xanthan", 4.78, 0.1547, p); }},
  };
  return entries;
}

}    // namespace

std::string Rheology::description() const
{
  if (newtonian()) return name() + " mu = " + number_text(consistency()) + " Pa s (no shear rates computed)";
  return name() + " K = " + number_text(consistency()) + " Pa s^n, n = " + number_text(index()) +
         ", shear rate clamped to [" + number_text(gamma_min()) + ", " + number_text(gamma_max()) + "] 1/s";
}

std::vector<std::string> rheology_names() { return model_names(rheology_models()); }

const std::vector<ModelInfo> &rheology_models()
{
  static const std::vector<ModelInfo> models = infos_of(registry());
  return models;
}

void set_rheology_parameter(RheologyParams &p, const std::string &parameter, double value)
{
  for (const auto &[name, field] : parameter_fields())
    if (parameter == name) {
      p.*field = value;
      return;
    }
  throw ConfigError("rheology: no parameter '" + parameter + "'");
}

std::unique_ptr<Rheology> make_rheology(const RheologyParams &p)
{
  for (const auto &e : registry())
    if (p.name == e.info.name) return e.make(p);
  throw ConfigError("unknown rheology '" + p.name + "' (use " + join_names(rheology_names()) + ")");
}

}    // namespace cfddem
