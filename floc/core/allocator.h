#pragma once
// Process-wide tuning of glibc's allocator for tensor work.

namespace floc {

// Keeps freed tensor memory in the process instead of returning it to the kernel. By default
// glibc serves every block above its (adaptive) mmap threshold with a fresh mmap and unmaps it
// on free, so each training step touches new zero pages: the page faults took more than half
// of a CPU-preset training step (measured with `floc bench-models`: multi-view 10.6 -> 21.5
// samples/s, single-frame 35 -> 69 at 2 threads). This raises the mmap threshold to glibc's
// maximum (32 MiB; larger blocks are still mapped per use) and stops trimming the heap. A
// MALLOC_MMAP_THRESHOLD_ or MALLOC_TRIM_THRESHOLD_ in the environment wins. Returns false
// where glibc refused a setting.
bool RetainFreedMemory();

}  // namespace floc
