#include "floc/eval/model_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "filters/likelihood.h"
#include "floc/core/error.h"
#include "floc/core/progress.h"
#include "floc/core/stopwatch.h"
#include "floc/eval/frame_localizer.h"

namespace floc::eval {
namespace {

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
const SceneMaps& Maps(MapCache& cache, const data::FrameSet& set, const std::string& scene,
                      const OracleOptions& o, const std::string& cache_dir) {
  auto& m = cache[scene];
  if (!m) m = std::make_unique<SceneMaps>(LoadSceneMaps(set.MapPath(scene), scene, o, cache_dir));
  return *m;
}

}  // namespace

ModelEvalResult EvaluateModel(models::ObservationModelImpl& model, const data::FrameSet& set,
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
                               const data::FrameSet& set, const data::ChunkDataset& ds,
                               const OracleOptions& o, const std::string& cache_dir, int batch_size,
                               int data_threads, const RoomTypeBatchSource* room) {
  torch::NoGradGuard no_grad;
  const int views = set.source_frames() + 1, needed = ChunkFrames(o, views);
  // Episodes: the runs of consecutive samples of one chunk, ending at its reference view (one
  // sample each in a reference-only dataset).
  std::vector<std::pair<int, int>> episodes;  // sample ranges [begin, end)
  for (int i = 0; i < ds.size();) {
    int j = i + 1;
    while (j < ds.size() && ds.chunk_of(j) == ds.chunk_of(i) && ds.scene_of(j) == ds.scene_of(i))
      ++j;
    FLOC_CHECK(ds.view_of(j - 1) == views - 1, "each chunk's samples end at its reference view");
    FLOC_CHECK(j - i >= needed, fmt::format("the localizer reads the last {} views of each chunk, "
                                            "the dataset holds {} (ChunkSampling every_view)",
                                            needed, j - i));
    episodes.emplace_back(i, j);
    i = j;
  }
  FrameLocalizer step(o, set.camera().f_w);
  MapCache maps;
  const SceneMaps* current = nullptr;
  Totals t;
  const int64_t chunks = static_cast<int64_t>(episodes.size());
  Progress progress(needed > 1 ? "eval (mcl)" : "eval", chunks);
  for (size_t e0 = 0; e0 < episodes.size();) {
    // Whole chunks per batch, at least one.
    size_t e1 = e0 + 1;
    while (e1 < episodes.size() &&
           episodes[e1].second - episodes[e0].first <= std::max(batch_size, 1))
      ++e1;
    std::vector<int> idx;
    for (int i = episodes[e0].first; i < episodes[e1 - 1].second; ++i) idx.push_back(i);
    const data::ChunkBatch b = ds.Get(idx, data_threads);
    const auto t0 = Clock::now();
    const torch::Tensor depth = predict(b).contiguous();  // [samples, columns]
    // The room classifier's p(t | I) per sample (its time counts as the network's).
    const torch::Tensor room_probs = room ? room->probs(b).contiguous() : torch::Tensor();
    t.net_ms += Ms(t0, Clock::now());
    if (depth.size(1) != b.ref_depth.size(1)) {
      throw Error(fmt::format("eval: the model predicts {} columns but the targets have {}",
                              depth.size(1), b.ref_depth.size(1)));
    }
    auto pose = [&](int64_t row) {
      const float* p = b.ref_pose[row].data_ptr<float>();
      return geometry::Pose2{p[0], p[1], p[2]};
    };
    // The depth loss of the reference views, batched.
    std::vector<int64_t> refs;
    for (size_t e = e0; e < e1; ++e) refs.push_back(episodes[e].second - 1 - idx.front());
    const torch::Tensor ref_rows = torch::tensor(refs);
    t.AddLoss(models::ComputeDepthLoss(depth.index_select(0, ref_rows),
                                       b.ref_depth.index_select(0, ref_rows), loss_shape_weight),
              static_cast<double>(refs.size()));
    for (size_t e = e0; e < e1; ++e) {
      const int64_t begin = episodes[e].first - idx.front(), ref = refs[e - e0];
      const std::string& scene = ds.scene_of(idx[ref]);
      const int chunk = ds.chunk_of(idx[ref]);
      const SceneMaps& m = Maps(maps, set, scene, o, cache_dir);
      CheckPoseInside(m.floorplan, pose(ref), set.PosesPath(scene),
                      static_cast<size_t>(chunk) * views + views);
      const auto t1 = Clock::now();
      if (&m != current) {
        step.UseMaps(m);
        current = &m;
      }
      step.Begin(static_cast<uint64_t>(chunk));  // the oracle's episode numbers
      filters::CellPose pred;
      for (int64_t row = std::max(begin, ref + 1 - needed); row <= ref; ++row) {
        step.SetTruePose(pose(row));
        if (room) {
          const float* p = room_probs[row].data_ptr<float>();
          step.SetRoomTypeProbs(std::vector<float>(p, p + room_probs.size(1)), room->types);
        }
        pred = step.Observe(depth[row].data_ptr<float>(), static_cast<int>(depth.size(1)));
        if (row < ref) step.Move(pose(row), pose(row + 1));
      }
      t.match_ms += Ms(t1, Clock::now());
      const auto truth = TruthCell(m.desdf, m.floorplan, pose(ref));
      t.AddFrame({scene, chunk, CellErrorM(m.desdf, pred, truth),
                  YawErrorDeg(pred.yaw_rad, truth.yaw_rad)});
    }
    progress.Tick(static_cast<int64_t>(e1 - e0));
    e0 = e1;
  }
  ModelEvalResult r = t.Finish(chunks);
  r.observation.localizer_stats = step.Stats();
  return r;
}

RayProvider ModelRayProvider(models::ObservationModelImpl& model, const data::FrameSet& set,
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

RoomTypeSource ClassifierRoomSource(RoomClassifier& classifier, const data::FrameSet& set,
                                    const data::ImageOptions& images, int batch) {
  if (batch < 1) throw Error(fmt::format("tracking: batch {} < 1", batch));
  // Probabilities of frames [first, first + probs.size()) of scene `name`.
  struct Cache {
    std::string name;
    size_t first = 0;
    std::vector<std::vector<float>> probs;
  };
  auto cache = std::make_shared<Cache>();
  RoomTypeSource source;
  source.types = classifier.types();
  source.probs = [&classifier, &set, images, batch, cache](const data::SceneData& scene, size_t i) {
    if (cache->name != scene.name || i < cache->first || i >= cache->first + cache->probs.size()) {
      const size_t end = std::min(scene.poses.size(), i + static_cast<size_t>(batch));
      std::vector<torch::Tensor> imgs;
      for (size_t k = i; k < end; ++k)
        imgs.push_back(
            data::LoadImageTensor(set.StepImagePath(scene.name, static_cast<int>(k)), images));
      const torch::Tensor p = classifier.Predict(torch::stack(imgs)).contiguous();
      cache->name = scene.name;
      cache->first = i;
      cache->probs.clear();
      for (int64_t k = 0; k < p.size(0); ++k) {
        const float* row = p[k].data_ptr<float>();
        cache->probs.emplace_back(row, row + p.size(1));
      }
    }
    return cache->probs[i - cache->first];
  };
  return source;
}

}  // namespace floc::eval
