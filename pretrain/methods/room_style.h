#pragma once
// The paper's pre-training (METHOD.md stage 2): the encoder learns room style from InfoMap
// pseudo-rooms of the refined kNN graph, with the cluster-level contrastive loss L_C against a
// momentum centroid memory plus gamma times the style network's same-room loss L_pred on
// balanced pairs. Batches are P clusters x K instances. The refinement strength lambda is
// fixed or re-fitted every epoch (FitLambda). Extra outputs: style_net.pt, and the columns
// loss_contrast, loss_pred, style_acc_train, style_acc_heldout.
#include <memory>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct RoomStyleOptions {
  double tau = 0.05, momentum = 0.2, gamma = 1.0;
  int pairs_per_batch = 64;  // style-network pairs per batch (half same room, half not)
  int style_hidden = 256;
  int instances_per_cluster = 4;  // K of the P x K batches (P = batch / K clusters)
  // refinement: lambda fixed (>= 0; 0 = no refinement) or learnable (FitLambda, starting at
  // lambda_init, re-fitted every epoch and used at the next clustering).
  bool lambda_learnable = true;
  double lambda = 0.5, max_lambda = 1.0;
};
// The `room_style:` section: tau, momentum, gamma, pairs_per_batch, style_hidden,
// instances_per_cluster (must divide batch_size), and
// refinement: {lambda: learnable | <number>, lambda_init, max_lambda}.
RoomStyleOptions LoadRoomStyleOptions(const ConfigNode& section, int batch_size);
std::shared_ptr<const MethodSpec> LoadRoomStyle(const ConfigNode& section,
                                                const PretrainOptions& common);

}  // namespace floc::pretrain
