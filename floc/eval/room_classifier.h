#pragma once
// Image room-type classifiers whose labels come from the map, not from people: a training frame's
// room type is the type of the rooms.png pixel under its ground-truth pose. Their per-frame
// probabilities p(t | I) feed the room prior (filters/room_prior.h) in `floc eval` and `floc
// track` (localization.room_prior.source: classifier).
//
// Both kinds embed a frame with a ResNet trunk (global average pool of its last layer; the frame
// resized to the trunk's input size by area averaging):
// - linear: a softmax regression on the standardized features, trained by cross-entropy on the
//   training frames' map labels (the trunk of a trained observation model, e.g. F3Loc_s's).
// - clusters: the room discriminator of the paper without labelled images. The room style
//   encoder's L2-normalized embeddings of the training frames are clustered as in its
//   pre-training (kNN graph, InfoMap); each cluster's room type is the histogram of its members'
//   map labels (add-one smoothed), and a frame's p(t | I) mixes the cluster histograms by the
//   softmax of its similarity to the cluster centroids over tau (the pre-training's temperature).
//   The encoder and the clusters see no label; only the cluster -> type table does.
#include <torch/torch.h>

#include <string>
#include <vector>

#include "floc/data/dataset.h"
#include "floc/data/torch_dataset.h"
#include "floc/models/resnet.h"

namespace floc {
class ConfigNode;
}

namespace floc::eval {

struct RoomClassifierOptions {
  std::string kind = "linear";    // linear | clusters
  int width = 160, height = 120;  // the trunk's input size
  // linear: full-batch Adam on the cross-entropy, L2 weight decay.
  int steps = 400;
  double lr = 0.05, weight_decay = 1e-3;
  // clusters: the pre-training's graph and clustering settings, and its temperature.
  int k = 10;
  double min_similarity = 0.0;
  int trials = 2, min_cluster_size = 4;
  double tau = 0.05;
  uint64_t seed = 0;
};
// The `classifier:` map of a room-classifier config (range-checked, unknown keys refused).
RoomClassifierOptions LoadRoomClassifierOptions(const ConfigNode& node);

// Frames with their map labels: the image files (read batch by batch, never all at once) and,
// per frame, the index of its room type in `types` (frames on no labelled pixel, e.g. in a door
// opening, are left out).
struct LabelledFrames {
  std::vector<std::string> paths;
  std::vector<int64_t> labels;
  std::vector<std::string> types;
  data::ImageOptions images;  // how the files are read (the set's image size)
  size_t size() const { return paths.size(); }
  // ImageNet-normalized frames [end - begin, 3, H, W].
  torch::Tensor Images(size_t begin, size_t end) const;
};
// Every view of every chunk (or every step of a trajectory) of the split's scenes, with the
// room type under its pose; `types` orders the type names of the split's rooms.yaml tables by
// id (a type already in `known_types` keeps its index; pass the training frames' types when
// reading val or test). Throws naming the scene when it has no rooms.png.
LabelledFrames ReadLabelledFrames(const data::FrameSet& set, const std::string& split,
                                  const data::ImageOptions& images,
                                  const std::vector<std::string>& known_types = {});

class RoomClassifier {
 public:
  // Fits a classifier of `options.kind` on `train` with `trunk` (eval mode, not trained).
  static RoomClassifier Fit(models::ResNet trunk, const models::ResNetOptions& trunk_options,
                            const RoomClassifierOptions& options, const LabelledFrames& train);
  // The folder written by Save: classifier.pt (trunk and head tensors) and classifier.yaml.
  static RoomClassifier Load(const std::string& dir);
  void Save(const std::string& dir) const;

  // p(t | I) over types(), [N, T], for ImageNet-normalized frames [N, 3, H, W] of any size.
  torch::Tensor Predict(const torch::Tensor& images);
  // The same for labelled frames, read batch by batch.
  torch::Tensor Predict(const LabelledFrames& frames);
  const std::vector<std::string>& types() const { return types_; }
  const RoomClassifierOptions& options() const { return options_; }
  int clusters() const { return static_cast<int>(centroids_.defined() ? centroids_.size(0) : 0); }

 private:
  RoomClassifier() = default;
  torch::Tensor Features(const torch::Tensor& images);  // [N, C]
  torch::Tensor Features(const LabelledFrames& frames);
  torch::Tensor Probabilities(const torch::Tensor& features) const;  // [N, T]

  RoomClassifierOptions options_;
  models::ResNetOptions trunk_options_;
  models::ResNet trunk_{nullptr};
  std::vector<std::string> types_;
  torch::Tensor mean_, std_, weight_, bias_;  // linear
  torch::Tensor centroids_, cluster_types_;   // clusters: [K, C], [K, T] (rows sum to 1)
};

// Accuracy and confusion matrix (rows: true type, columns: predicted) of `probs` [N, T].
struct RoomClassifierScore {
  int n = 0;
  double accuracy = 0;
  std::vector<std::vector<int>> confusion;
};
RoomClassifierScore ScoreRoomClassifier(const torch::Tensor& probs,
                                        const std::vector<int64_t>& labels, int types);

}  // namespace floc::eval
