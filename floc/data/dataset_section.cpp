#include "floc/data/dataset_section.h"

#include <fmt/format.h>

#include "floc/core/config.h"
#include "floc/core/file_io.h"

namespace floc::data {

DatasetSection LoadDatasetSection(const ConfigNode& d, const std::string& items) {
  DatasetSection s;
  s.path = d.Require<std::string>("path");
  if (!DirExists(s.path)) d.Fail("path", fmt::format("'{}' does not exist", s.path));
  s.train_split = d.GetChoice("train_split", s.train_split, {"train", "val", "test"});
  s.val_split = d.GetChoice("val_split", s.val_split, {"train", "val", "test"});
  s.resolution_m_per_px = d.GetDouble("resolution_m_per_px", s.resolution_m_per_px, 1e-4, 1.0);
  s.max_train = d.GetInt("max_train_" + items, 0, 0, 100000000);
  s.max_val = d.GetInt("max_val_" + items, 0, 0, 100000000);
  return s;
}

}  // namespace floc::data
