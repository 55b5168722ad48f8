#pragma once
// Process-wide tuning of glibc's allocator for tensor work.

namespace floc {

// Keeps freed tensor memory in the process instead of returning it to the kernel. By default
// glibc serves every block above its (adaptive, at most 32 MiB) mmap threshold with a fresh
// mmap and unmaps it on free, so each training step faults its tensors in again, page by page.
// Measured with `floc bench-models`, 2 threads: the faults took more than half of a CPU-preset
// step (multi-view 10.6 -> 21.5 samples/s, single-frame 35 -> 69 with the heap kept), and a
// paper-shape single-frame step (300 MB activations) took 18.4 s against 4.4 s with no block
// mapped on its own (about 18 % more peak memory). So: no mmap for any block (everything from
// the heap) and no trimming of the heap. MALLOC_MMAP_MAX_ or MALLOC_TRIM_THRESHOLD_ in the
// environment wins. Returns false where glibc refused a setting.
bool RetainFreedMemory();

}  // namespace floc
