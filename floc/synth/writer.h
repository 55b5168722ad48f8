#pragma once
// `floc synth dataset`: generates floors and writes them in exactly the on-disk format of the
// Gibson Floorplan Localization Dataset (synth_f, synth_g, synth_t), the Structured3D layout of
// the reference's helper scripts (synth_s3d), DESDFs, and navigation episodes with captures
// for pre-training.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "floc/data/rooms.h"
#include "floc/geometry/desdf.h"
#include "floc/synth/generator.h"
#include "floc/synth/renderer.h"

namespace floc {
class ConfigNode;
}

namespace floc::synth {

struct SynthDatasetOptions {
  uint64_t seed = 0;
  int threads = 0;  // 0: all cores
  int train_scenes = 4, val_scenes = 1, test_scenes = 1;
  double resolution_m_per_px = 0.01;  // map.png (Gibson)
  GeneratorOptions layout;
  CameraModel camera;           // synth_f / synth_g / synth_t images
  double noise_sigma = 2.0;     // pixel noise, 0..255 units
  int f_chunks_per_scene = 10;  // synth_f
  int g_chunks_per_scene = 10;  // synth_g
  // Forward step between consecutive views of a chunk, metres (min, max; uniform).
  std::array<double, 2> f_step_m{0.15, 0.35}, g_step_m{0.15, 0.35};
  int t_frames = 300;                            // synth_t: frames per trajectory
  std::vector<std::string> t_splits = {"test"};  // splits that get a synth_t trajectory
  bool s3d_enabled = true;                       // synth_s3d
  int s3d_frames_per_scene = 10;
  CameraModel s3d_camera;  // 80 deg FOV, 0.02 m maps
  double s3d_max_roll_pitch_deg = 5.0;
  int episodes_per_scene = 20;  // training scenes only
  double robot_radius_m = 0.1;
  int capture_headings = 4;
  CameraModel capture_camera;  // 90 deg FOV at 1.5 m
  geometry::DesdfOptions desdf;
  // Per-pixel ground truth beside every image (synth_f / g / t, synth_s3d, the captures):
  // depth/<name>.png (16-bit, mm along the optical axis) and classes/<name>.png (ids of
  // classes.yaml), and per floor semantics.png (the top-down class raster at map resolution).
  bool targets = false;
};
SynthDatasetOptions LoadSynthDatasetOptions(const ConfigNode& node);
// The options as YAML that LoadSynthDatasetOptions reads back (every key explicit).
std::string SynthOptionsYaml(const SynthDatasetOptions& options);

struct SynthDatasetSummary {
  std::vector<std::string> scenes;
  int images = 0, episodes = 0, captures = 0;
  double seconds = 0;
};

// split.yaml of a set: the scenes of each split.
std::string SplitYaml(const std::vector<std::string>& train, const std::vector<std::string>& val,
                      const std::vector<std::string>& test);
// <set_dir>/camera.yaml (F_W, width, height, camera_height_m), atomically.
void WriteCamera(const std::string& set_dir, const CameraModel& camera);

// Writes everything under out_dir (which must not hold a previous dataset unless overwrite).
SynthDatasetSummary WriteSynthDataset(const SynthDatasetOptions& options,
                                      const std::string& out_dir,
                                      const std::string& resolved_config_yaml);

// Scene `index` of a dataset: its name and layout (deterministic from the seed).
std::string SceneName(int index);
Layout SceneLayout(const SynthDatasetOptions& options, int index);
uint64_t SceneSeed(uint64_t seed, int index);

// Writes one Gibson-layout scene folder: map.png, poses.txt, depth40/160.txt, rgb/ images named
// chunk-view (chunk_views > 0) or step (chunk_views == 0), and the evaluation-only room of each
// pose, and the room-type raster (rooms.png, rooms.yaml); with `targets`, depth/ and classes/
// beside rgb/ and semantics.png. Returns the number of images.
int WriteGibsonScene(const std::string& dir, const Scene& scene,
                     const std::vector<geometry::Pose2>& poses, int chunk_views,
                     const CameraModel& camera, double noise_sigma, uint64_t seed, int threads,
                     bool targets = false);

// The top-down class raster of a floor at map resolution (SurfaceClassNames() ids): wall where
// the map blocks, floor inside a room, each furniture box's kind over its footprint, 0 elsewhere.
Image8 SemanticRaster(const Scene& scene);
// classes.yaml: the class names by id.
std::string ClassesYaml();
// For a dataset written by WriteSynthDataset (with or without targets): semantics.png in every
// scene folder of synth_f / g / t / s3d and classes.yaml at its root, from layouts/ and the seed
// in dataset.yaml; throws floc::Error when a rebuilt floor differs from the scene's map.png.
// Returns the number of rasters written.
int WriteSemantics(const std::string& data_dir);
// The room-type raster of a floor (data/rooms.h): RoomTypes() position + 1 of the room of each
// map pixel, 0 outside every room; the table names every type.
data::RoomRaster RoomRasterOf(const Scene& scene);
// rooms.png and rooms.yaml in every scene folder of a dataset written by WriteSynthDataset
// (written without them), rebuilt as WriteSemantics does. Returns the number of folders.
int WriteRoomRasters(const std::string& data_dir);
// For a dataset written by WriteSynthDataset: per-pixel depth (episodes/depth/<image>, 16-bit
// mm along the optical axis) and classes (episodes/classes/<image>) of every capture in
// episodes/captures.csv, rendered at its pose; throws floc::Error (naming the line) when a stored
// capture is not what its pose renders. Returns the number of captures.
int WriteCaptureTargets(const std::string& data_dir, int threads);

}  // namespace floc::synth
