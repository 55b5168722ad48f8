#include "floc/eval/model_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "filters/likelihood.h"
#include "floc/core/error.h"
#include "floc/core/progress.h"

namespace floc::eval {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct SceneMaps {
  geometry::Floorplan floorplan;
  geometry::Desdf desdf;
  std::vector<uint8_t> free_cells;  // for MCL, filled when first needed
};
using MapCache = std::map<std::string, std::unique_ptr<SceneMaps>>;

// What an evaluation sums: depth losses, times and per-frame errors.
struct Totals {
  ModelEvalResult r;
  std::vector<double> pos, yaw;
  double net_ms = 0, match_ms = 0, loss = 0, l1 = 0, shape = 0;
  void AddLoss(const models::DepthLoss& l, double frames) {
    loss += l.total.item<double>() * frames;
    l1 += l.l1.item<double>() * frames;
    shape += l.shape.item<double>() * frames;
  }
  void AddFrame(const FrameRecord& rec) {
    pos.push_back(rec.error_m);
    yaw.push_back(rec.yaw_error_deg);
    r.observation.frames.push_back(rec);
  }
  ModelEvalResult Finish(int64_t frames) {
    r.observation.metrics = ComputeRecall(pos, yaw);
    const double n = std::max<int64_t>(1, frames);
    r.loss = loss / n;
    r.l1_m = l1 / n;
    r.shape = shape / n;
    r.network_ms_per_frame = net_ms / n;
    r.matching_ms_per_frame = match_ms / n;
    r.observation.likelihood_ms_per_frame = r.matching_ms_per_frame;
    return r;
  }
};

// A scene's map and DESDF, loaded once per evaluation.
SceneMaps& Maps(MapCache& cache, const data::GibsonSet& set, const std::string& scene,
                const OracleOptions& o, const std::string& cache_dir) {
  auto& m = cache[scene];
  if (!m) {
    m = std::make_unique<SceneMaps>();
    m->floorplan = geometry::Floorplan::LoadPng(set.MapPath(scene), o.resolution_m_per_px);
    geometry::DesdfOptions dopt = o.desdf;
    dopt.threads = o.threads;
    m->desdf = geometry::LoadOrComputeDesdf(m->floorplan, dopt, cache_dir + "/" + scene);
  }
  return *m;
}

}  // namespace

ModelEvalResult EvaluateModel(models::ObservationModelImpl& model, const data::GibsonSet& set,
                              const data::ChunkDataset& ds, const OracleOptions& o,
                              const std::string& cache_dir, int batch_size, int data_threads) {
  torch::NoGradGuard no_grad;
  model.eval();
  const auto predict = [&model](const data::ChunkBatch& b) {
    return model.forward(b.ref_img, b.src_img, b.ref_pose, b.src_pose).depth;
  };
  return EvaluateDepths(predict, model.options().loss_shape_weight, set, ds, o, cache_dir,
                        batch_size, data_threads);
}

ModelEvalResult EvaluateDepthsMcl(const DepthPredictor& predict, double loss_shape_weight,
                                  const data::GibsonSet& set, const data::ChunkDataset& ds,
                                  const OracleOptions& o, const std::string& cache_dir,
                                  int batch_size, int data_threads) {
  FLOC_CHECK(o.method == "mcl", "EvaluateDepthsMcl runs MCL");
  torch::NoGradGuard no_grad;
  const int views = set.source_frames() + 1;
  FLOC_CHECK(ds.size() % views == 0, "every view of each chunk, in order");
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = set.camera().f_w;
  filters::LikelihoodOptions lo = o.likelihood;
  lo.threads = o.threads;
  MapCache maps;
  Totals t;
  filters::LikelihoodVolume vol;
  const int64_t chunks = ds.size() / views;
  // Whole chunks per batch: the views of a chunk are consecutive samples.
  const int64_t chunks_per_batch = std::max<int64_t>(1, batch_size / views);
  Progress progress("eval (mcl)", chunks);
  for (int64_t c0 = 0; c0 < chunks; c0 += chunks_per_batch) {
    const int64_t c1 = std::min(chunks, c0 + chunks_per_batch);
    std::vector<int> idx;
    for (int64_t i = c0 * views; i < c1 * views; ++i) idx.push_back(static_cast<int>(i));
    const data::ChunkBatch b = ds.Get(idx, data_threads);
    const auto t0 = Clock::now();
    const torch::Tensor depth = predict(b).contiguous();  // [chunks * views, columns]
    t.net_ms += Ms(t0, Clock::now());
    FLOC_CHECK(depth.size(1) == b.ref_depth.size(1), "predicted and target columns");
    for (int64_t c = 0; c < c1 - c0; ++c) {
      const int64_t ref = c * views + views - 1;  // row of the reference view in the batch
      FLOC_CHECK(
          ds.view_of(idx[ref]) == views - 1 && ds.chunk_of(idx[ref]) == ds.chunk_of(idx[c * views]),
          "every view of each chunk, in order");
      const models::DepthLoss loss = models::ComputeDepthLoss(
          depth[ref].unsqueeze(0), b.ref_depth[ref].unsqueeze(0), loss_shape_weight);
      t.AddLoss(loss, 1);
      const std::string& scene = ds.scene_of(idx[ref]);
      SceneMaps* m = &Maps(maps, set, scene, o, cache_dir);
      if (m->free_cells.empty()) m->free_cells = FreeCells(m->floorplan, m->desdf);
      const auto& d = m->desdf;
      const int chunk = ds.chunk_of(idx[ref]);
      auto pose = [&](int64_t row) {
        const float* p = b.ref_pose[row].data_ptr<float>();
        return geometry::Pose2{p[0], p[1], p[2]};
      };
      const size_t line = static_cast<size_t>(chunk) * views + views;
      CheckPoseInside(m->floorplan, pose(ref), set.SceneDir(scene) + "/poses.txt", line);
      const auto t1 = Clock::now();
      filters::MclOptions mo = o.mcl;
      mo.seed = o.mcl.seed + static_cast<uint64_t>(chunk);  // as the oracle's MCL
      filters::MonteCarloLocalizer mcl(d.rows, d.cols, d.orientations, d.cell_size_m, m->free_cells,
                                       mo);
      for (int v = views - std::min(o.mcl_frames, views); v < views; ++v) {
        const int64_t row = c * views + v;
        const auto rays = geometry::RaysFromColumnDepths(depth[row].data_ptr<float>(),
                                                         static_cast<int>(depth.size(1)), rays_opt);
        filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                   static_cast<int>(rays.size()), lo, &vol);
        mcl.Update(vol);
        if (v + 1 < views) mcl.Predict(geometry::RelativePose(pose(row), pose(row + 1)));
      }
      const filters::CellPose pred = mcl.Estimate();
      t.r.observation.mcl_reinitializations += mcl.reinitializations();
      t.match_ms += Ms(t1, Clock::now());
      const auto truth = TruthCell(d, m->floorplan, pose(ref));
      FrameRecord rec{scene, chunk, CellErrorM(d, pred, truth),
                      YawErrorDeg(pred.yaw_rad, truth.yaw_rad)};
      t.AddFrame(rec);
    }
    progress.Tick(c1 - c0);
  }
  return t.Finish(chunks);
}

DepthPredictor ConstantDepthPredictor(const data::ChunkDataset& train) {
  const torch::Tensor mean = train.MeanDepth();  // [columns]
  return [mean](const data::ChunkBatch& b) {
    return mean.unsqueeze(0).expand({b.ref_depth.size(0), mean.size(0)}).contiguous();
  };
}

ModelEvalResult EvaluateDepths(const DepthPredictor& predict, double loss_shape_weight,
                               const data::GibsonSet& set, const data::ChunkDataset& ds,
                               const OracleOptions& o, const std::string& cache_dir, int batch_size,
                               int data_threads) {
  if (o.method != "histogram") {
    throw Error(fmt::format(
        "localization.method '{}': model evaluation localizes with the histogram filter only",
        o.method));
  }
  torch::NoGradGuard no_grad;
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = set.camera().f_w;
  filters::LikelihoodOptions lo = o.likelihood;
  lo.threads = o.threads;
  MapCache maps;
  Totals t;
  filters::LikelihoodVolume vol;
  Progress progress("eval", ds.size());
  for (int64_t start = 0; start < ds.size(); start += batch_size) {
    std::vector<int> idx;
    for (int64_t i = start; i < std::min<int64_t>(ds.size(), start + batch_size); ++i)
      idx.push_back(static_cast<int>(i));
    const data::ChunkBatch b = ds.Get(idx, data_threads);
    const auto t0 = Clock::now();
    const torch::Tensor predicted = predict(b);
    t.net_ms += Ms(t0, Clock::now());
    if (predicted.size(1) != b.ref_depth.size(1)) {
      throw Error(fmt::format("eval: the model predicts {} columns but the targets have {}",
                              predicted.size(1), b.ref_depth.size(1)));
    }
    const models::DepthLoss loss =
        models::ComputeDepthLoss(predicted, b.ref_depth, loss_shape_weight);
    t.AddLoss(loss, static_cast<double>(idx.size()));
    const torch::Tensor depth = predicted.contiguous();
    for (size_t k = 0; k < idx.size(); ++k) {
      const std::string& scene = ds.scene_of(idx[k]);
      const SceneMaps* m = &Maps(maps, set, scene, o, cache_dir);
      const auto t1 = Clock::now();
      const float* dp = depth[static_cast<int64_t>(k)].data_ptr<float>();
      const auto rays =
          geometry::RaysFromColumnDepths(dp, static_cast<int>(depth.size(1)), rays_opt);
      const auto& d = m->desdf;
      filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                 static_cast<int>(rays.size()), lo, &vol);
      const auto pred = filters::ArgmaxPose(vol.prob_2d.data(), vol.argmax_o.data(), d.rows, d.cols,
                                            d.orientations);
      t.match_ms += Ms(t1, Clock::now());
      const float* rp = b.ref_pose[static_cast<int64_t>(k)].data_ptr<float>();
      const geometry::Pose2 ref_pose{rp[0], rp[1], rp[2]};
      const size_t views = static_cast<size_t>(set.source_frames()) + 1;
      CheckPoseInside(m->floorplan, ref_pose, set.SceneDir(scene) + "/poses.txt",
                      static_cast<size_t>(ds.chunk_of(idx[k])) * views + views);
      const auto truth = TruthCell(d, m->floorplan, ref_pose);
      FrameRecord rec{scene, ds.chunk_of(idx[k]), CellErrorM(d, pred, truth),
                      YawErrorDeg(pred.yaw_rad, truth.yaw_rad)};
      t.AddFrame(rec);
    }
    progress.Tick(static_cast<int64_t>(idx.size()));
  }
  return t.Finish(ds.size());
}

RayProvider ModelRayProvider(models::ObservationModelImpl& model, const data::GibsonSet& set,
                             const data::ImageOptions& images, const OracleOptions& o, int batch) {
  if (batch < 1) throw Error(fmt::format("tracking: batch {} < 1", batch));
  geometry::RayOptions rays_opt = o.rays;
  rays_opt.f_w = set.camera().f_w;
  const int L = model.options().source_frames;
  // Single-frame models: rays of frames [first, first + rays.size()) of scene `name`.
  struct Cache {
    std::string name;
    size_t first = 0;
    std::vector<std::vector<float>> rays;
  };
  auto cache = std::make_shared<Cache>();
  return [&model, &set, images, rays_opt, L, batch, cache](const data::SceneData& scene, size_t i) {
    torch::NoGradGuard no_grad;
    model.eval();
    auto pose = [&](size_t k) {
      const auto& p = scene.poses[k];
      return torch::tensor(
          {static_cast<float>(p.x_m), static_cast<float>(p.y_m), static_cast<float>(p.yaw_rad)});
    };
    if (!model.uses_sources()) {
      if (cache->name != scene.name || i < cache->first || i >= cache->first + cache->rays.size()) {
        const size_t end = std::min(scene.poses.size(), i + static_cast<size_t>(batch));
        std::vector<torch::Tensor> imgs, poses;
        for (size_t k = i; k < end; ++k) {
          imgs.push_back(
              data::LoadImageTensor(set.StepImagePath(scene.name, static_cast<int>(k)), images));
          poses.push_back(pose(k));
        }
        const auto out = model.forward(torch::stack(imgs), torch::Tensor(), torch::stack(poses),
                                       torch::Tensor());
        const torch::Tensor d = out.depth.contiguous();
        cache->name = scene.name;
        cache->first = i;
        cache->rays.clear();
        for (int64_t k = 0; k < d.size(0); ++k) {
          cache->rays.push_back(geometry::RaysFromColumnDepths(
              d[k].data_ptr<float>(), static_cast<int>(d.size(1)), rays_opt));
        }
      }
      return cache->rays[i - cache->first];
    }
    torch::Tensor ref =
        data::LoadImageTensor(set.StepImagePath(scene.name, static_cast<int>(i)), images)
            .unsqueeze(0);
    torch::Tensor src, src_pose;
    if (model.uses_sources()) {
      if (i < static_cast<size_t>(L))
        throw Error("tracking: a multi-view model needs L frames before the first estimate");
      std::vector<torch::Tensor> imgs, poses;
      for (size_t k = i - L; k < i; ++k) {
        imgs.push_back(
            data::LoadImageTensor(set.StepImagePath(scene.name, static_cast<int>(k)), images));
        poses.push_back(pose(k));
      }
      src = torch::stack(imgs).unsqueeze(0);
      src_pose = torch::stack(poses).unsqueeze(0);
    }
    const auto out = model.forward(ref, src, pose(i).unsqueeze(0), src_pose);
    const torch::Tensor d = out.depth[0].contiguous();
    return geometry::RaysFromColumnDepths(d.data_ptr<float>(), static_cast<int>(d.size(0)),
                                          rays_opt);
  };
}

}  // namespace floc::eval
