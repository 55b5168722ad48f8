#pragma once
// A rule between fields of an options struct that its values break: the key it belongs to
// (relative to the map the struct is read from; dotted for a nested one) and what is wrong.
// Each options struct with such rules has one Validate(const Options&) -> std::vector<
// OptionProblem> beside its loader: the loader checks it once after reading (ConfigNode::Check
// names the file and line), code that sets a field afterwards (what a model or a dataset
// decides) checks it again, and code handed options built in code checks them with
// ThrowIfProblem, so that each rule is written once.
#include <string>
#include <vector>

#include "floc/core/error.h"

namespace floc {

struct OptionProblem {
  std::string key, message;
};

// Throws the first of `problems` as "WHAT: KEY MESSAGE"; nothing when empty.
inline void ThrowIfProblem(const std::vector<OptionProblem>& problems, const std::string& what) {
  if (!problems.empty())
    throw Error(what + ": " + problems.front().key + " " + problems.front().message);
}

}  // namespace floc
