#pragma once
// User-facing errors: bad input, bad config, missing files. Libraries throw floc::Error with
// a message naming the file, line or key at fault; only floc/cli catches it.
#include <stdexcept>
#include <string>

namespace floc {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace floc
