#include "pretrain/embedding.h"

#include <algorithm>
#include <cstring>

#include "floc/dist/distributed.h"
#include "pretrain/image_bank.h"

namespace floc::pretrain {

Embeddings Embed(StyleEncoder& enc, const torch::Tensor& bank, const std::vector<int64_t>& rows,
                 int batch) {
  torch::NoGradGuard no_grad;
  enc->eval();
  Embeddings out(static_cast<Eigen::Index>(rows.size()), enc->dim());
  for (size_t s = 0; s < rows.size(); s += batch) {
    const size_t e = std::min(rows.size(), s + batch);
    const torch::Tensor idx = torch::from_blob(const_cast<int64_t*>(rows.data() + s),
                                               {static_cast<int64_t>(e - s)}, torch::kLong);
    const torch::Tensor f = enc->forward(Normalize(bank.index_select(0, idx))).contiguous();
    std::memcpy(out.row(static_cast<Eigen::Index>(s)).data(), f.data_ptr<float>(),
                sizeof(float) * f.numel());
  }
  return out;
}

torch::Tensor ToTensor(const Embeddings& e) {
  return torch::from_blob(const_cast<float*>(e.data()), {e.rows(), e.cols()}).clone();
}

Embeddings EmbedAll(StyleEncoder& enc, const torch::Tensor& bank, const std::vector<int64_t>& rows,
                    int batch, dist::Distributed& dd) {
  if (!dd.active()) return Embed(enc, bank, rows, batch);
  const int w = dd.world();
  std::vector<int64_t> mine;
  for (size_t i = static_cast<size_t>(dd.rank()); i < rows.size(); i += w) mine.push_back(rows[i]);
  Embeddings part = mine.empty() ? Embeddings(0, enc->dim()) : Embed(enc, bank, mine, batch);
  const torch::Tensor g = dd.AllGatherRows(ToTensor(part)).contiguous();
  Embeddings out(static_cast<Eigen::Index>(rows.size()), enc->dim());
  int64_t off = 0;
  for (int r = 0; r < w; ++r) {
    for (size_t i = static_cast<size_t>(r); i < rows.size(); i += w, ++off) {
      std::memcpy(out.row(static_cast<Eigen::Index>(i)).data(), g[off].data_ptr<float>(),
                  sizeof(float) * enc->dim());
    }
  }
  return out;
}

}  // namespace floc::pretrain
