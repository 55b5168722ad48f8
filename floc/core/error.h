#pragma once
// Two kinds of failure, kept apart as Ceres does (CHECK for bugs, a message for user errors):
// - floc::Error: bad input (bad config, missing or malformed file, out-of-range value). Libraries
//   throw it with a message naming the file, line or key at fault; floc/cli prints that one line
//   and exits 1.
// - floc::InternalError, thrown by FLOC_CHECK: a violated contract inside the code, i.e. a bug.
//   floc/cli says so and exits 2.
#include <stdexcept>
#include <string>

namespace floc {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

namespace detail {
[[noreturn]] inline void FailCheck(const char* condition, const char* file, int line,
                                   const std::string& message) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) + ": check '" + condition +
                      "' failed" + (message.empty() ? "" : ": " + message));
}
}  // namespace detail

}  // namespace floc

// A contract of the code (never bad input): FLOC_CHECK(v.size() == n, "rays for " + name).
#define FLOC_CHECK(condition, message)                                                      \
  do {                                                                                      \
    if (!(condition)) ::floc::detail::FailCheck(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
