// LibTorch pulls in glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include "floc/train/trainer.h"

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/synth/writer.h"
#include "tests/testing.h"

#include <regex>
#undef CHECK
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using namespace floc;

namespace {

// A tiny synthetic set at 160 x 120, written once per test binary run.
const std::string& TinySet() {
  static const std::string dir = [] {
    const std::string root = testing::TempDir("train_data") + "/data";
    const auto c = ConfigNode::FromString(
        "seed: 1\nscenes: {train: 2, val: 1, test: 1}\nlayout: {min_rooms: 4, max_rooms: 5}\n"
        "synth_f: {chunks_per_scene: 4}\nsynth_g: {chunks_per_scene: 0}\nsynth_t: {frames: 40, splits: []}\n"
        "synth_s3d: {enabled: false}\nepisodes: {per_scene: 0}\n",
        "train-test.yaml");
    const auto o = synth::LoadSynthDatasetOptions(c);
    synth::WriteSynthDataset(o, root, "");
    return root + "/synth_f";
  }();
  return dir;
}

train::TrainOptions TinyOptions(const std::vector<std::string>& overrides = {}) {
  static const std::string path = [] {
    const std::string p = testing::TempDir("train_cfg") + "/tiny-train.yaml";
    WriteFileAtomic(p, "dataset: {path: " + TinySet() + ", max_train_samples: 6, max_val_samples: 2}\n"
                       "images: {width: 160, height: 120}\n"
                       "model: {type: mono, mono: {trunk: {depth: 18, dilate: [false, false, false], last_layer: 3}}}\n"
                       "optim: {lr: 0.001, lr_schedule: constant}\n"
                       "train: {epochs: 3, batch_size: 3, threads: 1, data_threads: 1, seed: 5, log_every: 100}\n");
    return p;
  }();
  return train::LoadTrainOptions(ConfigNode::LoadFile(path, overrides));
}

}  // namespace

TEST_CASE("train: a killed and resumed run ends with the weights of an uninterrupted run", "[train]") {
  const std::string a = testing::TempDir("run_a"), b = testing::TempDir("run_b");
  const train::TrainOptions full = TinyOptions();
  train::Train(full, a, false, "cfg");
  // "Killed" after the first epoch: only its checkpoint exists; resume runs the rest.
  train::TrainOptions first = full;
  first.epochs = 1;
  train::Train(first, b, false, "cfg");
  const auto s = train::Train(full, b, true, "cfg");
  CHECK(s.epochs_run == 2);
  const auto ca = models::LoadCheckpoint(a + "/last.pt"), cb = models::LoadCheckpoint(b + "/last.pt");
  REQUIRE(ca.model.size() == cb.model.size());
  double worst = 0;
  for (const auto& [k, t] : ca.model) worst = std::max(worst, (t.to(torch::kFloat64) - cb.model.at(k).to(torch::kFloat64)).abs().max().item<double>());
  CHECK(worst == 0.0);
  CHECK(ca.epoch == 2);
  CHECK(FileExists(a + "/metrics.jsonl"));
  // The same losses and recalls epoch by epoch (the last column is wall time).
  const std::regex seconds(",[0-9.]+\n");
  CHECK(std::regex_replace(ReadFile(a + "/metrics.csv"), seconds, "\n") == std::regex_replace(ReadFile(b + "/metrics.csv"), seconds, "\n"));
  // Without --resume an existing run is not overwritten.
  REQUIRE_THROWS_WITH(train::Train(full, a, false, "cfg"), Contains("holds a run already"));
}

TEST_CASE("checkpoints: another architecture and a truncated file are clear errors", "[train]") {
  const std::string a = testing::TempDir("run_c");
  train::TrainOptions o = TinyOptions();
  o.epochs = 1;
  o.max_steps_per_epoch = 1;
  train::Train(o, a, false, "cfg");
  models::ModelOptions mv = o.model;
  mv.type = "mv";
  models::ObservationModel other(mv);
  REQUIRE_THROWS_WITH(models::LoadModelWeights(*other, a + "/last.pt"), Contains("another architecture"));
  const std::string raw = ReadFile(a + "/last.pt");
  WriteFileAtomic(a + "/cut.pt", raw.substr(0, raw.size() / 2));
  models::ObservationModel same(o.model);
  REQUIRE_THROWS_WITH(models::LoadModelWeights(*same, a + "/cut.pt"), Contains("cut.pt") && Contains("not a readable"));
  models::LoadModelWeights(*same, a + "/last.pt");
}

TEST_CASE("bad input: wrong image size and a trunk that disagrees with its head", "[train]") {
  REQUIRE_THROWS_WITH(train::Train(TinyOptions({"images.width=128", "images.height=96"}), testing::TempDir("run_d"), false, ""),
                      Contains("rgb/") && Contains("image is 160 x 120, the config expects 128 x 96"));
  REQUIRE_THROWS_WITH(TinyOptions({"model.mono.feature_channels=64"}),
                      Contains("model.mono") && Contains("feature_channels") && Contains("num_hypotheses"));
  REQUIRE_THROWS_WITH(TinyOptions({"model.mono.trunk.dilate=[false, false, true]"}),
                      Contains("dilate") && Contains("ResNet-18"));
  REQUIRE_THROWS_WITH(TinyOptions({"dataset.path=/nonexistent/set"}), Contains("dataset.path") && Contains("does not exist"));
}

TEST_CASE("train: gradients reach the trunk; comp trains only the selector", "[train]") {
  train::TrainOptions o = TinyOptions();
  models::ObservationModel m(o.model);
  const data::GibsonSet set = data::GibsonSet::Open(o.dataset, "chunks");
  const data::ChunkDataset ds(set, "train", o.images, m->OutputColumns(160), 0.01, 2);
  const auto b = ds.Get({0, 1}, 1);
  const auto out = m->forward(b.ref_img, b.src_img, b.ref_pose, b.src_pose);
  models::ComputeDepthLoss(out.depth, b.ref_depth, 1.0).total.backward();
  const auto g = m->mono->depth_feature->trunk->conv1->weight.grad();
  REQUIRE(g.defined());
  CHECK(g.abs().sum().item<double>() > 0);
  models::ModelOptions co = o.model;
  co.type = "comp";
  models::ObservationModel comp(co);
  size_t selector = comp->selector->parameters().size();
  CHECK(comp->TrainableParameters().size() == selector);
  for (const auto& p : comp->mono->parameters()) REQUIRE_FALSE(p.requires_grad());
}
