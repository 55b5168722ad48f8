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
};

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
  std::map<std::string, std::unique_ptr<SceneMaps>> maps;
  ModelEvalResult r;
  std::vector<double> pos, yaw;
  double net_ms = 0, match_ms = 0, loss_sum = 0, l1_sum = 0, shape_sum = 0;
  filters::LikelihoodVolume vol;
  Progress progress("eval", ds.size());
  for (int64_t start = 0; start < ds.size(); start += batch_size) {
    std::vector<int> idx;
    for (int64_t i = start; i < std::min<int64_t>(ds.size(), start + batch_size); ++i)
      idx.push_back(static_cast<int>(i));
    const data::ChunkBatch b = ds.Get(idx, data_threads);
    const auto t0 = Clock::now();
    const torch::Tensor predicted = predict(b);
    net_ms += Ms(t0, Clock::now());
    if (predicted.size(1) != b.ref_depth.size(1)) {
      throw Error(fmt::format("eval: the model predicts {} columns but the targets have {}",
                              predicted.size(1), b.ref_depth.size(1)));
    }
    const models::DepthLoss loss =
        models::ComputeDepthLoss(predicted, b.ref_depth, loss_shape_weight);
    loss_sum += loss.total.item<double>() * idx.size();
    l1_sum += loss.l1.item<double>() * idx.size();
    shape_sum += loss.shape.item<double>() * idx.size();
    const torch::Tensor depth = predicted.contiguous();
    for (size_t k = 0; k < idx.size(); ++k) {
      const std::string& scene = ds.scene_of(idx[k]);
      auto& m = maps[scene];
      if (!m) {
        m = std::make_unique<SceneMaps>();
        m->floorplan = geometry::Floorplan::LoadPng(set.MapPath(scene), o.resolution_m_per_px);
        geometry::DesdfOptions dopt = o.desdf;
        dopt.threads = o.threads;
        m->desdf = geometry::LoadOrComputeDesdf(m->floorplan, dopt, cache_dir + "/" + scene);
      }
      const auto t1 = Clock::now();
      const float* dp = depth[static_cast<int64_t>(k)].data_ptr<float>();
      const auto rays =
          geometry::RaysFromColumnDepths(dp, static_cast<int>(depth.size(1)), rays_opt);
      const auto& d = m->desdf;
      filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, rays.data(),
                                 static_cast<int>(rays.size()), lo, &vol);
      const auto pred = filters::ArgmaxPose(vol.prob_2d.data(), vol.argmax_o.data(), d.rows, d.cols,
                                            d.orientations);
      match_ms += Ms(t1, Clock::now());
      const float* rp = b.ref_pose[static_cast<int64_t>(k)].data_ptr<float>();
      const geometry::Pose2 ref_pose{rp[0], rp[1], rp[2]};
      const size_t views = static_cast<size_t>(set.source_frames()) + 1;
      CheckPoseInside(m->floorplan, ref_pose, set.SceneDir(scene) + "/poses.txt",
                      static_cast<size_t>(ds.chunk_of(idx[k])) * views + views);
      const auto truth = TruthCell(d, m->floorplan, ref_pose);
      FrameRecord rec{scene, ds.chunk_of(idx[k]), CellErrorM(d, pred, truth),
                      YawErrorDeg(pred.yaw_rad, truth.yaw_rad)};
      pos.push_back(rec.error_m);
      yaw.push_back(rec.yaw_error_deg);
      r.observation.frames.push_back(rec);
    }
    progress.Tick(static_cast<int64_t>(idx.size()));
  }
  r.observation.metrics = ComputeRecall(pos, yaw);
  const double n = std::max<int64_t>(1, ds.size());
  r.loss = loss_sum / n;
  r.l1_m = l1_sum / n;
  r.shape = shape_sum / n;
  r.network_ms_per_frame = net_ms / n;
  r.matching_ms_per_frame = match_ms / n;
  r.observation.likelihood_ms_per_frame = r.matching_ms_per_frame;
  return r;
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
