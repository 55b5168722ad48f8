#include "tests/train_set.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/models/state_dict.h"
#include "floc/synth/writer.h"
#include "tests/testing.h"

namespace floc::testing {

std::string WriteSynthSet(const std::string& tag, const std::string& yaml) {
  const std::string root = TempDir(tag) + "/data";
  synth::WriteSynthDataset(
      synth::LoadSynthDatasetOptions(ConfigNode::FromString(yaml, tag + ".yaml")), root, "");
  return root;
}

const std::string& TinyTrainSet() {
  static const std::string dir =
      WriteSynthSet(
          "train_data",
          "seed: 1\nscenes: {train: 2, val: 1, test: 1}\nlayout: {min_rooms: 4, max_rooms: "
          "5}\nsynth_f: {chunks_per_scene: 4}\nsynth_g: {chunks_per_scene: 0}\nsynth_t: "
          "{frames: 30, splits: [test]}\nsynth_s3d: {enabled: false}\nepisodes: "
          "{per_scene: 0}\n") +
      "/synth_f";
  return dir;
}

double MaxWeightDifference(const std::string& checkpoint_a, const std::string& checkpoint_b,
                           int* compared) {
  const models::TensorDict a = models::ReadTensorDict(checkpoint_a),
                           b = models::ReadTensorDict(checkpoint_b);
  double worst = 0;
  *compared = 0;
  for (const auto& [k, t] : a) {
    if (k.rfind("model.", 0) != 0 || !t.is_floating_point()) continue;
    const auto it = b.find(k);
    if (it == b.end()) return INFINITY;  // a tensor the other lacks
    worst = std::max(
        worst, (t.to(torch::kFloat64) - it->second.to(torch::kFloat64)).abs().max().item<double>());
    ++*compared;
  }
  return worst;
}

std::string MetricsWithoutTimings(const std::string& csv_path, int timing_columns) {
  std::istringstream in(ReadFile(csv_path));
  std::string line, out;
  while (std::getline(in, line)) {
    for (int i = 0; i < timing_columns; ++i) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

}  // namespace floc::testing
