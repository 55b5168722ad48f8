#include "floc/core/allocator.h"

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace floc {

bool RetainFreedMemory() {
  bool ok = true;
  // glibc caps M_MMAP_THRESHOLD at HEAP_MAX_SIZE / 2 (32 MiB on 64-bit systems).
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") == nullptr)
    ok = mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1 && ok;
  if (std::getenv("MALLOC_TRIM_THRESHOLD_") == nullptr)
    ok = mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024) == 1 && ok;
  return ok;
}

void ReexecWithHugePages(char** argv) {
  // FLOC_NO_HUGEPAGES: the user's opt-out; FLOC_HUGEPAGES_REEXEC: this is the re-run.
  if (std::getenv("FLOC_NO_HUGEPAGES") != nullptr ||
      std::getenv("FLOC_HUGEPAGES_REEXEC") != nullptr)
    return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables != nullptr ? tunables : "";
  if (current.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string wanted =
      current.empty() ? "glibc.malloc.hugetlb=1" : current + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  setenv("FLOC_HUGEPAGES_REEXEC", "1", 1);  // never twice, whatever the re-run's glibc makes of it
  execv("/proc/self/exe", argv);
  // Still here: the re-run failed; go on as we are.
  unsetenv("FLOC_HUGEPAGES_REEXEC");
  if (tunables != nullptr) {
    setenv("GLIBC_TUNABLES", current.c_str(), 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
}

}  // namespace floc
