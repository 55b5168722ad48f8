#include "pretrain/method_registry.h"

#include <fmt/format.h>

#include "floc/core/error.h"
#include "pretrain/methods/crl.h"
#include "pretrain/methods/depth_align.h"
#include "pretrain/methods/ecl.h"
#include "pretrain/methods/ego2map.h"
#include "pretrain/methods/pri3d.h"
#include "pretrain/methods/room_style.h"
#include "pretrain/methods/room_type.h"
#include "pretrain/methods/simclr.h"
#include "pretrain/methods/spa.h"

namespace floc::pretrain {

const std::vector<MethodEntry>& PretrainMethods() {
  static const std::vector<MethodEntry> methods = {
      {"room_style", "the paper: cluster contrast on InfoMap pseudo-rooms + style network",
       &LoadRoomStyle},
      {"simclr", "SimCLR: two augmented views, NT-Xent, projection head", &LoadSimClr},
      {"depth_align", "images aligned with their cast depth profiles (3DP-style)", &LoadDepthAlign},
      {"ego2map", "images aligned with the top-down class map around them (Ego2-Map-style)",
       &LoadEgo2Map},
      {"crl", "SimCLR on views drawn by their contrastive loss (CRL-style, no RL)", &LoadCrl},
      {"pri3d",
       "3DP as described (Pri3D-style): pixel correspondences across views + 2D-3D point "
       "contrast",
       &LoadPri3d},
      {"ecl",
       "windows of captures vs a PointNet of their semantic cloud + inverse dynamics (ECL-style, "
       "no RL)",
       &LoadEcl},
      {"room_type",
       "positive control, uses room labels: cross-entropy on each capture's true room type",
       &LoadRoomType},
      {"spa",
       "multi-view voxel features rendered to RGB + depth, masked input (SPA-style, no teacher)",
       &LoadSpa},
  };
  return methods;
}

const MethodEntry& FindPretrainMethod(const std::string& name) {
  std::string known;
  for (const MethodEntry& m : PretrainMethods()) {
    if (name == m.name) return m;
    known += (known.empty() ? "" : ", ") + std::string(m.name);
  }
  throw Error(fmt::format("unknown pre-training method '{}' (known: {})", name, known));
}

}  // namespace floc::pretrain
