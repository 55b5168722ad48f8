#pragma once
// One interface for the pose filters over the DESDF grid that are fed ray likelihood volumes
// (the histogram filter of F3Loc and MCL), and one registry (localizer_registry.cpp: a name,
// its traits and a factory per localizer; each localizer lives in a file of its own). Evaluation
// drives every localizer the same way: Reset at the start of an episode (a chunk, a single frame, a
// tracking piece), Update per observed frame, Predict with the odometry between frames, Estimate
// after each update.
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

struct GridSpec {
  int rows = 0, cols = 0, orientations = 0;
  double cell_size_m = 0.1;
};

struct LocalizerOptions {
  std::string method = "histogram";  // a name of the registry (Localizers())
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
// there; a localizer whose entry has needs_free_cells false accepts an empty mask).
using LocalizerFactory = std::unique_ptr<Localizer> (*)(const LocalizerOptions& options,
                                                        const GridSpec& grid,
                                                        std::vector<uint8_t> free_cells);

// What the evaluators need to know of a localizer, so that none of them names one.
struct LocalizerEntry {
  const char* name;         // the YAML name (localization.method)
  const char* description;  // one line, for --help and docs
  const char* label;        // appended to a row's method as " + <label>"; "" for none
  // A single-frame estimate integrates the last `mcl_frames` views of a chunk with the
  // odometry between them (MCL's protocol in F3Loc's Table 1), not the reference view alone.
  bool multi_frame = false;
  bool needs_free_cells = false;  // the factory reads the free-cell mask
  LocalizerFactory make = nullptr;
};

// Every localizer, in the order --help lists them.
const std::vector<LocalizerEntry>& Localizers();
// The entry of `name`; an unknown name throws naming `where` and the known ones.
const LocalizerEntry& FindLocalizer(const std::string& name, const std::string& where = "");
// The YAML names of every entry, for GetChoice.
std::vector<std::string> LocalizerNames();
// The entry of options.method, then its factory.
std::unique_ptr<Localizer> MakeLocalizer(const LocalizerOptions& options, const GridSpec& grid,
                                         std::vector<uint8_t> free_cells);

// The factories of the registry's entries (each defined beside its localizer).
std::unique_ptr<Localizer> MakeHistogramLocalizer(const LocalizerOptions& options,
                                                  const GridSpec& grid,
                                                  std::vector<uint8_t> free_cells);
std::unique_ptr<Localizer> MakeMclLocalizer(const LocalizerOptions& options, const GridSpec& grid,
                                            std::vector<uint8_t> free_cells);

}  // namespace floc::filters
