// Rheology of the injected fluid (run-time selectable by name, OpenFOAM style).
//
//   "newtonian":  mu = const (Pa s).
//   "powerlaw":   mu = K gammadot^(n-1) (Ostwald-de Waele; paper eq. 8), K in Pa s^n,
//                 0 < n <= 2, gammadot = sqrt(2 D:D), D = (grad u + grad u^T)/2.
//   "guar", "xanthan": power-law presets of the paper (section 3):
//                 guar K = 11 Pa s^n, n = 0.41; xanthan (XG) K = 4.78 Pa s^n, n = 0.1547.
//                 A preset fixes K and n (RheologyParams::K, n are not read); the bounds apply.
// Reference ("the paper"): D. Kazidenov, Y. Amanbek, CFD-DEM modeling of fracture initiation
// with polymer injection in granular media (arXiv), eq. 8 and section 3.
//
// The shear rate entering mu is clamped to [gamma_min, gamma_max] (1/s), so mu is always
// finite and positive (the power law has mu -> infinity at rest for n < 1 and mu -> 0 at
// infinite shear, neither of which a real polymer solution shows; OpenFOAM's powerLaw bounds
// nu the same way). Defaults: gamma_min = 1e-3 1/s, far below the shear rates of the
// injection scenes (u ~ 1e-4..1e-2 m/s over pores ~ 1e-4 m gives 1..100 1/s), so it is
// active only in stagnant fluid, where it caps guar at 11 * 1e-3^-0.59 = 648 Pa s and
// xanthan at 1.6e3 Pa s; gamma_max = 1e5 1/s, above any shear rate of the scenes, only a
// guard against mu -> 0 for n < 1 (mu -> infinity for n > 1). Each evaluation that hits a
// bound is counted (clamped_low, clamped_high) so runs can report when a bound was active.
#ifndef CFDDEM_RHEOLOGY_H
#define CFDDEM_RHEOLOGY_H

#include "cfddem/model_info.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace cfddem {

struct RheologyParams {
  std::string name;          // "newtonian" | "powerlaw" | "guar" | "xanthan"
  double mu = 0;             // Pa s, newtonian only
  double K = 0;              // Pa s^n, powerlaw only (presets set it)
  double n = 1;              // flow index, powerlaw only (presets set it)
  double gamma_min = 1e-3;   // 1/s, lower shear-rate bound
  double gamma_max = 1e5;    // 1/s, upper shear-rate bound
};

class Rheology {
 public:
  virtual ~Rheology() = default;
  virtual std::string name() const = 0;
  // The model as built: "guar K = 11 Pa s^n, n = 0.41, shear rate clamped to [0.001, 100000]
  // 1/s", "newtonian mu = 0.001 Pa s (no shear rates computed)".
  std::string description() const;
  // true: mu does not depend on the shear rate, callers may skip computing shear rates.
  virtual bool newtonian() const = 0;
  // Viscosity (Pa s) at shear rate gamma_dot (1/s), the shear rate clamped to the bounds.
  virtual double viscosity(double gamma_dot) const = 0;
  // K (Pa s^n) and n of mu = K gammadot^(n-1); a Newtonian fluid has K = mu, n = 1.
  virtual double consistency() const = 0;
  virtual double index() const = 0;
  double gamma_min() const { return gamma_min_; }
  double gamma_max() const { return gamma_max_; }

  // Diagnostics: evaluations of viscosity() and how many of them hit a bound.
  mutable long clamped_low = 0, clamped_high = 0, evaluations = 0;
  void reset_counters() const { clamped_low = clamped_high = evaluations = 0; }

 protected:
  Rheology(double gmin, double gmax) : gamma_min_(gmin), gamma_max_(gmax) {}
  // Shear rate clamped to [gamma_min, gamma_max], counting bound hits.
  double clamp_shear_rate(double gamma_dot) const
  {
    ++evaluations;
    if (!(gamma_dot >= gamma_min_)) {    // also catches NaN
      ++clamped_low;
      return gamma_min_;
    }
    if (gamma_dot > gamma_max_) {
      ++clamped_high;
      return gamma_max_;
    }
    return gamma_dot;
  }

 private:
  double gamma_min_, gamma_max_;
};

std::vector<std::string> rheology_names();    // {"newtonian", "powerlaw", "guar", "xanthan"}
// Their declarations: parameters (newtonian MU; powerlaw K n; the power laws' optional gmin,
// gmax) and traits (kNeedsShearRates).
const std::vector<ModelInfo> &rheology_models();
// Sets the RheologyParams field of a declared parameter ("MU", "K", "n", "gmin", "gmax");
// ConfigError for another name.
void set_rheology_parameter(RheologyParams &p, const std::string &parameter, double value);
// Validates (ConfigError naming the parameter and its accepted range): mu > 0 (newtonian),
// K > 0 and 0 < n <= 2 (powerlaw), 0 < gamma_min < gamma_max; unknown name lists the names.
std::unique_ptr<Rheology> make_rheology(const RheologyParams &);

// Kernel: shear rate gammadot = sqrt(2 D:D) of a velocity gradient g[i][j] = du_i/dx_j (1/s).
// Simple shear u_x = G y gives gammadot = G.
inline double shear_rate(const double g[3][3])
{
  double two_dd = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double d = 0.5 * (g[i][j] + g[j][i]);
      two_dd += 2.0 * d * d;
    }
  return std::sqrt(two_dd);
}

}    // namespace cfddem

#endif
