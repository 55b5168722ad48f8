// LibTorch pulls in glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/eval/figures.h"
#include "floc/eval/model_eval.h"
#include "floc/models/observation_model.h"
#include "floc/train/trainer.h"
#include "tests/testing.h"
#include "tests/train_set.h"
#undef CHECK
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using namespace floc;

namespace {

train::TrainOptions TinyOptions(const std::vector<std::string>& overrides = {}) {
  static const std::string path = [] {
    const std::string p = testing::TempDir("train_cfg") + "/tiny-train.yaml";
    WriteFileAtomic(p, "dataset: {path: " + testing::TinyTrainSet() +
                           ", max_train_samples: 6, max_val_samples: 2}\n"
                           "images: {width: 160, height: 120}\n"
                           "model: {type: mono, mono: {trunk: {depth: 18, dilate: [false, false, "
                           "false], last_layer: 3}}}\n"
                           "optim: {lr: 0.001, lr_schedule: constant}\n"
                           "train: {epochs: 3, batch_size: 3, threads: 1, data_threads: 1, seed: "
                           "5, log_every: 100}\n");
    return p;
  }();
  return train::LoadTrainOptions(ConfigNode::LoadFile(path, overrides));
}

}  // namespace

TEST_CASE(
    "tracking with a model: batched rays equal one frame at a time, history errors and figure rows",
    "[train]") {
  const std::string root = std::filesystem::path(testing::TinyTrainSet()).parent_path().string();
  const train::TrainOptions o = TinyOptions();
  torch::manual_seed(2);
  models::ObservationModel model(o.model);
  const data::FrameSet set =
      data::FrameSet::Open(root + "/synth_t", "trajectory", o.model.source_frames);
  eval::OracleOptions lo = o.localization;
  lo.threads = 1;
  lo.traj_len = 15;
  const data::SceneData scene = set.LoadScene(set.split().Get("test")[0], 0);
  const auto plain = eval::ModelRayProvider(*model, set, o.images, lo, 1);
  const auto fast = eval::ModelRayProvider(*model, set, o.images, lo, 8);
  for (size_t i = 0; i < scene.poses.size(); ++i) {
    const auto a = plain(scene, i), b = fast(scene, i);
    REQUIRE(a.size() == b.size());
    for (size_t k = 0; k < a.size(); ++k) CHECK(b[k] == Approx(a[k]).margin(1e-4));
  }
  const std::string fig = testing::TempDir("track_fig") + "/track.png";
  const auto r = eval::EvaluateTracking(set, "test", lo, testing::TempDir("track_cache"),
                                        eval::ProbabilityMapRecorder(fig, {1, 5, 99}), fast);
  REQUIRE(r.piece_errors_m.size() == 2);  // 30 frames / 15
  CHECK(r.piece_errors_m[0].size() == static_cast<size_t>(lo.traj_len - lo.source_frames));
  CHECK(r.piece_errors_m[1][0] == r.frames[r.piece_errors_m[0].size()].error_m);
  // Three rows (after 1 and 5 frames, and the last; 99 is past the piece) of likelihood |
  // posterior.
  const cv::Mat png = cv::imread(fig);
  REQUIRE(!png.empty());
  eval::EvaluateTracking(set, "test", lo, testing::TempDir("track_cache"),
                         eval::ProbabilityMapRecorder(fig, {}), fast);
  CHECK(png.rows == 3 * cv::imread(fig).rows);
}

TEST_CASE("train: a killed and resumed run ends with the weights of an uninterrupted run",
          "[train]") {
  const std::string a = testing::TempDir("run_a"), b = testing::TempDir("run_b");
  const train::TrainOptions full = TinyOptions();
  train::Train(full, a, false, "cfg");
  // "Killed" after the first epoch: only its checkpoint exists; resume runs the rest.
  train::TrainOptions first = full;
  first.epochs = 1;
  train::Train(first, b, false, "cfg");
  const double saved = models::LoadCheckpoint(b + "/last.pt").seconds;  // the first part's time
  CHECK(saved > 0);
  const auto resumed_at = std::chrono::steady_clock::now();
  const auto s = train::Train(full, b, true, "cfg");
  const double resumed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - resumed_at).count();
  CHECK(s.epochs_run == 3);  // with the epoch before the resume
  // The run's time is the first part's (kept in last.pt) plus the resumed part's.
  INFO("first part " << saved << " s, resumed part " << resumed_seconds << " s");
  CHECK(s.seconds > resumed_seconds);
  CHECK(s.seconds <= saved + resumed_seconds);
  const auto s_full = train::Train(full, testing::TempDir("run_a2"), false, "cfg");
  CHECK(s.best_epoch == s_full.best_epoch);  // model selection continues across the resume
  CHECK(s.best_val_loss_epoch == s_full.best_val_loss_epoch);
  int compared = 0;
  CHECK(testing::MaxWeightDifference(a + "/last.pt", b + "/last.pt", &compared) == 0.0);
  CHECK(compared > 10);
  CHECK(models::LoadCheckpoint(a + "/last.pt").epoch == 2);
  CHECK(FileExists(a + "/metrics.jsonl"));
  // The same losses and recalls epoch by epoch (the last two columns are timings).
  CHECK(testing::MetricsWithoutTimings(a + "/metrics.csv", 2) ==
        testing::MetricsWithoutTimings(b + "/metrics.csv", 2));
  // Without --resume an existing run is not overwritten.
  REQUIRE_THROWS_WITH(train::Train(full, a, false, "cfg"), Contains("holds a run already"));
}

TEST_CASE("train: early stopping after `patience` epochs without a val-loss gain, reported",
          "[train]") {
  // min_delta 1: nothing after the first epoch counts as an improvement.
  train::TrainOptions o = TinyOptions({"train.epochs=5", "train.patience=2", "train.min_delta=1"});
  o.max_steps_per_epoch = 1;
  const auto s = train::Train(o, testing::TempDir("run_stop"), false, "cfg");
  CHECK(s.stopped_early);
  CHECK(s.epochs_run == 3);
  CHECK(s.best_val_loss_epoch == 0);
  CHECK(s.converged);
  // min_epochs holds the stop back until that epoch.
  train::TrainOptions later = TinyOptions(
      {"train.epochs=5", "train.patience=2", "train.min_delta=1", "train.min_epochs=4"});
  later.max_steps_per_epoch = 1;
  const auto l = train::Train(later, testing::TempDir("run_stop_later"), false, "cfg");
  CHECK(l.stopped_early);
  CHECK(l.epochs_run == 4);
  CHECK(l.converged);
  // Without early stopping, a run whose val loss improves at its last epoch has not converged.
  train::TrainOptions never = TinyOptions({"train.epochs=1"});
  never.max_steps_per_epoch = 1;
  const auto one = train::Train(never, testing::TempDir("run_one"), false, "cfg");
  CHECK_FALSE(one.converged);
  CHECK(one.best_val_loss_epoch == 0);
}

TEST_CASE("encoder probe: a frozen trunk keeps its weights and BatchNorm statistics", "[train]") {
  train::TrainOptions o = TinyOptions({"train.epochs=1", "train.freeze_trunk=true"});
  o.max_steps_per_epoch = 2;
  torch::manual_seed(o.seed);
  models::ObservationModel before(o.model);  // the trainer's initialization (same seed)
  const std::string run = testing::TempDir("run_probe");
  train::Train(o, run, false, "cfg");
  models::ObservationModel after(o.model);
  models::LoadStateDict(*after, models::LoadCheckpoint(run + "/last.pt").model, "", true, {}, "");
  auto& t0 = *before->mono->depth_feature->trunk;
  auto& t1 = *after->mono->depth_feature->trunk;
  const auto p0 = t0.parameters(), p1 = t1.parameters();
  const auto b0 = t0.buffers(), b1 = t1.buffers();
  REQUIRE(p0.size() == p1.size());
  CHECK(p0.size() > 10);
  for (size_t k = 0; k < p0.size(); ++k) CHECK(torch::equal(p0[k], p1[k]));
  for (size_t k = 0; k < b0.size(); ++k)  // running statistics untouched (eval mode)
    if (b0[k].is_floating_point()) CHECK(torch::equal(b0[k], b1[k]));
  // The rest trained.
  const auto all0 = before->parameters(), all1 = after->parameters();
  REQUIRE(all0.size() == all1.size());
  int changed = 0;
  for (size_t k = 0; k < all0.size(); ++k) changed += !torch::equal(all0[k], all1[k]);
  CHECK(changed > 0);
  // Only the single-frame model has a probe.
  CHECK_THROWS_WITH(TinyOptions({"train.freeze_trunk=true", "model.type=mv"}),
                    Contains("freeze_trunk"));
}

TEST_CASE("train.precision bf16: mixed-precision steps train float32 weights, fp16 is refused",
          "[train]") {
  train::TrainOptions o = TinyOptions({"train.epochs=1", "train.precision=bf16"});
  CHECK(o.precision == models::Precision::kBf16);
  CHECK(TinyOptions().precision == models::Precision::kFp32);
  o.max_steps_per_epoch = 2;
  torch::manual_seed(o.seed);
  models::ObservationModel before(o.model);
  const std::string run = testing::TempDir("run_bf16");
  const floc::RunSummary s = train::Train(o, run, false, "cfg");
  CHECK(std::isfinite(s.last_train_loss));
  CHECK(s.last_train_loss > 0);
  const models::Checkpoint c = models::LoadCheckpoint(run + "/last.pt");
  models::ObservationModel after(o.model);
  models::LoadStateDict(*after, c.model, "", true, {}, "");
  const auto p0 = before->parameters(), p1 = after->parameters();
  REQUIRE(p0.size() == p1.size());
  int changed = 0;
  for (size_t k = 0; k < p0.size(); ++k) {
    CHECK(p1[k].scalar_type() == torch::kFloat);
    changed += !torch::equal(p0[k], p1[k]);
  }
  CHECK(changed > 0);
  CHECK_THROWS_WITH(TinyOptions({"train.precision=fp16"}), Contains("precision"));
}

TEST_CASE("single-frame training takes every labelled view and decodes only it", "[train]") {
  const train::TrainOptions o = TinyOptions();
  REQUIRE(o.train_every_view);  // the default for mono
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks");
  const data::ChunkDataset ref(set, "train", o.images, 40, 0.01, 0, {false, true});
  const data::ChunkDataset every(set, "train", o.images, 40, 0.01, 0, {true, false});
  REQUIRE(every.size() == 4 * ref.size());
  const auto b = every.Get({0, 1, 3}, 1);
  CHECK_FALSE(b.src_img.defined());
  CHECK(every.view_of(1) == 1);
  CHECK(every.chunk_of(3) == 0);
  const std::string scene = every.scene_of(1);
  const auto view1 = data::LoadImageTensor(set.ChunkImagePath(scene, 0, 1), o.images);
  CHECK(torch::equal(b.ref_img[1], view1));
  // The reference view of a chunk is the same sample in both (image, pose, depth).
  const auto r = ref.Get({0}, 1);
  CHECK(torch::equal(b.ref_img[2], r.ref_img[0]));
  CHECK(torch::equal(b.ref_depth[2], r.ref_depth[0]));
  CHECK(torch::equal(b.ref_pose[2], r.ref_pose[0]));
  // Multi-view models need the sources: every view is refused for them.
  REQUIRE_THROWS_WITH(TinyOptions({"model.type=mv", "dataset.train_views=every"}),
                      Contains("dataset.train_views") && Contains("single-frame"));
}

TEST_CASE("label efficiency: the first part of the training floors, each sample repeated",
          "[train]") {
  const train::TrainOptions o =
      TinyOptions({"dataset.train_floor_fraction=0.5", "dataset.train_repeat=2"});
  CHECK(o.train_floor_fraction == 0.5);
  CHECK(o.train_repeat == 2);
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks");
  const std::vector<std::string>& all = set.split().train;
  REQUIRE(all.size() >= 2);
  const data::ChunkDataset full(set, "train", o.images, 40, 0.01, 0, {true, false});
  const data::ChunkDataset half(set, "train", o.images, 40, 0.01, 0, {true, false, 0.5, 1});
  const data::ChunkDataset twice(set, "train", o.images, 40, 0.01, 0, {true, false, 0.5, 2});
  // The first ceil(n / 2) floors of split.yaml, in its order.
  const size_t keep = (all.size() + 1) / 2;
  REQUIRE(half.scenes().size() == keep);
  for (size_t i = 0; i < keep; ++i) CHECK(half.scenes()[i] == all[i]);
  CHECK(half.size() < full.size());
  for (int64_t i = 0; i < half.size(); ++i) CHECK(half.scene_of(static_cast<int>(i)) != all.back());
  // Repeated: every sample twice, the same sample (image, pose and depth) in each copy.
  REQUIRE(twice.size() == 2 * half.size());
  const auto a = twice.Get({1}, 1), b = twice.Get({static_cast<int>(half.size()) + 1}, 1);
  CHECK(torch::equal(a.ref_img, b.ref_img));
  CHECK(torch::equal(a.ref_depth, b.ref_depth));
  // The smallest fraction keeps one floor; 0 and more than 1 are refused naming the key.
  const data::ChunkDataset one(set, "train", o.images, 40, 0.01, 0, {true, false, 1e-6, 1});
  CHECK(one.scenes().size() == 1);
  REQUIRE_THROWS_WITH(TinyOptions({"dataset.train_floor_fraction=0"}),
                      Contains("dataset.train_floor_fraction"));
  REQUIRE_THROWS_WITH(TinyOptions({"dataset.train_floor_fraction=1.5"}),
                      Contains("dataset.train_floor_fraction"));
}

TEST_CASE("images.cache_mb: a dataset decodes each image once and keeps it for later epochs",
          "[train]") {
  const train::TrainOptions o = TinyOptions();
  REQUIRE(o.images.cache_mb > 0);  // on by default
  // A private copy of the set, since one of its images is deleted below.
  const std::string dir = testing::TempDir("image_cache") + "/set";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(testing::TinyTrainSet(), dir, std::filesystem::copy_options::recursive);
  const data::FrameSet set = data::FrameSet::Open(dir, "chunks");
  data::ImageOptions none = o.images;
  none.cache_mb = 0;
  const data::ChunkDataset cached(set, "train", o.images, 40, 0.01, 0, {false, true});
  const data::ChunkDataset plain(set, "train", none, 40, 0.01, 0, {false, true});
  const auto a = cached.Get({0, 1}, 2), b = plain.Get({0, 1}, 1);
  CHECK(torch::equal(a.ref_img, b.ref_img));
  CHECK(torch::equal(a.src_img, b.src_img));
  // Once read, an image comes from memory: deleting its file changes nothing for the cached
  // dataset (and its shards), while the uncached one fails naming the file.
  const std::string path = set.ChunkImagePath(cached.scene_of(0), cached.chunk_of(0), 0);
  REQUIRE(std::filesystem::remove(path));
  const auto again = cached.Get({0, 1}, 2);
  CHECK(torch::equal(again.ref_img, a.ref_img));
  CHECK(torch::equal(again.src_img, a.src_img));
  CHECK(torch::equal(cached.Shard(0, 1).Get({0}, 1).src_img[0], a.src_img[0]));
  CHECK_THROWS_WITH(plain.Get({0}, 1), Contains(path));
  CHECK_THROWS_WITH(TinyOptions({"images.cache_mb=-1"}), Contains("cache_mb"));
}

TEST_CASE("constant-depth baseline: the per-column training mean for every frame, localized",
          "[train]") {
  const train::TrainOptions o = TinyOptions();
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks");
  const data::ChunkDataset train(set, "train", o.images, 10, 0.01, 0, {true, false});
  const auto all = train.Get(
      [&] {
        std::vector<int> v(static_cast<size_t>(train.size()));
        std::iota(v.begin(), v.end(), 0);
        return v;
      }(),
      1);
  const torch::Tensor mean = all.ref_depth.mean(0);  // plain: over the decoded batch
  CHECK(torch::allclose(train.MeanDepth(), mean, 1e-5, 1e-5));
  const data::ChunkDataset test(set, "test", o.images, 10, 0.01, 0, {false, false});
  const auto b = test.Get({0, 1}, 1);
  const torch::Tensor p = eval::ConstantDepthPredictor(train)(b);
  REQUIRE(p.sizes() == b.ref_depth.sizes());
  CHECK(torch::equal(p[0], p[1]));
  const auto r = eval::EvaluateDepths(eval::ConstantDepthPredictor(train), 1.0, set, test,
                                      o.localization, testing::TempDir("const_cache"), 4, 1);
  CHECK(r.observation.metrics.n == test.size());
  CHECK(r.l1_m > 0);
}

TEST_CASE("MCL on predicted depths equals the oracle's MCL when the predictions are the truth",
          "[train]") {
  const train::TrainOptions o = TinyOptions();
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks");
  eval::OracleOptions lo = o.localization;
  lo.localizer.method = "mcl";
  lo.localizer.mcl.num_particles = 2000;
  const data::ChunkDataset every(set, "test", o.images, lo.depth_columns, 0.01, 0, {true, false});
  const auto truth = [](const data::ChunkBatch& b) { return b.ref_depth; };
  const std::string cache = testing::TempDir("mcl_cache");
  const auto learned = eval::EvaluateDepths(truth, 1.0, set, every, lo, cache, 8, 1);
  const auto oracle = eval::EvaluateOracleObservation(set, "test", lo, cache);
  REQUIRE(learned.observation.frames.size() == oracle.frames.size());
  for (size_t i = 0; i < oracle.frames.size(); ++i) {
    CHECK(learned.observation.frames[i].error_m == Approx(oracle.frames[i].error_m).margin(1e-9));
    CHECK(learned.observation.frames[i].yaw_error_deg ==
          Approx(oracle.frames[i].yaw_error_deg).margin(1e-9));
  }
  CHECK(learned.l1_m == 0.0);
}

TEST_CASE("train and evaluate on a Structured3D-layout set of single frames with map-pixel poses",
          "[train]") {
  const std::string root = testing::WriteSynthSet(
      "s3d_data",
      "seed: 3\nscenes: {train: 2, val: 1, test: 1}\nlayout: {min_rooms: 4, max_rooms: 5}\n"
      "synth_f: {chunks_per_scene: 1}\nsynth_g: {chunks_per_scene: 0}\n"
      "synth_t: {frames: 20, splits: []}\nepisodes: {per_scene: 0}\n"
      "synth_s3d: {enabled: true, frames_per_scene: 4, max_roll_pitch_deg: 0.0, camera: "
      "{width: 160, height: 90, fov_deg: 80, height_m: 1.5}}\n");
  const std::string set_dir = root + "/synth_s3d";
  // The reader converts the map-pixel poses to world poses once.
  const data::FrameSet set = data::FrameSet::Open(set_dir, "chunks", 3, 0.02);
  CHECK(set.layout() == data::SetLayout::kFrames);
  CHECK(set.source_frames() == 0);
  const std::string scene = set.split().test.front();
  const data::S3dScene raw = data::LoadS3dScene(set.SceneDir(scene), 0);
  const data::SceneData frames = set.LoadScene(scene, 0);
  const cv::Mat map = cv::imread(set.MapPath(scene), cv::IMREAD_GRAYSCALE);
  REQUIRE(frames.poses.size() == raw.frames.size());
  CHECK(frames.poses[1].x_m == Approx((raw.frames[1].x_px - map.cols / 2.0) * 0.02));
  CHECK(frames.poses[1].y_m == Approx((raw.frames[1].y_px - map.rows / 2.0) * 0.02));
  CHECK(frames.poses_file == set.SceneDir(scene) + "/poses_map.txt");
  const train::TrainOptions o =
      TinyOptions({"dataset.path=" + set_dir, "dataset.resolution_m_per_px=0.02",
                   "images.height=90", "train.epochs=1", "train.batch_size=2",
                   "localization.rays.num_rays=9", "dataset.max_train_samples=4"});
  const std::string run = testing::TempDir("s3d_run");
  const auto s = train::Train(o, run, false, "cfg");
  CHECK(s.epochs_run == 1);
  models::ObservationModel model(o.model);
  models::LoadStateDict(*model, models::LoadCheckpoint(run + "/last.pt").model, "", true, {}, "");
  const data::ChunkDataset test(set, "test", o.images, model->OutputColumns(o.images.width), 0.02,
                                0, {false, false});
  CHECK(test.size() == 4);
  const auto r =
      eval::EvaluateModel(*model, set, test, o.localization, testing::TempDir("s3d_cache"), 2, 1);
  CHECK(r.observation.metrics.n == 4);
  CHECK(std::isfinite(r.l1_m));
  // A multi-view model has no source views to read in single frames.
  const train::TrainOptions mv =
      TinyOptions({"dataset.path=" + set_dir, "dataset.resolution_m_per_px=0.02",
                   "images.height=90", "model.type=mv"});
  CHECK_THROWS_WITH(train::Train(mv, testing::TempDir("s3d_mv"), false, "cfg"),
                    Contains("no source views"));
}

TEST_CASE("checkpoints: another architecture and a truncated file are clear errors", "[train]") {
  const std::string a = testing::TempDir("run_c");
  train::TrainOptions o = TinyOptions();
  o.epochs = 1;
  o.max_steps_per_epoch = 1;
  train::Train(o, a, false, "cfg");
  models::ModelOptions mv = o.model;
  mv.type = models::ModelType::kMv;
  models::ObservationModel other(mv);
  REQUIRE_THROWS_WITH(models::LoadModelWeights(*other, a + "/last.pt"),
                      Contains("another architecture"));
  const std::string raw = ReadFile(a + "/last.pt");
  WriteFileAtomic(a + "/cut.pt", raw.substr(0, raw.size() / 2));
  models::ObservationModel same(o.model);
  REQUIRE_THROWS_WITH(models::LoadModelWeights(*same, a + "/cut.pt"),
                      Contains("cut.pt") && Contains("not a readable"));
  models::LoadModelWeights(*same, a + "/last.pt");
}

TEST_CASE("bad input: wrong image size and a trunk that disagrees with its head", "[train]") {
  REQUIRE_THROWS_WITH(
      train::Train(TinyOptions({"images.width=128", "images.height=96"}), testing::TempDir("run_d"),
                   false, ""),
      Contains("rgb/") && Contains("image is 160 x 120, the config expects 128 x 96"));
  REQUIRE_THROWS_WITH(
      TinyOptions({"model.mono.feature_channels=64"}),
      Contains("model.mono") && Contains("feature_channels") && Contains("num_hypotheses"));
  // A trunk initialization that is not there stops the run before any data is read; for
  // torchvision's ImageNet weights the message names the script that writes them.
  REQUIRE_THROWS_WITH(
      train::Train(TinyOptions({"model.trunk_init=weights/no_resnet50_torchvision.pt"}),
                   testing::TempDir("run_w"), false, ""),
      Contains("model.trunk_init") && Contains("weights/no_resnet50_torchvision.pt") &&
          Contains("scripts/export_torchvision_resnet.py"));
  REQUIRE_THROWS_WITH(TinyOptions({"dataset.path=/nonexistent/set"}),
                      Contains("dataset.path") && Contains("does not exist"));
}

TEST_CASE("train: gradients reach the trunk, and comp trains only the selector", "[train]") {
  train::TrainOptions o = TinyOptions();
  models::ObservationModel m(o.model);
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks");
  const data::ChunkDataset ds(set, "train", o.images, m->OutputColumns(160), 0.01, 2);
  const auto b = ds.Get({0, 1}, 1);
  const auto out = m->forward(b.ref_img, b.src_img, b.ref_pose, b.src_pose);
  models::ComputeDepthLoss(out.depth, b.ref_depth, 1.0).total.backward();
  const auto g = m->mono->depth_feature->trunk->conv1->weight.grad();
  REQUIRE(g.defined());
  CHECK(g.abs().sum().item<double>() > 0);
  models::ModelOptions co = o.model;
  co.type = models::ModelType::kComp;
  models::ObservationModel comp(co);
  size_t selector = comp->selector->parameters().size();
  CHECK(comp->TrainableParameters().size() == selector);
  for (const auto& p : comp->mono->parameters()) REQUIRE_FALSE(p.requires_grad());
  // The fused depth is the weighted sum of the branches' depths (the fusion mixes probabilities
  // over the same hypotheses), which eval --dump-columns reports beside it.
  torch::NoGradGuard ng;
  comp->eval();
  const auto f = comp->forward(b.ref_img, b.src_img, b.ref_pose, b.src_pose);
  REQUIRE(f.weights.defined());
  CHECK(f.weights.sizes() == torch::IntArrayRef{2, 2});
  CHECK(f.mv_depth.sizes() == f.depth.sizes());
  CHECK(f.mono_depth.sizes() == f.depth.sizes());
  const torch::Tensor mix = f.weights.select(1, 0).unsqueeze(1) * f.mv_depth +
                            f.weights.select(1, 1).unsqueeze(1) * f.mono_depth;
  CHECK((mix - f.depth).abs().max().item<double>() < 1e-4);
  CHECK_FALSE(out.weights.defined());  // the mono model fuses nothing
}
