#include "pretrain/method_registry.h"

#include <fmt/format.h>

#include "floc/core/error.h"
#include "pretrain/methods/depth_align.h"
#include "pretrain/methods/room_style.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {

const std::vector<MethodEntry>& PretrainMethods() {
  static const std::vector<MethodEntry> methods = {
      {"room_style", "the paper: cluster contrast on InfoMap pseudo-rooms + style network",
       &LoadRoomStyle},
      {"simclr", "SimCLR: two augmented views, NT-Xent, projection head", &LoadSimClr},
      {"depth_align", "images aligned with their cast depth profiles (3DP-style)", &LoadDepthAlign},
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
