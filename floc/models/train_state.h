#pragma once
// What a training run's last.pt keeps beside the weights so that a resumed run goes on exactly
// as an uninterrupted one: the optimizer's state, random-number engines and generators, as
// bytes in a tensor dict. Used by the observation-model trainer and the baselines' trainers.
#include <torch/torch.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "floc/core/plateau.h"
#include "floc/models/state_dict.h"

namespace floc::models {

// Bytes as a 1-D uint8 tensor (how strings travel in a tensor dict) and back.
torch::Tensor BytesTensor(const std::string& bytes);
std::string TensorBytes(const torch::Tensor& t);

// torch::optim state (Adam's moments, RMSprop's averages, step counts) by its own archive.
std::string SerializeOptimizer(torch::optim::Optimizer& opt);
void RestoreOptimizer(torch::optim::Optimizer& opt, const std::string& bytes);

// LibTorch's default CPU generator, and any CPU generator, as bytes.
std::string TorchRngState();
void SetTorchRngState(const std::string& bytes);
std::string GeneratorState(const at::Generator& gen);
void SetGeneratorState(at::Generator& gen, const std::string& bytes);

// A standard engine's state (its textual representation, as the standard defines it).
std::string EngineState(const std::mt19937_64& engine);
void SetEngineState(std::mt19937_64& engine, const std::string& bytes);

// What the baselines' trainers (PF-net, LASER) keep of a run in last.pt beside the weights and
// their own engines, and restore on a resume: the validation-loss record, the last epoch's
// losses, the images trained on, the training and the wall seconds so far. meta.epoch and
// meta.val_loss are the checkpoint's own keys; the optimizer and LibTorch's default generator
// travel with the record.
struct RunProgress {
  ValLossPlateau plateau;
  double last_train_loss = 0, last_val_loss = 0, images = 0, train_seconds = 0;
  double seconds = 0;  // wall seconds of the run up to the checkpoint
};
// Adds the record (with `seconds` as its wall time so far), the optimizer and the generator to d.
void PutRunProgress(const RunProgress& p, double seconds, torch::optim::Optimizer& opt,
                    TensorDict* d);
// The record of a last.pt written with PutRunProgress; restores the optimizer and the generator.
RunProgress RestoreRunProgress(const TensorDict& d, const std::string& path,
                               torch::optim::Optimizer& opt);

// What the baselines' trainers report at the end, derived from their RunProgress.
struct RunSummary {
  int epochs_run = 0, best_epoch = -1;  // best_epoch from 0
  double best_val_loss = 0, last_train_loss = 0, last_val_loss = 0, seconds = 0;
  double items_per_second = 0;  // training items (views, chunks) per second of training
  bool converged = false, stopped_early = false;
  std::string convergence;  // ValLossPlateau::ConvergenceText
};
// `seconds`: the run's wall time; `patience` and `max_epochs` as the trainer ran them.
RunSummary SummarizeRun(const RunProgress& p, int patience, int max_epochs, double seconds);
// summary.json of such a run: its fields (best_metric is -val_loss), the rate under `rate_key`.
nlohmann::json RunSummaryJson(const RunSummary& s, const std::string& rate_key);
// The last line of such a run's log: epochs, time, rate (`unit` per second), the best epoch
// (counted from 0, as summary.json) and what the validation loss did.
std::string RunSummaryLine(const RunSummary& s, const std::string& unit,
                           const std::string& out_dir);

// The run folder check of every trainer: without resume, a folder that holds a last.pt is an
// error (a run is never overwritten); with resume, one that holds none.
void CheckRunFolder(const std::string& run_dir, bool resume);

// dict[key], or floc::Error naming the checkpoint and the key (e.g. a last.pt written by a
// build that did not keep the resume state).
const torch::Tensor& NeedKey(const TensorDict& dict, const std::string& key,
                             const std::string& path);

}  // namespace floc::models
