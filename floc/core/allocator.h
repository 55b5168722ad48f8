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

// Tensors above the mmap threshold (the paper shapes' activations: 300 MB for a ResNet-50
// layer1 output at 16 x 640 x 480) are mapped fresh for each use, and faulting them in 4 KiB
// pages dominated a paper-shape training step: 18.4 s against 5.3 s per step with transparent
// huge pages (mono, batch 4, 2 threads, `floc bench-models`). glibc (2.35+) asks for huge pages
// when its tunable glibc.malloc.hugetlb=1 is set, which is read at process start: this re-runs
// the executable (/proc/self/exe, same arguments) with it added to GLIBC_TUNABLES, once. It
// returns only when the tunable is already there, when FLOC_NO_HUGEPAGES is set, or when the
// re-run cannot be made (the process then goes on without it).
void ReexecWithHugePages(char** argv);

}  // namespace floc
