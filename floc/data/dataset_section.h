#pragma once
// The `dataset:` section that the run configs share (observation models, PF-net): the set
// folder, which must exist, the training and validation splits and the maps' resolution.
#include <string>

namespace floc {
class ConfigNode;
}

namespace floc::data {

struct DatasetSection {
  std::string path, train_split = "train", val_split = "val";
  double resolution_m_per_px = 0.01;
};
// Reads those keys of `node`; the caller reads its own keys and calls node.Finish(). A missing
// or non-existent path is an error naming the key.
DatasetSection LoadDatasetSection(const ConfigNode& node);

}  // namespace floc::data
