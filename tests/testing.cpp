#include "tests/testing.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "floc/core/error.h"

namespace floc::testing {
namespace fs = std::filesystem;

namespace {
// The folders TempDir made, removed when the test binary exits (FLOC_KEEP_TEST_DIRS=1 keeps
// them for a look after a failure).
struct Made {
  std::vector<fs::path> dirs;
  ~Made() {
    const char* keep = std::getenv("FLOC_KEEP_TEST_DIRS");
    if (keep && *keep && std::string(keep) != "0") return;
    std::error_code ec;
    for (const fs::path& p : dirs) fs::remove_all(p, ec);
  }
};
Made& MadeDirs() {
  static Made made;
  return made;
}
}  // namespace

std::string TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path p =
      fs::temp_directory_path() /
      ("floc_test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  {
    static std::mutex mu;
    std::lock_guard<std::mutex> lock(mu);
    MadeDirs().dirs.push_back(p);
  }
  return p.string();
}

std::string GoldenDir() {
  const char* env = std::getenv("FLOC_GOLDEN_DIR");
#ifndef FLOC_DEFAULT_GOLDEN_DIR
#define FLOC_DEFAULT_GOLDEN_DIR "tests/golden"
#endif
  // The repository's own fixtures unless FLOC_GOLDEN_DIR points elsewhere (e.g. a full set).
  const std::string dir = env && *env ? env : FLOC_DEFAULT_GOLDEN_DIR;
  if (!fs::is_directory(dir + "/f3loc")) {
    throw Error("parity fixtures not found: '" + dir + "/f3loc' (set FLOC_GOLDEN_DIR)");
  }
  return dir;
}

int CountEntries(const std::string& dir) {
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it)
    ++n;
  return n;
}

}  // namespace floc::testing
