#pragma once
// An ECL-style pre-training (Chen et al., ACM MM 2024, "embodied contrastive learning") for
// Table 6, without its reinforcement learning (../shared/docs/BASELINES.md, section 8). ECL
// trains on windows of frames an exploring agent collects: the window's frame embeddings,
// concatenated and passed through an MLP, are contrasted (InfoNCE, T 0.07) with a PointNet
// encoding of the semantic point cloud observed over the window (geometric consistency), and an
// inverse-dynamics head predicts the actions between its frames (behavioural awareness);
// loss = CE + 0.2 InfoNCE. Here a window is the captures of one position of the episodes (the
// agent turning in place: 4 headings 90 degrees apart), its point cloud the window's per-pixel
// depth fused in the first view's frame with ground-truth class ids (instead of Mask R-CNN's),
// and the action between two consecutive headings is "turn left" or "turn right" (the pair's
// order drawn at random). Unlike the public code (a .detach() keeps both losses out of the
// encoder), the encoder receives both gradients, as the paper describes. Needs the captures'
// depth and classes (episodes/depth/, episodes/classes/: floc synth targets) and poses.
// Log columns: window_top1 (a window picks its own cloud among the slice's), action_acc.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct EclOptions {
  double tau = 0.07;         // InfoNCE temperature (ECL)
  double nce_weight = 0.2;   // loss = CE + nce_weight InfoNCE (ECL)
  int projection_dim = 128;  // window and cloud embeddings
  int hidden = 1024;         // window MLP width (ECL: 5 x 512 -> 1024)
  int window = 4;            // captures per window: the headings of one capture position
  int points = 1024;         // points of a window's cloud (ECL: 4,096)
  int point_hidden = 128;    // PointNet width
  int depth_step = 8;        // full-resolution pixels between the depth samples
  int classes = 32;          // one-hot width of the class ids (ids must be below it)
};
// The `ecl:` section: the keys above.
EclOptions LoadEclOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadEcl(const ConfigNode& section, const PretrainOptions& common);

// The windows of a set of captures: per (scene, position) with exactly `size` captures, their
// indices ordered by yaw counter-clockwise from the first one's (so that element k + 1 is
// element k turned left). Positions with another count are left out.
std::vector<std::vector<int64_t>> CaptureWindows(const std::vector<int>& scene,
                                                 const std::vector<int>& position,
                                                 const std::vector<double>& yaw, int size);

// Batches of whole windows of the training rows (what ecl and spa draw): windows at positions
// k * window of a batch, then a remainder of single images that no term of theirs reads.
class WindowBatches {
 public:
  // An error naming `method` (what needs them) when the captures have no poses.
  WindowBatches(const Collection& c, int window, std::string method);
  // On the first call: the windows of the training rows (bank_rows: their collection images),
  // an error when there are fewer than `min_windows`. Returns the images an epoch covers.
  int64_t Begin(const std::vector<int64_t>& bank_rows, std::mt19937_64& rng, size_t min_windows);
  Batch Sample(int size, ShuffledCycle& images, std::mt19937_64& rng);
  // Where the whole windows of a rank's slice [begin, begin + size) of the batch start,
  // relative to begin.
  std::vector<int64_t> FirstsInSlice(int64_t begin, int64_t size) const;
  int window() const { return window_; }

 private:
  int window_ = 4;
  std::string method_;
  std::vector<int> scene_, position_;  // per collection image
  std::vector<double> yaw_;
  std::vector<std::vector<int64_t>> windows_;  // training rows of each window, in yaw order
  ShuffledCycle cycle_;
};

}  // namespace floc::pretrain
