// Every config file under experiments/ loads with its loader (unknown keys, bad values and
// broken `base:` references fail here rather than an hour into a reproduction). Data paths
// are pointed at a tiny generated set; nothing trains.
#include <filesystem>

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
      sets.push_back("depth.maps=" + TinyData() + "/synth_f");
    CHECK_NOTHROW(pretrain::LoadPretrainOptions(ConfigNode::LoadFile(f, sets)));
    ++loaded;
  }
  CHECK(loaded >= 40);
}
