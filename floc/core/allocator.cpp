#include "floc/core/allocator.h"

#include <malloc.h>

#include <cstdlib>

namespace floc {

bool RetainFreedMemory() {
  bool ok = true;
  if (std::getenv("MALLOC_MMAP_MAX_") == nullptr) ok = mallopt(M_MMAP_MAX, 0) == 1 && ok;
  if (std::getenv("MALLOC_TRIM_THRESHOLD_") == nullptr)
    ok = mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024) == 1 && ok;
  return ok;
}

}  // namespace floc
