#include "floc/models/train_state.h"

#include <ATen/CPUGeneratorImpl.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::models {

torch::Tensor BytesTensor(const std::string& bytes) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(bytes.size())}, torch::kUInt8);
  if (!bytes.empty()) std::memcpy(t.data_ptr<uint8_t>(), bytes.data(), bytes.size());
  return t;
}

std::string TensorBytes(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kUInt8);
  return std::string(reinterpret_cast<const char*>(c.data_ptr<uint8_t>()),
                     static_cast<size_t>(c.numel()));
}

std::string SerializeOptimizer(torch::optim::Optimizer& opt) {
  std::ostringstream ss;
  torch::serialize::OutputArchive a;
  opt.save(a);
  a.save_to(ss);
  return ss.str();
}

void RestoreOptimizer(torch::optim::Optimizer& opt, const std::string& bytes) {
  std::istringstream ss(bytes);
  torch::serialize::InputArchive a;
  a.load_from(ss);
  opt.load(a);
}

std::string GeneratorState(const at::Generator& gen) { return TensorBytes(gen.get_state()); }

void SetGeneratorState(at::Generator& gen, const std::string& bytes) {
  gen.set_state(BytesTensor(bytes));
}

std::string TorchRngState() { return GeneratorState(at::detail::getDefaultCPUGenerator()); }

void SetTorchRngState(const std::string& bytes) {
  at::Generator g = at::detail::getDefaultCPUGenerator();
  SetGeneratorState(g, bytes);
}

std::string EngineState(const std::mt19937_64& engine) {
  std::ostringstream ss;
  ss << engine;
  return ss.str();
}

void SetEngineState(std::mt19937_64& engine, const std::string& bytes) {
  std::istringstream ss(bytes);
  ss >> engine;
  if (!ss) throw Error("not the state of a random-number engine");
}

void CheckRunFolder(const std::string& run_dir, bool resume) {
  const bool has_last = FileExists(run_dir + "/last.pt");
  if (!resume && has_last)
    throw Error(
        fmt::format("{}: holds a run already (last.pt); pass --resume or another --out", run_dir));
  if (resume && !has_last) throw Error(fmt::format("{}: nothing to resume (no last.pt)", run_dir));
}

void PutRunProgress(const RunProgress& p, double seconds, torch::optim::Optimizer& opt,
                    TensorDict* d) {
  (*d)["meta.optimizer"] = BytesTensor(SerializeOptimizer(opt));
  (*d)["meta.torch_rng"] = BytesTensor(TorchRngState());
  (*d)["meta.best_val_loss"] = torch::tensor(p.plateau.best, torch::kDouble);
  (*d)["meta.best_epoch"] = torch::tensor(static_cast<int64_t>(p.plateau.best_epoch));
  (*d)["meta.train_loss"] = torch::tensor(p.last_train_loss, torch::kDouble);
  (*d)["meta.images"] = torch::tensor(p.images, torch::kDouble);
  (*d)["meta.train_seconds"] = torch::tensor(p.train_seconds, torch::kDouble);
  (*d)["meta.seconds"] = torch::tensor(seconds, torch::kDouble);
}

RunProgress RestoreRunProgress(const TensorDict& d, const std::string& path,
                               torch::optim::Optimizer& opt) {
  auto need = [&](const char* key) -> const torch::Tensor& { return NeedKey(d, key, path); };
  RestoreOptimizer(opt, TensorBytes(need("meta.optimizer")));
  SetTorchRngState(TensorBytes(need("meta.torch_rng")));
  RunProgress p;
  p.plateau.best = need("meta.best_val_loss").item<double>();
  p.plateau.best_epoch = static_cast<int>(need("meta.best_epoch").item<int64_t>());
  p.plateau.epochs = static_cast<int>(need("meta.epoch").item<int64_t>()) + 1;
  p.last_train_loss = need("meta.train_loss").item<double>();
  p.last_val_loss = need("meta.val_loss").item<double>();
  p.images = need("meta.images").item<double>();
  p.train_seconds = need("meta.train_seconds").item<double>();
  p.seconds = need("meta.seconds").item<double>();
  return p;
}

RunSummary SummarizeRun(const RunProgress& p, int patience, int max_epochs, double seconds) {
  RunSummary s;
  s.epochs_run = p.plateau.epochs;
  s.best_epoch = p.plateau.best_epoch;
  s.best_val_loss = p.plateau.best;
  s.last_train_loss = p.last_train_loss;
  s.last_val_loss = p.last_val_loss;
  s.converged = p.plateau.Converged(patience);
  s.convergence = p.plateau.ConvergenceText(patience, p.last_val_loss);
  s.stopped_early = p.plateau.ShouldStop(patience) && p.plateau.epochs < max_epochs;
  s.seconds = seconds;
  s.items_per_second = p.images / std::max(p.train_seconds, 1e-9);
  return s;
}

nlohmann::json RunSummaryJson(const RunSummary& s, const std::string& rate_key) {
  return {{"epochs_run", s.epochs_run},       {"best_epoch", s.best_epoch},
          {"best_metric", -s.best_val_loss},  {"best_metric_name", "-val_loss"},
          {"best_val_loss", s.best_val_loss}, {"converged", s.converged},
          {"stopped_early", s.stopped_early}, {"last_train_loss", s.last_train_loss},
          {"last_val_loss", s.last_val_loss}, {"seconds", s.seconds},
          {rate_key, s.items_per_second}};
}

std::string RunSummaryLine(const RunSummary& s, const std::string& unit,
                           const std::string& out_dir) {
  return fmt::format(
      "{} epochs in {:.1f} s ({:.1f} {}/s); best val loss {:.4f} at epoch {} (from 0) -> "
      "{}/best.pt; {}",
      s.epochs_run, s.seconds, s.items_per_second, unit, s.best_val_loss, s.best_epoch, out_dir,
      s.convergence);
}

const torch::Tensor& NeedKey(const TensorDict& dict, const std::string& key,
                             const std::string& path) {
  const auto it = dict.find(key);
  if (it == dict.end()) {
    throw Error(
        fmt::format("{}: has no '{}' (a checkpoint of an older build cannot be resumed: "
                    "remove its run folder to train again)",
                    path, key));
  }
  return it->second;
}

}  // namespace floc::models
