#pragma once
// One interface for the pose filters over the DESDF grid that are fed ray likelihood volumes
// (the histogram filter of F3Loc and MCL; a room-consistency prior would be a third), and one
// factory. Evaluation drives every localizer the same way: Reset at the start of an episode (a
// chunk, a single frame, a tracking piece), Update per observed frame, Predict with the
// odometry between frames, Estimate after each update.
//
// Not covered: learned localizers that go from images to pose scores without a ray likelihood
// (PF-net, LASER in Table 1). They sit beside the ray provider at the evaluator level
// (floc/eval), fed frames, not under this interface. Torch-free.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "filters/histogram_filter.h"
#include "filters/likelihood.h"
#include "filters/mcl.h"
#include "floc/geometry/pose.h"

namespace floc::filters {

enum class LocalizerType { kHistogram, kMcl };
// "histogram" | "mcl" (the YAML names); anything else throws naming `where`.
LocalizerType ParseLocalizerType(const std::string& name, const std::string& where);
const char* LocalizerName(LocalizerType type);
// The YAML names of every type, for GetChoice.
std::vector<std::string> LocalizerNames();

struct GridSpec {
  int rows = 0, cols = 0, orientations = 0;
  double cell_size_m = 0.1;
};

struct LocalizerOptions {
  LocalizerType type = LocalizerType::kHistogram;
  MotionModelOptions motion;  // histogram: its cell_size_m is the grid's (set by MakeLocalizer)
  MclOptions mcl;             // mcl: episode e runs with seed mcl.seed + e
};

class Localizer {
 public:
  virtual ~Localizer() = default;
  // Uniform prior for a new episode; `episode` keys a sampling filter's seed, so that every
  // episode is reproducible on its own whatever ran before.
  virtual void Reset(uint64_t episode) = 0;
  virtual void Update(const LikelihoodVolume& likelihood) = 0;
  virtual void Predict(const geometry::Pose2& motion_in_robot) = 0;
  virtual CellPose Estimate() const = 0;
  // The belief volume [rows, cols, O] where the filter keeps one (histogram), for figures.
  virtual const std::vector<float>* Belief() const { return nullptr; }
  // Counters since construction, reported in the result JSON (MCL: mcl_reinitializations).
  virtual std::map<std::string, double> Stats() const { return {}; }
};

// free_cells: [rows * cols] mask of the cells whose map pixel is free (MCL places particles
// there; the histogram filter does not read it and accepts an empty mask).
std::unique_ptr<Localizer> MakeLocalizer(const LocalizerOptions& options, const GridSpec& grid,
                                         std::vector<uint8_t> free_cells);
// Whether MakeLocalizer needs the free-cell mask for this type.
bool NeedsFreeCells(LocalizerType type);

}  // namespace floc::filters
