#include "floc/synth/writer.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <random>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/core/parallel.h"
#include "floc/core/png16.h"
#include "floc/core/progress.h"
#include "floc/data/text_io.h"
#include "floc/geometry/camera.h"
#include "floc/synth/episodes.h"
#include "floc/synth/navigation.h"

namespace floc::synth {
namespace {

using geometry::Pose2;

CameraModel LoadCamera(const ConfigNode& n, CameraModel c, bool fov_key) {
  c.width = n.GetInt("width", c.width, 8, 8192);
  c.height = n.GetInt("height", c.height, 8, 8192);
  if (fov_key && n.Has("fov_deg")) {
    c.f_w = FwFromFovDeg(n.GetDouble("fov_deg", 90.0, 10.0, 170.0));
  } else {
    if (fov_key) n.Get<double>("fov_deg", 0.0);  // known key, absent
    c.f_w = n.GetDouble("f_w", c.f_w, 0.05, 10.0);
  }
  c.height_m = n.GetDouble("height_m", c.height_m, 0.1, 5.0);
  n.Finish();
  return c;
}

// step_m: [min, max] of a chunk's forward steps, metres.
std::array<double, 2> LoadStepRange(const ConfigNode& n, std::array<double, 2> d) {
  const auto v = n.Get<std::vector<double>>("step_m", {d[0], d[1]});
  if (v.size() != 2) n.Fail("step_m", "needs two values, [min, max] in metres");
  if (!(v[0] >= 0.01 && v[0] <= v[1] && v[1] <= 5.0))
    n.Fail("step_m", fmt::format("[{}, {}]: needs 0.01 <= min <= max <= 5", v[0], v[1]));
  return {v[0], v[1]};
}

std::string RoomLine(const Scene& s, double x, double y) {
  const int r = s.RoomAtWorld(x, y);
  return fmt::format("{} {}\n", r, r >= 0 ? s.layout.rooms[r].type : "outside");
}

}  // namespace

std::string SplitYaml(const std::vector<std::string>& train, const std::vector<std::string>& val,
                      const std::vector<std::string>& test) {
  auto list = [](const std::vector<std::string>& v) {
    if (v.empty()) return std::string(" []\n");
    std::string s = "\n";
    for (const auto& x : v) s += "  - " + x + "\n";
    return s;
  };
  return "train:" + list(train) + "val:" + list(val) + "test:" + list(test);
}

void WriteCamera(const std::string& set_dir, const CameraModel& c) {
  WriteFileAtomic(set_dir + "/camera.yaml",
                  fmt::format("F_W: {}\nwidth: {}\nheight: {}\ncamera_height_m: {}\n", c.f_w,
                              c.width, c.height, c.height_m));
}

SynthDatasetOptions LoadSynthDatasetOptions(const ConfigNode& n) {
  SynthDatasetOptions o;
  o.seed = static_cast<uint64_t>(n.Get<int64_t>("seed", 0));
  o.threads = n.GetInt("threads", o.threads, 0, 4096);
  const ConfigNode sc = n.Child("scenes");
  o.train_scenes = sc.GetInt("train", o.train_scenes, 0, 100000);
  o.val_scenes = sc.GetInt("val", o.val_scenes, 0, 100000);
  o.test_scenes = sc.GetInt("test", o.test_scenes, 0, 100000);
  sc.Finish();
  if (o.train_scenes + o.val_scenes + o.test_scenes == 0) sc.Fail("train", "no scenes at all");
  o.resolution_m_per_px = n.GetDouble("resolution_m_per_px", o.resolution_m_per_px, 0.001, 0.1);
  o.layout = LoadGeneratorOptions(n.Child("layout"));
  o.camera = LoadCamera(n.Child("camera"), o.camera, true);
  o.noise_sigma = n.GetDouble("noise_sigma", o.noise_sigma, 0.0, 50.0);
  const ConfigNode f = n.Child("synth_f");
  o.f_chunks_per_scene = f.GetInt("chunks_per_scene", o.f_chunks_per_scene, 0, 1000000);
  o.f_step_m = LoadStepRange(f, o.f_step_m);
  f.Finish();
  const ConfigNode g = n.Child("synth_g");
  o.g_chunks_per_scene = g.GetInt("chunks_per_scene", o.g_chunks_per_scene, 0, 1000000);
  o.g_step_m = LoadStepRange(g, o.g_step_m);
  g.Finish();
  const ConfigNode t = n.Child("synth_t");
  o.t_frames = t.GetInt("frames", o.t_frames, 20, 10000000);
  o.t_splits = t.Get<std::vector<std::string>>("splits", o.t_splits);
  for (const auto& s : o.t_splits) {
    if (s != "train" && s != "val" && s != "test")
      t.Fail("splits", "entries must be train, val or test");
  }
  t.Finish();
  const ConfigNode s3 = n.Child("synth_s3d");
  o.s3d_enabled = s3.Get<bool>("enabled", o.s3d_enabled);
  o.s3d_frames_per_scene = s3.GetInt("frames_per_scene", o.s3d_frames_per_scene, 0, 1000000);
  o.s3d_max_roll_pitch_deg =
      s3.GetDouble("max_roll_pitch_deg", o.s3d_max_roll_pitch_deg, 0.0, 30.0);
  CameraModel s3d;
  s3d.width = 160;
  s3d.height = 90;
  s3d.f_w = FwFromFovDeg(80.0);
  o.s3d_camera = LoadCamera(s3.Child("camera"), s3d, true);
  s3.Finish();
  const ConfigNode e = n.Child("episodes");
  o.episodes_per_scene = e.GetInt("per_scene", o.episodes_per_scene, 0, 1000000);
  o.robot_radius_m = e.GetDouble("robot_radius_m", o.robot_radius_m, 0.01, 2.0);
  o.capture_headings = e.GetInt("headings", o.capture_headings, 1, 64);
  CameraModel cap;
  cap.width = 128;
  cap.height = 128;
  cap.f_w = FwFromFovDeg(90.0);
  cap.height_m = 1.5;
  o.capture_camera = LoadCamera(e.Child("camera"), cap, true);
  e.Finish();
  n.Child("desdf").Refuse("threads", "threads are set by the top-level `threads` key");
  o.desdf = geometry::LoadDesdfOptions(n.Child("desdf"));
  o.targets = n.Get<bool>("targets", o.targets);
  n.Finish();
  return o;
}

std::string SynthOptionsYaml(const SynthDatasetOptions& o) {
  auto cam = [](const CameraModel& c) {
    return fmt::format("{{width: {}, height: {}, f_w: {}, height_m: {}}}", c.width, c.height, c.f_w,
                       c.height_m);
  };
  std::string splits;
  for (const auto& s : o.t_splits) splits += (splits.empty() ? "" : ", ") + s;
  const GeneratorOptions& g = o.layout;
  return fmt::format(
      "seed: {}\nthreads: {}\nscenes: {{train: {}, val: {}, test: {}}}\nresolution_m_per_px: {}\n"
      "layout: {{kind: {}, min_rooms: {}, max_rooms: {}, repetition: {}, corridor_width_m: {}, "
      "min_room_width_m: {}, "
      "max_room_width_m: {}, min_room_depth_m: {}, max_room_depth_m: {}, door_width_m: {}, "
      "internal_door_probability: {}, "
      "wall_thickness_m: {}, ceiling_height_m: {}}}\n"
      "camera: {}\nnoise_sigma: {}\nsynth_f: {{chunks_per_scene: {}, step_m: [{}, {}]}}\n"
      "synth_g: {{chunks_per_scene: {}, step_m: [{}, {}]}}\n"
      "synth_t: {{frames: {}, splits: [{}]}}\n"
      "synth_s3d: {{enabled: {}, frames_per_scene: {}, max_roll_pitch_deg: {}, camera: {}}}\n"
      "episodes: {{per_scene: {}, robot_radius_m: {}, headings: {}, camera: {}}}\n"
      "desdf: {{orientations: {}, cell_size_m: {}, max_range_m: {}}}\ntargets: {}\n",
      o.seed, o.threads, o.train_scenes, o.val_scenes, o.test_scenes, o.resolution_m_per_px, g.kind,
      g.min_rooms, g.max_rooms, g.repetition, g.corridor_width_m, g.min_room_width_m,
      g.max_room_width_m, g.min_room_depth_m, g.max_room_depth_m, g.door_width_m,
      g.internal_door_probability, g.wall_thickness_m, g.ceiling_height_m, cam(o.camera),
      o.noise_sigma, o.f_chunks_per_scene, o.f_step_m[0], o.f_step_m[1], o.g_chunks_per_scene,
      o.g_step_m[0], o.g_step_m[1], o.t_frames, splits, o.s3d_enabled ? "true" : "false",
      o.s3d_frames_per_scene, o.s3d_max_roll_pitch_deg, cam(o.s3d_camera), o.episodes_per_scene,
      o.robot_radius_m, o.capture_headings, cam(o.capture_camera), o.desdf.orientations,
      o.desdf.cell_size_m, o.desdf.max_range_m, o.targets ? "true" : "false");
}

std::string SceneName(int index) { return fmt::format("scene_{:05d}", index); }

uint64_t SceneSeed(uint64_t seed, int index) {
  uint64_t z =
      seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(index) * 0xBF58476D1CE4E5B9ULL + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Layout SceneLayout(const SynthDatasetOptions& o, int index) {
  return GenerateLayout(SceneSeed(o.seed, index), o.layout, SceneName(index));
}

Image8 SemanticRaster(const Scene& scene) {
  const geometry::Floorplan& fp = scene.floorplan;
  Image8 img;
  img.rows = fp.rows();
  img.cols = fp.cols();
  img.channels = 1;
  img.data.assign(static_cast<size_t>(img.rows) * img.cols, 0);
  const uint8_t wall = SurfaceClassId("wall"), floor = SurfaceClassId("floor");
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      img.data[static_cast<size_t>(r) * img.cols + c] = !fp.IsFree(r, c)               ? wall
                                                        : scene.RoomAtPixel(r, c) >= 0 ? floor
                                                                                       : 0;
  for (const Box& b : scene.boxes) {
    const uint8_t id = SurfaceClassId(b.kind);
    const int c0 = std::max(0, static_cast<int>(std::floor(fp.WorldToCol(b.x0)))),
              c1 = std::min(img.cols - 1, static_cast<int>(std::floor(fp.WorldToCol(b.x1)))),
              r0 = std::max(0, static_cast<int>(std::floor(fp.WorldToRow(b.y0)))),
              r1 = std::min(img.rows - 1, static_cast<int>(std::floor(fp.WorldToRow(b.y1))));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        uint8_t& v = img.data[static_cast<size_t>(r) * img.cols + c];
        if (v != wall) v = id;
      }
  }
  return img;
}

std::string ClassesYaml() {
  std::string y =
      "# Class ids of classes/*.png and semantics.png (floc synth, targets: true).\nclasses:\n";
  const auto& names = SurfaceClassNames();
  for (size_t i = 0; i < names.size(); ++i) y += fmt::format("  {}: {}\n", i, names[i]);
  return y;
}

namespace {

// The options a dataset folder was written with (its dataset.yaml).
SynthDatasetOptions DatasetOptionsOf(const std::string& data) {
  const std::string yaml = data + "/dataset.yaml";
  if (!FileExists(yaml))
    throw Error(fmt::format("{}: no dataset.yaml (not a floc synth dataset)", data));
  return LoadSynthDatasetOptions(ConfigNode::FromString(ReadFile(yaml), yaml));
}

// Scene `i` of a dataset rebuilt from layouts/ and its seed; with `map_dir`, an error when the
// rebuilt floor differs from <map_dir>/map.png (a dataset written by another version).
Scene RebuildScene(const std::string& data, const SynthDatasetOptions& o, int i, double res,
                   const std::string& map_dir = "") {
  const std::string layout_path = data + "/layouts/" + SceneName(i) + ".json";
  if (!FileExists(layout_path)) throw Error(fmt::format("{} does not exist", layout_path));
  const Scene scene = BuildScene(LoadLayout(layout_path), SceneSeed(o.seed, i), res);
  if (!map_dir.empty()) {
    const geometry::Floorplan fp = geometry::Floorplan::LoadPng(map_dir + "/map.png", res);
    if (fp.values() != scene.floorplan.values()) {
      throw Error(fmt::format(
          "{}/map.png: the floor rebuilt from {} (seed {}) differs from it; was the dataset "
          "written by another version?",
          map_dir, layout_path, o.seed));
    }
  }
  return scene;
}

// Calls `write(dir, scene)` for every scene folder of synth_f / g / t / s3d with the floor
// rebuilt at that set's resolution (checked against the folder's map.png); returns the count.
int ForEachSceneFolder(const std::string& data,
                       const std::function<void(const std::string&, const Scene&)>& write) {
  const SynthDatasetOptions o = DatasetOptionsOf(data);
  const int total = o.train_scenes + o.val_scenes + o.test_scenes;
  int written = 0;
  for (int i = 0; i < total; ++i) {
    const std::string name = SceneName(i);
    const std::vector<std::pair<std::string, double>> sets = {{"synth_f", o.resolution_m_per_px},
                                                              {"synth_g", o.resolution_m_per_px},
                                                              {"synth_t", o.resolution_m_per_px},
                                                              {"synth_s3d", 0.02}};
    for (const auto& [set, res] : sets) {
      const std::string dir = data + "/" + set + "/" + name;
      if (!DirExists(dir)) continue;
      write(dir, RebuildScene(data, o, i, res, dir));
      ++written;
    }
  }
  return written;
}

}  // namespace

int WriteSemantics(const std::string& data) {
  const int written = ForEachSceneFolder(data, [](const std::string& dir, const Scene& scene) {
    WritePngAtomic(dir + "/semantics.png", SemanticRaster(scene));
  });
  WriteFileAtomic(data + "/classes.yaml", ClassesYaml());
  return written;
}

data::RoomRaster RoomRasterOf(const Scene& scene) {
  data::RoomRaster r;
  r.rows = scene.floorplan.rows();
  r.cols = scene.floorplan.cols();
  const auto& types = RoomTypes();
  // Ids are RoomTypes() positions + 1 on every floor, so that one id means one type set-wide.
  for (size_t t = 0; t < types.size(); ++t) r.names[static_cast<int>(t) + 1] = types[t];
  std::vector<uint8_t> id_of_room;
  for (const Room& room : scene.layout.rooms)
    id_of_room.push_back(static_cast<uint8_t>(RoomTypeIndex(room.type) + 1));
  r.ids.resize(scene.room_px.size());
  for (size_t i = 0; i < r.ids.size(); ++i) {
    const int room = scene.room_px[i];
    r.ids[i] = room >= 0 ? id_of_room[static_cast<size_t>(room)] : 0;
  }
  return r;
}

int WriteRoomRasters(const std::string& data) {
  return ForEachSceneFolder(data, [](const std::string& dir, const Scene& scene) {
    data::SaveRoomRaster(dir, RoomRasterOf(scene));
  });
}

int WriteCaptureTargets(const std::string& data, int threads) {
  const SynthDatasetOptions o = DatasetOptionsOf(data);
  const std::string csv = data + "/episodes/captures.csv";
  if (!FileExists(csv)) throw Error(fmt::format("{} does not exist (no captures)", csv));
  struct Capture {
    std::string image;
    Pose2 pose;
    int line = 0;
  };
  std::map<std::string, std::vector<Capture>> by_scene;  // scene -> its captures in file order
  const data::CsvRows rows = data::ReadCsv(csv);
  const int c_img = data::CsvColumn(rows, "image", csv),
            c_scene = data::CsvColumn(rows, "scene", csv), c_x = data::CsvColumn(rows, "x", csv),
            c_y = data::CsvColumn(rows, "y", csv), c_yaw = data::CsvColumn(rows, "yaw", csv);
  for (const auto& [no, f] : rows.rows) {
    const std::string where = fmt::format("{}:{}", csv, no);
    Capture c;
    c.image = f[c_img];
    c.line = no;
    c.pose = {data::ParseFiniteField(f[c_x], where + " (x)"),
              data::ParseFiniteField(f[c_y], where + " (y)"),
              data::ParseFiniteField(f[c_yaw], where + " (yaw)")};
    by_scene[f[c_scene]].push_back(c);
  }
  const int total = o.train_scenes + o.val_scenes + o.test_scenes;
  int written = 0;
  double worst_frac = 0;
  std::string worst_image;
  Progress progress("synth targets", static_cast<int64_t>(by_scene.size()));
  for (int i = 0; i < total; ++i) {
    const std::string name = SceneName(i);
    const auto it = by_scene.find(name);
    if (it == by_scene.end()) continue;
    const std::string map_dir = data + "/synth_f/" + name;
    const Scene scene = RebuildScene(data, o, i, o.resolution_m_per_px,
                                     DirExists(map_dir) ? map_dir : std::string());
    MakeDirs(data + "/episodes/depth/" + name);
    MakeDirs(data + "/episodes/classes/" + name);
    const std::vector<Capture>& caps = it->second;
    std::vector<std::string> mismatch(caps.size());
    std::vector<double> differ_frac(caps.size(), 0.0);
    ParallelFor(
        static_cast<int64_t>(caps.size()), threads,
        [&](int64_t k) {
          const Capture& c = caps[k];
          // The capture's noise seed, as the writer drew it (its index within the floor).
          const std::string stem = c.image.substr(c.image.rfind('/') + 1);
          const uint64_t index = std::stoull(stem.substr(0, stem.find('.')));
          RenderTargets t;
          const Image8 img = Render(scene, c.pose, o.capture_camera,
                                    {o.noise_sigma, SceneSeed(o.seed, i) + 100 + index}, &t);
          // The stored image must be what this pose renders, compared in 8 x 8 pixel blocks.
          // Not exactly: captures.csv keeps the pose to 1 mm and 1e-6 rad, and the renderer's
          // wall lookups flip at exact map-pixel edges, where the capture positions (multiples of
          // 5 cm) lie, so a band of columns may change shade (up to 20 % of the blocks on the
          // bench data); another floor or pose changes most blocks.
          const Image8 stored = ReadPng(data + "/episodes/" + c.image);
          differ_frac[k] = 1.0;
          if (stored.data.size() == img.data.size()) {
            const int bw = (img.cols + 7) / 8, bh = (img.rows + 7) / 8;
            std::vector<double> sum(static_cast<size_t>(bw) * bh * 3, 0.0), n(sum.size(), 0.0);
            for (int r = 0; r < img.rows; ++r)
              for (int q = 0; q < img.cols; ++q)
                for (int ch = 0; ch < 3; ++ch) {
                  const size_t p = (static_cast<size_t>(r) * img.cols + q) * 3 + ch;
                  const size_t b = (static_cast<size_t>(r / 8) * bw + q / 8) * 3 + ch;
                  sum[b] += static_cast<int>(stored.data[p]) - img.data[p];
                  n[b] += 1;
                }
            int differ = 0;
            for (size_t b = 0; b < sum.size(); ++b) differ += std::fabs(sum[b] / n[b]) > 10.0;
            differ_frac[k] = static_cast<double>(differ) / static_cast<double>(sum.size());
          }
          if (stored.data.size() != img.data.size() || differ_frac[k] > 0.5) {
            mismatch[k] = fmt::format(
                "{}:{}: episodes/{} is not what its pose renders ({:.0f} % of its 8 x 8 blocks "
                "differ); was the dataset written by another version?",
                csv, c.line, c.image, 100 * differ_frac[k]);
            return;
          }
          WritePng16Atomic(data + "/episodes/depth/" + c.image, t.rows, t.cols, t.depth_mm);
          Image8 cls;
          cls.rows = t.rows;
          cls.cols = t.cols;
          cls.channels = 1;
          cls.data = std::move(t.classes);
          WritePngAtomic(data + "/episodes/classes/" + c.image, cls);
        },
        4);
    for (const std::string& m : mismatch)
      if (!m.empty()) throw Error(m);
    for (size_t k = 0; k < caps.size(); ++k) {
      if (differ_frac[k] > worst_frac) {
        worst_frac = differ_frac[k];
        worst_image = caps[k].image;
      }
    }
    written += static_cast<int>(caps.size());
    progress.Tick();
  }
  progress.Done();
  if (written == 0) throw Error(fmt::format("{}: no capture of a known floor", csv));
  spdlog::info(
      "synth targets: re-rendered captures agree with the stored ones; at most {:.2f} % "
      "of a capture's 8 x 8 block means differ by more than 10 ({})",
      100 * worst_frac, worst_image.empty() ? "none" : worst_image);
  WriteFileAtomic(data + "/classes.yaml", ClassesYaml());
  // The marker of a finished run (scripts/reproduce.sh's stage output).
  WriteFileAtomic(data + "/episodes/targets.yaml",
                  fmt::format("# floc synth targets: per-pixel depth (16-bit PNG, mm along the "
                              "optical axis) in depth/, class ids (classes.yaml) in classes/\n"
                              "captures: {}\n",
                              written));
  return written;
}

namespace {

// The image and, with targets, depth/ and classes/ beside it (rgb/X.png -> depth/X.png).
void WriteView(const std::string& dir, const std::string& sub, const std::string& file,
               const Scene& scene, const Pose2& pose, const CameraModel& camera,
               const RenderOptions& ro, bool targets) {
  RenderTargets t;
  const Image8 img = Render(scene, pose, camera, ro, targets ? &t : nullptr);
  WritePngAtomic(dir + "/" + sub + "/" + file, img);
  if (!targets) return;
  WritePng16Atomic(dir + "/depth/" + file, t.rows, t.cols, t.depth_mm);
  Image8 cls;
  cls.rows = t.rows;
  cls.cols = t.cols;
  cls.channels = 1;
  cls.data = std::move(t.classes);
  WritePngAtomic(dir + "/classes/" + file, cls);
}

}  // namespace

int WriteGibsonScene(const std::string& dir, const Scene& scene,
                     const std::vector<Pose2>& exact_poses, int chunk_views,
                     const CameraModel& camera, double noise_sigma, uint64_t seed, int threads,
                     bool targets) {
  MakeDirs(dir + "/rgb");
  if (targets) {
    MakeDirs(dir + "/depth");
    MakeDirs(dir + "/classes");
    WritePngAtomic(dir + "/semantics.png", SemanticRaster(scene));
  }
  std::vector<Pose2> poses;
  for (const Pose2& p : exact_poses) poses.push_back(data::QuantizePose(p));
  scene.floorplan.SavePng(dir + "/map.png");
  data::SaveRoomRaster(dir, RoomRasterOf(scene));
  data::SavePoses(dir + "/poses.txt", poses);
  for (int n : {40, 160}) {
    std::vector<std::vector<float>> depths(poses.size());
    for (size_t i = 0; i < poses.size(); ++i)
      depths[i] = geometry::ColumnDepths(scene.floorplan, poses[i], n, camera.f_w, 15.0);
    data::SaveDepths(fmt::format("{}/depth{}.txt", dir, n), depths);
  }
  std::string rooms;
  for (const Pose2& p : poses) rooms += RoomLine(scene, p.x_m, p.y_m);
  WriteFileAtomic(dir + "/rooms_eval_only.txt", rooms);
  const int64_t n = static_cast<int64_t>(poses.size());
  // An I/O error (disk full, no permission) leaves the loop as one floc::Error.
  ParallelFor(
      n, threads,
      [&](int64_t i) {
        const RenderOptions ro{noise_sigma, seed + static_cast<uint64_t>(i)};
        const std::string file =
            chunk_views > 0 ? fmt::format("{:05d}-{}.png", i / chunk_views, i % chunk_views)
                            : fmt::format("{:05d}.png", i);
        WriteView(dir, "rgb", file, scene, poses[i], camera, ro, targets);
      },
      4);
  return static_cast<int>(n);
}

namespace {

// The CSVs of the pre-training captures, filled scene by scene.
struct CaptureTables {
  std::string episodes_csv = "scene,episode,difficulty,start_x,start_y,goal_x,goal_y,geodesic_m\n";
  std::string captures_csv =
      "image,scene,episode,difficulty,position,position_id,heading,x,y,yaw\n";
  std::string captures_eval =
      "# EVALUATION ONLY: ground-truth rooms of the captures; pre-training must not read "
      "this.\nimage,room_id,room_type\n";
};

// One scene of the Structured3D-layout set into dir (its map at 0.02 m, single frames with
// random roll and pitch, depths, rooms) and its DESDF into desdf_dir; returns the images.
int WriteS3dScene(const SynthDatasetOptions& o, const Layout& layout, uint64_t seed,
                  const std::string& dir, const std::string& desdf_dir,
                  const geometry::DesdfOptions& dopt, std::mt19937_64& rng) {
  const Scene s3 = BuildScene(layout, seed, 0.02);
  MakeDirs(dir + "/imgs");
  s3.floorplan.SavePng(dir + "/map.png");
  data::SaveRoomRaster(dir, RoomRasterOf(s3));
  if (o.targets) {
    MakeDirs(dir + "/depth");
    MakeDirs(dir + "/classes");
    WritePngAtomic(dir + "/semantics.png", SemanticRaster(s3));
  }
  const auto poses =
      SampleChunks(s3.floorplan, s3.clearance_m, o.s3d_frames_per_scene, {1, false, 0.25}, rng);
  std::uniform_real_distribution<double> rp(-o.s3d_max_roll_pitch_deg, o.s3d_max_roll_pitch_deg);
  std::string lines, rooms;
  int images = 0;
  std::vector<std::vector<float>> depths;
  for (size_t k = 0; k < poses.size(); ++k) {
    CameraModel cam = o.s3d_camera;
    cam.roll_rad = rp(rng) * M_PI / 180;
    cam.pitch_rad = rp(rng) * M_PI / 180;
    WriteView(dir, "imgs", fmt::format("{:03d}.png", k), s3, poses[k], cam,
              {o.noise_sigma, seed + 3 + k}, o.targets);
    lines += fmt::format(
        "{:.3f} {:.3f} {:.6f} {:.6f} {:.6f}\n", s3.floorplan.WorldToCol(poses[k].x_m),
        s3.floorplan.WorldToRow(poses[k].y_m), poses[k].yaw_rad, cam.roll_rad, cam.pitch_rad);
    depths.push_back(geometry::ColumnDepths(s3.floorplan, poses[k], 40, cam.f_w, 15.0));
    rooms += RoomLine(s3, poses[k].x_m, poses[k].y_m);
    ++images;
  }
  WriteFileAtomic(dir + "/poses_map.txt", lines);
  data::SaveDepths(dir + "/depth40.txt", depths);
  WriteFileAtomic(dir + "/rooms_eval_only.txt", rooms);
  geometry::DesdfOptions d3 = dopt;
  d3.max_range_m = 20.0;
  geometry::LoadOrComputeDesdf(s3.floorplan, d3, desdf_dir);
  return images;
}

// One training scene's navigation episodes and their captures (episodes/<scene>/N.png), rows
// added to the capture tables.
void WriteEpisodeCaptures(const SynthDatasetOptions& o, const Scene& scene, const std::string& name,
                          uint64_t seed, const std::string& out, std::mt19937_64& rng,
                          CaptureTables* t, SynthDatasetSummary* sum) {
  const auto eps = SampleEpisodes(scene, name, o.episodes_per_scene, o.robot_radius_m, rng);
  if (static_cast<int>(eps.size()) < o.episodes_per_scene) {
    spdlog::info("synth: {} holds {} of {} episodes (floor too small for some difficulty bins)",
                 name, eps.size(), o.episodes_per_scene);
  }
  MakeDirs(out + "/episodes/" + name);
  if (o.targets) {
    MakeDirs(out + "/episodes/depth/" + name);
    MakeDirs(out + "/episodes/classes/" + name);
  }
  struct Shot {
    std::string image;
    Pose2 pose;
    int episode, position_id, heading;
    std::string difficulty, position;
  };
  std::vector<Shot> shots;
  std::uniform_real_distribution<double> off(0, 2 * M_PI);
  for (const Episode& e : eps) {
    t->episodes_csv +=
        fmt::format("{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", name, e.id, e.difficulty,
                    e.start_x, e.start_y, e.goal_x, e.goal_y, e.geodesic_m);
    for (int end = 0; end < 2; ++end) {
      const double x = end ? e.goal_x : e.start_x, y = end ? e.goal_y : e.start_y;
      const double base = off(rng);
      for (int h = 0; h < o.capture_headings; ++h) {
        const double yaw = geometry::WrapAngle(base + 2 * M_PI * h / o.capture_headings);
        const std::string img = fmt::format("{}/{:05d}.png", name, static_cast<int>(shots.size()));
        shots.push_back(
            {img, {x, y, yaw}, e.id, e.id * 2 + end, h, e.difficulty, end ? "goal" : "start"});
      }
    }
  }
  const int64_t n = static_cast<int64_t>(shots.size());
  ParallelFor(
      n, o.threads,
      [&](int64_t k) {
        // Captures: episodes/<scene>/N.png, with targets episodes/depth/<scene>/N.png.
        WriteView(out + "/episodes", ".", shots[k].image, scene, shots[k].pose, o.capture_camera,
                  {o.noise_sigma, seed + 100 + static_cast<uint64_t>(k)}, o.targets);
      },
      4);
  for (const Shot& s : shots) {
    t->captures_csv += fmt::format("{},{},{},{},{},{},{},{:.3f},{:.3f},{:.6f}\n", s.image, name,
                                   s.episode, s.difficulty, s.position, s.position_id, s.heading,
                                   s.pose.x_m, s.pose.y_m, s.pose.yaw_rad);
    const int room = scene.RoomAtWorld(s.pose.x_m, s.pose.y_m);
    t->captures_eval += fmt::format("{},{},{}\n", s.image, room,
                                    room >= 0 ? scene.layout.rooms[room].type : "outside");
  }
  sum->episodes += static_cast<int>(eps.size());
  sum->captures += static_cast<int>(shots.size());
}

}  // namespace

SynthDatasetSummary WriteSynthDataset(const SynthDatasetOptions& o, const std::string& out,
                                      const std::string& resolved) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  if (FileExists(out + "/dataset.yaml")) {
    throw Error(fmt::format(
        "{}: already holds a dataset (dataset.yaml); choose another --out or remove it", out));
  }
  MakeDirs(out);
  SynthDatasetSummary sum;
  std::vector<std::string> train, val, test;
  const int total = o.train_scenes + o.val_scenes + o.test_scenes;
  for (int i = 0; i < total; ++i) {
    const std::string name = SceneName(i);
    (i < o.train_scenes ? train : i < o.train_scenes + o.val_scenes ? val : test).push_back(name);
    sum.scenes.push_back(name);
  }
  auto split_of = [&](int i) {
    return i < o.train_scenes ? "train" : i < o.train_scenes + o.val_scenes ? "val" : "test";
  };
  std::vector<std::string> t_train, t_val, t_test;
  CaptureTables captures;
  Progress progress("synth dataset", total);
  for (int i = 0; i < total; ++i) {
    const std::string name = SceneName(i);
    const uint64_t seed = SceneSeed(o.seed, i);
    const Layout layout = SceneLayout(o, i);
    SaveLayout(out + "/layouts/" + name + ".json", layout);
    const Scene scene = BuildScene(layout, seed, o.resolution_m_per_px);
    std::mt19937_64 rng(seed ^ 0x5eed);
    if (o.f_chunks_per_scene > 0) {
      const auto poses = SampleChunks(scene.floorplan, scene.clearance_m, o.f_chunks_per_scene,
                                      {4, false, 0.25, o.f_step_m[0], o.f_step_m[1]}, rng);
      sum.images += WriteGibsonScene(out + "/synth_f/" + name, scene, poses, 4, o.camera,
                                     o.noise_sigma, seed, o.threads, o.targets);
    }
    if (o.g_chunks_per_scene > 0) {
      const auto poses = SampleChunks(scene.floorplan, scene.clearance_m, o.g_chunks_per_scene,
                                      {4, true, 0.25, o.g_step_m[0], o.g_step_m[1]}, rng);
      sum.images += WriteGibsonScene(out + "/synth_g/" + name, scene, poses, 4, o.camera,
                                     o.noise_sigma, seed + 1, o.threads, o.targets);
    }
    const std::string split = split_of(i);
    if (std::find(o.t_splits.begin(), o.t_splits.end(), split) != o.t_splits.end()) {
      const auto poses = SampleTrajectory(scene.floorplan, scene.clearance_m, o.t_frames, {}, rng);
      sum.images += WriteGibsonScene(out + "/synth_t/" + name, scene, poses, 0, o.camera,
                                     o.noise_sigma, seed + 2, o.threads, o.targets);
      (split == std::string("train") ? t_train
       : split == std::string("val") ? t_val
                                     : t_test)
          .push_back(name);
    }
    // DESDF at the dataset root, as the Gibson release ships it.
    geometry::DesdfOptions dopt = o.desdf;
    dopt.threads = o.threads;
    geometry::LoadOrComputeDesdf(scene.floorplan, dopt, out + "/desdf/" + name);

    if (o.s3d_enabled && o.s3d_frames_per_scene > 0)
      sum.images += WriteS3dScene(o, layout, seed, out + "/synth_s3d/" + name,
                                  out + "/desdf_s3d/" + name, dopt, rng);
    if (split == std::string("train") && o.episodes_per_scene > 0)
      WriteEpisodeCaptures(o, scene, name, seed, out, rng, &captures, &sum);
    progress.Tick();
  }
  progress.Done();
  for (const char* set : {"synth_f", "synth_g"}) {
    if ((std::string(set) == "synth_f" ? o.f_chunks_per_scene : o.g_chunks_per_scene) == 0)
      continue;
    WriteFileAtomic(out + "/" + set + "/split.yaml", SplitYaml(train, val, test));
    WriteCamera(out + "/" + set, o.camera);
  }
  if (!t_train.empty() || !t_val.empty() || !t_test.empty()) {
    WriteFileAtomic(out + "/synth_t/split.yaml", SplitYaml(t_train, t_val, t_test));
    WriteCamera(out + "/synth_t", o.camera);
  }
  if (o.s3d_enabled && o.s3d_frames_per_scene > 0) {
    WriteFileAtomic(out + "/synth_s3d/split.yaml", SplitYaml(train, val, test));
    WriteCamera(out + "/synth_s3d", o.s3d_camera);
  }
  if (sum.episodes > 0) {
    WriteFileAtomic(out + "/episodes/episodes.csv", captures.episodes_csv);
    WriteFileAtomic(out + "/episodes/captures.csv", captures.captures_csv);
    WriteFileAtomic(out + "/episodes/captures_eval_only.csv", captures.captures_eval);
    WriteCamera(out + "/episodes", o.capture_camera);
  }
  if (o.targets) WriteFileAtomic(out + "/classes.yaml", ClassesYaml());
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Written last: its presence marks a complete dataset.
  WriteFileAtomic(
      out + "/dataset.yaml",
      fmt::format(
          "# floc synthetic dataset; resolved config below.\n# scenes {}, images {}, episodes {}, "
          "captures {}, {:.1f} s\n{}",
          sum.scenes.size(), sum.images, sum.episodes, sum.captures, sum.seconds, resolved));
  return sum;
}

}  // namespace floc::synth
