// Fluid-particle drag laws (run-time selectable by name). Each returns the momentum exchange
// coefficient beta (kg/s) of ONE particle: the drag force on the particle is beta (u - v),
// with u the fluid velocity at the particle, v the particle velocity, w = u - v the slip and
// alpha the void fraction of its cell. V_p = pi d^3/6.
//
// "powerlaw": Christopher & Middleman (1965) as written in the paper (eqs 9-10):
//     f_d = f rho |w| w (1-alpha) V_p / (d alpha),  f = F_CM / Re_p,
//     F_CM = (150/12) (9 + 3/n)^n alpha^(2(1-n)) (1-alpha)^n,  Re_p = rho d^n |w|^(2-n) / K,
//   hence beta = F_CM K |w|^(n-1) (1-alpha) V_p / (d^(n+1) alpha) (rho cancels).
//   n = 1 gives beta = 150 mu (1-alpha)^2 V_p / (d^2 alpha): in model A that is (1-alpha)
//   times the Blake-Kozeny pressure drop, and no drag as alpha -> 1. The paper's law, the default.
// "powerlaw/bk": the same law normalised so that model A reproduces the Christopher-Middleman
//   pressure drop -dp/dx = H U^n exactly, H = (K/12)(9+3/n)^n (150 k alpha)^((1-n)/2) / k,
//   k = d^2 alpha^3 / (150 (1-alpha)^2), U = alpha |w| (superficial). In a uniform bed model A
//   balances alpha dp/dx = -(1-alpha)/V_p beta w, which gives
//     F_CM,bk = (150/12) (9 + 3/n)^n alpha^(1-n) (1-alpha)^(n-1)   (= F_CM alpha^(n-1)/(1-alpha)),
//   and at n = 1 beta = 150 mu (1-alpha) V_p/(d^2 alpha), i.e. exactly Blake-Kozeny,
//   -dp/dx = 150 mu (1-alpha)^2 U / (d^2 alpha^3).
// "difelice": Di Felice (1994), Newtonian only (for water, e.g. permeability runs):
//     f_d = 0.5 C_d rho (pi d^2/4) alpha^2 |w| w alpha^(-chi),  C_d = (0.63 + 4.8/sqrt(Re))^2,
//     Re = rho d alpha |w| / mu,  chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2).
//   beta is evaluated with C_d |w| expanded, (0.63^2 |w| + 2 0.63 4.8 sqrt(|w| mu/(rho d alpha))
//   + 4.8^2 mu/(rho d alpha)), which is finite at zero slip. Below Re = 1e-6 (the "Stokes
//   limit") beta = (4.8^2/8) pi mu d alpha^(1-3.7): chi is then within 1e-12 of 3.7 and
//   the dropped terms are below 2.7e-4 relative.
//
// Bounds of the power-law laws: both can be written beta = B(alpha, d) mu_eff with
// mu_eff = K gamma_eff^(n-1) and an in-situ shear rate gamma_eff = c(n) s(alpha) |w| / d,
// c(n) = ((9 + 3/n)^n / 12)^(1/(n-1)) (9.35 at n -> 1, 9.60 at n = 0.5, 10.3 at n = 0.15),
// s = (1-alpha)/alpha^2 for "powerlaw", s = (1-alpha)/alpha for "powerlaw/bk" (for n in [0.3, 1] the latter
// is Christopher-Middleman's 0.78 U/sqrt(k alpha) to within 4 %). gamma_eff is clamped to the
// rheology's [gamma_min, gamma_max], so the drag sees the same bounded viscosity as the fluid:
// for n != 1 the slip is floored at w_min = gamma_min d / (c(n) s(alpha)) (and capped at
// w_max = gamma_max d / (c(n) s(alpha))); within these bounds the result is eqs 9-10 exactly.
// beta is thus finite at zero slip, > 0 for alpha < 1, and 0 for alpha = 1 (no solid).
// "difelice" at alpha = 1 gives the isolated-sphere drag (2.88 pi mu d in the Stokes limit).
//
// References: R.H. Christopher, S. Middleman, Power-law flow through a packed tube, Ind. Eng.
// Chem. Fundam. 4 (1965) 422-426. R. Di Felice, The voidage function for fluid-particle
// interaction systems, Int. J. Multiphase Flow 20 (1994) 153-159. D. Kazidenov, Y. Amanbek,
// CFD-DEM modeling of fracture initiation with polymer injection in granular media, eqs 9-10.
// Model A: H.P. Zhu et al., Chem. Eng. Sci. 62 (2007) 3378-3396.
#ifndef CFDDEM_DRAG_H
#define CFDDEM_DRAG_H

#include "cfddem/model_info.h"
#include "cfddem/rheology.h"

#include <memory>
#include <string>
#include <vector>

namespace cfddem {

struct DragInput {
  double slip = 0;        // |u - v| (m/s)
  double alpha = 1;       // void fraction of the particle's cell, in (0, 1]
  double diameter = 0;    // particle diameter d (m)
  double rho_f = 0;       // fluid density (kg/m^3)
};

class DragModel {
 public:
  virtual ~DragModel() = default;
  virtual std::string name() const = 0;
  // "name: the law" from the registry's declaration (drag_models()).
  std::string description() const;
  // Throws ConfigError if the model cannot be used with this rheology (difelice: n != 1).
  virtual void check(const Rheology &) const {}
  // Momentum exchange coefficient beta (kg/s) of one particle; finite, > 0 for alpha < 1.
  // Throws SolverError on non-physical input (alpha outside (0, 1], d <= 0, rho_f <= 0, slip < 0 or NaN).
  virtual double beta(const DragInput &, const Rheology &) const = 0;
  // beta of n particles at once (the coupler's per-step loop): out[i] = beta() of slip[i],
  // alpha[i], diameter[i] and rho_f, the same bits, checks and counters. The power-law laws
  // override it with a loop the compiler can vectorise; the default calls beta() n times.
  virtual void beta_many(std::size_t n, const double *slip, const double *alpha, const double *diameter,
                         double rho_f, const Rheology &rh, double *out) const;

  // Diagnostics of the power-law laws: evaluations whose in-situ shear rate was raised to
  // gamma_min (slip floor active) or lowered to gamma_max.
  mutable long floor_hits = 0, cap_hits = 0;
  void reset_counters() const { floor_hits = cap_hits = 0; }
};

std::vector<std::string> drag_names();    // {"powerlaw", "powerlaw/bk", "difelice"}
// Their declarations: help line and traits (kNonlinearInSlip, kNewtonianOnly); no parameters.
const std::vector<ModelInfo> &drag_models();
// Unknown name -> ConfigError("unknown drag model 'x' (use powerlaw, powerlaw/bk or difelice)").
std::unique_ptr<DragModel> make_drag(const std::string &name);

// c(n) of the in-situ shear rate above (n -> 1 uses the limit 12 exp(-1/4)).
double christopher_middleman_shear_factor(double n);

}    // namespace cfddem

#endif
