// Always-on invariant checks (docs/style.md "Errors"): a violated internal invariant is a bug,
// reported with the condition, file and line. Bad *user input* never goes through here;
// it raises stereodock::InputError (common/errors.h) instead.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace stereodock {

/// Thrown when an internal invariant does not hold. Indicates a bug, not bad input.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line,
                                     const std::string& message) {
  std::ostringstream os;
  os << file << ":" << line << ": check failed: " << condition;
  if (!message.empty()) os << " (" << message << ")";
  throw InvariantError(os.str());
}
}  // namespace internal

}  // namespace stereodock

/// STEREODOCK_CHECK(cond) / STEREODOCK_CHECK_MSG(cond, msg): always on, also in Release.
#define STEREODOCK_CHECK(cond)                                                  \
  do {                                                                          \
    if (!(cond)) ::stereodock::internal::CheckFailed(#cond, __FILE__, __LINE__, ""); \
  } while (false)

#define STEREODOCK_CHECK_MSG(cond, msg)                                         \
  do {                                                                          \
    if (!(cond)) {                                                              \
      std::ostringstream stereodock_check_os_;                                  \
      stereodock_check_os_ << msg;                                              \
      ::stereodock::internal::CheckFailed(#cond, __FILE__, __LINE__,            \
                                          stereodock_check_os_.str());          \
    }                                                                           \
  } while (false)
