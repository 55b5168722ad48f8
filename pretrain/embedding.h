#pragma once
// Embeddings of bank images by the style encoder (eval mode, no autograd), alone or shared out
// over the data-parallel ranks.
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "pretrain/constraints.h"
#include "pretrain/networks.h"

namespace floc::dist {
class Distributed;
}

namespace floc::pretrain {

// Embeddings of bank rows `rows`, batch by batch.
Embeddings Embed(StyleEncoder& enc, const torch::Tensor& bank, const std::vector<int64_t>& rows,
                 int batch);
// The same with the rows shared out over the ranks (rank r takes rows r, r + W, ...) and
// gathered back, so that every rank holds all embeddings in the original order. Collective.
Embeddings EmbedAll(StyleEncoder& enc, const torch::Tensor& bank, const std::vector<int64_t>& rows,
                    int batch, dist::Distributed& dd);
// A copy as a float tensor [rows, dim].
torch::Tensor ToTensor(const Embeddings& e);

}  // namespace floc::pretrain
