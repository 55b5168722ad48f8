#pragma once
// One pre-training objective behind the loop of pretrainer.h. The loop owns the data (image
// bank, training rows, augmentation options), the clustering of every epoch, data parallelism,
// logging and the encoder's checkpoint; a method owns its heads, how a global batch is drawn,
// the loss of a step and its own log columns and files. Methods are listed, one line each, in
// method_registry.cpp; each lives in pretrain/methods/ and reads its own YAML section.
#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "pretrain/clustering.h"
#include "pretrain/collection.h"
#include "pretrain/constraints.h"
#include "pretrain/networks.h"
#include "pretrain/pretrain_options.h"

namespace floc::dist {
class Distributed;
}

namespace floc::pretrain {

// A cycle over items 0..n-1 in a shuffled order, reshuffled when it runs out.
class ShuffledCycle {
 public:
  ShuffledCycle() = default;
  ShuffledCycle(int64_t n, std::mt19937_64& rng);
  int64_t Next(std::mt19937_64& rng);

 private:
  std::vector<int64_t> order_;
  size_t next_ = 0;
};

// What the loop lends a method when the run starts.
struct MethodSetup {
  const PretrainOptions& options;
  const Collection& collection;  // the cleaned images; bank row i is image i
  int dim = 0;                   // encoder embedding size
  int threads = 1;
};

// The epoch's clustering of the training rows, made at its start.
struct EpochContext {
  int epoch = 0;  // 0-based
  const Embeddings& embeddings;
  const Clustering& clustering;
  const SparseGraph& graph;
  const std::vector<ImageMeta>& meta;
  const std::vector<int64_t>& bank_rows;  // the bank row (collection image) of each training row
};

// A global batch: positions in the training rows, and their pseudo-labels where the sampler
// used them (empty otherwise).
struct Batch {
  std::vector<int64_t> items;
  std::vector<int> labels;
};

// One step's input: the global batch and this rank's slice [begin, begin + size) of it.
struct StepInput {
  const Batch& batch;
  const torch::Tensor& images;     // uint8 RGB [G, 3, H, W] of the whole global batch
  const torch::Tensor& bank_rows;  // int64 [G]: the batch's rows of the image bank
  int64_t begin = 0, size = 0, global = 0;
  int rank = 0, world = 1;
};

// What the loop lends a method at the end of an epoch: held-out rows and a way to embed them
// (collective under data parallelism: every rank calls it).
struct EpochEnd {
  const std::vector<int64_t>& held_rows;  // bank rows never trained on
  const std::vector<int>& held_rooms;     // EVALUATION ONLY, -1 or empty if unknown
  const std::vector<int>& held_scenes;
  std::function<Embeddings(const std::vector<int64_t>&)> embed;
};

class PretrainMethod {
 public:
  virtual ~PretrainMethod() = default;
  // Trainable modules beyond the encoder: their parameters join the optimizer, their float
  // buffers are averaged over the ranks after every epoch.
  virtual std::vector<torch::nn::Module*> Heads() = 0;
  // The refinement strength lambda of the next clustering (0: plain cosine kNN).
  virtual double ClusteringLambda() const { return 0.0; }
  // After the epoch's clustering, before its steps; returns the number of images an epoch
  // covers (steps = that / global batch, unless train.steps_per_epoch is set).
  virtual int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& rng) = 0;
  // A global batch of `size`; `images` cycles over the training rows.
  virtual Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) = 0;
  // The loss of this rank's slice; the loop runs backward, the gradient reduction and the
  // optimizer step, then AfterStep.
  virtual torch::Tensor Loss(StyleEncoder& encoder, const StepInput& in, std::mt19937_64& rng) = 0;
  virtual void AfterStep(const StepInput& in, dist::Distributed& dd) {}
  // This method's columns of the epoch log, in order, and their values for the epoch that
  // ended (NaN: no value; averaged over the ranks by EndEpoch itself where needed).
  virtual std::vector<std::string> LogColumns() const = 0;
  virtual std::vector<double> EndEpoch(StyleEncoder& encoder, const EpochEnd& end,
                                       dist::Distributed& dd, std::mt19937_64& rng) = 0;
  // Files beside encoder.pt (rank 0, after every epoch).
  virtual void Save(const std::string& run_dir) const {}
};

// A method's parsed YAML section; builds the method when the run starts.
class MethodSpec {
 public:
  virtual ~MethodSpec() = default;
  virtual std::unique_ptr<PretrainMethod> Build(const MethodSetup& setup) const = 0;
};

// The spec of a method constructed as Method(options, setup): what every method's loader
// returns (std::make_shared<OptionsSpec<RoomStyle, RoomStyleOptions>>(options)).
template <class Method, class Options>
class OptionsSpec final : public MethodSpec {
 public:
  explicit OptionsSpec(Options options) : options_(std::move(options)) {}
  std::unique_ptr<PretrainMethod> Build(const MethodSetup& setup) const override {
    return std::make_unique<Method>(options_, setup);
  }

 private:
  Options options_;
};

}  // namespace floc::pretrain
