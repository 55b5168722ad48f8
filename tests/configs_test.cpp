// Every config file under experiments/ loads with its loader (unknown keys, bad values and
// broken `base:` references fail here rather than an hour into a reproduction). Data paths
// are pointed at a tiny generated set; nothing trains.
#include <filesystem>
#include <map>
#include <set>

#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/eval/oracle.h"
#include "floc/synth/writer.h"
#include "floc/train/trainer.h"
#include "pretrain/pretrainer.h"
#include "tests/testing.h"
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
  static const std::string root = [] {
    const std::string r = testing::TempDir("configs_data") + "/data";
    const auto c = ConfigNode::FromString(
        "seed: 1\nscenes: {train: 1, val: 1, test: 1}\nlayout: {min_rooms: 4, max_rooms: 4}\n"
        "synth_f: {chunks_per_scene: 1}\nsynth_g: {chunks_per_scene: 0}\nsynth_t: {frames: 20, "
        "splits: []}\n"
        "synth_s3d: {enabled: false}\nepisodes: {per_scene: 1}\n",
        "configs-test.yaml");
    synth::WriteSynthDataset(synth::LoadSynthDatasetOptions(c), r, "");
    return r;
  }();
  return root;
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
  for (const auto& f : Yamls("models")) {
    INFO(f);
    CHECK_NOTHROW(train::LoadTrainOptions(
        ConfigNode::LoadFile(f, {"dataset.path=" + TinyData() + "/synth_f"})));
    ++loaded;
  }
  for (const auto& f : Yamls("pretrain")) {
    INFO(f);
    std::vector<std::string> sets = {"data.episodes=" + TinyData() + "/episodes",
                                     "data.split_file=" + TinyData() + "/synth_f/split.yaml",
                                     "encoder.init=\"\""};
    if (f.find("depth_align") != std::string::npos)
      sets.push_back("depth_align.maps=" + TinyData() + "/synth_f");
    CHECK_NOTHROW(pretrain::LoadPretrainOptions(ConfigNode::LoadFile(f, sets)));
    ++loaded;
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
  const YAML::Node n =
      ConfigNode::LoadFile(std::string(FLOC_SOURCE_DIR) + "/experiments/" + file).node();
  std::set<std::string> drop = init_keys;
  drop.insert("method");
  return Canonical(n, drop);
}

}  // namespace

TEST_CASE("compared rows get the same budget: configs differ only in their initialization") {
  // Fine-tuned rows (Tables 1, 5, 6): F3Loc_X against every pre-trained X of the same variant.
  const std::set<std::string> model_init = {"model.trunk_init", "model.mono_checkpoint",
                                            "model.mv_checkpoint"};
  const std::vector<std::pair<std::string, std::vector<std::string>>> models = {
      {"mono",
       {"ours_s", "simclr_s", "depth_align_s", "ours_s_clean_only", "ours_s_refine_only",
        "ours_s_neither"}},
      {"mv", {"ours_m"}},
      {"comp", {"ours_f"}},
      {"mono_s3d", {"ours_s_s3d"}},
  };
  // Pre-trainings compared in Tables 5 and 6: the same images, encoder and schedule. Table 6
  // rows differ in their objective (the method's section and its augmentation); Table 5
  // ablations in cleaning and refinement only.
  const std::set<std::string> objective = {"room_style", "simclr", "depth_align",
                                           "images.min_crop_scale", "images.color_jitter"};
  const std::set<std::string> ablation = {"cleaning.enabled", "room_style.refinement.lambda"};
  const std::vector<std::pair<std::string, std::set<std::string>>> pretrainings = {
      {"simclr", objective},
      {"depth_align", objective},
      {"clean_only", ablation},
      {"refine_only", ablation},
      {"neither", ablation}};
  for (const std::string preset : {"cpu", "paper"}) {
    for (const auto& [base, rows] : models) {
      const std::string reference = "models/" + base + "_" + preset + ".yaml";
      for (const auto& row : rows) {
        const std::string file = "models/" + row + "_" + preset + ".yaml";
        INFO(file << " against " << reference);
        CHECK(Budget(file, model_init) == Budget(reference, model_init));
      }
    }
    const std::string reference = "pretrain/room_style_" + preset + ".yaml";
    for (const auto& [p, drop] : pretrainings) {
      const std::string file = "pretrain/" + p + "_" + preset + ".yaml";
      INFO(file << " against " << reference);
      CHECK(Budget(file, drop) == Budget(reference, drop));
    }
  }
}
