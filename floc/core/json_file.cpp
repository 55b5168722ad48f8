#include "floc/core/json_file.h"

#include <fmt/format.h>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc {

nlohmann::json ReadJsonFile(const std::string& path) {
  if (!FileExists(path)) throw Error(path + ": no such file");
  try {
    return nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not JSON ({})", path, e.what()));
  }
}

}  // namespace floc
