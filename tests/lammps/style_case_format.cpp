#include "style_case_format.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace style_case {

namespace {

const std::vector<std::string> kChecks = {"setup",   "run",  "newton", "restart",
                                          "restart_periodic", "data", "ranks", "reference"};

size_t edit_distance(const std::string &a, const std::string &b)
{
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); j++) row[j] = j;
  for (size_t i = 1; i <= a.size(); i++) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); j++) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string nearest(const std::string &word, const std::vector<std::string> &names)
{
  std::string best;
  size_t best_distance = 4;    // farther than 3 edits: no suggestion
  for (const auto &n : names) {
    const size_t d = edit_distance(word, n);
    if (d < best_distance) best_distance = d, best = n;
  }
  return best;
}

std::string joined(const std::vector<std::string> &names)
{
  std::string s;
  for (const auto &n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string unknown(const std::string &what, const std::string &word,
                    const std::vector<std::string> &names)
{
  const std::string hint = nearest(word, names);
  return "unknown " + what + " '" + word + "'" +
      (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; accepted: " + joined(names);
}

std::vector<std::string> words_of(const std::string &text)
{
  std::istringstream in(text);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

double number(const std::string &text, const std::string &key)
{
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception &) {
    used = 0;
  }
  if (used == 0 || text.find_first_not_of(" \t", used) != std::string::npos)
    throw std::runtime_error(key + " expects a number, got '" + text + "'");
  return v;
}

bool yes_no(const std::string &text, const std::string &key)
{
  if (text == "yes") return true;
  if (text == "no") return false;
  throw std::runtime_error(key + " expects yes or no, got '" + text + "'");
}

Expectation expectation(const std::string &line)
{
  const auto w = words_of(line);
  static const std::vector<std::string> ops = {">", "<", ">=", "<=", "=="};
  if (w.size() != 4 || (w[0] != "setup" && w[0] != "end"))
    throw std::runtime_error("expect line '" + line +
                             "': use 'setup|end EXPRESSION OP NUMBER', e.g. 'setup c_bonds[1] > 150'");
  if (std::find(ops.begin(), ops.end(), w[2]) == ops.end())
    throw std::runtime_error("expect line '" + line + "': " + unknown("operator", w[2], ops));
  return {w[0], w[1], w[2], number(w[3], "expect")};
}

std::string trim(const std::string &s)
{
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}    // namespace

bool Expectation::holds(double v) const
{
  if (op == ">") return v > bound;
  if (op == "<") return v < bound;
  if (op == ">=") return v >= bound;
  if (op == "<=") return v <= bound;
  return v == bound;
}

const std::vector<std::string> &known_checks() { return kChecks; }

Case parse_text(const std::string &text, const std::string &name, const std::string &where)
{
  Case c;
  c.name = name;
  c.path = where;
  std::map<std::string, std::function<void(const std::string &)>> keys = {
      {"description", [&](const std::string &v) { c.description = trim(v); }},
      {"packing", [&](const std::string &v) { c.packing = trim(v); }},
      {"boundary", [&](const std::string &v) { c.boundary = trim(v); }},
      {"pre_commands", [&](const std::string &v) { c.pre_commands = v; }},
      {"pair_commands", [&](const std::string &v) { c.pair_commands = v; }},
      {"commands", [&](const std::string &v) { c.commands = v; }},
      {"start_commands", [&](const std::string &v) { c.start_commands = v; }},
      {"reference_pair_commands", [&](const std::string &v) { c.reference_pair_commands = v; }},
      {"reference_commands", [&](const std::string &v) { c.reference_commands = v; }},
      {"reference_start_commands", [&](const std::string &v) { c.reference_start_commands = v; }},
      {"values", [&](const std::string &v) { c.values = words_of(v); }},
      {"expect",
       [&](const std::string &v) {
         std::istringstream lines(v);
         for (std::string l; std::getline(lines, l);)
           if (!trim(l).empty()) c.expectations.push_back(expectation(trim(l)));
       }},
      {"steps", [&](const std::string &v) { c.steps = static_cast<int>(number(v, "steps")); }},
      {"tolerance", [&](const std::string &v) { c.tolerance = number(v, "tolerance"); }},
      {"reference_tolerance",
       [&](const std::string &v) { c.reference_tolerance = number(v, "reference_tolerance"); }},
      {"min_change", [&](const std::string &v) { c.min_change = number(v, "min_change"); }},
      {"third_law", [&](const std::string &v) { c.third_law = yes_no(trim(v), "third_law"); }},
      {"repeatable_setup",
       [&](const std::string &v) { c.repeatable_setup = yes_no(trim(v), "repeatable_setup"); }},
      {"checks", [&](const std::string &v) { c.checks = words_of(v); }},
  };
  std::vector<std::string> key_names;
  for (const auto &k : keys) key_names.push_back(k.first);

  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::map<std::string, int> seen;
  for (size_t n = 0; n < lines.size(); n++) {
    const std::string &line = lines[n];
    const std::string at = where + ":" + std::to_string(n + 1) + ": ";
    if (trim(line).empty() || line[0] == '#') continue;
    if (line[0] == ' ' || line[0] == '\t')
      throw std::runtime_error(at + "indented line outside a block (a block starts with 'key: |')");
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw std::runtime_error(at + "expected 'key: value' or 'key: |', got '" + line + "'");
    const std::string key = trim(line.substr(0, colon));
    std::string value = trim(line.substr(colon + 1));
    if (!keys.count(key)) throw std::runtime_error(at + unknown("key", key, key_names));
    if (seen.count(key))
      throw std::runtime_error(at + "key '" + key + "' given twice (first on line " +
                               std::to_string(seen[key]) + ")");
    seen[key] = static_cast<int>(n + 1);
    if (value == "|") {
      // block: the following indented (or empty) lines, indentation removed
      value.clear();
      while (n + 1 < lines.size() &&
             (lines[n + 1].empty() || lines[n + 1][0] == ' ' || lines[n + 1][0] == '\t')) {
        const std::string &b = lines[++n];
        const auto start = b.find_first_not_of(" \t");
        if (start != std::string::npos) value += b.substr(start) + "\n";
      }
    }
    try {
      keys[key](value);
    } catch (const std::runtime_error &e) {
      throw std::runtime_error(at + e.what());
    }
  }
  const std::string at = where + ": ";
  if (c.checks.empty()) throw std::runtime_error(at + "no checks; accepted: " + joined(kChecks));
  for (const auto &check : c.checks)
    if (std::find(kChecks.begin(), kChecks.end(), check) == kChecks.end())
      throw std::runtime_error(at + unknown("check", check, kChecks));
  if (c.pair_commands.empty() && c.commands.empty())
    throw std::runtime_error(at + "neither pair_commands nor commands: nothing to test");
  const bool wants_reference =
      std::find(c.checks.begin(), c.checks.end(), "reference") != c.checks.end();
  if (wants_reference && c.reference_pair_commands.empty())
    throw std::runtime_error(at + "check 'reference' needs reference_pair_commands");
  const bool wants_periodic =
      std::find(c.checks.begin(), c.checks.end(), "restart_periodic") != c.checks.end();
  if (wants_periodic && c.packing.empty() &&
      c.pre_commands.find("${boundary}") == std::string::npos)
    throw std::runtime_error(at + "check 'restart_periodic' needs packing: or 'boundary "
                             "${boundary}' in pre_commands");
  if (c.steps < 2) throw std::runtime_error(at + "steps must be at least 2");
  return c;
}

Case parse_file(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read case file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_text(text.str(), std::filesystem::path(path).stem().string(), path);
}

}    // namespace style_case
