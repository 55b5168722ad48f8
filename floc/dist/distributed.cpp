#include "floc/dist/distributed.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "floc/core/error.h"

namespace floc::dist {
namespace {

using Clock = std::chrono::system_clock;
constexpr auto kBeat = std::chrono::milliseconds(1000);

int EnvInt(const char* name, int fallback, int lo, int hi) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end || x < lo || x > hi)
    throw Error(
        fmt::format("environment: {}='{}' must be an integer in [{}, {}]", name, v, lo, hi));
  return static_cast<int>(x);
}

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch())
      .count();
}

std::vector<uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

DistOptions DistOptionsFromEnv() {
  DistOptions o;
  o.world_size = EnvInt("WORLD_SIZE", 1, 1, 65536);
  o.rank = EnvInt("RANK", 0, 0, o.world_size - 1);
  if (const char* a = std::getenv("MASTER_ADDR"); a && *a) o.master_addr = a;
  o.master_port = EnvInt("MASTER_PORT", o.master_port, 1, 65535);
  o.timeout_s = EnvInt("FLOC_DIST_TIMEOUT_S", static_cast<int>(o.timeout_s), 1, 86400);
  return o;
}

Distributed::Distributed(const DistOptions& o) : options_(o) {
  if (o.world_size <= 1) return;
  if (o.rank < 0 || o.rank >= o.world_size)
    throw Error(fmt::format("distributed: rank {} outside world size {}", o.rank, o.world_size));
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000));
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<uint16_t>(o.master_port);
    so.isServer = o.rank == 0;
    so.numWorkers = o.world_size;
    so.waitWorkers = true;
    so.timeout = timeout;
    store_ = c10::make_intrusive<c10d::TCPStore>(o.master_addr, so);
    auto po = c10d::ProcessGroupGloo::Options::create(timeout);
    po->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(
        o.master_addr == "localhost" ? "127.0.0.1" : o.master_addr));
    po->threads = 1;
    pg_ = c10::make_intrusive<c10d::ProcessGroupGloo>(store_, o.rank, o.world_size, po);
  } catch (const std::exception& e) {
    throw Error(fmt::format("distributed: rank {} of {} could not join {}:{} within {:.0f} s: {}",
                            o.rank, o.world_size, o.master_addr, o.master_port, o.timeout_s,
                            e.what()));
  }
  store_->set(fmt::format("floc/hb/{}", o.rank), Bytes(std::to_string(NowMs())));
  heartbeat_ = std::thread([this] { Heartbeat(); });
  spdlog::info("distributed: rank {} of {} joined {}:{} (gloo)", o.rank, o.world_size,
               o.master_addr, o.master_port);
}

Distributed::~Distributed() {
  stop_ = true;
  if (heartbeat_.joinable()) heartbeat_.join();
}

void Distributed::Heartbeat() {
  // Each rank refreshes floc/hb/<rank> with its clock; a failed collective reads them to name
  // the rank that stopped. The store lives in rank 0, so its loss ends the heartbeats too.
  while (!stop_) {
    for (int i = 0; i < 10 && !stop_; ++i) std::this_thread::sleep_for(kBeat / 10);
    try {
      store_->set(fmt::format("floc/hb/{}", options_.rank), Bytes(std::to_string(NowMs())));
    } catch (const std::exception&) {
      return;  // the store (rank 0) is gone; the next collective reports it
    }
  }
}

void Distributed::Check(const std::exception& e, const char* what) const {
  // A peer that died has stopped refreshing its heartbeat: wait until one is stale (up to
  // 6 beats), then name every stale rank. The store lives in rank 0; if it no longer answers,
  // rank 0 is the one lost.
  std::vector<std::string> lost;
  const int64_t beat = std::chrono::duration_cast<std::chrono::milliseconds>(kBeat).count();
  for (int attempt = 0; attempt < 12 && lost.empty(); ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(kBeat / 2);
    try {
      const int64_t now = NowMs();
      for (int r = 0; r < options_.world_size; ++r) {
        if (r == options_.rank) continue;
        const auto v = store_->get(fmt::format("floc/hb/{}", r));
        const int64_t last = std::stoll(std::string(v.begin(), v.end()));
        if (now - last > 3 * beat)
          lost.push_back(
              fmt::format("rank {} (no heartbeat for {:.1f} s)", r, (now - last) / 1000.0));
      }
    } catch (const std::exception&) {
      lost.push_back("rank 0 (it hosts the store, which no longer answers)");
    }
  }
  std::string who =
      lost.empty() ? std::string("a peer (connection lost, every heartbeat still fresh)") : "";
  for (size_t i = 0; i < lost.size(); ++i) who += (i ? ", " : "") + lost[i];
  throw Error(fmt::format("distributed: rank {}: {} failed; lost {}: {}", options_.rank, what, who,
                          e.what()));
}

void Distributed::Broadcast(const std::vector<torch::Tensor>& tensors) {
  if (!active()) return;
  try {
    for (const auto& t : tensors) {
      std::vector<at::Tensor> v = {t.detach().contiguous()};
      pg_->broadcast(v)->wait();
      if (!t.is_contiguous() || v[0].data_ptr() != t.data_ptr()) t.detach().copy_(v[0]);
    }
  } catch (const std::exception& e) {
    Check(e, "broadcast");
  }
}

void Distributed::AllReduceSum(const std::vector<torch::Tensor>& tensors, size_t bucket_bytes) {
  if (!active()) return;
  try {
    // Buckets of consecutive tensors of one dtype, flattened into one buffer each.
    size_t i = 0;
    while (i < tensors.size()) {
      size_t j = i, bytes = 0;
      while (j < tensors.size() && tensors[j].scalar_type() == tensors[i].scalar_type() &&
             (j == i || bytes + tensors[j].nbytes() <= bucket_bytes)) {
        bytes += tensors[j].nbytes();
        ++j;
      }
      std::vector<torch::Tensor> flat;
      for (size_t k = i; k < j; ++k) flat.push_back(tensors[k].detach().reshape({-1}));
      std::vector<at::Tensor> buf = {torch::cat(flat)};
      pg_->allreduce(buf)->wait();
      int64_t off = 0;
      for (size_t k = i; k < j; ++k) {
        const int64_t n = tensors[k].numel();
        tensors[k].detach().copy_(buf[0].narrow(0, off, n).view(tensors[k].sizes()));
        off += n;
      }
      i = j;
    }
  } catch (const floc::Error&) {
    throw;
  } catch (const std::exception& e) {
    Check(e, "all-reduce");
  }
}

std::vector<double> Distributed::AllReduceSum(const std::vector<double>& values) {
  if (!active() || values.empty()) return values;
  torch::Tensor t = torch::tensor(values, torch::kDouble);
  AllReduceSum({t});
  return std::vector<double>(t.data_ptr<double>(), t.data_ptr<double>() + t.numel());
}

void Distributed::ReduceGradients(const std::vector<torch::Tensor>& params, int64_t local_n,
                                  int64_t global_n) {
  if (!active()) return;
  std::vector<torch::Tensor> grads;
  for (const auto& p : params) {
    torch::Tensor& g = const_cast<torch::Tensor&>(p).mutable_grad();
    if (!g.defined()) g = torch::zeros_like(p);
    if (local_n == 0) g.zero_();
    g.mul_(static_cast<double>(local_n) / static_cast<double>(global_n));
    grads.push_back(g);
  }
  AllReduceSum(grads);
}

torch::Tensor Distributed::AllGatherRows(const torch::Tensor& rows) {
  if (!active()) return rows;
  try {
    // Sizes first, then rows padded to the largest count.
    std::vector<double> counts(options_.world_size, 0.0);
    counts[options_.rank] = static_cast<double>(rows.size(0));
    counts = AllReduceSum(counts);
    int64_t most = 0;
    for (double c : counts) most = std::max<int64_t>(most, static_cast<int64_t>(c));
    std::vector<int64_t> shape = rows.sizes().vec();
    shape[0] = most;
    torch::Tensor padded = torch::zeros(shape, rows.options());
    padded.narrow(0, 0, rows.size(0)).copy_(rows);
    std::vector<std::vector<at::Tensor>> out(1);
    for (int r = 0; r < options_.world_size; ++r) out[0].push_back(torch::empty_like(padded));
    std::vector<at::Tensor> in = {padded};
    pg_->allgather(out, in)->wait();
    std::vector<torch::Tensor> parts;
    for (int r = 0; r < options_.world_size; ++r)
      parts.push_back(out[0][r].narrow(0, 0, static_cast<int64_t>(counts[r])));
    return torch::cat(parts);
  } catch (const floc::Error&) {
    throw;
  } catch (const std::exception& e) {
    Check(e, "all-gather");
  }
  return {};
}

void Distributed::Barrier() {
  if (!active()) return;
  try {
    pg_->barrier()->wait();
  } catch (const std::exception& e) {
    Check(e, "barrier");
  }
}

}  // namespace floc::dist
