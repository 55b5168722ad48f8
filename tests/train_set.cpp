#include "tests/train_set.h"

#include "floc/core/config.h"
#include "floc/synth/writer.h"
#include "tests/testing.h"

namespace floc::testing {

const std::string& TinyTrainSet() {
  static const std::string dir = [] {
    const std::string root = TempDir("train_data") + "/data";
    const auto c = ConfigNode::FromString(
        "seed: 1\nscenes: {train: 2, val: 1, test: 1}\nlayout: {min_rooms: 4, max_rooms: 5}\n"
        "synth_f: {chunks_per_scene: 4}\nsynth_g: {chunks_per_scene: 0}\nsynth_t: {frames: 30, "
        "splits: [test]}\nsynth_s3d: {enabled: false}\nepisodes: {per_scene: 0}\n",
        "train-test.yaml");
    synth::WriteSynthDataset(synth::LoadSynthDatasetOptions(c), root, "");
    return root + "/synth_f";
  }();
  return dir;
}

}  // namespace floc::testing
