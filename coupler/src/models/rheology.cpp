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
  const char *name;
  std::function<std::unique_ptr<Rheology>(const RheologyParams &)> make;
};

// The registry: name -> factory. Presets carry the paper's K, n (section 3).
const std::vector<Entry> &registry()
{
  static const std::vector<Entry> entries = {
      {"newtonian",
       [](const RheologyParams &p) -> std::unique_ptr<Rheology> {
         CFDDEM_CHECK(std::isfinite(p.mu) && p.mu > 0, ConfigError,
                      "rheology newtonian: mu must be > 0 (Pa s), got " << p.mu);
         check_bounds(p);
         return std::make_unique<Newtonian>(p.mu, p.gamma_min, p.gamma_max);
       }},
      {"powerlaw", [](const RheologyParams &p) { return make_power_law("powerlaw", p.K, p.n, p); }},
      {"guar", [](const RheologyParams &p) { return make_power_law("guar", 11.0, 0.41, p); }},
      {"xanthan", [](const RheologyParams &p) { return make_power_law("xanthan", 4.78, 0.1547, p); }},
  };
  return entries;
}

}    // namespace

std::vector<std::string> rheology_names()
{
  std::vector<std::string> names;
  for (const auto &e : registry()) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<Rheology> make_rheology(const RheologyParams &p)
{
  for (const auto &e : registry())
    if (p.name == e.name) return e.make(p);
  throw ConfigError("unknown rheology '" + p.name + "' (use " + join_names(rheology_names()) + ")");
}

}    // namespace cfddem
