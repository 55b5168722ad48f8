#pragma once
// Oracle evaluation: ground-truth column depths (from depthN.txt, or cast on the map) turned
// into rays, matched against the DESDF, localized single-frame or tracked with the histogram
// filter (or MCL) along trajectories with ground-truth odometry.
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "filters/likelihood.h"
#include "filters/localizer.h"
#include "filters/room_prior.h"
#include "floc/core/option_problem.h"
#include "floc/data/dataset.h"
#include "floc/eval/frame_localizer.h"
#include "floc/eval/metrics.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/desdf.h"

namespace floc {
class ConfigNode;
}

namespace floc::eval {

struct OracleOptions {
  double resolution_m_per_px = 0.01;  // map.png resolution (Gibson 0.01, Structured3D 0.02)
  std::string layout = "auto";        // auto, chunks, trajectory or frames (Structured3D)
  int source_frames = 3;              // L: chunks hold L + 1 views, the last is localized
  int depth_columns = 40;             // which depthN.txt feeds the rays
  enum class DepthSource {
    kFile,
    kMap
  };  // depth_source: file (depthN.txt) | map (cast on map.png)
  DepthSource depth_source = DepthSource::kFile;
  double max_depth_m = 15.0;  // cap for depths cast on the map
  // localization.method: histogram (F3Loc) or mcl, with the motion model (histogram) and the
  // particle options (mcl).
  filters::LocalizerOptions localizer = {"histogram", filters::TrackingMotionOptions(), {}};
  int mcl_frames = 4;  // a multi-frame localizer (MCL): views of the chunk it integrates
  int traj_len = 100;  // tracking: frames per piece
  int max_scenes = 0;  // 0: all scenes of the split
  geometry::DesdfOptions desdf;
  geometry::RayOptions rays;  // f_w is replaced by the set's camera F_W
  filters::LikelihoodOptions likelihood;
  // localization.room_prior: each frame's room-type evidence as a factor on its likelihood
  // (filters/room_prior.h). source "none": off; "truth": one-hot at the room type of the
  // ground-truth pose (the upper bound of the prior; needs room-labelled floorplans, rooms.png);
  // "classifier": p(t | I) of the image room-type classifier in the folder `classifier`
  // (floc room-classifier; floc eval and floc track only, they have the images).
  struct RoomPrior {
    std::string source = "none";
    std::string classifier;
    filters::RoomPriorOptions options;
    bool on() const { return source != "none"; }
  } room_prior;
  // localization.odometry: the ego-motion the filter's motion update gets along a trajectory.
  // noise "none": the exact relative pose of consecutive ground-truth poses; "gaussian": each
  // step's translation and rotation get independent zero-mean Gaussian errors with sigma =
  // frac x the step's size + a floor (translation per axis in the robot frame, in metres;
  // rotation in radians), drawn from (seed, scene, piece) alone, so every row tracking the same
  // pieces gets the same noise.
  struct Odometry {
    std::string noise = "none";
    // A stated choice (neither F3Loc nor the paper models odometry noise: both track with the
    // ground-truth relative poses): on the trajectories' 0.15 m steps, sigma_xy is 3.75 cm per
    // step, 12 cm (8 % of the distance) over 10 steps as a random walk, within the range of
    // wheel odometry's drift.
    double trans_frac = 0.15, trans_m = 0.015;  // sigma_xy = 0.15 |t| + 0.015 m
    double yaw_frac = 0.15, yaw_rad = 0.015;    // sigma_yaw = 0.15 |dyaw| + 0.015 rad
    uint64_t seed = 0;
    bool on() const { return noise != "none"; }
  } odometry;
  int threads = 0;  // 0: all cores (desdf, likelihood, motion)
};
OracleOptions LoadOracleOptions(const ConfigNode& node);
// The ego-motion from `from` to `to` as the odometry of `o` reports it: exact, or with the
// configured noise drawn from `rng`.
geometry::Pose2 OdometryMotion(const OracleOptions::Odometry& o, const geometry::Pose2& from,
                               const geometry::Pose2& to, std::mt19937_64& rng);
// The `localization:` map of a model config: method, mcl_frames, traj_len, max_scenes, desdf,
// rays, likelihood, motion, mcl. The keys that the model, its dataset or train.threads decide
// (resolution_m_per_px, layout, source_frames, depth_columns, depth_source, max_depth_m,
// threads) are refused, naming what decides each. `source_frames` stays at its
// default here: the caller (the trainer) sets it from the model and then checks Validate.
OracleOptions LoadModelLocalizationOptions(const ConfigNode& node);
// The `localization:` map of a learned scorer that is not an observation model (PF-net, LASER,
// named by `who`): as LoadModelLocalizationOptions, without the room prior's classifier source
// (the scorer rates poses itself; floc eval / floc track run the classifier), with the map
// resolution and threads its run decides, checked with Validate.
OracleOptions LoadScorerLocalizationOptions(const ConfigNode& node, const std::string& who,
                                            double resolution_m_per_px, int threads);

struct FrameRecord {
  std::string scene;
  int index = 0;  // chunk (single frame) or frame (tracking)
  double error_m = 0, yaw_error_deg = 0;
};

struct ObservationResult {
  RecallMetrics metrics;
  std::vector<FrameRecord> frames;
  double likelihood_ms_per_frame = 0;
  std::map<std::string, double> localizer_stats;  // Localizer::Stats summed over the run
};

struct TrackingResult {
  TrackingMetrics metrics;
  std::vector<FrameRecord> frames;
  // Per piece, the position error after each filter update (element h - 1: after h frames of
  // history), the data of the recall-versus-threshold curves per history length (Figure 3).
  std::vector<std::vector<double>> piece_errors_m;
  // Per piece, its scene and the largest position error of its scored (last) frames: success
  // at tau is piece_worst_m < tau (the paired tests of the tables read them).
  std::vector<std::string> piece_scenes;
  std::vector<double> piece_worst_m;
  double likelihood_ms_per_frame = 0, filter_ms_per_frame = 0, provider_ms_per_frame = 0;
  std::map<std::string, double> localizer_stats;
};

// What a tracking evaluation shows an observer after each filter update (figures are drawn by
// observers, not by the evaluator).
struct TrackingStep {
  const std::string& scene;
  int piece = 0;
  int history = 0;    // frames integrated so far in this piece (1 after the first update)
  bool last = false;  // the piece's last frame
  const SceneMaps& maps;
  const filters::LikelihoodVolume& likelihood;  // of this frame
  const filters::Localizer& localizer;          // after this frame's update
  filters::CellPose truth, estimate;
  double error_m = 0;
};
using TrackingObserver = std::function<void(const TrackingStep&)>;

// Ground-truth pose in continuous DESDF cells (x along columns, y along rows).
filters::CellPose TruthCell(const geometry::Desdf& desdf, const geometry::Floorplan& floorplan,
                            const geometry::Pose2& world_pose);
// The DESDF cells whose map pixel is free (where MCL draws its particles), [rows * cols].
std::vector<uint8_t> FreeCells(const geometry::Floorplan& floorplan, const geometry::Desdf& desdf);
// Throws floc::Error "<file>:<line>: pose (x, y) m is outside the floorplan ..." when a
// ground-truth pose lies outside the map (a corrupt pose would otherwise be a silent miss).
void CheckPoseInside(const geometry::Floorplan& floorplan, const geometry::Pose2& world_pose,
                     const std::string& file, size_t line);
// The same for every pose of a scene's poses.txt (line i + 1 holds pose i).
void CheckPosesInside(const geometry::Floorplan& floorplan, const data::SceneData& scene);
// Position error in metres between two cell poses.
double CellErrorM(const geometry::Desdf& desdf, const filters::CellPose& a,
                  const filters::CellPose& b);

// The rules between the fields of `options` (floc/core/option_problem.h), keys relative
// to the map it is read from (an oracle config, or a model config's `localization:`):
// - traj_len: a tracking piece scores its last 10 frames after its L = source_frames source
//   frames, so traj_len must exceed L + 9;
// - room_prior.classifier: required with room_prior.source classifier, read only with it.
// LoadOracleOptions checks them; the loaders of a model config's localization (the trainer's,
// PF-net's, LASER's) once they have set what the model decides (source_frames).
std::vector<OptionProblem> Validate(const OracleOptions& options);

// How many views of a chunk of `views` feed the localizer: the reference alone for a
// single-frame one (the histogram filter: F3Loc's single-frame localization), the last
// mcl_frames for a multi-frame one (MCL; with the ground-truth odometry between them).
int ChunkFrames(const OracleOptions& options, int views);

// Rays (left to right) for frame `index` of a scene; the oracle casts them from ground-truth
// depths, a model predicts them from images. Returning them may throw floc::Error.
using RayProvider = std::function<std::vector<float>(const data::SceneData& scene, size_t index)>;

// Room-type probabilities p(t | I) of frame `index` of a scene, over `types` (the room prior's
// "classifier" source).
struct RoomTypeSource {
  std::vector<std::string> types;
  std::function<std::vector<float>(const data::SceneData& scene, size_t index)> probs;
};

// The likelihood volume of frame `index` of a scene on its DESDF grid, for a localizer that
// scores poses from images without rays (LASER). May throw floc::Error.
using VolumeProvider = std::function<void(const SceneMaps& maps, const data::SceneData& scene,
                                          size_t index, filters::LikelihoodVolume* out)>;

// cache_dir holds one DESDF per scene (<cache_dir>/<scene>/desdf.{npy,yaml}). Chunks (the
// reference view localized, or the last mcl_frames views with MCL) and Structured3D frames
// (each frame on its own; MCL: one update of a fresh particle set).
ObservationResult EvaluateOracleObservation(const data::FrameSet& set, const std::string& split,
                                            const OracleOptions& options,
                                            const std::string& cache_dir);
TrackingResult EvaluateOracleTracking(const data::FrameSet& set, const std::string& split,
                                      const OracleOptions& options, const std::string& cache_dir,
                                      const TrackingObserver& observer = nullptr);
// The same tracking with rays from `rays` (its time, and the room source's, is reported as
// provider_ms_per_frame); `room`, when given, is each frame's room-type evidence.
TrackingResult EvaluateTracking(const data::FrameSet& set, const std::string& split,
                                const OracleOptions& options, const std::string& cache_dir,
                                const TrackingObserver& observer, const RayProvider& rays,
                                const RoomTypeSource* room = nullptr);
// The same tracking with likelihood volumes from `volumes` (their time is provider_ms_per_frame;
// likelihood_ms_per_frame is 0).
TrackingResult EvaluateTrackingVolumes(const data::FrameSet& set, const std::string& split,
                                       const OracleOptions& options, const std::string& cache_dir,
                                       const TrackingObserver& observer,
                                       const VolumeProvider& volumes);

}  // namespace floc::eval
