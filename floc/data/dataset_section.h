#pragma once
// The `dataset:` section that the run configs share (observation models, PF-net, LASER): the set
// folder, which must exist, the training and validation splits and the maps' resolution.
#include <string>

#include "floc/core/config.h"

namespace floc::data {

struct DatasetSection {
  std::string path, train_split = "train", val_split = "val";
  double resolution_m_per_px = 0.01;
  int max_train = 0, max_val = 0;  // max_train_<items> / max_val_<items> (0: all)
};
// Reads those keys of `node`, the limits as max_train_<items> and max_val_<items> (e.g. items
// "chunks"); the caller reads its own keys and calls node.Finish(). A missing or non-existent
// path is an error naming the key.
DatasetSection LoadDatasetSection(const ConfigNode& node, const std::string& items);

// The section's folder, splits and resolution into a run's options (every trainer's options
// name them dataset, train_split, val_split, resolution_m_per_px).
template <class RunOptions>
void ApplyDatasetSection(const DatasetSection& s, RunOptions* o) {
  o->dataset = s.path;
  o->train_split = s.train_split;
  o->val_split = s.val_split;
  o->resolution_m_per_px = s.resolution_m_per_px;
}

// A run config's head, as every trainer reads it: its `method` label and its `dataset:` section
// into `o` (ApplyDatasetSection), the section's limits into *max_train and *max_val. Returns the
// section for the caller's own keys; the caller calls its Finish().
template <class RunOptions>
ConfigNode LoadRunHead(const ConfigNode& run, const std::string& items, RunOptions* o,
                       int* max_train, int* max_val) {
  o->method = run.Get<std::string>("method", "");
  ConfigNode section = run.Child("dataset");
  const DatasetSection s = LoadDatasetSection(section, items);
  ApplyDatasetSection(s, o);
  *max_train = s.max_train;
  *max_val = s.max_val;
  return section;
}

}  // namespace floc::data
