// floc room-classifier: an image room-type classifier whose labels come from the map (the room
// type under each training frame's pose), for the room prior's "classifier" source.
#include <fmt/format.h>
#include <torch/torch.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/core/stopwatch.h"
#include "floc/eval/room_classifier.h"
#include "floc/models/observation_model.h"
#include "floc/models/state_dict.h"
#include "floc/train/trainer.h"

namespace floc::cli {
namespace {

// The trunk the classifier embeds frames with, and its options.
struct Encoder {
  models::ResNet trunk{nullptr};
  models::ResNetOptions options;
  std::string description;
};

// encoder.source observation: the single-frame trunk of a trained observation model (its run's
// config.yaml and checkpoint); pretrain: encoder.pt of floc pretrain (a ResNet trunk with
// torchvision names) at encoder.trunk.
Encoder LoadEncoder(const ConfigNode& n) {
  Encoder e;
  const std::string source = n.GetChoice("source", "observation", {"observation", "pretrain"});
  if (source == "observation") {
    n.Refuse("path", "encoder.source observation (its weights are encoder.checkpoint)");
    n.Refuse("trunk", "the observation model's config (encoder.config)");
    const std::string config = n.Require<std::string>("config");
    const std::string checkpoint = n.Require<std::string>("checkpoint");
    n.Finish();
    const train::TrainOptions o = train::LoadTrainOptions(LoadRunConfig(config, {}, {}).node);
    if (o.model.type != models::ModelType::kMono)
      n.Fail("config", fmt::format("names a {} model; the classifier takes a single-frame (mono) "
                                   "model's trunk",
                                   models::ModelTypeName(o.model.type)));
    models::ObservationModel model(o.model);
    models::LoadModelWeights(*model, checkpoint);
    e.trunk = model->mono->depth_feature->trunk;
    e.options = o.model.mono.trunk;
    e.description = "observation model trunk: " + checkpoint;
  } else {
    n.Refuse("config", "encoder.source observation");
    n.Refuse("checkpoint", "encoder.source observation");
    const std::string path = n.Require<std::string>("path");
    e.options = models::LoadResNetOptions(n.Child("trunk"), models::ResNetOptions{18});
    n.Finish();
    e.trunk = models::ResNet(e.options);
    models::LoadStateDict(*e.trunk, models::ReadTensorDict(path), "", /*strict=*/true, {"fc."},
                          path);
    e.description = "pre-trained encoder: " + path;
  }
  e.trunk->eval();
  return e;
}

nlohmann::json ScoreJson(const eval::RoomClassifierScore& s) {
  return {{"n", s.n}, {"accuracy", s.accuracy}, {"confusion", s.confusion}};
}

// A Markdown confusion matrix (rows: true type; columns: predicted).
std::string ConfusionTable(const eval::RoomClassifierScore& s,
                           const std::vector<std::string>& types) {
  std::string t = "| true \\ predicted |";
  for (const auto& n : types) t += " " + n + " |";
  t += "\n|---|";
  for (size_t i = 0; i < types.size(); ++i) t += "---:|";
  t += "\n";
  for (size_t r = 0; r < s.confusion.size(); ++r) {
    t += "| " + types[r] + " |";
    for (int v : s.confusion[r]) t += fmt::format(" {} |", v);
    t += "\n";
  }
  return t;
}

}  // namespace

Runner AddRoomClassifierCommand(CLI::App& app) {
  struct Args {
    std::string config, out;
    std::vector<std::string> set;
    ConfigFlags flags;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--config", a->config, "Classifier config (experiments/room_classifier/*.yaml)")
      ->required();
  app.add_option("--out", a->out,
                 "Folder for classifier.pt, classifier.yaml, summary.json and config.yaml")
      ->required();
  app.add_option("--set", a->set, "Override a config value: --set encoder.checkpoint=RUN/best.pt");
  a->flags.Add(app, "--dataset", "dataset.path", "Set whose frames it learns from (train split)");
  a->flags.Add(app, "--threads", "threads", "Threads (0: all cores)");
  return [a]() {
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    const ConfigNode& n = rc.node;
    const ConfigNode ds = n.Child("dataset");
    const std::string path = ds.Require<std::string>("path");
    const std::string train_split = ds.Get<std::string>("train_split", "train");
    const std::string val_split = ds.Get<std::string>("val_split", "val");
    const std::string test_split = ds.Get<std::string>("test_split", "test");
    const double resolution = ds.GetDouble("resolution_m_per_px", 0.01, 1e-4, 1.0);
    ds.Finish();
    const eval::RoomClassifierOptions options =
        eval::LoadRoomClassifierOptions(n.Child("classifier"));
    const int threads = n.GetInt("threads", 0, 0, 4096);
    const ConfigNode enc = n.Child("encoder");
    n.Finish();
    torch::set_num_threads(ResolveThreads(threads));
    const auto t0 = Clock::now();
    Encoder e = LoadEncoder(enc);
    const data::FrameSet set = data::FrameSet::Open(path, "auto", 3, resolution);
    data::ImageOptions images;
    images.width = set.camera().width;
    images.height = set.camera().height;
    const eval::LabelledFrames train = eval::ReadLabelledFrames(set, train_split, images);
    spdlog::info("room-classifier: {} labelled frames of {} types in {} ({}), {}",
                 train.labels.size(), train.types.size(), path, train_split, e.description);
    eval::RoomClassifier c = eval::RoomClassifier::Fit(e.trunk, e.options, options, train);
    nlohmann::json j = {{"kind", options.kind},
                        {"encoder", e.description},
                        {"dataset", path},
                        {"types", c.types()}};
    if (options.kind == "clusters") j["clusters"] = c.clusters();
    auto score = [&](const std::string& split, const eval::LabelledFrames& f) {
      const eval::RoomClassifierScore s =
          eval::ScoreRoomClassifier(c.Predict(f), f.labels, static_cast<int>(f.types.size()));
      j[split] = ScoreJson(s);
      spdlog::info("room-classifier: {} accuracy {:.1f} % over {} frames", split,
                   100.0 * s.accuracy, s.n);
      return s;
    };
    score("train", train);
    score("val", eval::ReadLabelledFrames(set, val_split, images, c.types()));
    const eval::LabelledFrames test = eval::ReadLabelledFrames(set, test_split, images, c.types());
    const eval::RoomClassifierScore s = score("test", test);
    j["test"]["confusion_types"] = test.types;
    j["seconds"] = SecondsSince(t0);
    c.Save(a->out);
    WriteFileAtomic(a->out + "/config.yaml", rc.resolved_yaml);
    WriteJson(a->out + "/summary.json", j, rc);
    std::cout << "Test split, " << s.n << " frames, accuracy "
              << fmt::format("{:.1f} %", 100.0 * s.accuracy) << ":\n"
              << ConfusionTable(s, test.types);
    return 0;
  };
}

}  // namespace floc::cli
