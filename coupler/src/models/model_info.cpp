// Text of the model declarations (cfddem/model_info.h).
#include "cfddem/model_info.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace cfddem {

namespace {

// A bound as a user writes it: %g for reals, every digit for integers.
std::string bound_text(double v, bool integer)
{
  if (integer) return std::to_string(static_cast<long long>(v));
  std::ostringstream os;
  os << v;
  return os.str();
}

}    // namespace

std::string number_text(double v)
{
  if (!std::isfinite(v) || v == 0) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  char buf[64];
  int digits = 1;
  for (; digits < 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(v))));
  if (exponent >= -4 && exponent < 16)
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, digits - 1 - exponent), v);
  else
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

bool ValueRange::contains(double v) const
{
  if (std::isnan(v)) return false;
  if (symmetric) return std::abs(v) <= hi;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string ValueRange::text(bool integer) const
{
  if (symmetric) return "within +-" + bound_text(hi, integer);
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("in ") + (lo_open ? "(" : "[") + bound_text(lo, integer) + ", " + bound_text(hi, integer) + (hi_open ? ")" : "]");
  if (has_lo) return (lo_open ? "> " : ">= ") + bound_text(lo, integer);
  if (has_hi) return (hi_open ? "< " : "<= ") + bound_text(hi, integer);
  return {};
}

std::string ModelInfo::synopsis(bool positional_only) const
{
  std::string out = name;
  for (const auto &p : parameters) {
    if (!p.optional)
      out += " " + p.placeholder();
    else if (!positional_only)
      out += " [" + p.name + " " + p.placeholder() + "]";
  }
  return out;
}

const ParameterInfo *ModelInfo::parameter(const std::string &which) const
{
  for (const auto &p : parameters)
    if (p.name == which) return &p;
  return nullptr;
}

std::string trait_text(unsigned traits)
{
  static const std::pair<ModelTrait, const char *> kNames[] = {
      {kNeedsShearRates, "needs shear rates"},
      {kNonlinearInSlip, "nonlinear in the slip"},
      {kNewtonianOnly, "Newtonian fluids only"},
  };
  std::string out;
  for (const auto &[trait, text] : kNames)
    if (traits & trait) out += (out.empty() ? "" : ", ") + std::string(text);
  return out;
}

const ModelInfo *find_model(const std::vector<ModelInfo> &models, const std::string &name)
{
  for (const auto &m : models)
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> model_names(const std::vector<ModelInfo> &models)
{
  std::vector<std::string> names;
  for (const auto &m : models) names.push_back(m.name);
  return names;
}

std::string model_description(const std::vector<ModelInfo> &models, const std::string &name)
{
  const ModelInfo *info = find_model(models, name);
  return info ? name + ": " + info->help : name;
}

}    // namespace cfddem
