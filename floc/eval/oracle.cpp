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
#include "floc/eval/figures.h"

namespace floc::eval {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct SceneContext {
  geometry::Floorplan floorplan;
  geometry::Desdf desdf;
  data::SceneData data;
};

SceneContext LoadContext(const data::GibsonSet& set, const std::string& scene,
                         const OracleOptions& o, const std::string& cache_dir,
                         bool poses_only = false) {
  SceneContext ctx;
  ctx.floorplan = geometry::Floorplan::LoadPng(set.MapPath(scene), o.resolution_m_per_px);
  ctx.data = set.LoadScene(scene, o.depth_source == "file" && !poses_only ? o.depth_columns : 0);
  CheckPosesInside(ctx.floorplan, ctx.data);
  geometry::DesdfOptions d = o.desdf;
  d.threads = o.threads;
  ctx.desdf = geometry::LoadOrComputeDesdf(ctx.floorplan, d, cache_dir + "/" + scene);
  return ctx;
}

std::vector<float> FrameDepths(const SceneContext& ctx, const OracleOptions& o, double f_w,
                               size_t i) {
  if (o.depth_source == "file") return ctx.data.depths[i];
  return geometry::ColumnDepths(ctx.floorplan, ctx.data.poses[i], o.depth_columns, f_w,
                                o.max_depth_m);
}

std::vector<std::string> Scenes(const data::GibsonSet& set, const std::string& split,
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
  std::vector<uint8_t> m(static_cast<size_t>(d.rows) * d.cols);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      const int row = static_cast<int>(d.CellYToRow(r)), col = static_cast<int>(d.CellXToCol(c));
      m[static_cast<size_t>(r) * d.cols + c] =
          floorplan.InBounds(row, col) && floorplan.IsFree(row, col);
    }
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
  const std::string file = scene.dir + "/poses.txt";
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
  o.method = n.GetChoice("method", o.method, {"histogram", "mcl"});
  o.traj_len = n.GetInt("traj_len", o.traj_len, 2, 1000000);
  o.max_scenes = n.GetInt("max_scenes", o.max_scenes, 0, 1000000);
  const std::string threads_why = "threads are set by the top-level `threads` key";
  n.Child("desdf").Refuse("threads", threads_why);
  o.desdf = geometry::LoadDesdfOptions(n.Child("desdf"));
  o.rays = geometry::LoadRayOptions(n.Child("rays"));
  o.likelihood = filters::LoadLikelihoodOptions(n.Child("likelihood"));
  o.motion = filters::LoadMotionModelOptions(n.Child("motion"), o.motion);
  o.mcl = filters::LoadMclOptions(n.Child("mcl"));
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
  if (o.traj_len < o.source_frames + 10) {
    n.Fail("traj_len", fmt::format("must be >= {} so that 10 frames are scored after the {} "
                                   "source frames",
                                   o.source_frames + 10, o.source_frames));
  }
  n.Finish();
  return o;
}

OracleOptions LoadOracleOptions(const ConfigNode& n) {
  OracleOptions o;
  o.resolution_m_per_px = n.GetDouble("resolution_m_per_px", o.resolution_m_per_px, 1e-5, 10.0);
  o.layout = n.GetChoice("layout", o.layout, {"auto", "chunks", "trajectory"});
  o.source_frames = n.GetInt("source_frames", o.source_frames, 0, 100);
  o.depth_columns = n.GetInt("depth_columns", o.depth_columns, 2, 100000);
  o.depth_source = n.GetChoice("depth_source", o.depth_source, {"file", "map"});
  o.max_depth_m = n.GetDouble("max_depth_m", o.max_depth_m, 0.01, 1000.0);
  o.mcl_frames = n.GetInt("mcl_frames", o.mcl_frames, 1, 100);
  o.threads = n.GetInt("threads", o.threads, 0, 4096);
  LoadLocalizationKeys(n, &o);
  if (o.traj_len <= o.source_frames + 10 - 1) {
    n.Fail("traj_len",
           fmt::format("must exceed source_frames + 9 = {} so that 10 frames are scored",
                       o.source_frames + 9));
  }
  n.Finish();
  return o;
}

bool IsS3dSet(const std::string& dir) {
  if (!FileExists(dir + "/split.yaml")) return false;
  const data::Split split = data::LoadSplit(dir + "/split.yaml");
  for (const auto* v : {&split.train, &split.val, &split.test}) {
    if (!v->empty()) return FileExists(dir + "/" + v->front() + "/poses_map.txt");
  }
  return false;
}

ObservationResult EvaluateOracleS3d(const std::string& dir, const std::string& split_name,
                                    const OracleOptions& o, const std::string& cache_dir) {
  if (o.depth_source != "file")
    throw Error(
        fmt::format("{}: Structured3D sets are evaluated from depth{}.txt (depth_source: file)",
                    dir, o.depth_columns));
  const data::Split split = data::LoadSplit(dir + "/split.yaml");
  std::vector<std::string> scenes = split.Get(split_name);
  if (scenes.empty())
    throw Error(fmt::format("{}/split.yaml: split '{}' has no scenes", dir, split_name));
  if (o.max_scenes > 0 && static_cast<int>(scenes.size()) > o.max_scenes)
    scenes.resize(o.max_scenes);
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = data::LoadCameraInfo(dir).f_w;
  filters::LikelihoodOptions lo = o.likelihood;
  lo.threads = o.threads;
  ObservationResult result;
  std::vector<double> pos_err, yaw_err;
  double like_ms = 0;
  int like_n = 0;
  filters::LikelihoodVolume vol;
  for (const auto& scene : scenes) {
    SceneContext ctx;
    ctx.floorplan =
        geometry::Floorplan::LoadPng(dir + "/" + scene + "/map.png", o.resolution_m_per_px);
    const data::S3dScene s3 = data::LoadS3dScene(dir + "/" + scene, o.depth_columns);
    for (size_t k = 0; k < s3.frames.size(); ++k) {
      const auto& f = s3.frames[k];
      if (!(f.x_px >= 0 && f.y_px >= 0 && f.x_px < ctx.floorplan.cols() &&
            f.y_px < ctx.floorplan.rows())) {
        throw Error(fmt::format(
            "{}/{}/poses_map.txt:{}: pose ({:g}, {:g}) px is outside the "
            "floorplan ({} x {} px)",
            dir, scene, k + 1, f.x_px, f.y_px, ctx.floorplan.cols(), ctx.floorplan.rows()));
      }
    }
    geometry::DesdfOptions dopt = o.desdf;
    dopt.threads = o.threads;
    ctx.desdf = geometry::LoadOrComputeDesdf(ctx.floorplan, dopt, cache_dir + "/" + scene);
    const auto& d = ctx.desdf;
    std::vector<uint8_t> free_cells;
    if (o.method == "mcl") free_cells = FreeCells(ctx.floorplan, ctx.desdf);
    Progress progress(fmt::format("eval-oracle {}", scene), static_cast<int64_t>(s3.frames.size()));
    for (size_t k = 0; k < s3.frames.size(); ++k) {
      const auto rays = geometry::RaysFromColumnDepths(
          s3.depths[k].data(), static_cast<int>(s3.depths[k].size()), rays_opt);
      const auto t0 = Clock::now();
      filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                 static_cast<int>(rays.size()), lo, &vol);
      like_ms += Ms(t0, Clock::now());
      ++like_n;
      filters::CellPose pred;
      if (o.method == "histogram") {
        pred = filters::ArgmaxPose(vol.prob_2d.data(), vol.argmax_o.data(), d.rows, d.cols,
                                   d.orientations);
      } else {
        filters::MclOptions mo = o.mcl;
        mo.seed = o.mcl.seed + static_cast<uint64_t>(k);
        filters::MonteCarloLocalizer mcl(d.rows, d.cols, d.orientations, d.cell_size_m, free_cells,
                                         mo);
        mcl.Update(vol);
        pred = mcl.Estimate();
        result.mcl_reinitializations += mcl.reinitializations();
      }
      const auto& f = s3.frames[k];
      filters::CellPose truth;
      truth.x_cell = d.ColToCellX(f.x_px);
      truth.y_cell = d.RowToCellY(f.y_px);
      truth.yaw_rad = f.yaw_rad;
      FrameRecord rec{scene, static_cast<int>(k), CellErrorM(d, pred, truth),
                      YawErrorDeg(pred.yaw_rad, truth.yaw_rad)};
      pos_err.push_back(rec.error_m);
      yaw_err.push_back(rec.yaw_error_deg);
      result.frames.push_back(rec);
      progress.Tick();
    }
    progress.Done();
  }
  result.metrics = ComputeRecall(pos_err, yaw_err);
  result.likelihood_ms_per_frame = like_n ? like_ms / like_n : 0;
  return result;
}

ObservationResult EvaluateOracleObservation(const data::GibsonSet& set, const std::string& split,
                                            const OracleOptions& o, const std::string& cache_dir) {
  if (set.layout() != data::SetLayout::kChunks) {
    throw Error(
        fmt::format("{}: single-frame evaluation needs chunked scenes (gibson_f / gibson_g layout)",
                    set.dir()));
  }
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = set.camera().f_w;
  filters::LikelihoodOptions lo = o.likelihood;
  lo.threads = o.threads;
  const int views = set.source_frames() + 1;
  ObservationResult result;
  std::vector<double> pos_err, yaw_err;
  double like_ms = 0;
  int like_n = 0;
  filters::LikelihoodVolume vol;
  for (const auto& scene : Scenes(set, split, o)) {
    const SceneContext ctx = LoadContext(set, scene, o, cache_dir);
    const auto& d = ctx.desdf;
    const int chunks = static_cast<int>(ctx.data.poses.size()) / views;
    Progress progress(fmt::format("eval-oracle {}", scene), chunks);
    std::vector<uint8_t> free_cells;
    if (o.method == "mcl") free_cells = FreeCells(ctx.floorplan, ctx.desdf);
    for (int k = 0; k < chunks; ++k) {
      const size_t ref = static_cast<size_t>(k) * views + views - 1;
      filters::CellPose pred;
      if (o.method == "histogram") {
        const auto depth = FrameDepths(ctx, o, rays_opt.f_w, ref);
        const auto rays =
            geometry::RaysFromColumnDepths(depth.data(), static_cast<int>(depth.size()), rays_opt);
        const auto t0 = Clock::now();
        filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                   static_cast<int>(rays.size()), lo, &vol);
        pred = filters::ArgmaxPose(vol.prob_2d.data(), vol.argmax_o.data(), d.rows, d.cols,
                                   d.orientations);
        like_ms += Ms(t0, Clock::now());
        ++like_n;
      } else {
        filters::MclOptions mo = o.mcl;
        mo.seed = o.mcl.seed + static_cast<uint64_t>(k);
        filters::MonteCarloLocalizer mcl(d.rows, d.cols, d.orientations, d.cell_size_m, free_cells,
                                         mo);
        const int first = views - std::min(o.mcl_frames, views);
        for (int v = first; v < views; ++v) {
          const size_t i = static_cast<size_t>(k) * views + v;
          const auto depth = FrameDepths(ctx, o, rays_opt.f_w, i);
          const auto rays = geometry::RaysFromColumnDepths(
              depth.data(), static_cast<int>(depth.size()), rays_opt);
          const auto t0 = Clock::now();
          filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                     static_cast<int>(rays.size()), lo, &vol);
          like_ms += Ms(t0, Clock::now());
          ++like_n;
          mcl.Update(vol);
          if (v + 1 < views)
            mcl.Predict(geometry::RelativePose(ctx.data.poses[i], ctx.data.poses[i + 1]));
        }
        pred = mcl.Estimate();
        result.mcl_reinitializations += mcl.reinitializations();
      }
      const auto truth = TruthCell(ctx.desdf, ctx.floorplan, ctx.data.poses[ref]);
      FrameRecord rec{scene, k, CellErrorM(ctx.desdf, pred, truth),
                      YawErrorDeg(pred.yaw_rad, truth.yaw_rad)};
      pos_err.push_back(rec.error_m);
      yaw_err.push_back(rec.yaw_error_deg);
      result.frames.push_back(rec);
      progress.Tick();
    }
  }
  result.metrics = ComputeRecall(pos_err, yaw_err);
  result.likelihood_ms_per_frame = like_n ? like_ms / like_n : 0.0;
  return result;
}

TrackingResult EvaluateOracleTracking(const data::GibsonSet& set, const std::string& split,
                                      const OracleOptions& o, const std::string& cache_dir,
                                      const FigureRequest& figure) {
  return EvaluateTracking(set, split, o, cache_dir, figure, nullptr);
}

TrackingResult EvaluateTracking(const data::GibsonSet& set, const std::string& split,
                                const OracleOptions& o, const std::string& cache_dir,
                                const FigureRequest& figure, const RayProvider& provider) {
  if (set.layout() != data::SetLayout::kTrajectory) {
    throw Error(fmt::format("{}: tracking needs trajectory scenes (gibson_t layout)", set.dir()));
  }
  if (o.traj_len < o.source_frames + 10) {
    throw Error(
        fmt::format("tracking: traj_len {} must be >= source_frames + 10 = {} (the last "
                    "10 frames of a piece are scored)",
                    o.traj_len, o.source_frames + 10));
  }
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = set.camera().f_w;
  filters::LikelihoodOptions lo = o.likelihood;
  lo.threads = o.threads;
  filters::MotionModelOptions mo = o.motion;
  mo.threads = o.threads;
  const int L = o.source_frames, window = 10;
  TrackingResult result;
  std::vector<PieceErrors> pieces;
  double like_ms = 0, filt_ms = 0, provider_ms = 0;
  int steps = 0;
  bool figure_done = figure.path.empty();
  filters::LikelihoodVolume vol;
  for (const auto& scene : Scenes(set, split, o)) {
    const SceneContext ctx = LoadContext(set, scene, o, cache_dir, static_cast<bool>(provider));
    const auto& d = ctx.desdf;
    mo.cell_size_m = d.cell_size_m;
    const int n_pieces = static_cast<int>(ctx.data.poses.size()) / o.traj_len;
    if (n_pieces == 0) {
      spdlog::warn("track-oracle: scene {} has {} frames, fewer than traj_len {}; skipped", scene,
                   ctx.data.poses.size(), o.traj_len);
      continue;
    }
    Progress progress(fmt::format("track-oracle {}", scene), n_pieces);
    filters::HistogramFilter hf(d.rows, d.cols, d.orientations, mo);
    std::vector<uint8_t> free_cells;
    if (o.method == "mcl") free_cells = FreeCells(ctx.floorplan, ctx.desdf);
    for (int p = 0; p < n_pieces; ++p) {
      const size_t base = static_cast<size_t>(p) * o.traj_len;
      hf.ResetUniform();
      filters::MclOptions mcl_opt = o.mcl;
      mcl_opt.seed = o.mcl.seed + static_cast<uint64_t>(p);
      std::unique_ptr<filters::MonteCarloLocalizer> mcl;
      if (o.method == "mcl") {
        mcl = std::make_unique<filters::MonteCarloLocalizer>(d.rows, d.cols, d.orientations,
                                                             d.cell_size_m, free_cells, mcl_opt);
      }
      PieceErrors piece;
      std::vector<double> errors;
      std::vector<ProbabilityMapFigure> rows;  // the figure's rows (first piece only)
      for (int t = L; t < o.traj_len; ++t) {
        const size_t i = base + t;
        const auto tp = Clock::now();
        std::vector<float> rays;
        if (provider) {
          rays = provider(ctx.data, i);
        } else {
          const auto depth = FrameDepths(ctx, o, rays_opt.f_w, i);
          rays = geometry::RaysFromColumnDepths(depth.data(), static_cast<int>(depth.size()),
                                                rays_opt);
        }
        provider_ms += Ms(tp, Clock::now());
        const auto t0 = Clock::now();
        filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                   static_cast<int>(rays.size()), lo, &vol);
        const auto t1 = Clock::now();
        filters::CellPose est;
        if (mcl) {
          mcl->Update(vol);
          est = mcl->Estimate();
        } else {
          hf.Update(vol.prob.data());
          est = hf.Estimate();
        }
        const bool last = t + 1 == o.traj_len;
        if (!last) {
          const auto motion = geometry::RelativePose(ctx.data.poses[i], ctx.data.poses[i + 1]);
          if (mcl)
            mcl->Predict(motion);
          else
            hf.Predict(motion);
        }
        const auto t2 = Clock::now();
        like_ms += Ms(t0, t1);
        filt_ms += Ms(t1, t2);
        ++steps;
        const auto truth = TruthCell(ctx.desdf, ctx.floorplan, ctx.data.poses[i]);
        const double err = CellErrorM(ctx.desdf, est, truth);
        if (t >= o.traj_len - window) piece.last_errors_m.push_back(err);
        errors.push_back(err);
        result.frames.push_back(
            {scene, static_cast<int>(i), err, YawErrorDeg(est.yaw_rad, truth.yaw_rad)});
        const int history = t - L + 1;
        if (!figure_done && !mcl &&
            (last ||
             std::find(figure.steps.begin(), figure.steps.end(), history) != figure.steps.end())) {
          ProbabilityMapFigure fig;
          fig.desdf = &d;
          fig.floorplan = &ctx.floorplan;
          fig.likelihood_2d = vol.prob_2d;
          // Kept as [rows, cols]: a row per step must not hold the whole belief.
          fig.posterior = MaxOverOrientation2d(hf.belief(), d.rows, d.cols);
          fig.truth = truth;
          fig.estimate = est;
          fig.title = fmt::format("{} piece {}, {} frame{}: error {:.2f} m", scene, p, history,
                                  history == 1 ? "" : "s", err);
          rows.push_back(std::move(fig));
          if (last) {
            WriteProbabilityMapPng(figure.path, rows);
            figure_done = true;
          }
        }
      }
      if (mcl) result.mcl_reinitializations += mcl->reinitializations();
      pieces.push_back(std::move(piece));
      result.piece_errors_m.push_back(std::move(errors));
      progress.Tick();
    }
  }
  if (pieces.empty())
    throw Error(
        fmt::format("{}: no trajectory of at least traj_len = {} frames", set.dir(), o.traj_len));
  result.metrics = ComputeTrackingMetrics(pieces);
  result.likelihood_ms_per_frame = steps ? like_ms / steps : 0.0;
  result.filter_ms_per_frame = steps ? filt_ms / steps : 0.0;
  result.provider_ms_per_frame = steps ? provider_ms / steps : 0.0;
  return result;
}

}  // namespace floc::eval
