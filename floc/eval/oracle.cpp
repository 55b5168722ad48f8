#include "floc/eval/oracle.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/core/progress.h"
#include "floc/core/stopwatch.h"
#include "floc/eval/image_localizer.h"

namespace floc::eval {
namespace {

struct SceneContext {
  SceneMaps maps;
  data::SceneData data;
};

SceneContext LoadContext(const data::FrameSet& set, const std::string& scene,
                         const OracleOptions& o, const std::string& cache_dir,
                         bool poses_only = false) {
  SceneContext ctx;
  ctx.maps = LoadSceneMaps(set.MapPath(scene), scene, o, cache_dir);
  ctx.data = set.LoadScene(scene, o.depth_source == OracleOptions::DepthSource::kFile && !poses_only
                                      ? o.depth_columns
                                      : 0);
  CheckPosesInside(ctx.maps.floorplan, ctx.data);
  return ctx;
}

// Ground-truth column depths of frame i: its depth<N>.txt line, or cast on the map
// (options.depth_source).
std::vector<float> FrameDepths(const SceneMaps& maps, const data::SceneData& scene,
                               const OracleOptions& o, double f_w, size_t i) {
  if (o.depth_source == OracleOptions::DepthSource::kFile) return scene.depths.at(i);
  return geometry::ColumnDepths(maps.floorplan, scene.poses[i], o.depth_columns, f_w,
                                o.max_depth_m);
}

std::vector<std::string> Scenes(const data::FrameSet& set, const std::string& split,
                                const OracleOptions& o) {
  std::vector<std::string> s = set.split().Get(split);
  if (s.empty())
    throw Error(fmt::format("{}/split.yaml: split '{}' has no scenes", set.dir(), split));
  if (o.max_scenes > 0 && static_cast<int>(s.size()) > o.max_scenes) s.resize(o.max_scenes);
  return s;
}

}  // namespace

filters::CellPose TruthCell(const geometry::Desdf& d, const geometry::Floorplan& fp,
                            const geometry::Pose2& p) {
  filters::CellPose c;
  c.x_cell = d.ColToCellX(fp.WorldToCol(p.x_m));
  c.y_cell = d.RowToCellY(fp.WorldToRow(p.y_m));
  c.yaw_rad = p.yaw_rad;
  return c;
}

std::vector<uint8_t> FreeCells(const geometry::Floorplan& floorplan, const geometry::Desdf& d) {
  // The map value at each cell's pixel (0, blocked, outside the map), then free or not.
  std::vector<uint8_t> m = SampleOnCells(floorplan.values(), floorplan.rows(), floorplan.cols(), d);
  for (uint8_t& v : m) v = v == 255;
  return m;
}

void CheckPoseInside(const geometry::Floorplan& fp, const geometry::Pose2& p,
                     const std::string& file, size_t line) {
  const double col = fp.WorldToCol(p.x_m), row = fp.WorldToRow(p.y_m);
  // Compared as doubles: a pose at 1e30 m must not overflow an int conversion.
  if (!(col >= 0 && row >= 0 && col < fp.cols() && row < fp.rows())) {
    throw Error(fmt::format(
        "{}:{}: pose ({:g}, {:g}) m is outside the floorplan ({:g} x {:g} m, centred on 0)", file,
        line, p.x_m, p.y_m, fp.cols() * fp.resolution_m_per_px(),
        fp.rows() * fp.resolution_m_per_px()));
  }
}

void CheckPosesInside(const geometry::Floorplan& fp, const data::SceneData& scene) {
  const std::string& file = scene.poses_file;
  for (size_t i = 0; i < scene.poses.size(); ++i) CheckPoseInside(fp, scene.poses[i], file, i + 1);
}

double CellErrorM(const geometry::Desdf& d, const filters::CellPose& a,
                  const filters::CellPose& b) {
  return std::hypot(a.x_cell - b.x_cell, a.y_cell - b.y_cell) * d.cell_size_m;
}

namespace {

// The keys shared by the oracle and by learned models (`localization:` of a model config).
void LoadLocalizationKeys(const ConfigNode& n, OracleOptions* out) {
  OracleOptions& o = *out;
  o.localizer.method = n.GetChoice("method", o.localizer.method, filters::LocalizerNames());
  o.traj_len = n.GetInt("traj_len", o.traj_len, 2, 1000000);
  o.max_scenes = n.GetInt("max_scenes", o.max_scenes, 0, 1000000);
  const std::string threads_why = "threads are set by the top-level `threads` key";
  n.Child("desdf").Refuse("threads", threads_why);
  o.desdf = geometry::LoadDesdfOptions(n.Child("desdf"));
  o.rays = geometry::LoadRayOptions(n.Child("rays"));
  o.likelihood = filters::LoadLikelihoodOptions(n.Child("likelihood"));
  o.localizer.motion = filters::LoadMotionModelOptions(n.Child("motion"), o.localizer.motion);
  o.localizer.mcl = filters::LoadMclOptions(n.Child("mcl"));
  const ConfigNode rp = n.Child("room_prior");
  o.room_prior.source =
      rp.GetChoice("source", o.room_prior.source, {"none", "truth", "classifier"});
  o.room_prior.classifier = rp.Get<std::string>("classifier", o.room_prior.classifier);
  o.room_prior.options = filters::LoadRoomPriorOptions(rp, o.room_prior.options);
  const ConfigNode od = n.Child("odometry");
  o.odometry.noise = od.GetChoice("noise", o.odometry.noise, {"none", "gaussian"});
  o.odometry.trans_frac = od.GetDouble("trans_frac", o.odometry.trans_frac, 0.0, 10.0);
  o.odometry.trans_m = od.GetDouble("trans_m", o.odometry.trans_m, 0.0, 10.0);
  o.odometry.yaw_frac = od.GetDouble("yaw_frac", o.odometry.yaw_frac, 0.0, 10.0);
  o.odometry.yaw_rad = od.GetDouble("yaw_rad", o.odometry.yaw_rad, 0.0, 3.2);
  o.odometry.seed = static_cast<uint64_t>(od.GetInt("seed", 0, 0, 1 << 30));
  od.Finish();
}

}  // namespace

OracleOptions LoadModelLocalizationOptions(const ConfigNode& n) {
  OracleOptions o;
  n.Refuse("resolution_m_per_px", "set by dataset.resolution_m_per_px");
  n.Refuse("threads", "set by train.threads");
  n.Refuse("layout", "model evaluation reads chunks, tracking reads trajectories");
  n.Refuse("source_frames", "set by model.source_frames");
  n.Refuse("depth_columns", "the model's output columns feed the rays");
  n.Refuse("depth_source", "the model predicts the depths");
  n.Refuse("max_depth_m", "the model's depth range (model.d_max) caps its depths");
  o.mcl_frames = n.GetInt("mcl_frames", o.mcl_frames, 1, 100);
  LoadLocalizationKeys(n, &o);
  n.Finish();
  return o;
}

OracleOptions LoadScorerLocalizationOptions(const ConfigNode& n, const std::string& who,
                                            double resolution_m_per_px, int threads) {
  OracleOptions o = LoadModelLocalizationOptions(n);
  if (o.room_prior.source == "classifier")
    n.Child("room_prior")
        .Fail("source", "classifier: " + who +
                            " scores poses without the room classifier (floc eval / floc track "
                            "run it)");
  o.resolution_m_per_px = resolution_m_per_px;
  o.threads = threads;
  n.Check(Validate(o));
  return o;
}

OracleOptions LoadOracleOptions(const ConfigNode& n) {
  OracleOptions o;
  o.resolution_m_per_px = n.GetDouble("resolution_m_per_px", o.resolution_m_per_px, 1e-5, 10.0);
  o.layout = n.GetChoice("layout", o.layout, {"auto", "chunks", "trajectory", "frames"});
  o.source_frames = n.GetInt("source_frames", o.source_frames, 0, 100);
  o.depth_columns = n.GetInt("depth_columns", o.depth_columns, 2, 100000);
  o.depth_source = n.GetChoice("depth_source", "file", {"file", "map"}) == "map"
                       ? OracleOptions::DepthSource::kMap
                       : OracleOptions::DepthSource::kFile;
  o.max_depth_m = n.GetDouble("max_depth_m", o.max_depth_m, 0.01, 1000.0);
  o.mcl_frames = n.GetInt("mcl_frames", o.mcl_frames, 1, 100);
  o.threads = n.GetInt("threads", o.threads, 0, 4096);
  LoadLocalizationKeys(n, &o);
  n.Check(Validate(o));
  n.Finish();
  return o;
}

geometry::Pose2 OdometryMotion(const OracleOptions::Odometry& o, const geometry::Pose2& from,
                               const geometry::Pose2& to, std::mt19937_64& rng) {
  geometry::Pose2 m = geometry::RelativePose(from, to);
  if (!o.on()) return m;
  std::normal_distribution<double> n(0.0, 1.0);
  const double st = o.trans_frac * std::hypot(m.x_m, m.y_m) + o.trans_m;
  const double sy = o.yaw_frac * std::fabs(m.yaw_rad) + o.yaw_rad;
  m.x_m += st * n(rng);
  m.y_m += st * n(rng);
  m.yaw_rad += sy * n(rng);
  return m;
}

std::vector<OptionProblem> Validate(const OracleOptions& o) {
  std::vector<OptionProblem> out;
  if (o.traj_len <= o.source_frames + 9)
    out.push_back({"traj_len", fmt::format("must exceed source_frames + 9 = {} so that 10 frames "
                                           "are scored after the {} source frames (got {})",
                                           o.source_frames + 9, o.source_frames, o.traj_len)});
  const auto& rp = o.room_prior;
  if (rp.source == "classifier" && rp.classifier.empty())
    out.push_back({"room_prior.classifier",
                   "is required with source: classifier (a folder of floc room-classifier)"});
  if (rp.source != "classifier" && !rp.classifier.empty())
    out.push_back({"room_prior.classifier",
                   "is read only with source: classifier (source is " + rp.source + ")"});
  return out;
}

int ChunkFrames(const OracleOptions& o, int views) {
  return filters::FindLocalizer(o.localizer.method).multi_frame ? std::min(o.mcl_frames, views) : 1;
}

ObservationResult EvaluateOracleObservation(const data::FrameSet& set, const std::string& split,
                                            const OracleOptions& o, const std::string& cache_dir) {
  RayFrameLocalizer rays(o, set.camera().f_w);
  ObservationResult r = EvaluateImageLocalizer(rays, set, split, o, cache_dir,
                                               ChunkFrames(o, set.source_frames() + 1));
  r.likelihood_ms_per_frame = rays.likelihood_ms_per_frame();
  return r;
}

RayFrameLocalizer::RayFrameLocalizer(const OracleOptions& o, double f_w)
    : options_(o), f_w_(f_w), step_(o, f_w) {}

void RayFrameLocalizer::UseScene(const SceneMaps& maps) {
  maps_ = &maps;
  step_.UseMaps(maps);
}

filters::CellPose RayFrameLocalizer::Observe(const ObservedFrame& f) {
  FLOC_CHECK(maps_ != nullptr, "RayFrameLocalizer::UseScene first");
  const std::vector<float> depth = FrameDepths(*maps_, f.scene, options_, f_w_, f.index);
  step_.SetTruePose(f.scene.poses[f.index]);
  return step_.Observe(depth.data(), static_cast<int>(depth.size()));
}

double RayFrameLocalizer::likelihood_ms_per_frame() const {
  return step_.updates() ? step_.likelihood_ms() / step_.updates() : 0.0;
}

ObservationResult EvaluateImageLocalizer(ImageLocalizer& localizer, const data::FrameSet& set,
                                         const std::string& split, const OracleOptions& o,
                                         const std::string& cache_dir, int frames_per_chunk) {
  if (set.layout() == data::SetLayout::kTrajectory) {
    throw Error(fmt::format(
        "{}: single-frame evaluation needs chunks (gibson_f / gibson_g) or single frames "
        "(Structured3D), not trajectories",
        set.dir()));
  }
  const int views = set.source_frames() + 1;
  FLOC_CHECK(frames_per_chunk >= 1 && frames_per_chunk <= views, "frames per chunk");
  const int first = views - frames_per_chunk;
  ObservationResult result;
  std::vector<double> pos_err, yaw_err;
  for (const auto& scene : Scenes(set, split, o)) {
    const SceneContext ctx = LoadContext(set, scene, o, cache_dir);
    localizer.UseScene(ctx.maps);
    const int chunks = static_cast<int>(ctx.data.poses.size()) / views;
    Progress progress(fmt::format("eval {}", scene), chunks);
    for (int k = 0; k < chunks; ++k) {
      const size_t ref = static_cast<size_t>(k) * views + views - 1;
      localizer.Begin(static_cast<uint64_t>(k));
      filters::CellPose pred;
      for (int v = first; v < views; ++v) {
        const size_t i = static_cast<size_t>(k) * views + v;
        pred = localizer.Observe({set, ctx.data, i, set.ChunkImagePath(scene, k, v)});
        if (v + 1 < views) localizer.Move(ctx.data.poses[i], ctx.data.poses[i + 1]);
      }
      const auto truth = TruthCell(ctx.maps.desdf, ctx.maps.floorplan, ctx.data.poses[ref]);
      FrameRecord rec{scene, k, CellErrorM(ctx.maps.desdf, pred, truth),
                      YawErrorDeg(pred.yaw_rad, truth.yaw_rad)};
      pos_err.push_back(rec.error_m);
      yaw_err.push_back(rec.yaw_error_deg);
      result.frames.push_back(rec);
      progress.Tick();
    }
  }
  result.metrics = ComputeRecall(pos_err, yaw_err);
  result.localizer_stats = localizer.Stats();
  return result;
}

TrackingResult EvaluateOracleTracking(const data::FrameSet& set, const std::string& split,
                                      const OracleOptions& o, const std::string& cache_dir,
                                      const TrackingObserver& observer) {
  return EvaluateTracking(set, split, o, cache_dir, observer, nullptr);
}

namespace {

// One frame's update of a tracking piece: the estimate after it; adds the provider's time.
using TrackObserve = std::function<filters::CellPose(FrameLocalizer& step, const SceneContext& ctx,
                                                     size_t index, double* provider_ms)>;

TrackingResult Track(const data::FrameSet& set, const std::string& split, const OracleOptions& o,
                     const std::string& cache_dir, const TrackingObserver& observer,
                     bool poses_only, const TrackObserve& observe) {
  if (set.layout() != data::SetLayout::kTrajectory) {
    throw Error(fmt::format("{}: tracking needs trajectory scenes (gibson_t layout)", set.dir()));
  }
  ThrowIfProblem(Validate(o), "tracking");
  FrameLocalizer step(o, set.camera().f_w);
  const int L = o.source_frames, window = 10;
  TrackingResult result;
  std::vector<PieceErrors> pieces;
  double provider_ms = 0;
  for (const auto& scene : Scenes(set, split, o)) {
    const SceneContext ctx = LoadContext(set, scene, o, cache_dir, poses_only);
    const auto& d = ctx.maps.desdf;
    const int n_pieces = static_cast<int>(ctx.data.poses.size()) / o.traj_len;
    if (n_pieces == 0) {
      spdlog::warn("track-oracle: scene {} has {} frames, fewer than traj_len {}; skipped", scene,
                   ctx.data.poses.size(), o.traj_len);
      continue;
    }
    step.UseMaps(ctx.maps);
    Progress progress(fmt::format("track-oracle {}", scene), n_pieces);
    for (int p = 0; p < n_pieces; ++p) {
      const size_t base = static_cast<size_t>(p) * o.traj_len;
      step.Begin(static_cast<uint64_t>(p));
      // The odometry's noise of this piece: from (seed, scene, piece) alone.
      std::seed_seq seq{static_cast<uint32_t>(o.odometry.seed),
                        static_cast<uint32_t>(std::hash<std::string>{}(scene)),
                        static_cast<uint32_t>(p)};
      std::mt19937_64 odometry_rng(seq);
      PieceErrors piece;
      std::vector<double> errors;
      for (int t = L; t < o.traj_len; ++t) {
        const size_t i = base + t;
        step.SetTruePose(ctx.data.poses[i]);
        const filters::CellPose est = observe(step, ctx, i, &provider_ms);
        const auto truth = TruthCell(d, ctx.maps.floorplan, ctx.data.poses[i]);
        const double err = CellErrorM(d, est, truth);
        const bool last = t + 1 == o.traj_len;
        if (observer) {
          observer({scene, p, t - L + 1, last, ctx.maps, step.likelihood(), step.localizer(), truth,
                    est, err});
        }
        if (!last) {
          step.MoveBy(
              OdometryMotion(o.odometry, ctx.data.poses[i], ctx.data.poses[i + 1], odometry_rng));
        }
        if (t >= o.traj_len - window) piece.last_errors_m.push_back(err);
        errors.push_back(err);
        result.frames.push_back(
            {scene, static_cast<int>(i), err, YawErrorDeg(est.yaw_rad, truth.yaw_rad)});
      }
      result.piece_scenes.push_back(scene);
      result.piece_worst_m.push_back(
          *std::max_element(piece.last_errors_m.begin(), piece.last_errors_m.end()));
      pieces.push_back(std::move(piece));
      result.piece_errors_m.push_back(std::move(errors));
      progress.Tick();
    }
  }
  if (pieces.empty())
    throw Error(
        fmt::format("{}: no trajectory of at least traj_len = {} frames", set.dir(), o.traj_len));
  result.metrics = ComputeTrackingMetrics(pieces);
  const int steps = step.updates();
  result.likelihood_ms_per_frame = steps ? step.likelihood_ms() / steps : 0.0;
  result.filter_ms_per_frame = steps ? step.filter_ms() / steps : 0.0;
  result.provider_ms_per_frame = steps ? provider_ms / steps : 0.0;
  result.localizer_stats = step.Stats();
  return result;
}

}  // namespace

TrackingResult EvaluateTracking(const data::FrameSet& set, const std::string& split,
                                const OracleOptions& o, const std::string& cache_dir,
                                const TrackingObserver& observer, const RayProvider& provider,
                                const RoomTypeSource* room) {
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = set.camera().f_w;
  return Track(set, split, o, cache_dir, observer, static_cast<bool>(provider),
               [&](FrameLocalizer& step, const SceneContext& ctx, size_t i, double* ms) {
                 const auto tp = Clock::now();
                 std::vector<float> rays;
                 if (provider) {
                   rays = provider(ctx.data, i);
                 } else {
                   const auto depth = FrameDepths(ctx.maps, ctx.data, o, rays_opt.f_w, i);
                   rays = geometry::RaysFromColumnDepths(depth.data(),
                                                         static_cast<int>(depth.size()), rays_opt);
                 }
                 if (room) step.SetRoomTypeProbs(room->probs(ctx.data, i), room->types);
                 *ms += Ms(tp, Clock::now());
                 return step.ObserveRays(rays);
               });
}

TrackingResult EvaluateTrackingVolumes(const data::FrameSet& set, const std::string& split,
                                       const OracleOptions& o, const std::string& cache_dir,
                                       const TrackingObserver& observer,
                                       const VolumeProvider& volumes) {
  filters::LikelihoodVolume volume;
  return Track(set, split, o, cache_dir, observer, /*poses_only=*/true,
               [&](FrameLocalizer& step, const SceneContext& ctx, size_t i, double* ms) {
                 const auto tp = Clock::now();
                 volumes(ctx.maps, ctx.data, i, &volume);
                 *ms += Ms(tp, Clock::now());
                 return step.ObserveVolume(&volume);
               });
}

}  // namespace floc::eval
