// Every config under experiments/ loads with its loader, alone and as floc plan composes it for
// each preset (unknown keys, bad values and broken `base:` references fail here rather than an
// hour into a reproduction), and the rows that the tables compare get the same budget. Data
// paths point at a tiny generated set; nothing trains.
#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <set>

#include "floc/baselines/laser/laser_run.h"
#include "floc/baselines/pfnet/pfnet_run.h"
#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/eval/oracle.h"
#include "floc/eval/tables.h"
#include "floc/models/observation_model.h"
#include "floc/plan/plan.h"
#include "floc/plan/result_stage.h"
#include "floc/synth/writer.h"
#include "floc/train/trainer.h"
#include "pretrain/method_registry.h"
#include "pretrain/pretrainer.h"
#include "tests/testing.h"
#include "tests/train_set.h"
#undef CHECK
#include <catch2/catch.hpp>

using namespace floc;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> Yamls(const std::string& sub) {
  std::vector<std::string> out;
  for (const auto& e :
       fs::directory_iterator(std::string(FLOC_SOURCE_DIR) + "/experiments/" + sub)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const std::string& TinyData() {
  static const std::string root = testing::WriteSynthSet(
      "configs_data",
      "seed: 1\nscenes: {train: 1, val: 1, test: 1}\nlayout: {min_rooms: 4, max_rooms: 4}\n"
      "synth_f: {chunks_per_scene: 1}\nsynth_g: {chunks_per_scene: 0}\nsynth_t: {frames: 20, "
      "splits: []}\nsynth_s3d: {enabled: true, frames_per_scene: 2}\nepisodes: {per_scene: 1}\n");
  return root;
}

// The plan of experiments/runs.yaml for a preset (cpu, paper), its configs written to a temp
// folder; run name -> composed config path.
std::map<std::string, std::string> Planned(const std::string& preset, int seed = 0) {
  plan::PlanInputs in;
  in.seed = seed;
  const std::string src = FLOC_SOURCE_DIR;
  in.manifest = src + "/experiments/runs.yaml";
  in.experiments = src + "/experiments";
  in.preset_dir = src + "/experiments/presets/" + preset;
  in.run_dir = "runs/test";
  for (const char* k : {"f", "g", "t", "s3d"}) in.sets[k] = TinyData() + "/synth_" + std::string(k);
  in.sets["episodes"] = TinyData() + "/episodes";
  const auto runs = plan::MakePlan(in);
  const auto paths =
      plan::WritePlan(runs, testing::TempDir("plan_" + preset + std::to_string(seed)));
  std::map<std::string, std::string> out;
  for (size_t i = 0; i < runs.size(); ++i) out[runs[i].kind + "/" + runs[i].name] = paths[i];
  return out;
}

}  // namespace

TEST_CASE("every experiments/ config loads") {
  int loaded = 0;
  for (const auto& f : Yamls("data")) {
    INFO(f);
    CHECK_NOTHROW(synth::LoadSynthDatasetOptions(ConfigNode::LoadFile(f)));
    ++loaded;
  }
  for (const auto& f : Yamls("oracle")) {
    INFO(f);
    CHECK_NOTHROW(eval::LoadOracleOptions(ConfigNode::LoadFile(f)));
    ++loaded;
  }
  // The row files alone (over the loader's defaults) and the tiny standalone configs.
  const std::vector<std::string> data_sets = {"dataset.path=" + TinyData() + "/synth_f"};
  const std::vector<std::string> episodes = {
      "data.episodes=" + TinyData() + "/episodes",
      "data.split_file=" + TinyData() + "/synth_f/split.yaml", "encoder.init=\"\"",
      "depth_align.maps=" + TinyData() + "/synth_f", "ego2map.maps=" + TinyData() + "/synth_f"};
  for (const auto& f : Yamls("models")) {
    INFO(f);
    CHECK_NOTHROW(train::LoadTrainOptions(ConfigNode::LoadFile(f, data_sets)));
    ++loaded;
  }
  // The baselines' configs, alone and under each preset's settings of them (as reproduce.sh
  // composes them).
  auto load_baseline = [&](const std::string& f) {
    INFO(f);
    if (f.find("laser") != std::string::npos) {
      CHECK_NOTHROW(baselines::laser::LoadLaserRunOptions(ConfigNode::LoadFile(f, data_sets)));
    } else {
      CHECK_NOTHROW(baselines::pfnet::LoadPfNetRunOptions(ConfigNode::LoadFile(f, data_sets)));
    }
    ++loaded;
  };
  for (const auto& f : Yamls("baselines")) {
    load_baseline(f);
    const std::string name = std::filesystem::path(f).filename().string();
    for (const char* preset : {"cpu", "paper"}) {
      const std::string over =
          std::string(FLOC_SOURCE_DIR) + "/experiments/presets/" + preset + "/" + name;
      REQUIRE(std::filesystem::exists(over));
      const std::string composed = testing::TempDir("baseline_" + std::string(preset)) + "/" + name;
      WriteFileAtomic(composed, "base: [" + f + ", " + over + "]\n");
      load_baseline(composed);
    }
  }
  for (const auto& f : Yamls("pretrain")) {
    INFO(f);
    // The first three overrides apply to every method; each method's maps only to it.
    std::vector<std::string> sets(episodes.begin(), episodes.begin() + 3);
    if (f.find("depth_align") != std::string::npos) sets.push_back(episodes[3]);
    if (f.find("ego2map") != std::string::npos) sets.push_back(episodes[4]);
    CHECK_NOTHROW(pretrain::LoadPretrainOptions(ConfigNode::LoadFile(f, sets)));
    ++loaded;
  }
  // Every run of the manifest as composed for each preset (the paper's ImageNet weights are not
  // here: encoder.init is cleared).
  for (const std::string preset : {"cpu", "paper"}) {
    for (const auto& [run, path] : Planned(preset)) {
      INFO(preset << " " << run << ": " << path);
      if (run.rfind("pretrain/", 0) == 0) {
        CHECK_NOTHROW(
            pretrain::LoadPretrainOptions(ConfigNode::LoadFile(path, {"encoder.init=\"\""})));
      } else {
        CHECK_NOTHROW(train::LoadTrainOptions(ConfigNode::LoadFile(path)));
      }
      ++loaded;
    }
  }
  CHECK(loaded >= 40);
}

namespace {

// A YAML value as text with map keys sorted, without the keys in `drop` (dotted, from here).
std::string Canonical(const YAML::Node& n, const std::set<std::string>& drop,
                      const std::string& at = "") {
  if (n.IsMap()) {
    std::map<std::string, std::string> kv;
    for (const auto& e : n) {
      const std::string key = e.first.as<std::string>(), path = at.empty() ? key : at + "." + key;
      if (!drop.count(path)) kv[key] = Canonical(e.second, drop, path);
    }
    std::string s = "{";
    for (const auto& [k, v] : kv) s += k + ": " + v + ", ";
    return s + "}";
  }
  if (n.IsSequence()) {
    std::string s = "[";
    for (const auto& e : n) s += Canonical(e, drop, at) + ", ";
    return s + "]";
  }
  return n.IsDefined() && !n.IsNull() ? n.Scalar() : "~";
}

// What a row trains with: everything but its name and what it is initialized from.
std::string Budget(const std::string& file, const std::set<std::string>& init_keys) {
  const YAML::Node n = ConfigNode::LoadFile(file).node();
  std::set<std::string> drop = init_keys;
  drop.insert("method");
  return Canonical(n, drop);
}

}  // namespace

TEST_CASE("compared rows get the same budget: configs differ only in their initialization") {
  // Fine-tuned rows (Tables 1, 3, 5, 6): each pre-trained row against the F3Loc row of its
  // variant and data (the manifest row without a method label), on both presets.
  const std::set<std::string> model_init = {"model.trunk_init",      "model.trunk_init_prefix",
                                            "model.trunk_overlay",   "model.trunk_overlay_prefix",
                                            "model.mono_checkpoint", "model.mv_checkpoint"};
  const std::vector<std::pair<std::string, std::string>> models = {
      {"ours_s", "f3loc_s"},
      {"simclr_s", "f3loc_s"},
      {"depth_align_s", "f3loc_s"},
      {"ego2map_s", "f3loc_s"},
      {"crl_s", "f3loc_s"},
      {"ours_s_clean_only", "f3loc_s"},
      {"ours_s_refine_only", "f3loc_s"},
      {"ours_s_neither", "f3loc_s"},
      {"ours_m", "f3loc_m"},
      {"ours_f", "f3loc_f"},
      {"s3d_ours_s", "s3d_f3loc_s"},
      {"probe_room_style", "probe_none"},
      {"probe_simclr", "probe_none"},
      {"probe_crl", "probe_none"},
      {"probe_ego2map", "probe_none"},
      {"probe_depth_align", "probe_none"},
      {"pri3d_s", "f3loc_s"},
      {"s3d_pri3d_s", "s3d_f3loc_s"},
      {"probe_pri3d", "probe_none"},
      {"ecl_s", "f3loc_s"},
      {"probe_ecl", "probe_none"},
      {"spa_s", "f3loc_s"},
      {"probe_spa", "probe_none"},
      {"room_type_s", "f3loc_s"},
      {"probe_room_type", "probe_none"},
      {"ours_s_deep", "f3loc_s_deep"},
      {"room_type_s_deep", "f3loc_s_deep"},
      {"pri3d_s_deep", "f3loc_s_deep"},
      {"probe_room_style_deep", "probe_none_deep"},
      {"probe_room_type_deep", "probe_none_deep"},
      {"probe_pri3d_deep", "probe_none_deep"},
      {"ours_s_deep_1of8", "f3loc_s_deep_1of8"},
      {"room_type_s_deep_1of8", "f3loc_s_deep_1of8"},
      {"pri3d_s_deep_1of8", "f3loc_s_deep_1of8"},
      {"ours_s_deep_1of4", "f3loc_s_deep_1of4"},
      {"room_type_s_deep_1of4", "f3loc_s_deep_1of4"},
      {"pri3d_s_deep_1of4", "f3loc_s_deep_1of4"},
      {"ours_s_deep_1of2", "f3loc_s_deep_1of2"},
      {"room_type_s_deep_1of2", "f3loc_s_deep_1of2"},
      {"pri3d_s_deep_1of2", "f3loc_s_deep_1of2"}};
  // 3DP's multi-view network differs from F3Loc's in its trunk and upsampling only.
  std::set<std::string> network_3dp = model_init;
  network_3dp.insert({"model.mv.trunk", "model.mv.upsample"});
  const std::vector<std::pair<std::string, std::string>> models_3dp = {{"pri3d_m", "f3loc_m"},
                                                                       {"pri3d_f", "f3loc_f"}};
  // Pre-trainings compared in Tables 5 and 6: the same images, encoder and schedule. Table 6
  // rows differ in their objective (the method's section and its augmentation); Table 5
  // ablations in cleaning and refinement only.
  // The methods come from the registry, so that a new method is checked without touching this.
  std::set<std::string> objective = {"images.min_crop_scale", "images.color_jitter"};
  for (const auto& m : floc::pretrain::PretrainMethods()) objective.insert(m.name);
  const std::set<std::string> ablation = {"cleaning.enabled", "room_style.refinement.lambda"};
  std::vector<std::pair<std::string, std::set<std::string>>> pretrainings = {
      {"clean_only", ablation}, {"refine_only", ablation}, {"neither", ablation}};
  for (const auto& m : floc::pretrain::PretrainMethods())
    if (std::string(m.name) != "room_style") pretrainings.emplace_back(m.name, objective);
  for (const std::string preset : {"cpu", "paper"}) {
    const auto planned = Planned(preset);
    for (const auto& [row, reference] : models) {
      INFO(preset << ": " << row << " against " << reference);
      CHECK(Budget(planned.at("model/" + row), model_init) ==
            Budget(planned.at("model/" + reference), model_init));
    }
    for (const auto& [row, reference] : models_3dp) {
      INFO(preset << ": " << row << " against " << reference);
      CHECK(Budget(planned.at("model/" + row), network_3dp) ==
            Budget(planned.at("model/" + reference), network_3dp));
    }
    for (const auto& [p, drop] : pretrainings) {
      INFO(preset << ": " << p << " against room_style");
      CHECK(Budget(planned.at("pretrain/" + p), drop) ==
            Budget(planned.at("pretrain/room_style"), drop));
    }
  }
  // Single-frame against multi-view (F3Loc_s / F3Loc_m, Ours_s / Ours_m): the same floors, the
  // same schedule and stopping rule and the same number of epochs over the same chunks, so each
  // training image is seen equally often (mono trains on each of a chunk's 4 views, mv on the
  // chunk). The architecture, the batch (a multi-view sample holds 4 images) and which views
  // carry a label differ by design.
  for (const std::string preset : {"cpu", "paper"}) {
    const auto planned = Planned(preset);
    auto schedule = [&](const std::string& run) {
      const YAML::Node n = ConfigNode::LoadFile(planned.at("model/" + run)).node();
      YAML::Node s;
      s["dataset"] = n["dataset"];
      s["optim"] = n["optim"];
      for (const char* k : {"epochs", "patience", "min_delta", "min_epochs", "seed"}) {
        const YAML::Node v = n["train"][k];
        s["train"][k] = v.IsDefined() ? v.Scalar() : "default";
      }
      return Canonical(s, {"dataset.train_views"});
    };
    for (const auto& [s, m] : {std::pair{"f3loc_s", "f3loc_m"}, std::pair{"ours_s", "ours_m"}}) {
      INFO(preset << ": " << s << " against " << m);
      CHECK(schedule(s) == schedule(m));
    }
  }
  // And the check can fail: a budget change in one row is caught.
  const auto planned = Planned("cpu");
  const std::string changed = testing::TempDir("budget") + "/ours_s.yaml";
  WriteFileAtomic(changed, "base: " + planned.at("model/ours_s") + "\ntrain: {epochs: 99}\n");
  CHECK(Budget(changed, model_init) != Budget(planned.at("model/f3loc_s"), model_init));
}

TEST_CASE("the CPU preset's multi-view rows keep the checkpoint of best val loss") {
  // experiments/presets/cpu/mv.yaml says why; the rows compared with each other keep theirs
  // alike (the budget test above), the single-frame rows by val recall at 1 m.
  const auto planned = Planned("cpu");
  auto val_recall = [&](const std::string& run) {
    const YAML::Node n = ConfigNode::LoadFile(planned.at("model/" + run)).node();
    REQUIRE(n["train"]["val_recall"].IsDefined());
    return n["train"]["val_recall"].as<bool>();
  };
  // INFO here, not in the lambda: a message lives only in the scope that logs it.
  for (const char* m : {"f3loc_m", "ours_m", "pri3d_m"}) {
    INFO(m);
    CHECK_FALSE(val_recall(m));
  }
  for (const char* s : {"f3loc_s", "ours_s", "pri3d_s"}) {
    INFO(s);
    CHECK(val_recall(s));
  }
}

TEST_CASE("the multi-view rows start from their single-frame row's trunk (trunk_from)") {
  const auto planned = Planned("cpu");
  for (const auto& [m, s] : {std::pair{"f3loc_m", "f3loc_s"}, std::pair{"ours_m", "ours_s"}}) {
    INFO(m << " from " << s);
    const YAML::Node n = ConfigNode::LoadFile(planned.at(std::string("model/") + m)).node();
    CHECK(n["model"]["trunk_init"].as<std::string>().find("/models/" + std::string(s) +
                                                          "/best.pt") != std::string::npos);
    CHECK(n["model"]["trunk_init_prefix"].as<std::string>() ==
          "model.mono.depth_feature.resnet.0.");
  }
  // 3DP_m: its trunk to layer4 from the pri3d encoder, conv1..layer2 then from 3DP_s.
  {
    const YAML::Node n = ConfigNode::LoadFile(planned.at("model/pri3d_m")).node();
    CHECK(n["model"]["trunk_init"].as<std::string>().find("/pretrain/pri3d/encoder.pt") !=
          std::string::npos);
    CHECK(n["model"]["trunk_overlay"].as<std::string>().find("/models/pri3d_s/best.pt") !=
          std::string::npos);
  }
  // With a pre-training too, the encoder initializes the trunk and the run's trunk goes over
  // it (trunk_overlay: the layers it has); without a trunk_init an overlay is refused.
  const std::string dir = testing::TempDir("trunk_from");
  const std::string manifest = dir + "/runs.yaml";
  WriteFileAtomic(manifest,
                  "pretrain: {room_style: {config: room_style}}\n"
                  "models:\n  a: {variant: mono, data: f}\n"
                  "  b: {variant: mv, data: f, init_from: room_style, trunk_from: a}\n");
  plan::PlanInputs in;
  const std::string src = FLOC_SOURCE_DIR;
  in.manifest = manifest;
  in.experiments = src + "/experiments";
  in.preset_dir = src + "/experiments/presets/cpu";
  in.run_dir = dir + "/run";
  in.sets["f"] = TinyData() + "/synth_f";
  in.sets["episodes"] = TinyData() + "/episodes";
  const auto runs = plan::MakePlan(in);
  const auto b =
      std::find_if(runs.begin(), runs.end(), [](const auto& r) { return r.name == "b"; });
  REQUIRE(b != runs.end());
  const YAML::Node bm = YAML::Load(b->config)["model"];
  CHECK(bm["trunk_init"].as<std::string>().find("/pretrain/room_style/encoder.pt") !=
        std::string::npos);
  CHECK(bm["trunk_overlay"].as<std::string>().find("/models/a/best.pt") != std::string::npos);
  CHECK(bm["trunk_overlay_prefix"].as<std::string>() == "model.mono.depth_feature.resnet.0.");
  CHECK(std::count(b->needs.begin(), b->needs.end(), "model/a") == 1);
  CHECK_THROWS_WITH(
      models::LoadModelOptions(ConfigNode::FromString("type: mv\ntrunk_overlay: x.pt\n", "m"), 1.0),
      Catch::Contains("trunk_overlay"));
}

TEST_CASE(
    "variant lists compose in order: deep rows differ in the trunk alone (probes in budget too)") {
  for (const std::string preset : {"cpu", "paper"}) {
    const auto planned = Planned(preset);
    for (const auto& [deep, plain] :
         {std::pair{"f3loc_s_deep", "f3loc_s"}, std::pair{"probe_none_deep", "probe_none"}}) {
      INFO(preset << ": " << deep << " against " << plain);
      const auto a =
          train::LoadTrainOptions(ConfigNode::LoadFile(planned.at(std::string("model/") + deep)));
      const auto b =
          train::LoadTrainOptions(ConfigNode::LoadFile(planned.at(std::string("model/") + plain)));
      CHECK(a.model.mono.trunk.last_layer == 4);
      CHECK(a.freeze_trunk == b.freeze_trunk);
      // The CPU preset's deep trunk is ResNet-18 to layer4 with layer4 dilated; the paper
      // preset's single-frame trunk is that already (ResNet-50), so there the rows are alike.
      if (preset == "cpu") {
        CHECK(a.model.mono.trunk.depth == 18);
        CHECK(a.model.mono.trunk.dilate == std::array<bool, 3>{false, false, true});
        CHECK(b.model.mono.trunk.last_layer == 2);
      }
      // The depth-4 probes train on the fine-tuning's schedule (overlay probe_long), the
      // layer2 probes on probe.yaml's: for the probes the budget may differ too.
      std::set<std::string> trunk = {"method", "model.mono.trunk"};
      if (a.freeze_trunk)
        trunk.insert({"train.epochs", "train.min_epochs", "optim.lr_step_epochs"});
      YAML::Node na = ConfigNode::LoadFile(planned.at(std::string("model/") + deep)).node();
      YAML::Node nb = ConfigNode::LoadFile(planned.at(std::string("model/") + plain)).node();
      CHECK(Canonical(na, trunk) == Canonical(nb, trunk));
    }
    // On the CPU preset the depth-4 probe's budget is the depth-4 fine-tuning's: epochs,
    // minimum, early stopping and the learning-rate schedule (the paper preset's probes train
    // 20 epochs at every depth; it has no probe_long.yaml).
    if (preset != "cpu") continue;
    const auto probe =
        train::LoadTrainOptions(ConfigNode::LoadFile(planned.at("model/probe_none_deep")));
    const auto tuned =
        train::LoadTrainOptions(ConfigNode::LoadFile(planned.at("model/f3loc_s_deep")));
    INFO(preset << ": probe_none_deep's budget against f3loc_s_deep's");
    CHECK(probe.freeze_trunk);
    CHECK(probe.epochs == tuned.epochs);
    CHECK(probe.min_epochs == tuned.min_epochs);
    CHECK(probe.patience == tuned.patience);
    CHECK(probe.min_delta == tuned.min_delta);
    CHECK(probe.lr_step_epochs == tuned.lr_step_epochs);
  }
  // The label-efficiency rows: the deep row on the first 1/k of the floors, each sample k times.
  for (const std::string preset : {"cpu", "paper"}) {
    const auto planned = Planned(preset);
    for (const int k : {8, 4, 2}) {
      const std::string part = "model/f3loc_s_deep_1of" + std::to_string(k);
      INFO(preset << ": " << part);
      const auto o = train::LoadTrainOptions(ConfigNode::LoadFile(planned.at(part)));
      CHECK(o.train_floor_fraction == Approx(1.0 / k));
      CHECK(o.train_repeat == k);
      const std::set<std::string> data = {"method", "dataset.train_floor_fraction",
                                          "dataset.train_repeat"};
      CHECK(Canonical(ConfigNode::LoadFile(planned.at(part)).node(), data) ==
            Canonical(ConfigNode::LoadFile(planned.at("model/f3loc_s_deep")).node(), data));
    }
  }
  // An empty list and an unknown member are refused, naming the key.
  const std::string dir = testing::TempDir("variant_list");
  plan::PlanInputs in;
  const std::string src = FLOC_SOURCE_DIR;
  in.manifest = dir + "/runs.yaml";
  in.experiments = src + "/experiments";
  in.preset_dir = src + "/experiments/presets/cpu";
  in.run_dir = dir + "/run";
  in.sets["f"] = TinyData() + "/synth_f";
  in.sets["episodes"] = TinyData() + "/episodes";
  WriteFileAtomic(in.manifest, "pretrain: {}\nmodels:\n  a: {variant: [mono, dep], data: f}\n");
  CHECK_THROWS_WITH(plan::MakePlan(in), Catch::Contains("variant") && Catch::Contains("dep.yaml"));
  WriteFileAtomic(in.manifest, "pretrain: {}\nmodels:\n  a: {variant: [], data: f}\n");
  CHECK_THROWS_WITH(plan::MakePlan(in),
                    Catch::Contains("variant") && Catch::Contains("no variant"));
}

TEST_CASE("plan --seed: runs named @k with train.seed k, reading the @k runs they need") {
  const auto plain = Planned("cpu"), seeded = Planned("cpu", 2);
  REQUIRE(plain.size() == seeded.size());
  for (const auto& [run, path] : plain) {
    INFO(run);
    REQUIRE(seeded.count(run + "@2") == 1);
    YAML::Node a = YAML::Clone(ConfigNode::LoadFile(path).node());
    const YAML::Node b = ConfigNode::LoadFile(seeded.at(run + "@2")).node();
    CHECK(b["train"]["seed"].as<int>() == 2);
    CHECK(a["train"]["seed"].as<int>() == 0);
    if (a["model"] && a["model"]["trunk_init"]) {
      const std::string t = a["model"]["trunk_init"].as<std::string>(),
                        u = b["model"]["trunk_init"].as<std::string>();
      // runs/test/pretrain/room_style/encoder.pt -> runs/test/pretrain/room_style@2/encoder.pt
      const size_t slash = t.rfind('/');
      CHECK(u == t.substr(0, slash) + "@2" + t.substr(slash));
    }
    if (a["model"] && a["model"]["trunk_overlay"])
      CHECK(b["model"]["trunk_overlay"].as<std::string>().find("@2/best.pt") != std::string::npos);
    // Apart from the seed and the @2 paths, the configs are the same.
    a["train"]["seed"] = 2;
    if (a["model"] && a["model"]["trunk_init"]) a["model"]["trunk_init"] = b["model"]["trunk_init"];
    for (const char* k : {"mono_checkpoint", "mv_checkpoint", "trunk_overlay"})
      if (a["model"] && a["model"][k]) a["model"][k] = b["model"][k];
    CHECK(YAML::Dump(a) == YAML::Dump(b));
  }
}

TEST_CASE("result stages: each result name of the grammar gives its stage's fields") {
  const std::set<std::string> runs = {"f3loc_s",       "f3loc_s@1",           "f3loc_m",
                                      "s3d_f3loc_s@2", "f3loc_s_deep_1of8@1", "ours_s_refine_only"};
  const auto is_run = [&](const std::string& n) { return runs.count(n) > 0; };
  // file -> kind, subject, set, variant, seed tag
  const std::vector<std::array<std::string, 6>> cases = {
      {"eval/f3loc_s@1_f.json", "eval", "f3loc_s@1", "f", "", ""},
      {"eval/ours_s_refine_only_g.json", "eval", "ours_s_refine_only", "g", "", ""},
      {"eval/f3loc_s_deep_1of8@1_g.json", "eval", "f3loc_s_deep_1of8@1", "g", "", ""},
      {"eval/mcl_s3d_f3loc_s@2_s3d.json", "eval", "s3d_f3loc_s@2", "s3d", "mcl", ""},
      {"eval/posefree_f3loc_m_g.json", "eval", "f3loc_m", "g", "posefree", ""},
      {"eval/roomprior_f3loc_s_f.json", "eval", "f3loc_s", "f", "roomprior", ""},
      {"eval/roomprior0_f3loc_s@1_f.json", "eval", "f3loc_s@1", "f", "roomprior0", ""},
      {"eval/roomcls_f3loc_s_g.json", "eval", "f3loc_s", "g", "roomcls", ""},
      {"eval/roomdisc_f3loc_s_g.json", "eval", "f3loc_s", "g", "roomdisc", ""},
      {"eval/constant_f3loc_s_f.json", "constant", "f3loc_s", "f", "", ""},
      {"eval/oracle_cols_f3loc_m_f.json", "oracle_cols", "f3loc_m", "f", "", ""},
      {"eval/roomprior_oracle_cols_f3loc_s_g.json", "oracle_cols", "f3loc_s", "g", "roomprior", ""},
      {"eval/oracle_mcl_f.json", "oracle", "mcl", "f", "", ""},
      {"eval/roomprior_oracle_histogram_s3d.json", "oracle", "histogram", "s3d", "roomprior", ""},
      {"eval/pfnet_f.json", "baseline", "pfnet", "f", "", ""},
      {"eval/laser@2_s3d.json", "baseline", "laser", "s3d", "", "@2"},
      {"eval/track_f3loc_s@1.json", "track", "f3loc_s@1", "t", "", ""},
      {"eval/track_roomprior0_f3loc_s.json", "track", "f3loc_s", "t", "roomprior0", ""},
      {"eval/track_hard_f3loc_s@1.json", "track", "f3loc_s@1", "hard", "", ""},
      {"eval/track_oracle.json", "track_oracle", "", "t", "", ""},
      {"eval/track_roomprior_oracle.json", "track_oracle", "", "t", "roomprior", ""},
      {"eval/track_hard_exact_oracle.json", "track_oracle", "", "hard", "exact", ""},
      {"eval/track_hard_laser@1.json", "baseline_track", "laser", "hard", "", "@1"},
      {"eval/track_laser.json", "baseline_track", "laser", "t", "", ""},
  };
  for (const auto& c : cases) {
    INFO(c[0]);
    const plan::ResultStage s = plan::StageOfResult(c[0], is_run);
    CHECK(s.file == c[0]);
    CHECK(s.kind == c[1]);
    CHECK(s.subject == c[2]);
    CHECK(s.set == c[3]);
    CHECK(s.variant == c[4]);
    CHECK(s.seed_tag == c[5]);
  }
  CHECK(plan::StageLine(plan::StageOfResult("eval/track_oracle.json", is_run)) ==
        "eval/track_oracle.json\ttrack_oracle\t-\tt\t-\t-");
  CHECK(plan::StageLine(plan::StageOfResult("eval/laser@2_g.json", is_run)) ==
        "eval/laser@2_g.json\tbaseline\tlaser\tg\t-\t@2");
}

TEST_CASE("result stages: a name outside the grammar is an error naming the file and the part") {
  const auto is_run = [](const std::string& n) { return n == "f3loc_s" || n == "f3loc_m"; };
  using Catch::Contains;
  // A run the manifest does not have (a typo in tables.yaml), with and without a variant.
  CHECK_THROWS_WITH(plan::StageOfResult("eval/f3lco_s_f.json", is_run),
                    Contains("eval/f3lco_s_f.json") && Contains("'f3lco_s' is no run"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/roomprior_f3lco_s_f.json", is_run),
                    Contains("'f3lco_s' is no run"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/track_f3loc_x.json", is_run),
                    Contains("'f3loc_x' is no run"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/oracle_cols_f3loc_x_f.json", is_run),
                    Contains("'f3loc_x' is no run"));
  // Unknown set, oracle method; not eval/NAME.json.
  CHECK_THROWS_WITH(plan::StageOfResult("eval/f3loc_s_h.json", is_run),
                    Contains("unknown set 'h'"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/oracle_particle_f.json", is_run),
                    Contains("unknown oracle method 'particle'"));
  CHECK_THROWS_WITH(plan::StageOfResult("results/f3loc_s_f.json", is_run),
                    Contains("expected eval/NAME.json"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/f3loc_s_f.csv", is_run),
                    Contains("expected eval/NAME.json"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/f3loc.json", is_run), Contains("expected NAME_SET"));
  // A variant its kind does not take.
  CHECK_THROWS_WITH(plan::StageOfResult("eval/posefree_oracle_mcl_f.json", is_run),
                    Contains("oracle result takes no variant 'posefree'"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/constant_pfnet_f.json", is_run),
                    Contains("baseline result takes no variant 'constant'"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/track_exact_oracle.json", is_run),
                    Contains("hard set's diagnostic"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/track_pfnet.json", is_run),
                    Contains("only LASER's scores are tracked"));
  CHECK_THROWS_WITH(plan::StageOfResult("eval/laser@x_f.json", is_run), Contains("laser@x"));
}

TEST_CASE(
    "result stages: every result of experiments/tables.yaml names a stage and a run of "
    "runs.yaml") {
  std::set<std::string> runs;
  for (int seed = 0; seed < 3; ++seed)
    for (const auto& [run, path] : Planned("cpu", seed))
      if (run.rfind("model/", 0) == 0) runs.insert(run.substr(6));
  const auto is_run = [&](const std::string& n) { return runs.count(n) > 0; };
  size_t n = 0;
  for (const auto& t :
       eval::LoadTableSpecs(std::string(FLOC_SOURCE_DIR) + "/experiments/tables.yaml")) {
    for (const auto& file : eval::TableResultFiles(t, 3)) {
      INFO(t.name << ": " << file);
      CHECK_NOTHROW(plan::StageOfResult(file, is_run));
      ++n;
    }
  }
  CHECK(n > 300);
}

TEST_CASE("the trainer checks the localization's rules again with the model's source frames") {
  const auto planned = Planned("cpu");
  const std::string m = planned.at("model/f3loc_m");
  // model.source_frames 3: a piece needs more than 3 + 9 frames.
  CHECK_THROWS_WITH(
      train::LoadTrainOptions(ConfigNode::LoadFile(m, {"localization.traj_len=12"})),
      Catch::Contains("localization.traj_len") && Catch::Contains("source_frames + 9 = 12"));
  CHECK(train::LoadTrainOptions(ConfigNode::LoadFile(m, {"localization.traj_len=13"}))
            .localization.traj_len == 13);
  // The other rules of the localization hold there too.
  CHECK_THROWS_WITH(train::LoadTrainOptions(
                        ConfigNode::LoadFile(m, {"localization.room_prior.source=classifier"})),
                    Catch::Contains("localization.room_prior.classifier") &&
                        Catch::Contains("is required with source: classifier"));
}
