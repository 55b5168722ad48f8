#pragma once
// LASER as a run of this codebase: the YAML options (experiments/baselines/laser.yaml), training
// on the single views of the training floors (every view of every chunk) with LASER's triplet
// losses over three kinds of negatives and its refinement loss, the single-frame localizer of
// Tables 1 and 3 (the 0.1 m DESDF grid rendered once per floor, every orientation scored by a
// circular shift of the rings, then refinement) and, for Table 2, the score volume on the same
// grid as the likelihood of the histogram filter.
#include <torch/torch.h>

#include <map>
#include <string>
#include <unordered_map>

#include "floc/baselines/laser/laser_model.h"
#include "floc/data/torch_dataset.h"
#include "floc/eval/image_localizer.h"
#include "floc/eval/oracle.h"
#include "floc/geometry/boundary.h"
#include "floc/models/train_state.h"

namespace floc {
class ConfigNode;
}

namespace floc::baselines::laser {

struct LaserRunOptions {
  std::string method;  // the table label ("" = the default LASER label)
  std::string dataset, train_split = "train", val_split = "val";
  double resolution_m_per_px = 0.01;
  int max_train_images = 0, max_val_images = 0;  // 0: all
  data::ImageOptions images;
  LaserOptions model;
  geometry::BoundaryOptions boundary;
  int max_points = 2048;  // a fixed random subset of a floor's boundary points beyond this
  // Training (LASER's train.py: Adam 1e-3, margin 1, three thirds of negatives; the batch and
  // the epochs are the preset's).
  int epochs = 8, floors_per_batch = 2, images_per_floor = 4, negatives = 48, refine_poses = 20;
  int patience = 2, log_every = 20;
  int min_epochs = 0;  // no early stop before this many epochs
  double min_delta = 0.01, lr = 1e-3, margin = 1.0, refine_weight = 1.0;
  double refine_radius_m = 0.5, refine_yaw_deg = 30.0, min_negative_distance_m = 0.5;
  bool rotate_floors = true;  // global rotation augmentation
  uint64_t seed = 0;
  int threads = 0;
  // Localization: refinement iterations after the grid argmax (Tables 1, 3), the temperature of
  // the likelihood exp(score / temperature) given to the histogram filter (Table 2).
  int refine_iterations = 3;
  double temperature = 0.05;
  int grid_batch = 4096;  // positions rendered per pass
  eval::OracleOptions localization;
};
// Sections dataset, images, model, train, filter and localization; an unknown key is an error.
LaserRunOptions LoadLaserRunOptions(const ConfigNode& node);
// "LASER (re-impl., no semantics; ResNet-18, D = 64, N its)"; `steps`: training iterations.
std::string LaserLabel(const LaserRunOptions& o, int64_t steps);

// A floor's boundary points (ExtractBoundaryPoints, at most max_points: a subset fixed by the
// map's checksum).
FloorPoints LoadFloorPoints(const geometry::Floorplan& floorplan, const LaserRunOptions& o);

// Trains into out_dir: best.pt / last.pt (atomic), metrics.jsonl / .csv, config.yaml. The
// summary's items are training views; its extra holds steps (training iterations) and
// last_val_rank1. Model
// selection and early stopping on the validation loss (a fixed draw of negatives). With resume,
// continues from out_dir/last.pt (weights, optimizer, the engine that orders the data and draws
// the negatives, the validation-loss record), so that a killed and resumed run ends as an
// uninterrupted one; without it, a run folder that holds a last.pt is an error.
RunSummary TrainLaser(const LaserRunOptions& o, const std::string& out_dir,
                      const std::string& resolved_yaml, bool resume);
// Weights of a checkpoint written by TrainLaser (strict); returns its training steps.
int64_t LoadLaserWeights(LaserNet& net, const std::string& checkpoint);

// What LASER computes once per floor: the codebook of its points and the world rings of the DESDF
// grid's cell positions, normalized per bin.
struct SceneRings {
  FloorPoints points;
  torch::Tensor codebook;  // [N, G + H, D]
  Rings grid;              // [rows * cols, V, D], unit (or zero) bins
  torch::Tensor cross;     // [rows * cols, V]: bin b . bin b + 1
  int rows = 0, cols = 0;
  double seconds = 0;
};
SceneRings RenderScene(LaserNet& net, const LaserRunOptions& o, const eval::SceneMaps& maps);

// The image side of one frame: its ring [V, D] and the mask of the bins in its field of view.
struct ImageRing {
  torch::Tensor ring, valid;
};
ImageRing EncodeImage(LaserNet& net, const LaserRunOptions& o, const std::string& path, double f_w);

// Scores [rows * cols, O] of every cell and orientation o (yaw 2 pi o / O): the mean cosine over
// the image's bins of the grid ring rotated by the yaw (circular interpolation). Same values as
// RotateRings + RingScores per orientation (laser_test), from one matrix product.
torch::Tensor ScoreGrid(const SceneRings& scene, const ImageRing& image, int orientations);

// Up to `iterations` refinement steps from a world pose [3] (x, y, yaw).
torch::Tensor Refine(LaserNet& net, const LaserRunOptions& o, const SceneRings& scene,
                     const ImageRing& image, torch::Tensor pose, int iterations);

// Single-frame localizer (Tables 1, 3): the grid argmax over cells and orientations, refined.
class LaserLocalizer final : public eval::ImageLocalizer {
 public:
  LaserLocalizer(LaserNet net, const LaserRunOptions& o, double f_w);
  void UseScene(const eval::SceneMaps& maps) override;
  void Begin(uint64_t) override {}
  filters::CellPose Observe(const eval::ObservedFrame& frame) override;
  void Move(const geometry::Pose2&, const geometry::Pose2&) override {}
  std::map<std::string, double> Stats() const override;

 private:
  LaserNet net_;
  const LaserRunOptions& o_;
  double f_w_;
  const eval::SceneMaps* maps_ = nullptr;
  SceneRings scene_;
  int64_t frames_ = 0, scenes_ = 0;
  double ms_ = 0, render_s_ = 0;
};

// Table 2: the likelihood volume of a trajectory frame, exp((score - max) / temperature) on the
// DESDF grid, for eval::EvaluateTrackingVolumes. Floors are rendered once and kept.
class LaserVolumes {
 public:
  LaserVolumes(LaserNet net, const LaserRunOptions& o, const data::FrameSet& set);
  void operator()(const eval::SceneMaps& maps, const data::SceneData& scene, size_t index,
                  filters::LikelihoodVolume* out);

 private:
  LaserNet net_;
  const LaserRunOptions& o_;
  const data::FrameSet& set_;
  std::unordered_map<std::string, SceneRings> scenes_;
};

}  // namespace floc::baselines::laser
