#pragma once
// The machine's limits, measured in the same run as a benchmark so that its figures read as a
// fraction of what these cores can do: memory bandwidth (a streaming copy) and the
// single-precision FMA peak. Hand-written loops: no library of the stack measures them.
namespace floc::cli {

// Bytes read + written per second by a copy of a 256 MiB buffer on `threads` threads, GB/s.
double CopyGbps(int threads, int repeats);
// Single-precision FMA peak of `threads` cores (2 flops per FMA lane), GFLOP/s: each thread runs
// independent chains of 16-float vector FMAs that the compiler keeps in registers.
double FmaGflops(int threads, int repeats);

}  // namespace floc::cli
