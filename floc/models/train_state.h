#pragma once
// What a training run's last.pt keeps beside the weights so that a resumed run goes on exactly
// as an uninterrupted one: the optimizer's state, random-number engines and generators, as
// bytes in a tensor dict. Used by the observation-model trainer and the baselines' trainers.
#include <torch/torch.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "floc/core/epoch_loop.h"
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
// their own engines, and restore on a resume: the epoch loop's record (floc/core/epoch_loop.h;
// they select best.pt by the validation loss). meta.epoch and meta.val_loss are the checkpoint's
// own keys; the optimizer and LibTorch's default generator travel with the record.
void PutRunRecord(const RunRecord& r, torch::optim::Optimizer& opt, TensorDict* d);
// The record of a last.pt written with PutRunRecord; restores the optimizer and the generator.
RunRecord RestoreRunRecord(const TensorDict& d, const std::string& path,
                           torch::optim::Optimizer& opt);

// The run folder check of every trainer: without resume, a folder that holds a last.pt is an
// error (a run is never overwritten); with resume, one that holds none.
void CheckRunFolder(const std::string& run_dir, bool resume);

// The start of a baseline trainer's run (PF-net, LASER): the folder created and checked
// (CheckRunFolder), the resolved config written for a fresh run, LibTorch's generator seeded.
// Returns the path of the run's last.pt.
std::string BeginRunFolder(const std::string& run_dir, const std::string& resolved_yaml,
                           bool resume, uint64_t seed);

// dict[key], or floc::Error naming the checkpoint and the key (e.g. a last.pt written by a
// build that did not keep the resume state).
const torch::Tensor& NeedKey(const TensorDict& dict, const std::string& key,
                             const std::string& path);

}  // namespace floc::models
