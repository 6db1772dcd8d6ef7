// The declaration of fix cfd/coupling's keywords and the parser and doc table made from it
// (fix_cfd_coupling_options.h). Each keyword is one entry of options(): its words, optional
// "word VALUE..." pairs, default, help and what it sets. A word that names a model takes the
// model's own parameters from the coupler's registry (cfddem/model_info.h).
#include "fix_cfd_coupling_options.h"

#include "cfddem/drag.h"
#include "cfddem/errors.h"
#include "cfddem/model_info.h"
#include "cfddem/pressure_solver.h"
#include "cfddem/rheology.h"
#include "cfddem/void_fraction.h"

#include "utils.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <utility>

namespace LAMMPS_NS {
namespace CfdCouplingOptions {

namespace {

using cfddem::ValueRange;

// ---- the grammar ------------------------------------------------------------------------------

enum class Kind {
  Integer,           // written in full, within range (never wrapped)
  Real,              // a finite number within range
  RealOrVariable,    // a Real, or v_name: an equal-style variable evaluated later
  Choice,            // one of choices
  Model,             // a model of family, followed by the model's own words and pairs
  Text,              // any word (a file name prefix)
};

struct Family;

struct Word {
  std::string name;    // placeholder in the synopsis ("RHO", "FACE")
  Kind kind = Kind::Real;
  std::string unit;    // SI unit, or what is counted ("passes per fluid step"); "" for none
  ValueRange range = ValueRange::any();
  std::vector<std::string> choices;    // Choice
  std::string noun;                    // Choice, Model: what one is called in messages ("face")
  const Family *family = nullptr;      // Model
  std::string help = {};               // what the value is, for the doc table ("consistency")
};

// An optional "word VALUE..." after the positional words, in any order, the last one given winning.
struct Pair {
  std::string word;
  std::vector<Word> values;
  std::string default_text;    // "" when there is none to state
};

// One model of a family: its positional words and optional pairs.
struct Variant {
  std::string name;
  std::string help;
  std::string traits;    // cfddem::trait_text
  std::vector<Word> words;
  std::vector<Pair> pairs;
};

struct Family {
  std::string noun;       // for "unknown model 'x'"
  std::string subject;    // for "'gmin' does not apply to a newtonian fluid"
  std::vector<Variant> variants;
  const Variant *find(const std::string &name) const
  {
    for (const auto &v : variants)
      if (v.name == name) return &v;
    return nullptr;
  }
  std::vector<std::string> names() const
  {
    std::vector<std::string> out;
    for (const auto &v : variants) out.push_back(v.name);
    return out;
  }
};

// A value as given.
struct Value {
  std::string text;
  double number = 0;
  int integer = 0;
  bool variable = false;    // RealOrVariable given as v_name (text without the v_)
};

// A keyword as given: its positional values (a model's own values follow the model's name),
// the model chosen and the pairs given, in input order.
struct Given {
  std::vector<Value> values;
  const Variant *variant = nullptr;
  std::vector<std::pair<std::string, std::vector<Value>>> pairs;
  std::vector<std::string> list;
};

struct Option {
  std::string name;
  std::vector<Word> words;
  std::vector<Pair> pairs;
  bool is_list = false;        // one or more list_item words (ended by the next keyword)
  Word list_item;
  bool needs_a_pair = false;   // no positional words: at least one pair
  bool required = false;
  std::string default_text;    // as written in an input; "(...)": in words; "": none to state
  std::string help;
  std::function<void(const Given &, Settings &, const Box &)> apply;
};

// ---- model families from the coupler's registries -------------------------------------------------

Word word_of(const cfddem::ParameterInfo &p, const std::string &name)
{
  Word w;
  w.name = name;
  w.kind = p.integer ? Kind::Integer : Kind::Real;
  w.unit = p.unit;
  w.range = p.range;
  w.help = p.help;
  return w;
}

Family family_of(const std::vector<cfddem::ModelInfo> &models, std::string noun, std::string subject)
{
  Family f;
  f.noun = std::move(noun);
  f.subject = std::move(subject);
  for (const auto &m : models) {
    Variant v;
    v.name = m.name;
    v.help = m.help;
    v.traits = cfddem::trait_text(m.traits);
    for (const auto &p : m.parameters) {
      if (!p.optional) {
        v.words.push_back(word_of(p, p.name));
      } else {
        Pair pair;
        pair.word = p.name;
        pair.values.push_back(word_of(p, p.placeholder()));
        pair.default_text = p.integer ? std::to_string(static_cast<long long>(p.default_value))
                                      : cfddem::number_text(p.default_value);
        v.pairs.push_back(pair);
      }
    }
    f.variants.push_back(v);
  }
  return f;
}

const Family &rheology_family()
{
  static const Family f = family_of(cfddem::rheology_models(), "model", "fluid");
  return f;
}
const Family &drag_family()
{
  static const Family f = family_of(cfddem::drag_models(), "model", "drag law");
  return f;
}
const Family &void_fraction_family()
{
  static const Family f = family_of(cfddem::void_fraction_models(), "model", "void fraction");
  return f;
}
const Family &solver_family()
{
  static const Family f = family_of(cfddem::pressure_solver_models(), "solver", "solver");
  return f;
}

// The kinds of inlet, a family of the fix's own.
const Family &inlet_family()
{
  static const Family f = [] {
    Family fam;
    fam.noun = "inlet type";
    fam.subject = "inlet";
    Word u{"U", Kind::RealOrVariable, "m/s", ValueRange::between(0, cfddem::kMaxInletVelocity, true, false), {}, {}, nullptr};
    u.range.reason = "an incompressible creeping flow";
    Word axis{"AXIS", Kind::Choice, "", ValueRange::any(), {"x", "y", "z"}, "patch axis", nullptr};
    Word lo{"lo", Kind::Real, "m", ValueRange::any(), {}, {}, nullptr};
    Word hi{"hi", Kind::Real, "m", ValueRange::any(), {}, {}, nullptr};
    fam.variants.push_back({"velocity",
                            "inflow at the superficial speed U normal to FACE into the box, on the whole face or "
                            "on lo <= AXIS <= hi (box coordinates, AXIS tangential; the rest of the face is a slip "
                            "wall)",
                            "",
                            {u},
                            {{"patch", {axis, lo, hi}, ""}}});
    Word p{"P", Kind::RealOrVariable, "Pa", ValueRange::any(), {}, {}, nullptr};
    p.range.symmetric = true;
    p.range.hi = cfddem::kMaxInletPressure;
    p.range.reason = "an incompressible fluid";
    fam.variants.push_back({"pressure", "prescribed dynamic pressure P on FACE", "", {p}, {}});
    return fam;
  }();
  return f;
}

// ---- small helpers ----------------------------------------------------------------------------------

std::vector<std::string> face_names()
{
  std::vector<std::string> out;
  for (int f = 0; f < 6; ++f) out.emplace_back(cfddem::face_name(static_cast<cfddem::Face>(f)));
  return out;
}

Word face_word() { return {"FACE", Kind::Choice, "", ValueRange::any(), face_names(), "face", nullptr}; }
Word yes_no(const std::string &name) { return {name, Kind::Choice, "", ValueRange::any(), {"yes", "no"}, "value", nullptr}; }
Word integer(const std::string &name, int lo, int hi, const std::string &unit = "")
{
  return {name, Kind::Integer, unit, ValueRange::between(lo, hi, false, false), {}, {}, nullptr};
}
Word real(const std::string &name, const std::string &unit, ValueRange range)
{
  return {name, Kind::Real, unit, std::move(range), {}, {}, nullptr};
}
Word model(const std::string &name, const Family &family)
{
  return {name, Kind::Model, "", ValueRange::any(), {}, family.noun, &family};
}

std::string comma_list(const std::vector<std::string> &names)
{
  std::string out;
  for (const auto &n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// "; did you mean 'x'?" or nothing.
std::string hint(const std::string &word, const std::vector<std::string> &candidates)
{
  const std::string near = nearest_name(word, candidates);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

std::string with_unit(const std::string &label, const std::string &unit)
{
  return unit.empty() ? label : label + " (" + unit + ")";
}

std::string default_number(double v) { return cfddem::number_text(v); }

// ---- the declaration ---------------------------------------------------------------------------

cfddem::Face face_of(const Value &v) { return cfddem::face_from_name(v.text.c_str()); }

// FACE gets its one boundary condition (inlet, outlet or wall).
void claim_face(const std::string &keyword, const Value &face, Settings &s)
{
  const int fi = static_cast<int>(face_of(face));
  if (s.face_given[fi])
    throw OptionError(keyword, "face " + face.text +
                                   " already has a boundary condition (one of inlet, outlet or wall per face)");
  s.face_given[fi] = true;
}

const std::vector<Option> &options()
{
  static const std::vector<Option> table = [] {
    const cfddem::CouplerConfig defaults;
    std::vector<Option> t;

    t.push_back({"every", {integer("N", 1, INT_MAX)}, {}, false, {}, false, true, "(required, first)",
                 "the fluid advances every N DEM steps, dt_CFD = N dt",
                 [](const Given &g, Settings &s, const Box &) { s.every = g.values[0].integer; }});

    const Word division{"D", Kind::Choice, "", ValueRange::any(), {"replicated", "distributed"}, "division", nullptr};
    t.push_back({"grid", {integer("nx", 1, INT_MAX), integer("ny", 1, INT_MAX), integer("nz", 1, INT_MAX)},
                 {{"division", {division}, defaults.grid_division}}, false, {}, false, true, "(required)",
                 "cells per axis over the simulation box; nz = 1 solves 2D. division: replicated, every rank "
                 "holds the whole grid; distributed, each rank the block of its sub-domain (see Parallel runs)",
                 [](const Given &g, Settings &s, const Box &) {
                   for (int a = 0; a < 3; ++a) s.cells[a] = g.values[a].integer;
                   for (const auto &[word, values] : g.pairs) s.config.grid_division = values[0].text;
                 }});

    t.push_back({"density", {real("RHO", "kg/m^3", ValueRange::positive())}, {}, false, {}, false, false,
                 default_number(defaults.density), "fluid density",
                 [](const Given &g, Settings &s, const Box &) { s.config.density = g.values[0].number; }});

    t.push_back({"rheology", {model("MODEL", rheology_family())}, {}, false, {}, false, false,
                 defaults.rheology.name + " " + default_number(defaults.rheology.mu),
                 "viscosity law of the fluid; a power law's shear rate is clamped to [G1, G2]",
                 [](const Given &g, Settings &s, const Box &) {
                   cfddem::RheologyParams p;
                   p.name = g.variant->name;
                   for (size_t k = 0; k < g.variant->words.size(); ++k)
                     cfddem::set_rheology_parameter(p, g.variant->words[k].name, g.values[1 + k].number);
                   for (const auto &[word, values] : g.pairs) cfddem::set_rheology_parameter(p, word, values[0].number);
                   if (p.gamma_min >= p.gamma_max)
                     throw OptionError("rheology", fmt::format("gmin ({}) must be below gmax ({})", p.gamma_min,
                                                               p.gamma_max));
                   try {
                     cfddem::make_rheology(p);
                   } catch (const cfddem::ConfigError &e) {
                     throw OptionError("rheology", e.what());
                   }
                   s.config.rheology = p;
                 }});

    t.push_back({"drag", {model("MODEL", drag_family())}, {}, false, {}, false, false, defaults.drag,
                 "drag law (the force on a particle is beta (u - v))",
                 [](const Given &g, Settings &s, const Box &) { s.config.drag = g.variant->name; }});

    {
      Option forces{"forces", {}, {}, true,
                    {"FORCE", Kind::Choice, "", ValueRange::any(), {"drag", "gradp", "viscous", "buoyancy"}, "force",
                     nullptr},
                    false, false, "drag",
                    "fluid forces on the particles (at least one); only the drag acts back on the fluid",
                    [](const Given &g, Settings &s, const Box &) {
                      cfddem::CouplerConfig &c = s.config;
                      c.force_drag = c.force_gradp = c.force_viscous = c.force_buoyancy = false;
                      for (const auto &f : g.list) {
                        if (f == "drag") c.force_drag = true;
                        if (f == "gradp") c.force_gradp = true;
                        if (f == "viscous") c.force_viscous = true;
                        if (f == "buoyancy") c.force_buoyancy = true;
                      }
                    }};
      t.push_back(forces);
    }

    t.push_back({"inlet", {face_word(), model("TYPE", inlet_family())}, {}, false, {}, false, false, "",
                 "an inlet on FACE; U or P may be v_name, an equal-style variable evaluated at each fluid step",
                 [](const Given &g, Settings &s, const Box &box) {
                   claim_face("inlet", g.values[0], s);
                   const cfddem::Face face = face_of(g.values[0]);
                   const int fi = static_cast<int>(face);
                   const bool velocity = g.variant->name == "velocity";
                   const Value &v = g.values[2];
                   cfddem::BoundaryCondition bc;
                   bc.type = velocity ? cfddem::BoundaryCondition::InletVelocity
                                      : cfddem::BoundaryCondition::InletPressure;
                   if (v.variable) {
                     s.inlet_variable[fi] = v.text;
                     bc.value = velocity ? 1.0 : 0.0;    // placeholder until the first fluid step
                   } else {
                     bc.value = v.number;
                   }
                   for (const auto &[word, values] : g.pairs) {    // patch AXIS lo hi
                     const int axis = values[0].text[0] - 'x';
                     if (axis == cfddem::face_axis(face))
                       throw OptionError("inlet", fmt::format("patch axis {} is normal to face {}; use a tangential axis",
                                                              values[0].text, cfddem::face_name(face)));
                     bc.patch_axis = axis;
                     bc.patch_lo = values[1].number;
                     bc.patch_hi = values[2].number;
                     if (!(bc.patch_lo < bc.patch_hi) || bc.patch_lo < box.lo[axis] || bc.patch_hi > box.hi[axis])
                       throw OptionError("inlet", fmt::format("patch {} {} {} must satisfy {} <= lo < hi <= {} (box "
                                                              "coordinates, m)",
                                                              values[0].text, bc.patch_lo, bc.patch_hi, box.lo[axis],
                                                              box.hi[axis]));
                   }
                   s.config.bc[fi] = bc;
                 }});

    t.push_back({"outlet", {face_word()}, {}, false, {}, false, false, "", "p = 0 at FACE, free outflow",
                 [](const Given &g, Settings &s, const Box &) {
                   claim_face("outlet", g.values[0], s);
                   s.config.bc[static_cast<int>(face_of(g.values[0]))].type = cfddem::BoundaryCondition::Outlet;
                 }});

    t.push_back({"wall",
                 {face_word(), {"TYPE", Kind::Choice, "", ValueRange::any(), {"noslip", "slip"}, "wall type", nullptr}},
                 {}, false, {}, false, false, "slip", "impermeable wall; faces not named are slip walls",
                 [](const Given &g, Settings &s, const Box &) {
                   claim_face("wall", g.values[0], s);
                   s.config.bc[static_cast<int>(face_of(g.values[0]))].type =
                       g.values[1].text == "noslip" ? cfddem::BoundaryCondition::WallNoSlip
                                                    : cfddem::BoundaryCondition::WallSlip;
                 }});

    const Pair smooth_pair{"smooth", {real("L", "m", ValueRange::at_least(0))}, default_number(defaults.smooth_length)};
    t.push_back({"voidfraction", {model("MODEL", void_fraction_family())}, {smooth_pair}, false, {}, false, false,
                 defaults.void_fraction, "mapping of the particles to the cells, with an optional smoothing length L",
                 [](const Given &g, Settings &s, const Box &) {
                   s.config.void_fraction = g.variant->name;
                   for (const auto &[word, values] : g.pairs) s.config.smooth_length = values[0].number;
                 }});

    t.push_back({"smooth", {real("L", "m", ValueRange::at_least(0))}, {}, false, {}, false, false,
                 default_number(defaults.smooth_length),
                 "the smoothing length on its own (as voidfraction MODEL smooth L), at most the largest box extent",
                 [](const Given &g, Settings &s, const Box &) { s.config.smooth_length = g.values[0].number; }});

    t.push_back({"solver", {model("NAME", solver_family())}, {}, false, {}, false, false,
                 defaults.solver + " tol " + default_number(defaults.solver_options.tol) + " maxiter " +
                     std::to_string(defaults.solver_options.maxiter),
                 "pressure solver: preconditioned CG to the relative residual T, at most M iterations",
                 [](const Given &g, Settings &s, const Box &) {
                   s.config.solver = g.variant->name;
                   for (const auto &[word, values] : g.pairs)
                     cfddem::set_solver_option(s.config.solver_options, word, values[0].number);
                 }});

    t.push_back({"momentum", {},
                 {{"tol", {real("T", "", ValueRange::between(0, 1, true, true))}, default_number(defaults.momentum_tol)},
                  {"maxiter", {integer("M", 1, INT_MAX)}, std::to_string(defaults.momentum_maxiter)}},
                 false, {}, true, false, "",
                 "implicit momentum (viscous) solve: relative residual T, iteration limit M",
                 [](const Given &g, Settings &s, const Box &) {
                   for (const auto &[word, values] : g.pairs) {
                     if (word == "tol") s.config.momentum_tol = values[0].number;
                     if (word == "maxiter") s.config.momentum_maxiter = values[0].integer;
                   }
                 }});

    t.push_back({"picard", {},
                 {{"tol", {real("T", "", ValueRange::between(0, 1, false, true))}, default_number(defaults.picard_tol)},
                  {"maxiter", {integer("M", 1, 20, "passes per fluid step")}, std::to_string(defaults.picard_passes)}},
                 false, {}, true, false, "",
                 "Picard passes of a fluid step with a nonlinear drag or rheology: stop once a pass changed the "
                 "velocity by at most T of its largest value, at most M passes; T = 0 always runs M",
                 [](const Given &g, Settings &s, const Box &) {
                   for (const auto &[word, values] : g.pairs) {
                     if (word == "tol") s.config.picard_tol = values[0].number;
                     if (word == "maxiter") s.config.picard_passes = values[0].integer;
                   }
                 }});

    t.push_back({"vtk", {integer("EVERY", 1, INT_MAX), {"PREFIX", Kind::Text, "", ValueRange::any(), {}, {}, nullptr}},
                 {}, false, {}, false, false, "(off)",
                 "fluid snapshots PREFIX_<step>.vti at the first fluid step and every EVERY DEM steps after it (a "
                 "multiple of N), indexed by PREFIX.pvd",
                 [](const Given &g, Settings &s, const Box &) {
                   s.vtk_every = g.values[0].integer;
                   if (s.vtk_every % s.every != 0)
                     throw OptionError("vtk", fmt::format("EVERY ({}) must be a multiple of the coupling interval "
                                                          "every N ({}): files are written at fluid steps",
                                                          s.vtk_every, s.every));
                   s.vtk_prefix = g.values[1].text;
                 }});

    t.push_back({"hele-shaw", {yes_no("YESNO")}, {{"gap", {real("B", "m", ValueRange::positive())}, "the box z extent"}},
                 false, {}, false, false, "no", "gap friction 12 mu/B^2 of a Hele-Shaw cell (needs grid nz = 1)",
                 [](const Given &g, Settings &s, const Box &box) {
                   s.config.hele_shaw = g.values[0].text == "yes";
                   s.config.gap = box.hi[2] - box.lo[2];
                   for (const auto &[word, values] : g.pairs) s.config.gap = values[0].number;
                 }});

    t.push_back({"alpha_min", {real("A", "", ValueRange::between(0, 1, true, true))}, {}, false, {}, false, false,
                 default_number(defaults.alpha_min), "lower clip of the void fraction",
                 [](const Given &g, Settings &s, const Box &) { s.config.alpha_min = g.values[0].number; }});

    t.push_back({"continuity",
                 {{"FORM", Kind::Choice, "", ValueRange::any(), {"implicit", "lagged"}, "form", nullptr}}, {}, false, {},
                 false, false, defaults.continuity, "fluid continuity with mobile particles (see Continuity)",
                 [](const Given &g, Settings &s, const Box &) { s.config.continuity = g.values[0].text; }});

    t.push_back({"frozen", {yes_no("YESNO")}, {}, false, {}, false, false, "no",
                 "yes: the DEM holds the group fixed, so the drag uses the plain beta",
                 [](const Given &g, Settings &s, const Box &) { s.frozen = g.values[0].text == "yes"; }});

    t.push_back({"gravity",
                 {real("GX", "m/s^2", ValueRange::any()), real("GY", "m/s^2", ValueRange::any()),
                  real("GZ", "m/s^2", ValueRange::any())},
                 {}, false, {}, false, false, "(fix gravity, else 0)", "gravity for buoyancy",
                 [](const Given &g, Settings &s, const Box &) {
                   for (int a = 0; a < 3; ++a) s.config.gravity[a] = g.values[a].number;
                   s.gravity_given = true;
                 }});
    return t;
  }();
  return table;
}

const Option *find_option(const std::string &name)
{
  for (const auto &o : options())
    if (o.name == name) return &o;
  return nullptr;
}

bool is_keyword(const std::string &word) { return word != "every" && find_option(word) != nullptr; }

// "grid nx ny nz", "solver NAME [tol T] [maxiter M]" (a model word by its placeholder).
std::string synopsis(const Option &o)
{
  std::string out = o.name;
  for (const auto &w : o.words) out += " " + w.name;
  if (o.is_list) out += " " + o.list_item.name + " ...";
  for (const auto &p : o.pairs) {
    out += " [" + p.word;
    for (const auto &w : p.values) out += " " + w.name;
    out += "]";
  }
  return out;
}

std::string variant_synopsis(const Variant &v, bool with_pairs)
{
  std::string out = v.name;
  for (const auto &w : v.words) out += " " + w.name;
  if (with_pairs)
    for (const auto &p : v.pairs) {
      out += " [" + p.word;
      for (const auto &w : p.values) out += " " + w.name;
      out += "]";
    }
  return out;
}

// ---- the parser ---------------------------------------------------------------------------------

class Parser {
 public:
  Parser(const std::vector<std::string> &words, const Box &box) : words_(words), box_(box) {}

  Settings run()
  {
    if (words_.size() < 2 || words_[0] != "every")
      throw OptionError("", "expected 'fix ID group cfd/coupling every N keyword values ...' (keywords: " +
                                cfddem::join_names(keyword_names()) + ")");
    Settings s;
    const Option *last = nullptr;
    std::vector<const Option *> given;
    while (at_ < words_.size()) {
      const std::string &kw = words_[at_];
      const Option *o = at_ == 0 ? find_option("every") : (is_keyword(kw) ? find_option(kw) : nullptr);
      if (o == nullptr) unknown_keyword(kw, last);
      ++at_;
      const Given g = read(*o);
      o->apply(g, s, box_);
      given.push_back(o);
      last = o;
    }
    for (const auto &o : options())
      if (o.required && std::find(given.begin(), given.end(), &o) == given.end())
        throw OptionError("", "keyword '" + synopsis(o) + "' is required");
    s.config.grid = cfddem::Grid(s.cells, box_.lo, box_.hi);
    if (s.config.hele_shaw && s.cells[2] != 1)
      throw OptionError("hele-shaw", fmt::format("needs one cell across the gap (grid nz = 1), got nz = {}", s.cells[2]));
    return s;
  }

 private:
  [[noreturn]] void unknown_keyword(const std::string &word, const Option *last) const
  {
    // A number where a keyword should be: the keyword before it was given too many values.
    if (last && utils::is_double(word.c_str()))
      throw OptionError(last->name, fmt::format("'{}' is not a keyword, and '{}' takes no more values", word,
                                                last_form_));
    throw OptionError("", fmt::format("unknown keyword '{}' (use {}){}", word, cfddem::join_names(keyword_names()),
                                      hint(word, keyword_names())));
  }

  bool more() const { return at_ < words_.size(); }

  // The next word, or an error saying which value is missing and what the keyword takes.
  const std::string &next(const Option &o, const std::string &label, const std::string &form)
  {
    if (!more()) throw OptionError(o.name, fmt::format("missing {} (expected '{}')", label, form));
    return words_[at_++];
  }

  Value value(const Option &o, const Word &w, const std::string &label, const std::string &form)
  {
    Value v;
    v.text = next(o, label, form);
    const char *t = v.text.c_str();
    switch (w.kind) {
      case Kind::Integer: {
        long long n = 0;
        errno = 0;
        char *end = nullptr;
        bool ok = utils::is_integer(t);
        if (ok) n = std::strtoll(t, &end, 10);
        ok = ok && errno != ERANGE && end != t && *end == '\0' && w.range.contains(static_cast<double>(n));
        if (!ok)
          throw OptionError(o.name, fmt::format("{} must be an integer {}, got '{}'", label, w.range.text(true), v.text));
        v.integer = static_cast<int>(n);
        v.number = static_cast<double>(n);
        return v;
      }
      case Kind::RealOrVariable:
        if (v.text.size() > 2 && v.text.compare(0, 2, "v_") == 0) {
          v.variable = true;
          v.text = v.text.substr(2);
          return v;
        }
        [[fallthrough]];
      case Kind::Real: {
        const bool number = utils::is_double(t) && std::isfinite(std::atof(t));
        const std::string range = w.range.text();
        const std::string reason = w.range.reason.empty() ? "" : " (" + w.range.reason + ")";
        if (!number)
          throw OptionError(o.name, fmt::format("{} must be a number{}{}{}, got '{}'", label, range.empty() ? "" : " ",
                                                range, reason, v.text));
        v.number = std::atof(t);
        if (!w.range.contains(v.number))
          throw OptionError(o.name, fmt::format("{} must be {}{}, got '{}'", label, range, reason, v.text));
        return v;
      }
      case Kind::Choice:
        if (std::find(w.choices.begin(), w.choices.end(), v.text) == w.choices.end())
          throw OptionError(o.name, fmt::format("unknown {} '{}' (use {}){}", w.noun, v.text,
                                                cfddem::join_names(w.choices), hint(v.text, w.choices)));
        return v;
      case Kind::Model: {
        if (w.family->find(v.text) == nullptr) {
          std::vector<std::string> forms;
          for (const auto &m : w.family->variants) forms.push_back(variant_synopsis(m, false));
          throw OptionError(o.name, fmt::format("unknown {} '{}' (use {}){}", w.noun, v.text, cfddem::join_names(forms),
                                                hint(v.text, w.family->names())));
        }
        return v;
      }
      case Kind::Text:
        return v;
    }
    return v;
  }

  // Whether word would start option o (its first value accepts the word after it).
  bool starts(const Option &o, size_t at) const
  {
    if (o.words.empty() || o.words[0].kind != Kind::Model) return true;
    return at + 1 < words_.size() && o.words[0].family->find(words_[at + 1]) != nullptr;
  }

  Given read(const Option &o)
  {
    Given g;
    std::vector<const Pair *> pairs;
    for (const auto &p : o.pairs) pairs.push_back(&p);
    std::string form = synopsis(o);
    const Family *family = nullptr;
    for (const auto &w : o.words) {
      g.values.push_back(value(o, w, with_unit(w.name, w.unit), form));
      if (w.kind != Kind::Model) continue;
      family = w.family;
      g.variant = family->find(g.values.back().text);
      form = o.name;
      for (const auto &before : o.words) {
        if (&before == &w) break;
        form += " " + before.name;
      }
      form += " " + variant_synopsis(*g.variant, true);
      for (const auto &mw : g.variant->words)
        g.values.push_back(value(o, mw, with_unit(g.variant->name + " " + mw.name, mw.unit), form));
      for (const auto &p : g.variant->pairs) pairs.push_back(&p);
    }
    if (o.is_list) {
      while (more()) {
        const std::string &f = words_[at_];
        const bool item = std::find(o.list_item.choices.begin(), o.list_item.choices.end(), f) != o.list_item.choices.end();
        if (is_keyword(f) && (!item || starts(*find_option(f), at_))) break;
        if (!item)
          throw OptionError(o.name, fmt::format("unknown {} '{}' (use any of {}){}", o.list_item.noun, f,
                                                comma_list(o.list_item.choices), hint(f, o.list_item.choices)));
        g.list.push_back(f);
        ++at_;
      }
      if (g.list.empty()) throw OptionError(o.name, "list at least one of " + comma_list(o.list_item.choices));
    }
    while (more()) {
      const std::string &word = words_[at_];
      const Pair *pair = nullptr;
      for (const Pair *p : pairs)
        if (p->word == word) pair = p;
      if (pair == nullptr) {
        if (family && !is_keyword(word)) not_for_this_model(o, *family, *g.variant, word);
        break;
      }
      ++at_;
      std::vector<Value> values;
      for (const auto &w : pair->values)
        values.push_back(value(o, w, with_unit(pair->word + " " + w.name, w.unit), form));
      g.pairs.emplace_back(pair->word, values);
    }
    if (o.needs_a_pair && g.pairs.empty()) {
      std::vector<std::string> forms;
      for (const auto &p : o.pairs) forms.push_back(p.word + " " + p.values[0].name);
      std::string text;
      for (const auto &f : forms) text += (text.empty() ? "" : " and/or ") + f;
      throw OptionError(o.name, "expected " + text);
    }
    last_form_ = form;
    return g;
  }

  // A pair word another model of the family takes, given to one that does not take it.
  void not_for_this_model(const Option &o, const Family &family, const Variant &chosen, const std::string &word) const
  {
    std::vector<std::string> takers;
    for (const auto &v : family.variants)
      for (const auto &p : v.pairs)
        if (p.word == word) takers.push_back(v.name);
    if (takers.empty()) return;
    throw OptionError(o.name, fmt::format("'{}' does not apply to a {} {} (it applies to {})", word, chosen.name,
                                          family.subject, cfddem::join_names(takers)));
  }

  const std::vector<std::string> &words_;
  const Box &box_;
  size_t at_ = 0;
  std::string last_form_;    // synopsis of the keyword read last (with its model)
};

// ---- the doc table ----------------------------------------------------------------------------

std::string article(const std::string &noun)
{
  return std::string(noun.find_first_of("aeiou") == 0 ? "an " : "a ") + noun;
}

// "nx, ny, nz: integer in [1, 2147483647]"; consecutive words alike are stated once.
std::string accepted(const std::vector<Word> &words, const std::string &prefix = "")
{
  std::vector<std::string> parts;
  for (size_t i = 0; i < words.size();) {
    size_t j = i + 1;
    auto alike = [&](const Word &a, const Word &b) {
      return a.kind == b.kind && a.unit == b.unit && a.range.text() == b.range.text() && a.choices == b.choices &&
             a.kind != Kind::Model;
    };
    while (j < words.size() && alike(words[i], words[j])) ++j;
    std::string names;
    for (size_t k = i; k < j; ++k) names += (names.empty() ? "" : ", ") + prefix + words[k].name;
    const Word &w = words[i];
    const std::string unit = w.help.empty() && w.unit.empty() ? ""
                             : " (" + w.help + (w.help.empty() || w.unit.empty() ? "" : ", ") + w.unit + ")";
    const std::string reason = w.range.reason.empty() ? "" : " (" + w.range.reason + ")";
    switch (w.kind) {
      case Kind::Integer: parts.push_back(names + unit + ": integer " + w.range.text(true)); break;
      case Kind::Real:
        parts.push_back(names + unit + (w.range.text().empty() ? ": a number" : " " + w.range.text()) + reason);
        break;
      case Kind::RealOrVariable:
        parts.push_back(names + unit + " " + w.range.text() + reason + ", or v_name");
        break;
      case Kind::Choice: parts.push_back(names + ": " + cfddem::join_names(w.choices)); break;
      case Kind::Model: parts.push_back(names + ": " + article(w.noun) + ", below"); break;
      case Kind::Text: parts.push_back(names + ": a file name prefix"); break;
    }
    i = j;
  }
  std::string out;
  for (const auto &p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

std::string pairs_accepted(const std::vector<Pair> &pairs)
{
  std::string out;
  for (const auto &p : pairs) {
    std::string text = accepted(p.values, p.word + " ");
    if (!p.default_text.empty()) text += ", default " + p.default_text;
    out += (out.empty() ? "" : "; ") + text;
  }
  return out;
}

std::string join_cells(const std::string &a, const std::string &b)
{
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a + "; " + b;
}

std::string code(const std::string &text) { return text.empty() ? "" : "`" + text + "`"; }

// A default written as in an input is shown as code; one in parentheses is prose.
std::string default_cell(const std::string &text)
{
  if (!text.empty() && text.front() == '(') return text.substr(1, text.size() - 2);
  return code(text);
}


}    // namespace

// ---- public ------------------------------------------------------------------------------------

Settings parse(const std::vector<std::string> &words, const Box &box)
{
  return Parser(words, box).run();
}

std::vector<std::string> keyword_names()
{
  std::vector<std::string> out;
  for (const auto &o : options())
    if (o.name != "every") out.push_back(o.name);
  return out;
}

std::string markdown_table()
{
  std::string out = "| keyword | values | accepted | default | meaning |\n|---|---|---|---|---|\n";
  auto row = [&](const std::vector<std::string> &cells) {
    for (const auto &c : cells) out += c.empty() ? "| " : "| " + c + " ";
    out += "|\n";
  };
  for (const auto &o : options()) {
    const std::string form = synopsis(o);
    const std::string values = form.size() > o.name.size() ? form.substr(o.name.size() + 1) : "";
    // A model keyword: one row for the keyword, then one per model, after the words before it.
    const Family *family = nullptr;
    std::string before;
    for (const auto &w : o.words) {
      if (w.kind == Kind::Model) {
        family = w.family;
        break;
      }
      before += w.name + " ";
    }
    const std::string acc =
        o.is_list ? o.list_item.name + ": any of " + comma_list(o.list_item.choices) : accepted(o.words);
    row({code(o.name), code(values), join_cells(acc, pairs_accepted(o.pairs)), default_cell(o.default_text), o.help});
    if (!family) continue;
    for (const auto &v : family->variants) {
      const std::string help = v.traits.empty() ? v.help : v.help + "; " + v.traits;
      row({"", code(before + variant_synopsis(v, true)), join_cells(accepted(v.words), pairs_accepted(v.pairs)), "",
           help});
    }
  }
  return out;
}

std::string nearest_name(const std::string &word, const std::vector<std::string> &candidates)
{
  // Optimal string alignment distance (Levenshtein plus transpositions of neighbours).
  auto distance = [](const std::string &a, const std::string &b) {
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
    for (size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (size_t i = 1; i <= n; ++i)
      for (size_t j = 1; j <= m; ++j) {
        const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[n][m];
  };
  // A slip is about one edit in three letters; a one-letter word has no likely neighbour.
  const size_t limit = (word.size() + 1) / 3;
  std::string best;
  size_t best_distance = limit + 1;
  for (const auto &c : candidates) {
    const size_t dist = distance(word, c);
    if (dist < best_distance && dist < c.size()) {
      best = c;
      best_distance = dist;
    }
  }
  return best;
}

}    // namespace CfdCouplingOptions
}    // namespace LAMMPS_NS
