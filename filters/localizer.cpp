// The localizer registry: one entry per localizer. Adding one is a file with its class and
// factory (declared in localizer.h) and a line here.
#include "filters/localizer.h"

#include <fmt/format.h>

#include "floc/core/error.h"

namespace floc::filters {

const std::vector<LocalizerEntry>& Localizers() {
  static const std::vector<LocalizerEntry> entries = {
      {"histogram", "F3Loc's histogram filter over the DESDF grid (single frame: the argmax)", "",
       false, false, &MakeHistogramLocalizer},
      {"mcl", "Monte Carlo localization (particles on the free cells)", "MCL", true, true,
       &MakeMclLocalizer},
  };
  return entries;
}

const LocalizerEntry& FindLocalizer(const std::string& name, const std::string& where) {
  std::string known;
  for (const LocalizerEntry& e : Localizers()) {
    if (name == e.name) return e;
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  throw Error(fmt::format("{}{}unknown localizer '{}' (known: {})", where,
                          where.empty() ? "" : ": ", name, known));
}

std::vector<std::string> LocalizerNames() {
  std::vector<std::string> names;
  for (const LocalizerEntry& e : Localizers()) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<Localizer> MakeLocalizer(const LocalizerOptions& o, const GridSpec& grid,
                                         std::vector<uint8_t> free_cells) {
  return FindLocalizer(o.method).make(o, grid, std::move(free_cells));
}

}  // namespace floc::filters
