#pragma once
// Evaluation of observation models: predicted column depths -> rays -> DESDF matching, on
// chunked sets (recall, per-frame network and matching times) and along trajectories with the
// histogram filter (through the tracking of oracle.h).
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "floc/data/torch_dataset.h"
#include "floc/eval/oracle.h"
#include "floc/eval/room_classifier.h"
#include "floc/models/observation_model.h"

namespace floc::eval {

struct ModelEvalResult {
  ObservationResult observation;  // metrics and per-frame errors
  double loss = 0;                // mean depth loss (L1 + w shape)
  double l1_m = 0;                // mean absolute depth error per column, metres
  double shape = 0;               // mean 1 - cosine(predicted, true column depths)
  double network_ms_per_frame = 0, matching_ms_per_frame = 0;
};

// Column depths [B, columns] for a batch of reference views: a network, or a baseline.
using DepthPredictor = std::function<torch::Tensor(const data::ChunkBatch&)>;

// Evaluates predicted depths like a model's (loss with this shape weight, rays, DESDF matching,
// recall); its time is reported as network_ms_per_frame. Each chunk is one localization
// episode: the histogram filter localizes its reference view alone (the dataset may hold only
// the reference views); MCL integrates the last options.mcl_frames of its L + 1 views in order,
// with the ground-truth odometry between them, as the oracle's MCL does, so `dataset` must then
// hold every view of each chunk in order (ChunkSampling every_view; what a single-frame model
// predicts from each view's own image). Loss, l1_m and shape are those of the reference views;
// network time per reference frame counts every view's prediction.
// Room-type probabilities [B, types.size()] for a batch's frames (ref_img), the room prior's
// "classifier" source in single-frame evaluation.
struct RoomTypeBatchSource {
  std::vector<std::string> types;
  std::function<torch::Tensor(const data::ChunkBatch&)> probs;
};
ModelEvalResult EvaluateDepths(const DepthPredictor& predict, double loss_shape_weight,
                               const data::FrameSet& set, const data::ChunkDataset& dataset,
                               const OracleOptions& options, const std::string& cache_dir,
                               int batch_size, int data_threads,
                               const RoomTypeBatchSource* room = nullptr);

// The "constant depth (no image)" baseline: every frame gets the per-column mean of the
// training targets (`train`: the training split at the model's column count), whatever its
// image. It shows what localization the room shapes alone allow at that column count.
DepthPredictor ConstantDepthPredictor(const data::ChunkDataset& train);

// Batches of `batch_size`; `options` supplies DESDF, rays (F_W from the set) and likelihood.
ModelEvalResult EvaluateModel(models::ObservationModelImpl& model, const data::FrameSet& set,
                              const data::ChunkDataset& dataset, const OracleOptions& options,
                              const std::string& cache_dir, int batch_size, int data_threads);

// Rays for tracking from a model: frame t of a trajectory is the reference, frames t-L..t-1 the
// sources (mv / comp / hard). Images are read from the set's rgb/%05d.png. A single-frame model
// runs `batch` consecutive frames in one forward pass and serves the next calls from them
// (batch 1: one pass per frame; the rays are the same up to float rounding, see eval_test).
RayProvider ModelRayProvider(models::ObservationModelImpl& model, const data::FrameSet& set,
                             const data::ImageOptions& images, const OracleOptions& options,
                             int batch = 16);

// The room prior's "classifier" source along trajectories: p(t | I) of each frame of `set` by
// `classifier` (kept by reference), `batch` frames per forward pass.
RoomTypeSource ClassifierRoomSource(RoomClassifier& classifier, const data::FrameSet& set,
                                    const data::ImageOptions& images, int batch);

}  // namespace floc::eval
