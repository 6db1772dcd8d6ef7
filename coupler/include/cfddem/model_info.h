// What a model selectable by name takes, declared once beside its factory: its parameters
// (name, unit, accepted range, default, one-line help) and its traits. Each model family's
// registry returns these (rheology_models(), drag_models(), void_fraction_models(),
// pressure_solver_models()), so that a DEM code's input parser, its error messages and its
// documentation are all made from the same declaration; adding a model to a registry adds
// it to all of them.
#ifndef CFDDEM_MODEL_INFO_H
#define CFDDEM_MODEL_INFO_H

#include <limits>
#include <string>
#include <vector>

namespace cfddem {

// Accepted values of a number: the interval between lo and hi, each end open or closed
// (an infinite end means unbounded); symmetric: |x| <= hi instead. reason says why the bounds
// are what they are when that is not obvious ("an incompressible fluid").
struct ValueRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool symmetric = false;
  std::string reason;

  bool contains(double v) const;
  // "> 0", ">= 0", "in (0, 2]", "within +-1e+10", "" when unbounded; integer: bounds in
  // full ("in [1, 2147483647]").
  std::string text(bool integer = false) const;

  static ValueRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false, false, {}}; }
  static ValueRange at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false, false, {}}; }
  static ValueRange between(double lo, double hi, bool lo_open, bool hi_open)
  {
    return {lo, hi, lo_open, hi_open, false, {}};
  }
  static ValueRange any() { return {}; }
};

// One number a model takes. A positional parameter is written as its value (in the order
// declared); an optional one as "name VALUE" after them (symbol is the VALUE placeholder),
// with its default applying when it is not given.
struct ParameterInfo {
  std::string name;       // "MU", "K", "n"; for an optional parameter the word before its value ("gmin")
  std::string symbol;     // placeholder of the value in a synopsis ("G1"); empty: name
  std::string unit;       // SI unit ("Pa s"), empty for a pure number
  ValueRange range;
  bool integer = false;   // an integer (range bounds then are integers)
  bool optional = false;
  double default_value = 0;    // optional parameters
  std::string help;            // one line

  const std::string &placeholder() const { return symbol.empty() ? name : symbol; }
};

// Properties of a model that the code around it depends on.
enum ModelTrait : unsigned {
  kNeedsShearRates = 1u << 0,    // rheology: mu depends on the shear rate, which must be computed
  kNonlinearInSlip = 1u << 1,    // drag: beta depends on the slip even for a Newtonian fluid
  kNewtonianOnly = 1u << 2,      // drag: only for n = 1 (Model::check refuses the others)
};

struct ModelInfo {
  std::string name;
  std::string help;    // one line: the law and where it comes from
  std::vector<ParameterInfo> parameters;    // positional first, then optional ones
  unsigned traits = 0;

  bool has(ModelTrait t) const { return (traits & t) != 0; }
  // "powerlaw K n [gmin G1] [gmax G2]"; positional_only: "powerlaw K n".
  std::string synopsis(bool positional_only = false) const;
  const ParameterInfo *parameter(const std::string &name) const;    // nullptr if not declared
};

// The shortest text that reads back as v, fixed notation for 1e-4 <= |v| < 1e16 ("0.001",
// "100000", "4.78"), else exponent notation ("1e-05", "1e+20"). For descriptions of models.
std::string number_text(double v);

// "needs shear rates, nonlinear in the slip" ("" for none).
std::string trait_text(unsigned traits);

// The entry of `name` in a family's list, nullptr if there is none.
const ModelInfo *find_model(const std::vector<ModelInfo> &models, const std::string &name);

// The names of a family's list, in its order.
std::vector<std::string> model_names(const std::vector<ModelInfo> &models);

// "name: help" of `name` in a family's list (name alone if it is not declared there).
std::string model_description(const std::vector<ModelInfo> &models, const std::string &name);

// The declarations of a registry whose entries hold them as `info`, in its order.
template <class Entries> std::vector<ModelInfo> infos_of(const Entries &entries)
{
  std::vector<ModelInfo> out;
  for (const auto &e : entries) out.push_back(e.info);
  return out;
}

}    // namespace cfddem

#endif
