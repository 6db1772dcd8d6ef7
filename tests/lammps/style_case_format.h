// Style test cases as data: the parsed form of one tests/lammps/style_cases/*.case file (the
// format is described in tests/README.md, "Style cases"). Parsing knows nothing of LAMMPS.
#ifndef CFDDEM_TESTS_STYLE_CASE_FORMAT_H
#define CFDDEM_TESTS_STYLE_CASE_FORMAT_H

#include <string>
#include <vector>

namespace style_case {

// "WHEN EXPRESSION OP BOUND": an equal-style expression checked after setup or at the end.
struct Expectation {
  std::string when;          // "setup" or "end"
  std::string expression;    // e.g. c_bonds[1]
  std::string op;            // > < >= <= ==
  double bound = 0.0;
  bool holds(double value) const;
};

struct Case {
  std::string name;    // file stem
  std::string path;
  std::string description;
  // "NX NY NZ [types N] [speed V]": gran_test::packing_setup before pre_commands; empty: none
  std::string packing;
  std::string boundary = "p p p";
  std::string pre_commands;
  std::string pair_commands;
  std::string commands;
  std::string start_commands;
  std::string reference_pair_commands;
  std::string reference_commands;
  std::string reference_start_commands;
  std::vector<std::string> values;    // equal-style expressions compared like the forces
  std::vector<Expectation> expectations;
  int steps = 200;
  double tolerance = 1e-10;
  double reference_tolerance = 1e-10;
  double min_change = 1e-4;
  bool third_law = true;
  bool repeatable_setup = true;    // a second `run 0` gives the forces of the first
  std::vector<std::string> checks;
};

// The check names a case can list, in the order they run.
const std::vector<std::string> &known_checks();

// Parses one case file; throws std::runtime_error naming the file, the line and what is
// accepted when it cannot.
Case parse_file(const std::string &path);
Case parse_text(const std::string &text, const std::string &name, const std::string &where);

}    // namespace style_case

#endif
