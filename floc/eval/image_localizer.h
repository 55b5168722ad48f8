#pragma once
// Localizers at the evaluator level, fed frames: what goes from a frame's image to a pose
// estimate without necessarily forming a ray likelihood (PF-net and LASER in Table 1 score poses
// from images directly, so they do not fit filters::Localizer). The ray pipeline itself (ground
// truth or predicted depths -> likelihood -> histogram filter / MCL) is one implementation
// (RayFrameLocalizer), so single-frame evaluation is one loop for all of them. Torch-free.
#include <cstdint>
#include <map>
#include <string>

#include "filters/likelihood.h"
#include "floc/data/dataset.h"
#include "floc/eval/frame_localizer.h"
#include "floc/eval/metrics.h"
#include "floc/geometry/pose.h"

namespace floc::eval {

struct OracleOptions;
struct ObservationResult;

// One frame of a scene as an evaluation shows it to a localizer.
struct ObservedFrame {
  const data::FrameSet& set;
  const data::SceneData& scene;  // poses (and depths where the evaluation loaded them)
  size_t index = 0;              // the frame's line in the scene's poses
  std::string image_path;        // its RGB image
};

class ImageLocalizer {
 public:
  virtual ~ImageLocalizer() = default;
  // The scene the next episodes run on (its map, DESDF and free cells).
  virtual void UseScene(const SceneMaps& maps) = 0;
  // A new episode (a chunk, a single frame); `episode` keys any sampling seed.
  virtual void Begin(uint64_t episode) = 0;
  // Integrates one frame; the estimate after it.
  virtual filters::CellPose Observe(const ObservedFrame& frame) = 0;
  // The odometry from world pose `from` to `to` before the next frame.
  virtual void Move(const geometry::Pose2& from, const geometry::Pose2& to) = 0;
  // Counters for the result JSON.
  virtual std::map<std::string, double> Stats() const { return {}; }
};

// The ray pipeline as an ImageLocalizer: column depths of each frame (depth<N>.txt or cast on
// the map, options.depth_source; a learned model's would come the same way), rays, the
// likelihood, the filter of options.localizer.
class RayFrameLocalizer final : public ImageLocalizer {
 public:
  RayFrameLocalizer(const OracleOptions& options, double f_w);
  void UseScene(const SceneMaps& maps) override;
  void Begin(uint64_t episode) override { step_.Begin(episode); }
  filters::CellPose Observe(const ObservedFrame& frame) override;
  void Move(const geometry::Pose2& from, const geometry::Pose2& to) override {
    step_.Move(from, to);
  }
  std::map<std::string, double> Stats() const override { return step_.Stats(); }
  double likelihood_ms_per_frame() const;

 private:
  const OracleOptions& options_;
  double f_w_;
  FrameLocalizer step_;
  const SceneMaps* maps_ = nullptr;
};

// Single-frame evaluation of any ImageLocalizer on a set of chunks or Structured3D frames: each
// chunk is one episode in which the last `frames_per_chunk` views (ending at the reference) are
// observed in order with the ground-truth odometry between them; the estimate after the
// reference view is scored. Scenes, DESDF cache and pose checks as the oracle's.
ObservationResult EvaluateImageLocalizer(ImageLocalizer& localizer, const data::FrameSet& set,
                                         const std::string& split, const OracleOptions& options,
                                         const std::string& cache_dir, int frames_per_chunk);

}  // namespace floc::eval
