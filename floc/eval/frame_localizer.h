#pragma once
// The per-frame localization step shared by every evaluation (single-frame, multi-frame MCL,
// tracking; oracle depths and learned models alike): column depths or rays -> ray likelihood
// volume on the scene's DESDF -> the localizer's update -> its estimate, timed. Torch-free.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "filters/likelihood.h"
#include "filters/localizer.h"
#include "filters/room_prior.h"
#include "floc/data/rooms.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/desdf.h"
#include "floc/geometry/floorplan.h"
#include "floc/geometry/pose.h"

namespace floc::eval {

struct OracleOptions;

// A scene's map and DESDF, the free-cell mask where the localizer needs one, and its room types
// where the room prior is on.
struct SceneMaps {
  geometry::Floorplan floorplan;
  geometry::Desdf desdf;
  std::vector<uint8_t> free_cells;
  data::RoomRaster rooms;             // rooms.png beside map.png
  std::vector<uint8_t> room_cells;    // [rows * cols] of the DESDF: the id at each cell's pixel
  std::vector<uint8_t> room_present;  // [rooms.NumIds()]: the ids that occur in room_cells
};
// The room-type id of the map pixel under a world pose (0: no room, e.g. a door opening): the
// room of a ground-truth pose, for the prior's truth source and for the classifiers' labels.
int RoomIdAt(const data::RoomRaster& rooms, const geometry::Floorplan& floorplan,
             const geometry::Pose2& pose);
// The value of a map-resolution raster at each DESDF cell's pixel, [rows * cols] (0 outside).
std::vector<uint8_t> SampleOnCells(const std::vector<uint8_t>& raster, int raster_rows,
                                   int raster_cols, const geometry::Desdf& desdf);
// Loads map.png at options.resolution_m_per_px and its DESDF (cached under cache_dir/<name>),
// and rooms.png where options.room_prior is on (an error naming the scene when it has none).
SceneMaps LoadSceneMaps(const std::string& map_path, const std::string& name,
                        const OracleOptions& options, const std::string& cache_dir);

class FrameLocalizer {
 public:
  // f_w: the camera's F_W (rays from column depths); likelihood, localizer and threads from
  // `options`.
  FrameLocalizer(const OracleOptions& options, double f_w);

  // The scene the next episodes run on (kept by reference until the next call): a localizer
  // on its grid.
  void UseMaps(const SceneMaps& maps);
  // A new episode: Reset(episode).
  void Begin(uint64_t episode);
  // Rays from planar column depths (left to right), then ObserveRays.
  filters::CellPose Observe(const float* depths, int columns);
  // Likelihood of the rays, localizer update; the estimate after it.
  filters::CellPose ObserveRays(const std::vector<float>& rays);
  // A likelihood volume on the scene's grid computed elsewhere (a localizer that scores poses
  // from images, LASER in Table 2): taken over (swapped with this step's buffer), then the
  // update; the estimate after it.
  filters::CellPose ObserveVolume(filters::LikelihoodVolume* volume);
  // The ground-truth pose of the next observed frame. Only the room prior's "truth" source (the
  // upper-bound row) reads it: the room type there becomes that frame's one-hot evidence.
  void SetTruePose(const geometry::Pose2& pose);
  // The room prior's "classifier" source: the next observed frame's p(t | I) over the type names
  // `types`, carried to the scene's ids by name (a scene type the classifier does not know gets
  // 0). Call after SetTruePose, which clears the evidence.
  void SetRoomTypeProbs(const std::vector<float>& probs, const std::vector<std::string>& types);
  // The odometry from world pose `from` to `to`, as the localizer's prediction.
  void Move(const geometry::Pose2& from, const geometry::Pose2& to);
  // The motion update by an ego-motion in the robot frame (what odometry reports).
  void MoveBy(const geometry::Pose2& motion);

  const filters::LikelihoodVolume& likelihood() const { return volume_; }
  const filters::Localizer& localizer() const { return *localizer_; }
  // Summed over every localizer this step has driven (one per scene).
  std::map<std::string, double> Stats() const;
  double likelihood_ms() const { return likelihood_ms_; }
  double filter_ms() const { return filter_ms_; }
  int updates() const { return updates_; }

 private:
  // The room prior on this step's volume, then the evidence cleared (ObserveRays and
  // ObserveVolume call it).
  void ApplyRoomEvidence();

  filters::LocalizerOptions options_;
  filters::LikelihoodOptions likelihood_options_;
  std::string room_source_;
  filters::RoomPriorOptions room_options_;
  std::vector<float> room_evidence_;  // of the next frame; empty: none
  int room_prior_frames_ = 0;         // frames whose likelihood the prior changed
  geometry::RayOptions rays_;
  const SceneMaps* maps_ = nullptr;
  std::unique_ptr<filters::Localizer> localizer_;
  std::map<std::string, double> done_stats_;  // of the localizers before the current one
  filters::LikelihoodVolume volume_;
  double likelihood_ms_ = 0, filter_ms_ = 0;
  int updates_ = 0;
};

}  // namespace floc::eval
