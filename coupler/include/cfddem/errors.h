// Errors of the coupler library.
//   ConfigError: the user asked for something invalid (unknown model name, K <= 0, ...).
//   SolverError: a numerical failure with numbers (no convergence, non-finite state).
// CFDDEM_CHECK(cond, ConfigError, "message " << value) throws with a formatted message.
#ifndef CFDDEM_ERRORS_H
#define CFDDEM_ERRORS_H

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfddem {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "a, b or c": for messages that list the accepted values.
inline std::string join_names(const std::vector<std::string> &names)
{
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += (i + 1 == names.size()) ? " or " : ", ";
    out += names[i];
  }
  return out;
}

}    // namespace cfddem

#define CFDDEM_CHECK(cond, ErrorType, message)                                             \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::ostringstream cfddem_check_os_;                                                  \
      cfddem_check_os_ << message;                                                          \
      throw ErrorType(cfddem_check_os_.str());                                              \
    }                                                                                       \
  } while (0)

#endif
