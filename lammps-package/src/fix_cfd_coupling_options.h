// The keywords of fix cfd/coupling, declared once (fix_cfd_coupling_options.cpp): each with its
// grammar (the words it takes and their types), unit, default, accepted values or range and a
// line of help. The one declaration gives the parser, its error messages (naming the keyword
// and what it accepts, with a "did you mean" for a misspelt name) and the keyword table of the
// doc page (markdown_table(); a test keeps doc/fix_cfd_coupling.md equal to it). The model
// families (rheology, drag, voidfraction, solver) come from the coupler's registries
// (cfddem/model_info.h), so a new model needs no change here.
//
// Nothing here depends on a LAMMPS instance: FixCfdCoupling hands the words over and turns an
// OptionError into error->all().
#ifndef CFDDEM_FIX_CFD_COUPLING_OPTIONS_H
#define CFDDEM_FIX_CFD_COUPLING_OPTIONS_H

#include "cfddem/coupler.h"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace LAMMPS_NS {
namespace CfdCouplingOptions {

// What the keywords set: the coupler's configuration and the fix's own settings.
struct Settings {
  cfddem::CouplerConfig config;                  // config.grid from cells and the box
  int every = 1;                                 // coupling interval N (DEM steps)
  std::array<int, 3> cells{{0, 0, 0}};
  bool gravity_given = false;                    // 'gravity' keyword, else fix gravity
  bool frozen = false;
  int vtk_every = 0;                             // DEM steps between .vti files, 0: off
  std::string vtk_prefix;
  std::array<std::string, 6> inlet_variable;     // per face: equal-style variable name, or empty
  std::array<bool, 6> face_given{};              // faces with an inlet, outlet or wall keyword
};

// The simulation box (m) the grid covers; patches and the Hele-Shaw gap are checked against it.
struct Box {
  std::array<double, 3> lo, hi;
};

// A bad input. keyword: the keyword it concerns (empty: the command as a whole).
class OptionError : public std::runtime_error {
 public:
  OptionError(std::string keyword, const std::string &message)
      : std::runtime_error(message), keyword_(std::move(keyword))
  {
  }
  const std::string &keyword() const { return keyword_; }

 private:
  std::string keyword_;
};

// Parses the words after the style name, "every N keyword values ...". Throws OptionError.
Settings parse(const std::vector<std::string> &words, const Box &box);

// The keywords in declaration order (every, which comes first, left out).
std::vector<std::string> keyword_names();

// The keyword table of the doc page, in markdown, from the declaration.
std::string markdown_table();

// The name among candidates nearest to word in edit distance (a swap of two neighbouring
// letters counts as one edit), if it is close enough to be a likely slip; else empty.
std::string nearest_name(const std::string &word, const std::vector<std::string> &candidates);

}    // namespace CfdCouplingOptions
}    // namespace LAMMPS_NS

#endif
