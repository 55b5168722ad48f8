#pragma once
// Data-parallel training across processes and machines with PyTorch's own c10d engine
// (ProcessGroupGloo over a TCPStore): parameter broadcast from rank 0, bucketed gradient
// all-reduce, metric reductions and gathers. World size 1 makes every call a no-op, so the
// training loops run the same code on one process.
//
// A rank that dies: its peers' next collective fails (the TCP connection closes; a stalled peer
// hits the timeout) and they exit with an error naming the lost rank, found from the per-rank
// heartbeats every rank writes to the store.
#include <torch/torch.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "floc/dist/dist_options.h"

namespace c10d {
class Store;
class ProcessGroupGloo;
}  // namespace c10d

namespace floc::dist {

class Distributed {
 public:
  explicit Distributed(const DistOptions& options);
  ~Distributed();
  Distributed(const Distributed&) = delete;
  Distributed& operator=(const Distributed&) = delete;

  int rank() const { return options_.rank; }
  int world() const { return options_.world_size; }
  bool main() const { return options_.rank == 0; }
  bool active() const { return options_.world_size > 1; }

  // Copies rank 0's values into every rank's tensors (parameters and buffers at start).
  void Broadcast(const std::vector<torch::Tensor>& tensors);
  // Sums the tensors over ranks in place, in flat buckets of at most bucket_bytes.
  void AllReduceSum(const std::vector<torch::Tensor>& tensors, size_t bucket_bytes = 25u << 20);
  std::vector<double> AllReduceSum(const std::vector<double>& values);
  // One data-parallel step's gradients: each rank's gradient of its slice's mean loss, weighted
  // by its share local_n / global_n of the global batch, summed over the ranks (undefined
  // gradients become zeros so that every rank sends the same tensors). No-op on one process.
  void ReduceGradients(const std::vector<torch::Tensor>& params, int64_t local_n, int64_t global_n);
  // Concatenates every rank's rows (dim 0; sizes may differ) in rank order.
  torch::Tensor AllGatherRows(const torch::Tensor& rows);
  void Barrier();

 private:
  void Check(const std::exception& e, const char* what) const;  // rethrows naming lost ranks
  void Heartbeat();
  DistOptions options_;
  c10::intrusive_ptr<c10d::Store> store_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> pg_;
  std::atomic<bool> stop_{false};
  std::thread heartbeat_;
};

}  // namespace floc::dist
