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

std::string BeginRunFolder(const std::string& run_dir, const std::string& resolved_yaml,
                           bool resume, uint64_t seed) {
  MakeDirs(run_dir);
  CheckRunFolder(run_dir, resume);
  if (!resume) WriteFileAtomic(run_dir + "/config.yaml", resolved_yaml);
  torch::manual_seed(seed);
  return run_dir + "/last.pt";
}

void PutRunRecord(const RunRecord& r, torch::optim::Optimizer& opt, TensorDict* d) {
  (*d)["meta.optimizer"] = BytesTensor(SerializeOptimizer(opt));
  (*d)["meta.torch_rng"] = BytesTensor(TorchRngState());
  (*d)["meta.best_val_loss"] = torch::tensor(r.plateau.best, torch::kDouble);
  (*d)["meta.best_epoch"] = torch::tensor(static_cast<int64_t>(r.plateau.best_epoch));
  (*d)["meta.train_loss"] = torch::tensor(r.last_train_loss, torch::kDouble);
  (*d)["meta.images"] = torch::tensor(r.items, torch::kDouble);
  (*d)["meta.train_seconds"] = torch::tensor(r.train_seconds, torch::kDouble);
  (*d)["meta.seconds"] = torch::tensor(r.seconds, torch::kDouble);
}

RunRecord RestoreRunRecord(const TensorDict& d, const std::string& path,
                           torch::optim::Optimizer& opt) {
  auto need = [&](const char* key) -> const torch::Tensor& { return NeedKey(d, key, path); };
  RestoreOptimizer(opt, TensorBytes(need("meta.optimizer")));
  SetTorchRngState(TensorBytes(need("meta.torch_rng")));
  RunRecord r;
  r.plateau.best = need("meta.best_val_loss").item<double>();
  r.plateau.best_epoch = static_cast<int>(need("meta.best_epoch").item<int64_t>());
  r.plateau.epochs = static_cast<int>(need("meta.epoch").item<int64_t>()) + 1;
  r.best_metric = -r.plateau.best;  // selected by the validation loss
  r.best_epoch = r.plateau.best_epoch;
  r.last_train_loss = need("meta.train_loss").item<double>();
  r.last_val_loss = need("meta.val_loss").item<double>();
  r.items = need("meta.images").item<double>();
  r.train_seconds = need("meta.train_seconds").item<double>();
  r.seconds = need("meta.seconds").item<double>();
  return r;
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
