#include "floc/core/seed_name.h"

#include <fmt/format.h>

#include "floc/core/error.h"

namespace floc {

std::string SeedTag(int seed) { return seed == 0 ? "" : fmt::format("@{}", seed); }

std::string SeededName(const std::string& name, int seed) { return name + SeedTag(seed); }

SeededRun ParseSeededName(const std::string& seeded, const std::string& what) {
  const size_t at = seeded.find('@');
  SeededRun r;
  r.name = seeded.substr(0, at);
  if (at == std::string::npos) return r;
  const std::string k = seeded.substr(at + 1);
  // digits only, at most 9 (no sign, no overflow in stoi), and no leading zero: "@0" is not
  // how seed 0 is written
  if (k.empty() || k.size() > 9 || k.find_first_not_of("0123456789") != std::string::npos ||
      k[0] == '0')
    throw Error(fmt::format("{}: the seed '{}' after '@' is not a number k >= 1", what, k));
  r.seed = std::stoi(k);
  return r;
}

}  // namespace floc
