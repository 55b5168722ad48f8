#pragma once
// The pre-training methods by name: one line each in method_registry.cpp. The registry is an
// explicit table, not static self-registration (a static library's unreferenced registrars are
// dropped by the linker).
#include <memory>
#include <string>
#include <vector>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct MethodEntry {
  const char* name;  // the value of `method:` and the name of the method's YAML section
  const char* what;  // one line: what it trains
  // Parses and checks the method's section (an empty map when the config has none) against the
  // shared options, which are loaded first.
  std::shared_ptr<const MethodSpec> (*load)(const ConfigNode& section,
                                            const PretrainOptions& common);
};

const std::vector<MethodEntry>& PretrainMethods();
// The entry called `name`; throws naming the known methods when there is none.
const MethodEntry& FindPretrainMethod(const std::string& name);

}  // namespace floc::pretrain
