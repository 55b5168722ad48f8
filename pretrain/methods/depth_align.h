#pragma once
// A cross-modal pre-training in the spirit of 3DP (Table 6): each image is aligned (InfoNCE,
// both directions) with the depth profile its camera sees: `columns` planar column depths cast
// on the floorplan at the capture pose (the depth a sensor would give; the synthetic benchmark
// has no depth images), through a small MLP depth branch. The crop / flip of each image is
// applied to its profile too. Extra column: align_top1 (does each image pick its own profile
// within the slice?).
#include <memory>
#include <string>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

// The targets: <maps>/<scene>/map.png at resolution_m_per_px, f_w from <episodes>/camera.yaml
// unless given.
struct DepthAlignOptions {
  double tau = 0.1;
  int projection_dim = 128;
  std::string maps;
  double resolution_m_per_px = 0.01;
  int columns = 32;
  double max_range_m = 15.0;
  double f_w = 0.0;  // 0: from <episodes>/camera.yaml (required there then)
  int hidden = 256;
};
// The `depth_align:` section: tau, projection_dim, maps (required), resolution_m_per_px,
// columns, max_range_m, f_w, hidden.
DepthAlignOptions LoadDepthAlignOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadDepthAlign(const ConfigNode& section,
                                                 const PretrainOptions& common);

}  // namespace floc::pretrain
