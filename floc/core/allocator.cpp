#include "floc/core/allocator.h"

#include <malloc.h>

#include <cstdlib>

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

}  // namespace floc
