#pragma once
// A JSON file read whole (results, summaries): a missing file or text that is not JSON is a
// floc::Error naming the file, never a bare parser exception.
#include <nlohmann/json.hpp>
#include <string>

namespace floc {

nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace floc
