#include "pretrain/methods/cross_modal.h"

#include "pretrain/image_bank.h"
#include "pretrain/networks.h"

namespace floc::pretrain {

CrossModalMethod::CrossModalMethod(const MethodSetup& s, int projection_dim, double tau,
                                   std::string column)
    : o_(s.options),
      tau_(tau),
      column_(std::move(column)),
      proj_(ProjectionHead(s.dim, projection_dim)) {}

std::vector<torch::nn::Module*> CrossModalMethod::Heads() {
  return {proj_.ptr().get(), PartnerNet()};
}

int64_t CrossModalMethod::BeginEpoch(const EpochContext& ctx, std::mt19937_64& /*rng*/) {
  top1_.Reset();
  return static_cast<int64_t>(ctx.meta.size());
}

Batch CrossModalMethod::SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) {
  return UniformBatch(size, images, rng);
}

torch::Tensor CrossModalMethod::Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) {
  torch::Tensor theta;
  const torch::Tensor img =
      Augment(in.images, o_.augment, rng, &theta).narrow(0, in.begin, in.size);
  const torch::Tensor za = proj_->forward(enc->forward(img)), zb = Partners(in, theta);
  // Retrieval top-1 inside the slice: does each image pick its own partner?
  top1_.Add(za, zb);
  return AlignInfoNceLoss(za, zb, tau_);
}

void RequireCapturePoses(const Collection& c, const std::string& method) {
  if (c.poses.size() != c.size()) {
    throw Error(fmt::format(
        "{}/captures.csv: method {} needs the capture poses (columns x, y, yaw)", c.dir, method));
  }
}

}  // namespace floc::pretrain
